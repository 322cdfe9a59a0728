//! Helpers shared by the `bks` subcommands: list parsing, stdout that reports failures as errors
//! instead of panicking, the finite-output check, atomic file writes.

use anyhow::{bail, Context, Result};
use std::io::Write;
use std::path::Path;

/// Parses a comma-separated list of finite numbers (DESIGN §3 `LIST`). `flag` names the flag in
/// the error message, e.g. `--x`. At most [`crate::limits::MAX_LIST_ITEMS`] items (counted
/// before anything is parsed or allocated).
pub fn parse_list(flag: &str, text: &str) -> Result<Vec<f64>> {
    let items = text.split(',').count();
    if items > crate::limits::MAX_LIST_ITEMS {
        bail!(
            "{flag}: {items} items; allowed: at most {}",
            crate::limits::MAX_LIST_ITEMS
        );
    }
    if text.trim().is_empty() {
        bail!("{flag}: empty list; allowed: comma-separated finite numbers");
    }
    let mut out = Vec::with_capacity(items);
    for (i, item) in text.split(',').enumerate() {
        let item = item.trim();
        let v: f64 = item.parse().map_err(|_| {
            anyhow::anyhow!(
                "{flag}: item {} `{}` is not a number",
                i + 1,
                shorten(item, 40)
            )
        })?;
        if !v.is_finite() {
            bail!(
                "{flag}: item {} `{}` is {v}; allowed: a finite number",
                i + 1,
                shorten(item, 40)
            );
        }
        out.push(v);
    }
    Ok(out)
}

/// A user's number for an error message: plain for ordinary magnitudes, scientific otherwise
/// (so `1e300` is not printed as 301 digits).
pub fn num(x: f64) -> String {
    if x != 0.0 && x.is_finite() && !(1e-4..1e6).contains(&x.abs()) {
        format!("{x:e}")
    } else {
        format!("{x}")
    }
}

/// `text`, cut to at most `max` characters (with `…`) for quoting in a one-line error.
pub fn shorten(text: &str, max: usize) -> String {
    if text.chars().count() <= max {
        text.to_string()
    } else {
        let mut s: String = text.chars().take(max).collect();
        s.push('…');
        s
    }
}

/// A failure to write the command's output to stdout. `main` ends quietly with status 141 when
/// the reader went away (broken pipe, the shell's code for death by SIGPIPE) and with the usual
/// exit-2 line otherwise (a full disk, an I/O error).
#[derive(Debug, thiserror::Error)]
#[error("writing to stdout: {0}")]
pub struct StdoutError(pub std::io::Error);

/// Writes `args` and a newline to stdout; an I/O failure is a [`StdoutError`], never a panic
/// (`println!` panics on a closed pipe or a full disk).
pub fn write_stdout(args: std::fmt::Arguments<'_>) -> Result<()> {
    let mut out = std::io::stdout().lock();
    out.write_fmt(args)
        .and_then(|()| out.write_all(b"\n"))
        .map_err(|e| anyhow::Error::new(StdoutError(e)))
}

/// Flushes stdout (end of a command), mapping a failure to [`StdoutError`].
pub fn flush_stdout() -> Result<()> {
    std::io::stdout()
        .lock()
        .flush()
        .map_err(|e| anyhow::Error::new(StdoutError(e)))
}

/// `println!` that returns a [`StdoutError`] instead of panicking (use it with `?` in a command).
#[macro_export]
macro_rules! outln {
    () => { $crate::cli::common::write_stdout(format_args!("")) };
    ($($arg:tt)*) => { $crate::cli::common::write_stdout(format_args!($($arg)*)) };
}

/// Prints one JSON object on stdout (the `--json` contract of DESIGN §3) — or, inside
/// [`capture_json`] on this thread, hands it to the caller instead.
pub fn print_json(value: &serde_json::Value) -> Result<()> {
    let captured = CAPTURED.with(|c| {
        let mut slot = c.borrow_mut();
        match slot.as_mut() {
            Some(v) => {
                *v = Some(value.clone());
                true
            }
            None => false,
        }
    });
    if captured {
        return Ok(());
    }
    let text = serde_json::to_string(value).context("serialising the JSON output")?;
    write_stdout(format_args!("{text}"))
}

thread_local! {
    /// `Some(slot)` while [`capture_json`] runs on this thread.
    static CAPTURED: std::cell::RefCell<Option<Option<serde_json::Value>>> =
        const { std::cell::RefCell::new(None) };
}

