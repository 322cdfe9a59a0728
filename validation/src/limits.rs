//! Resource limits of the `bks` command line — part of its contract (README "Limits").
//!
//! Every size a user can ask for has a bound here, checked **before** anything is allocated, so
//! that no command can panic on a capacity overflow, abort on an allocation failure, run for
//! hours or read without end. Each bound is derived from what the 2-core reference machine does
//! in a few seconds and a few hundred MB (the derivation is in each constant's doc). Where a user
//! legitimately wants more, `--allow-large` raises a bound to its `*_LARGE` value — still a
//! bound (checked the same way), chosen so that the largest request fits in ~1 GB and minutes,
//! not hours.
//!
//! The module is shared: `bks approx`, `moments`, `table1`, `dynamics`, `simulate`, `validate`
//! use it now, and `bks sweep` can reuse [`Limits`], [`read_text_file`] and the check helpers.

use anyhow::{bail, Result};
use std::io::Read;
use std::path::Path;

/// Operator degree n (`--n`): the default bound.
///
/// Preparing an operator of degree n costs O(n²) (the coefficient transform) and evaluating it
/// O(n) per point: `bks approx --operator bks --function 'exp(x)' --grid 2001` took 0.21 s at
/// n = 1 000 and 8.1 s at n = 10 000 (dev-profile binary, 2-core machine at load ≈ 10, 2026-12-17);
/// at n = 100 000 the previous code did not finish within 20 s.
pub const MAX_DEGREE: usize = 10_000;
/// Operator degree with `--allow-large` (O(n²): about 100 × the n = 10 000 time, minutes).
pub const MAX_DEGREE_LARGE: usize = 100_000;
/// Evaluation points (`--grid`, the length of `--x`): 8 bytes each per output column.
pub const MAX_POINTS: usize = 1_000_000;
/// Evaluation points with `--allow-large` (≈ 0.5 GB of output columns).
pub const MAX_POINTS_LARGE: usize = 20_000_000;
/// Degrees of `table1 --n` and `--curves-n-max` (every n runs the whole table, with
/// `--optimize` an LP whose size grows with n).
pub const MAX_TABLE1_DEGREE: usize = 2_000;
/// `table1` degrees with `--allow-large`.
pub const MAX_TABLE1_DEGREE_LARGE: usize = 20_000;
/// Items of one comma-separated list (`--x`, `--lambdas`, `--q`, …). The kernel caps one
/// argument at 128 KiB, so this bound is only reached through a file or a script.
pub const MAX_LIST_ITEMS: usize = 1_000_000;
/// Monte Carlo seeds of `bks validate --seeds` (each seed costs ≈ 0.1 s of simulation).
pub const MAX_SEEDS: usize = 1_000;
/// Seeds with `--allow-large`.
pub const MAX_SEEDS_LARGE: usize = 10_000;
/// Control steps of one simulation, duration / control_dt (10 s at 1 kHz is 10 000 steps and
/// takes ≈ 0.1 s; 1 000 000 steps ≈ 10 s).
pub const MAX_CONTROL_STEPS: usize = 1_000_000;
/// Control steps with `--allow-large` (≈ 15 min).
pub const MAX_CONTROL_STEPS_LARGE: usize = 100_000_000;
/// Plant (RK4) steps of one simulation, duration / plant_dt; also bounds the vibration-noise
/// table (2 samples per plant step per noisy joint, 8 bytes each: 2·10⁶ steps ≈ 96 MB).
pub const MAX_PLANT_STEPS: usize = 2_000_000;
/// Plant steps with `--allow-large` (the noise table then needs up to ≈ 1 GB).
pub const MAX_PLANT_STEPS_LARGE: usize = 20_000_000;
/// RK4 substeps per control step, control_dt / plant_dt.
pub const MAX_SUBSTEPS: usize = 10_000;
/// Recorded samples of one simulation, steps / record_every: 11 signals × DOF × 8 bytes each
/// (528 bytes for the 6-joint PUMA; 200 000 rows ≈ 106 MB).
pub const MAX_RECORDED: usize = 200_000;
/// Recorded samples with `--allow-large` (≈ 1 GB at 8 joints).
pub const MAX_RECORDED_LARGE: usize = 1_500_000;
/// Size of a scenario or robot TOML file (the shipped ones are < 2 KB).
pub const MAX_TOML_BYTES: u64 = 1 << 20;
/// Size of a `--samples` CSV file (≈ 1.5 M rows of `t,f`).
pub const MAX_CSV_BYTES: u64 = 64 << 20;
/// Data rows of a `--samples` CSV file.
pub const MAX_CSV_ROWS: usize = 1_000_000;
/// Characters of a `--function` expression.
pub const MAX_EXPR_LEN: usize = 4_096;
/// Nesting depth of a `--function` expression: brackets, function calls and chains of unary
/// operators together (the parser and evaluator recurse once per level).
pub const MAX_EXPR_DEPTH: usize = 64;
/// Work budget of one command's `--function` evaluations, in expression-tree node evaluations
/// (evaluations × nodes). A count, not a timer, so the same input always gets the same answer.
/// evalexpr manages about 10⁶ node evaluations per second on the loaded reference machine
/// (a 100-term sum at n = 200: 1.26 s), so the budget caps a command at about a minute there.
pub const MAX_EXPR_WORK: u64 = 50_000_000;
/// Sampling period of `bks tune --dt`, s: the gains are [α, β/T, 2γ/T²], so T must keep T⁻²
/// finite and well away from overflow (T ≥ 1e-9 s → 2γ/T² ≤ 2e18) and be a sampling period, not
/// a geological age (T ≤ 1e3 s).
pub const TUNE_DT_RANGE: (f64, f64) = (1e-9, 1e3);