/// Runs a command (`f`, e.g. `|| cli::tune::run(&args)` with `json: true`) and returns the JSON
/// object it would print with `--json`, instead of printing it: the same values and the same
/// errors as the `bks` binary (the Python bindings use this). An error if the command printed
/// no JSON object.
pub fn capture_json(f: impl FnOnce() -> Result<()>) -> Result<serde_json::Value> {
    struct Reset(Option<Option<serde_json::Value>>);
    impl Drop for Reset {
        fn drop(&mut self) {
            let prev = self.0.take();
            CAPTURED.with(|c| *c.borrow_mut() = prev);
        }
    }
    let prev = CAPTURED.with(|c| c.borrow_mut().replace(None));
    let _reset = Reset(prev);
    f()?;
    CAPTURED
        .with(|c| c.borrow_mut().as_mut().and_then(Option::take))
        .context("the command printed no JSON object (was `json: true` set?)")
}

/// Every number a command promises must be finite. `serde_json` turns NaN and ±inf into `null`,
/// so this walks the output object and fails on any `null` whose key path (array indices
/// dropped, e.g. `metrics.settling_time_s`) is not exactly one of `nullable` — the documented
/// optional keys. The error names the key path and `input`, a description of the input that produced it.
pub fn require_finite(value: &serde_json::Value, nullable: &[&str], input: &str) -> Result<()> {
    fn walk(v: &serde_json::Value, path: &str, shown: &str, nullable: &[&str]) -> Option<String> {
        let allowed = |p: &str| nullable.contains(&p);
        match v {
            serde_json::Value::Null if !allowed(path) => Some(shown.to_string()),
            serde_json::Value::Array(a) => a
                .iter()
                .enumerate()
                .find_map(|(i, x)| walk(x, path, &format!("{shown}[{i}]"), nullable)),
            serde_json::Value::Object(o) => o.iter().find_map(|(k, x)| {
                let join = |base: &str| {
                    if base.is_empty() {
                        k.clone()
                    } else {
                        format!("{base}.{k}")
                    }
                };
                walk(x, &join(path), &join(shown), nullable)
            }),
            _ => None,
        }
    }
    if let Some(key) = walk(value, "", "", nullable) {
        bail!("{key} is not finite (NaN or infinite) for {input}; allowed: inputs for which it is a finite number");
    }
    Ok(())
}

/// Writes `bytes` to `path` atomically: first to a temporary file in the same directory, then
/// renamed over the target, so a reader never sees a half-written file.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<()> {
    let dir = path
        .parent()
        .filter(|p| !p.as_os_str().is_empty())
        .unwrap_or(Path::new("."));
    std::fs::create_dir_all(dir)
        .with_context(|| format!("creating directory {}", dir.display()))?;
    let name = path
        .file_name()
        .with_context(|| format!("{} has no file name", path.display()))?;
    let tmp = dir.join(format!(
        ".{}.{}.tmp",
        name.to_string_lossy(),
        std::process::id()
    ));
    std::fs::write(&tmp, bytes).with_context(|| format!("writing {}", tmp.display()))?;
    std::fs::rename(&tmp, path).with_context(|| format!("renaming to {}", path.display()))?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parse_list_accepts_negatives_and_rejects_garbage() {
        assert_eq!(
            parse_list("--x", "-2, 4,5.5").unwrap(),
            vec![-2.0, 4.0, 5.5]
        );
        assert!(parse_list("--x", "1,abc").is_err());
        assert!(parse_list("--x", "1,NaN").is_err());
        assert!(parse_list("--x", "").is_err());
        let e = parse_list("--x", "1,inf").unwrap_err().to_string();
        assert_eq!(e, "--x: item 2 `inf` is inf; allowed: a finite number");
    }

    #[test]
    fn capture_json_returns_the_printed_object_and_nests() {
        let v = capture_json(|| {
            let inner = capture_json(|| print_json(&serde_json::json!({"inner": 1})))?;
            assert_eq!(inner, serde_json::json!({"inner": 1}));
            print_json(&serde_json::json!({"outer": 2}))
        })
        .unwrap();
        assert_eq!(v, serde_json::json!({"outer": 2}));
        assert!(capture_json(|| Ok(())).is_err());
        let e = capture_json(|| bail!("--s 2: allowed: 0 < s < 1")).unwrap_err();
        assert_eq!(e.to_string(), "--s 2: allowed: 0 < s < 1");
        // Outside a capture the slot is empty again.
        assert!(CAPTURED.with(|c| c.borrow().is_none()));
    }

    #[test]
    fn require_finite_names_the_key_and_skips_documented_nulls() {
        let v = serde_json::json!({"a": [1.0, f64::NAN], "b": null, "c": {"d": f64::INFINITY}});
        let e = require_finite(&v, &["b"], "--q 1").unwrap_err().to_string();
        assert!(e.starts_with("a[1] is not finite"), "{e}");
        assert!(e.contains("for --q 1"), "{e}");
        let v = serde_json::json!({"a": [1.0], "b": null, "c": {"d": f64::INFINITY}});
        let e = require_finite(&v, &["b"], "x").unwrap_err().to_string();
        assert!(e.starts_with("c.d is not finite"), "{e}");
        let v = serde_json::json!({"a": [1.0], "b": null});
        assert!(require_finite(&v, &["b"], "x").is_ok());
    }
}