/// The bounds in force for one command: the defaults, or the `--allow-large` values.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Limits {
    /// `--allow-large` given.
    pub large: bool,
}

impl Limits {
    /// The bounds for `large` = `--allow-large`.
    pub fn new(large: bool) -> Self {
        Limits { large }
    }

    fn pick(&self, default: usize, large: usize) -> usize {
        if self.large {
            large
        } else {
            default
        }
    }

    /// Bound on the operator degree.
    pub fn degree(&self) -> usize {
        self.pick(MAX_DEGREE, MAX_DEGREE_LARGE)
    }
    /// Bound on evaluation points.
    pub fn points(&self) -> usize {
        self.pick(MAX_POINTS, MAX_POINTS_LARGE)
    }
    /// Bound on table1 degrees.
    pub fn table1_degree(&self) -> usize {
        self.pick(MAX_TABLE1_DEGREE, MAX_TABLE1_DEGREE_LARGE)
    }
    /// Bound on Monte Carlo seeds.
    pub fn seeds(&self) -> usize {
        self.pick(MAX_SEEDS, MAX_SEEDS_LARGE)
    }
    /// Bound on control steps.
    pub fn control_steps(&self) -> usize {
        self.pick(MAX_CONTROL_STEPS, MAX_CONTROL_STEPS_LARGE)
    }
    /// Bound on plant steps.
    pub fn plant_steps(&self) -> usize {
        self.pick(MAX_PLANT_STEPS, MAX_PLANT_STEPS_LARGE)
    }
    /// Bound on recorded samples.
    pub fn recorded(&self) -> usize {
        self.pick(MAX_RECORDED, MAX_RECORDED_LARGE)
    }

    /// The hint appended to a bound's error: how to get more, if one can.
    pub fn hint(&self) -> &'static str {
        if self.large {
            " (the --allow-large bound)"
        } else {
            "; use --allow-large to raise the bound"
        }
    }

    /// Checks `value ≤ bound` for `flag`, with `what` explaining the bound (e.g. "≈ 80 MB").
    pub fn at_most(&self, flag: &str, value: usize, bound: usize, what: &str) -> Result<()> {
        if value > bound {
            bail!("{flag} {value}: at most {bound} ({what}){}", self.hint());
        }
        Ok(())
    }
}

/// The bytes of a regular file of at most `cap` bytes, with the checks of [`read_text_file`]
/// (no FIFOs or devices, size checked before and while reading). `Ok(None)` if it does not
/// exist.
pub fn read_bytes_if_exists(what: &str, path: &Path, cap: u64) -> Result<Option<Vec<u8>>> {
    match std::fs::symlink_metadata(path) {
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => Ok(None),
        _ => read_file_capped(what, path, cap).map(Some),
    }
}

fn read_file_capped(what: &str, path: &Path, cap: u64) -> Result<Vec<u8>> {
    let shown = path.display();
    let meta =
        std::fs::metadata(path).map_err(|e| anyhow::anyhow!("{what} {shown}: cannot read: {e}"))?;
    let ft = meta.file_type();
    if !ft.is_file() {
        let kind = file_kind(&ft);
        bail!("{what} {shown}: is {kind}; allowed: a regular file of at most {cap} bytes");
    }
    if meta.len() > cap {
        bail!(
            "{what} {shown}: {} bytes; allowed: at most {cap} bytes",
            meta.len()
        );
    }
    let file = std::fs::File::open(path)
        .map_err(|e| anyhow::anyhow!("{what} {shown}: cannot read: {e}"))?;
    // The path may have been swapped between the two calls: check what was opened.
    let opened = file
        .metadata()
        .map_err(|e| anyhow::anyhow!("{what} {shown}: cannot read: {e}"))?;
    if !opened.file_type().is_file() {
        bail!(
            "{what} {shown}: is {}; allowed: a regular file",
            file_kind(&opened.file_type())
        );
    }
    let mut bytes = Vec::with_capacity(opened.len().min(cap) as usize);
    file.take(cap + 1)
        .read_to_end(&mut bytes)
        .map_err(|e| anyhow::anyhow!("{what} {shown}: cannot read: {e}"))?;
    if bytes.len() as u64 > cap {
        bail!(
            "{what} {shown}: grew past {cap} bytes while being read; allowed: at most {cap} bytes"
        );
    }
    Ok(bytes)
}

/// Reads a text file of at most `cap` bytes, for the flag or key `what` (e.g. `--samples`).
///
/// Refuses, before opening it, anything that is not a regular file after following symlinks
/// (directories, FIFOs, character and block devices, sockets) — opening a FIFO would block and
/// a device would be read without end — and any file whose size exceeds `cap`. The read itself
/// is capped at `cap + 1` bytes, so a file that grows while it is read is caught too. Errors
/// name `what`, the path and the bound.
pub fn read_text_file(what: &str, path: &Path, cap: u64) -> Result<String> {
    let bytes = read_file_capped(what, path, cap)?;
    let shown = path.display();
    String::from_utf8(bytes).map_err(|e| {
        let at = e.utf8_error().valid_up_to();
        let line = e.as_bytes()[..at].iter().filter(|&&b| b == b'\n').count() + 1;
        anyhow::anyhow!("{what} {shown}:{line}: not UTF-8 text (byte {at})")
    })
}

fn file_kind(ft: &std::fs::FileType) -> &'static str {
    use std::os::unix::fs::FileTypeExt;
    if ft.is_dir() {
        "a directory"
    } else if ft.is_fifo() {
        "a FIFO"
    } else if ft.is_char_device() {
        "a character device"
    } else if ft.is_block_device() {
        "a block device"
    } else if ft.is_socket() {
        "a socket"
    } else {
        "not a regular file"
    }
}

/// Checks a `--function` expression's length and nesting depth before it is parsed (the parser
/// and the evaluator recurse once per nesting level, so an unbounded depth overflows the stack
/// and an unbounded length costs unbounded time per evaluation).
///
/// Depth counts open brackets plus the longest run of prefix operators (`-`, `!`) and of `^`
/// chains, a conservative upper bound of the parse tree's depth.
pub fn check_expression(flag: &str, text: &str) -> Result<()> {
    let len = text.chars().count();
    if len > MAX_EXPR_LEN {
        bail!("{flag}: expression of {len} characters; allowed: at most {MAX_EXPR_LEN}");
    }
    let (mut depth, mut max_depth, mut run, mut pow_run) = (0usize, 0usize, 0usize, 0usize);
    for c in text.chars() {
        match c {
            '(' => {
                depth += 1;
                run = 0;
            }
            ')' => {
                depth = depth.saturating_sub(1);
                run = 0;
            }
            '-' | '!' => run += 1,
            '^' => {
                pow_run += 1;
                run = 0;
            }
            c if c.is_whitespace() => {}
            _ => run = 0,
        }
        max_depth = max_depth.max(depth + run).max(pow_run);
    }
    if max_depth > MAX_EXPR_DEPTH {
        bail!(
            "{flag}: nesting depth {max_depth} (brackets, calls, prefix operators and powers); allowed: at most {MAX_EXPR_DEPTH}"
        );
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn read_refuses_devices_fifos_directories_and_big_files() {
        let e = read_text_file("--samples", Path::new("/dev/zero"), 100).unwrap_err();
        assert!(e.to_string().contains("character device"), "{e}");
        let e = read_text_file("--samples", Path::new("/"), 100).unwrap_err();
        assert!(e.to_string().contains("a directory"), "{e}");
        let dir = std::env::temp_dir().join(format!("bks-limits-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let f = dir.join("big.csv");
        std::fs::write(&f, vec![b'1'; 101]).unwrap();
        let e = read_text_file("--samples", &f, 100).unwrap_err();
        assert!(
            e.to_string().contains("101 bytes; allowed: at most 100"),
            "{e}"
        );
        std::fs::write(&f, vec![b'1'; 100]).unwrap();
        assert_eq!(read_text_file("--samples", &f, 100).unwrap().len(), 100);
        std::fs::write(&f, b"ok\n\xff").unwrap();
        let e = read_text_file("--samples", &f, 100).unwrap_err();
        assert!(e.to_string().contains(":2: not UTF-8"), "{e}");
        let _ = std::fs::remove_dir_all(&dir);
    }

    #[test]
    fn expression_bounds() {
        assert!(check_expression("--function", "sin(10.0*x) + exp(-x)").is_ok());
        let deep = "(".repeat(MAX_EXPR_DEPTH) + "x" + &")".repeat(MAX_EXPR_DEPTH);
        assert!(check_expression("--function", &deep).is_ok());
        let deeper = "(".repeat(MAX_EXPR_DEPTH + 1) + "x" + &")".repeat(MAX_EXPR_DEPTH + 1);
        assert!(check_expression("--function", &deeper).is_err());
        assert!(check_expression("--function", &("-".repeat(65) + "x")).is_err());
        assert!(check_expression("--function", &"x".repeat(MAX_EXPR_LEN + 1)).is_err());
    }

    #[test]
    fn at_most_names_flag_value_bound_and_override() {
        let e = Limits::new(false)
            .at_most("--n", 1_000_000_000, MAX_DEGREE, "O(n²) preparation")
            .unwrap_err()
            .to_string();
        assert_eq!(
            e,
            "--n 1000000000: at most 10000 (O(n²) preparation); use --allow-large to raise the bound"
        );
    }
}
