//! The command line under hostile input (issue 17): several hundred generated cases across every
//! command and every input-file kind, each run as its own `bks` process under a memory limit
//! (`ulimit -v`), a CPU limit (`ulimit -t`) and a wall-clock timeout, and classified:
//!
//! * **panic** — exit status 101;
//! * **abort** — killed by a signal (allocation failure, stack overflow, …) other than the
//!   SIGPIPE of a closed stdout;
//! * **hang** — still running at the timeout (killed);
//! * **unbounded read** — a panic, abort or hang on a case whose input is a device, a FIFO or an
//!   oversized file (counted here instead of in the three above);
//! * **silent non-finite** — exit 0 with `NaN`/`inf` in the text output, or a JSON `null` where
//!   the command's documented keys promise a number;
//! * **contract** — any other breach of README's contract: an exit status other than 0, 2 (and
//!   141 for a closed stdout), an exit-2 stderr that is not exactly one `bks: …` line or that does
//!   not name the offending flag/file the case expects, output on stdout with exit 2, a
//!   pre-existing file changed or removed, a `--out` refused only after the suite ran.
//!
//! The counts are printed (and written to `target/tmp/hostile-summary.txt`, or to
//! `$BKS_HOSTILE_SUMMARY`); the test asserts all of them are zero. `BKS_HOSTILE_BIN` runs the
//! same cases against another build (the baseline counts of the issue note came from the commit
//! before this suite), `BKS_HOSTILE_FILTER` keeps only the cases whose label contains it. Cases are generated from lists of hostile values per flag kind, so
//! adding a flag to a list adds its cases.

use std::collections::BTreeMap;
use std::io::Read;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Mutex;
use std::time::{Duration, Instant};

/// Virtual-memory limit per case, KiB (1.5 GiB: the largest legitimate case needs < 300 MB).
const MEM_KIB: u64 = 1_536_000;
/// CPU-time limit per case, s.
const CPU_S: u64 = 30;
/// Wall-clock timeout per case, s (a default-limited command finishes in well under 1 s; the
/// slowest legitimate case, a short simulation, in about 1 s on the 2-core reference machine).
const TIMEOUT_S: u64 = 20;
/// Captured stdout is cut at this many bytes (a case printing more is itself suspicious).
const STDOUT_CAP: usize = 8 << 20;

#[derive(Clone, Copy, Debug, PartialEq)]
enum Out {
    Pipe,
    Closed,
    Full,
}

#[derive(Clone, Debug)]
struct Case {
    label: String,
    args: Vec<String>,
    out: Out,
    /// The case reads a device, FIFO or oversized file.
    reads_hostile_file: bool,
    /// On exit 2, stderr must contain this text (the flag or file to blame).
    mention: Option<String>,
    /// Files that must be byte-identical (or still exist as directories) after the run.
    preserve: Vec<PathBuf>,
    /// The input must be refused before any long computation starts (`validate --out`): a
    /// timeout then means "refused late, or not at all" — a contract breach, not a hang.
    refuse_early: bool,
    timeout: u64,
}

impl Case {
    fn new(label: impl Into<String>, args: &[&str]) -> Self {
        Case {
            label: label.into(),
            args: args.iter().map(|s| s.to_string()).collect(),
            out: Out::Pipe,
            reads_hostile_file: false,
            mention: None,
            preserve: Vec::new(),
            refuse_early: false,
            timeout: TIMEOUT_S,
        }
    }
    fn mention(mut self, m: &str) -> Self {
        self.mention = Some(m.to_string());
        self
    }
    fn hostile_file(mut self) -> Self {
        self.reads_hostile_file = true;
        self
    }
    fn out(mut self, o: Out) -> Self {
        self.out = o;
        self
    }
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
enum Class {
    Clean,
    Panic,
    Abort,
    StackOverflow,
    Hang,
    UnboundedRead,
    SilentNonFinite,
    Contract,
}

/// JSON keys that may legitimately be `null` (documented in README / the command docs).
fn null_allowed(path: &str, cmd: &str) -> bool {
    match cmd {
        "approx" => path == "exact" || path == "max_abs_error",
        "simulate" => {
            path.starts_with("metrics.window_rms_error")
                || path.starts_with("metrics.estimation_rms_error")
                || path.starts_with("metrics.settling_time_s")
                || path == "disturbance_window_s"
                || path == "loop" // tdo-smc and ndob have their own law (cli::simulate docs)
        }
        "tune" => path == "variance_reduction",
        // Documented: `shard` is null when the whole plan runs unsharded (cli::sweep docs).
        "sweep" => path == "shard",
        // Documented: no window for estimator-less controllers, no group delay when D-hat = 0.
        "loop" => path == "window" || path == "group_delay_samples",
        "table1" => matches!(
            path,
            "rows.paper_max_abs_error"
                | "rows.solver"
                | "paper_table1.n6"
                | "paper_table1.n40"
                | "smallest.paper_params"
                | "smallest.all_rows"
                | "curves"
        ),
        // The validation summary has its own documented nulls (missing components), and since
        // validation v2 (issue 15): metrics.manipulator_medians[].attributable_error_rad and
        // .reference_window_error_rad (null for the reference run, case 0), .settling_time_s /
        // .convergence_time_s (null when no seed settled), metrics.c2_comparisons[] /
        // c3_comparisons[].ci_lo, .ci_hi (null for n < 2), metrics.c8_estimator_flops_per_step.<name>
        // (null for an estimator without a cost model).
        "validate" => true,
        _ => false,
    }
}

fn find_nulls(v: &serde_json::Value, path: &str, out: &mut Vec<String>) {
    match v {
        serde_json::Value::Null => out.push(path.to_string()),
        serde_json::Value::Array(a) => {
            for (i, x) in a.iter().enumerate() {
                find_nulls(x, &format!("{path}[{i}]"), out);
            }
        }
        serde_json::Value::Object(o) => {
            for (k, x) in o {
                let p = if path.is_empty() {
                    k.clone()
                } else {
                    format!("{path}.{k}")
                };
                find_nulls(x, &p, out);
            }
        }
        _ => {}
    }
}

fn strip_index(p: &str) -> String {
    // `metrics.window_rms_error[3]` → `metrics.window_rms_error`, `rows[2].x` → `rows.x`.
    let mut s = String::new();
    let mut depth = 0;
    for c in p.chars() {
        match c {
            '[' => depth += 1,
            ']' => depth -= 1,
            _ if depth == 0 => s.push(c),
            _ => {}
        }
    }
    s
}

fn text_has_nonfinite(s: &str) -> bool {
    s.split(|c: char| !(c.is_ascii_alphanumeric()))
        .any(|w| matches!(w, "NaN" | "nan" | "inf" | "Inf" | "infinity" | "Infinity"))
}

struct Outcome {
    class: Class,
    detail: String,
    secs: f64,
}

/// What a preserved path holds, read bounded: the bytes of a regular file up to 16 MiB, else
/// its kind, size and modification time. (Reading preserved paths whole was what OOM-killed
/// this harness once the sweep cases preserved their plan files: `sparse.toml` is a 64 GiB
/// sparse file and `zero.toml` a link to /dev/zero — 24 GB resident before the kill.)
fn snapshot(p: &Path) -> Option<Vec<u8>> {
    let meta = std::fs::metadata(p).ok()?;
    if meta.is_file() && meta.len() <= 16 << 20 {
        let mut buf = Vec::new();
        std::fs::File::open(p)
            .ok()?
            .take(16 << 20)
            .read_to_end(&mut buf)
            .ok()?;
        return Some(buf);
    }
    Some(
        format!(
            "{:?} {} {:?}",
            meta.file_type(),
            meta.len(),
            meta.modified().ok()
        )
        .into_bytes(),
    )
}

fn run_case(bin: &Path, cwd: &Path, c: &Case) -> Outcome {
    // A closed stdout: the read end of the child's pipe is dropped right after the spawn and
    // the child waits 0.2 s before it starts, so its first write meets a pipe without reader.
    let delay = if c.out == Out::Closed {
        "sleep 0.2 && "
    } else {
        ""
    };
    let script = format!("ulimit -v {MEM_KIB} && ulimit -t {CPU_S} && {delay}exec \"$0\" \"$@\"");
    let mut cmd = Command::new("sh");
    cmd.arg("-c")
        .arg(script)
        .arg(bin)
        .args(&c.args)
        .current_dir(cwd)
        .stdin(Stdio::null())
        .stderr(Stdio::piped());
    let before: Vec<(PathBuf, Option<Vec<u8>>)> = c
        .preserve
        .iter()
        .map(|p| (p.clone(), snapshot(p)))
        .collect();
    match c.out {
        Out::Pipe => {
            cmd.stdout(Stdio::piped());
        }
        Out::Closed => {
            cmd.stdout(Stdio::piped());
        }
        Out::Full => {
            let f = std::fs::OpenOptions::new()
                .write(true)
                .open("/dev/full")
                .expect("/dev/full");
            cmd.stdout(f);
        }
    }
    let t0 = Instant::now();
    let mut child = cmd.spawn().expect("spawn sh");
    if c.out == Out::Closed {
        drop(child.stdout.take());
    }
    let mut so = child.stdout.take();
    let mut se = child.stderr.take().expect("stderr");
    let so_t = std::thread::spawn(move || {
        let mut buf = Vec::new();
        if let Some(s) = so.as_mut() {
            let _ = s.take(STDOUT_CAP as u64).read_to_end(&mut buf);
            // Drain the rest so the child never blocks on a full pipe.
            let _ = std::io::copy(s, &mut std::io::sink());
        }
        buf
    });
    let se_t = std::thread::spawn(move || {
        let mut buf = Vec::new();
        let _ = (&mut se).take(STDOUT_CAP as u64).read_to_end(&mut buf);
        // Drain the rest (bounded memory, and the child never blocks on a full pipe).
        let _ = std::io::copy(&mut se, &mut std::io::sink());
        buf
    });
    let deadline = Duration::from_secs(c.timeout);
    let status = loop {
        if let Some(st) = child.try_wait().expect("wait") {
            break Some(st);
        }
        if t0.elapsed() > deadline {
            let _ = child.kill();
            let _ = child.wait();
            break None;
        }
        std::thread::sleep(Duration::from_millis(5));
    };
    let secs = t0.elapsed().as_secs_f64();
    let stdout = so_t.join().unwrap_or_default();
    let stderr = String::from_utf8_lossy(&se_t.join().unwrap_or_default()).into_owned();
    let first_err = stderr.lines().next().unwrap_or("").to_string();
    use std::os::unix::process::ExitStatusExt;
    let bad = |class: Class, detail: String| Outcome {
        class: if c.reads_hostile_file
            && matches!(
                class,
                Class::Panic | Class::Abort | Class::Hang | Class::StackOverflow
            ) {
            Class::UnboundedRead
        } else {
            class
        },
        detail,
        secs,
    };
    let Some(st) = status else {
        if c.refuse_early {
            return bad(
                Class::Contract,
                format!("not refused within {} s (the suite ran)", c.timeout),
            );
        }
        return bad(Class::Hang, format!("no exit after {} s", c.timeout));
    };
    // Files that must survive.
    for (p, old) in &before {
        let now = snapshot(p);
        if &now != old {
            return bad(
                Class::Contract,
                format!("{} was changed or removed", p.display()),
            );
        }
    }
    if let Some(sig) = st.signal() {
        if c.out == Out::Closed && sig == 13 {
            return Outcome {
                class: Class::Clean,
                detail: String::new(),
                secs,
            };
        }
        let class = if stderr.contains("overflowed its stack") {
            Class::StackOverflow
        } else {
            Class::Abort
        };
        return bad(class, format!("signal {sig}: {first_err}"));
    }
    let code = st.code().unwrap_or(-1);
    let stdout_text = String::from_utf8_lossy(&stdout).into_owned();
    match code {
        101 => bad(Class::Panic, first_err),
        0 => {
            if c.out == Out::Full {
                return bad(
                    Class::Contract,
                    "exit 0 although stdout is /dev/full".into(),
                );
            }
            if c.out == Out::Closed {
                return if stderr.is_empty() {
                    Outcome {
                        class: Class::Clean,
                        detail: String::new(),
                        secs,
                    }
                } else {
                    bad(
                        Class::Contract,
                        format!("closed stdout, stderr: {first_err}"),
                    )
                };
            }
            let cmd = c.args.first().map(String::as_str).unwrap_or("");
            if c.args.iter().any(|a| a == "--json") {
                let lines = stdout_text.trim_end().lines().count();
                let Ok(v) = serde_json::from_str::<serde_json::Value>(stdout_text.trim()) else {
                    return bad(
                        Class::Contract,
                        "--json output is not one JSON value".into(),
                    );
                };
                if lines != 1 {
                    return bad(Class::Contract, format!("--json printed {lines} lines"));
                }
                let mut nulls = Vec::new();
                find_nulls(&v, "", &mut nulls);
                if let Some(p) = nulls
                    .iter()
                    .find(|p| !null_allowed(&strip_index(p), cmd) && !null_allowed(p, cmd))
                {
                    return bad(Class::SilentNonFinite, format!("null at `{p}`"));
                }
            } else if text_has_nonfinite(&stdout_text) {
                let line = stdout_text
                    .lines()
                    .find(|l| text_has_nonfinite(l))
                    .unwrap_or("");
                return bad(Class::SilentNonFinite, format!("text output: {line}"));
            }
            Outcome {
                class: Class::Clean,
                detail: String::new(),
                secs,
            }
        }
        2 => {
            let lines = stderr.lines().count();
            if lines != 1 || !stderr.starts_with("bks: ") {
                return bad(
                    Class::Contract,
                    format!("exit 2 with {lines} stderr lines: {first_err}"),
                );
            }
            if !stdout.is_empty() && c.out == Out::Pipe {
                return bad(Class::Contract, "exit 2 but stdout not empty".into());
            }
            if let Some(m) = &c.mention {
                if !stderr.contains(m.as_str()) {
                    return bad(
                        Class::Contract,
                        format!("error does not name `{m}`: {first_err}"),
                    );
                }
            }
            Outcome {
                class: Class::Clean,
                detail: String::new(),
                secs,
            }
        }
        141 if c.out == Out::Closed && stderr.is_empty() => Outcome {
            class: Class::Clean,
            detail: String::new(),
            secs,
        },
        other => bad(Class::Contract, format!("exit {other}: {first_err}")),
    }
}

// ---------------------------------------------------------------- case generation

const BAD_UINT: &[&str] = &[
    "0",
    "-1",
    "abc",
    "",
    "1.5",
    "1e3",
    "9223372036854775807",
    "18446744073709551615",
    "18446744073709551616",
    "1000000000",
    "99999999999999999999999999",
];
const BAD_FLOAT: &[&str] = &[
    "nan", "NaN", "inf", "-inf", "1e300", "-1e300", "1e-320", "-0", "0", "abc", "", "1e", "0x10",
    "1_0",
];
/// Hostile `--function` expressions, each with a short label (the long ones are generated).
fn bad_exprs() -> Vec<(String, String)> {
    let mut v: Vec<(String, String)> = [
        "",
        "x",
        "ln(x)",
        "1/0",
        "1.0/0.0",
        "x/0.0",
        "sqrt(-1.0)",
        "sqrt(x-2.0)",
        "\"text\"",
        "true",
        "x = 3",
        "y",
        "foo(x)",
        "exp(exp(exp(x)))*1e308",
        "1e308*1e308",
        "x^1e308",
        "ln(0.0)",
        "(",
        ")",
        "x +",
        ",,",
        "x;x",
        "tan(pi/2)",
        "1/(x-0.5)",
        "exp(1000.0*x)",
        "abs",
        "sin(x,x)",
        "math::ln(x)",
        "x % 0",
        "0/0",
        "str::from(x)",
    ]
    .iter()
    .map(|s| (format!("expr `{s}`"), s.to_string()))
    .collect();
    v.push(("50000-char sum".into(), vec!["x"; 25_000].join("+")));
    v.push(("5000-char sum".into(), vec!["x"; 2_500].join("+")));
    v.push((
        "nesting 10000".into(),
        "(".repeat(10_000) + "x" + &")".repeat(10_000),
    ));
    v.push((
        "nesting 1000".into(),
        "(".repeat(1000) + "x" + &")".repeat(1000),
    ));
    v.push(("unary chain 20000".into(), "-".repeat(20_000) + "x"));
    v.push(("not chain 20000".into(), "!".repeat(20_000) + "x"));
    v.push((
        "call nesting 3000".into(),
        "sin(".repeat(3000) + "x" + &")".repeat(3000),
    ));
    v.push((
        "long string literal".into(),
        format!("\"{}\"", "a".repeat(100_000)),
    ));
    v.push(("power tower".into(), vec!["x"; 2000].join("^")));
    v
}

struct Fixtures {
    dir: PathBuf,
}

impl Fixtures {
    fn p(&self, name: &str) -> String {
        self.dir.join(name).display().to_string()
    }

    fn build() -> Self {
        let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR"))
            .join(format!("hostile-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).unwrap();
        let w = |name: &str, text: &str| std::fs::write(dir.join(name), text).unwrap();
        // Samples CSVs.
        w("ok.csv", "t,f\n0,0\n0.5,1\n1,0\n");
        w("empty.csv", "");
        w("header.csv", "t,f\n");
        w("one.csv", "0,1\n");
        w("nan.csv", "0,0\n0.5,nan\n1,0\n");
        w("inf.csv", "0,0\n0.5,1e400\n1,0\n");
        w("unsorted.csv", "0,0\n1,1\n0.5,2\n");
        w("dup.csv", "0,0\n0.5,1\n0.5,2\n1,0\n");
        w("three.csv", "0,0,0\n1,1,1\n");
        w("garbage.csv", "\u{0}\u{1}\u{2},\u{ff}\n");
        w("crlf.csv", "t,f\r\n0,0\r\n1,1\r\n");
        w("huge_vals.csv", "0,1e308\n0.5,-1e308\n1,1e308\n");
        w("wide_t.csv", "-1e300,0\n1e300,1\n");
        w("long_line.csv", &format!("0,{}\n", "1".repeat(1_000_000)));
        std::fs::write(dir.join("binary.csv"), [0xffu8, 0xfe, 0x00, 0x0a, 0x80]).unwrap();
        let mut big = String::from("t,f\n");
        for i in 0..300_000 {
            big.push_str(&format!("{},{}\n", i as f64 / 300_000.0, (i % 7) as f64));
        }
        w("rows300k.csv", &big);
        // A sparse 64 GiB file: reading it whole exhausts any memory limit.
        let f = std::fs::File::create(dir.join("sparse.csv")).unwrap();
        f.set_len(64 << 30).unwrap();
        drop(f);
        std::os::unix::fs::symlink("/dev/zero", dir.join("zero.csv")).unwrap();
        std::os::unix::fs::symlink("/dev/zero", dir.join("zero.toml")).unwrap();
        std::os::unix::fs::symlink("/dev/urandom", dir.join("urandom.toml")).unwrap();
        std::os::unix::fs::symlink("/nonexistent/x", dir.join("dangling.toml")).unwrap();
        std::os::unix::fs::symlink("sparse.csv", dir.join("sparse.toml")).unwrap();
        for fifo in ["fifo.csv", "fifo.toml"] {
            let ok = Command::new("mkfifo")
                .arg(dir.join(fifo))
                .status()
                .map(|s| s.success())
                .unwrap_or(false);
            assert!(ok, "mkfifo");
        }
        std::fs::create_dir_all(dir.join("adir.toml")).unwrap();
        // Scenario files.
        let base = "robot = \"puma560\"\nduration = 0.2\ncontrol_dt = 1e-3\nplant_dt = 5e-4\n";
        w("sc_ok.toml", base);
        let scen: &[(&str, &str)] = &[
            ("sc_dur_big", "duration = 1e300\n"),
            ("sc_dur_1e5", "duration = 1e5\n"),
            ("sc_dur_neg", "duration = -1.0\n"),
            ("sc_dur_nan", "duration = nan\n"),
            ("sc_dur_inf", "duration = inf\n"),
            ("sc_dur_zero", "duration = 0.0\n"),
            ("sc_cdt_tiny", "control_dt = 1e-9\n"),
            ("sc_cdt_zero", "control_dt = 0.0\n"),
            ("sc_cdt_nan", "control_dt = nan\n"),
            ("sc_cdt_big", "control_dt = 1e300\n"),
            ("sc_pdt_tiny", "plant_dt = 1e-12\n"),
            ("sc_pdt_gt", "plant_dt = 2e-3\n"),
            ("sc_pdt_nondiv", "plant_dt = 3e-4\n"),
            ("sc_rec_zero", "record_every = 0\n"),
            ("sc_rec_huge", "record_every = 18446744073709551615\n"),
            ("sc_off_len", "initial_offset = [0.1, 0.2]\n"),
            ("sc_off_nan", "initial_offset = [nan, 0, 0, 0, 0, 0]\n"),
            ("sc_off_big", "initial_offset = [1e300, 0, 0, 0, 0, 0]\n"),
            (
                "sc_vel_big",
                "initial_velocity_offset = [1e300, 0, 0, 0, 0, 0]\n",
            ),
            ("sc_unknown", "bogus = 1\n"),
            ("sc_robot_bad", "robot = \"r2d2\"\n"),
            ("sc_type", "duration = \"long\"\n"),
            ("sc_limits", "[limits]\nq_max = -1.0\n"),
            ("sc_limits_nan", "[limits]\nq_max = nan\n"),
            (
                "sc_noise_sigma",
                "[noise]\nvibration = true\nvibration_sigma = 1e300\n",
            ),
            (
                "sc_noise_neg",
                "[noise]\nmeasurement = true\nmeasurement_sigma = -1.0\n",
            ),
            (
                "sc_noise_band",
                "[noise]\nvibration = true\nvibration_band = [1e9, 1e10]\n",
            ),
            ("sc_dist_case", "[disturbance]\ncase = 9\n"),
            ("sc_nominal", "[nominal]\nseed = 1\nspread = 5.0\n"),
            (
                "sc_integ",
                "integrator = { kind = \"dormand_prince\", rtol = 0.0, atol = 0.0 }\n",
            ),
            (
                "sc_integ_tiny",
                "integrator = { kind = \"dormand_prince\", rtol = 1e-300, atol = 1e-300 }\n",
            ),
        ];
        for (name, extra) in scen {
            // Later keys would be duplicates; put the hostile line first and drop the default one.
            let key = extra.split([' ', '=']).next().unwrap_or("");
            let kept: String = base
                .lines()
                .filter(|l| key.starts_with('[') || !l.starts_with(&format!("{key} ")))
                .map(|l| format!("{l}\n"))
                .collect();
            let text = if extra.starts_with('[') {
                format!("{kept}{extra}")
            } else {
                format!("{extra}{kept}")
            };
            w(&format!("{name}.toml"), &text);
        }
        w(
            "sc_deep.toml",
            &format!(
                "{base}x = {}1{}\n",
                "[".repeat(100_000),
                "]".repeat(100_000)
            ),
        );
        w(
            "sc_deep_inline.toml",
            &format!(
                "{base}x = {}1{}\n",
                "{a=".repeat(50_000),
                "}".repeat(50_000)
            ),
        );
        w(
            "sc_long_key.toml",
            &format!("{}{} = 1\n", base, "k".repeat(1_000_000)),
        );
        w("sc_bad_utf8.toml", "robot = \"\u{fffd}\"\nduration = 0.2\n");
        std::fs::write(dir.join("sc_binary.toml"), [0xffu8, 0xfe, 0x00, b'=', 0x80]).unwrap();
        // Robot model files.
        let link = "[[link]]\nd = 0.0\na = 1.0\nalpha = 0.0\nmass = 1.0\ncom = [-0.5, 0.0, 0.0]\n";
        w("rb_ok.toml", &format!("name = \"arm\"\n{link}{link}"));
        w(
            "rb_heavy.toml",
            &format!(
                "name = \"arm\"\n{}{}",
                link.replace("mass = 1.0", "mass = 1e308"),
                link
            ),
        );
        w(
            "rb_neg_mass.toml",
            &format!(
                "name = \"arm\"\n{}{}",
                link.replace("mass = 1.0", "mass = -1.0"),
                link
            ),
        );
        w(
            "rb_nan.toml",
            &format!(
                "name = \"arm\"\n{}{}",
                link,
                link.replace("a = 1.0", "a = nan")
            ),
        );
        w(
            "rb_big_a.toml",
            &format!(
                "name = \"arm\"\n{}{}",
                link,
                link.replace("a = 1.0", "a = 1e200")
            ),
        );
        w("rb_nolinks.toml", "name = \"arm\"\n");
        w("rb_zero_links.toml", "name = \"arm\"\nlink = []\n");
        w(
            "rb_many.toml",
            &format!("name = \"arm\"\n{}", link.repeat(1000)),
        );
        w(
            "rb_unknown.toml",
            &format!("name = \"arm\"\nbogus = 1\n{link}"),
        );
        w(
            "rb_gravity.toml",
            &format!("name = \"arm\"\ngravity = [1e308, 1e308, 1e308]\n{link}{link}"),
        );
        w("rb_type.toml", &format!("name = 3\n{link}"));
        w(
            "rb_inertia.toml",
            &format!(
                "name = \"arm\"\n{}{}",
                link.replace(
                    "mass = 1.0",
                    "mass = 1.0\ninertia = [-1.0, 0.0, 0.0, 0.0, 0.0, 0.0]"
                ),
                link
            ),
        );
        // Sweep plans (bks sweep): a 1-cell plan of 0.2 s, and hostile variants.
        let pl_base = format!("{base}[nominal]\nseed = 1\nspread = 0.2\n");
        w("pl_base.toml", &pl_base);
        let plan = |base: &str, sweep_extra: &str, factors: &str| {
            format!(
                "[sweep]\nbase = \"{base}\"\ncontrollers = [\"raw\"]\nbaseline = \"raw\"\nseeds = 1\n{sweep_extra}\n[factors]\n{factors}\n"
            )
        };
        let okf = "\"noise.measurement_sigma\" = [1e-4]";
        w("pl_ok.toml", &plan("pl_base.toml", "", okf));
        let plans: &[(&str, String)] = &[
            ("pl_empty", String::new()),
            ("pl_garbage", "\u{0}\u{1}[[[ = = \u{ff}\n".into()),
            ("pl_no_sweep", "[factors]\nduration = [0.2]\n".into()),
            ("pl_base_zero", plan("zero.toml", "", okf)),
            ("pl_base_fifo", plan("fifo.toml", "", okf)),
            ("pl_base_sparse", plan("sparse.toml", "", okf)),
            ("pl_base_dir", plan("adir.toml", "", okf)),
            ("pl_base_missing", plan("nope.toml", "", okf)),
            ("pl_base_self", plan("pl_base_self.toml", "", okf)),
            ("pl_f_nan", plan("pl_base.toml", "", "duration = [nan]")),
            ("pl_f_inf", plan("pl_base.toml", "", "duration = [inf]")),
            ("pl_f_huge", plan("pl_base.toml", "", "duration = [1e300]")),
            ("pl_f_neg", plan("pl_base.toml", "", "duration = [-1.0]")),
            ("pl_f_zero", plan("pl_base.toml", "", "duration = [0.0]")),
            ("pl_f_empty", plan("pl_base.toml", "", "duration = []")),
            ("pl_f_scalar", plan("pl_base.toml", "", "duration = 0.2")),
            (
                "pl_f_dup",
                plan("pl_base.toml", "", "duration = [0.2, 0.2]"),
            ),
            ("pl_f_unknown", plan("pl_base.toml", "", "bogus = [1]")),
            (
                "pl_f_seedkey",
                plan("pl_base.toml", "", "\"nominal.seed\" = [1, 2]"),
            ),
            (
                "pl_f_sigma_nan",
                plan("pl_base.toml", "", "\"noise.measurement_sigma\" = [nan]"),
            ),
            (
                "pl_f_sigma_neg",
                plan("pl_base.toml", "", "\"noise.measurement_sigma\" = [-1.0]"),
            ),
            (
                "pl_f_window_huge",
                plan(
                    "pl_base.toml",
                    "",
                    "\"estimator.window\" = [18446744073709551615]",
                ),
            ),
            (
                "pl_f_s_bad",
                plan("pl_base.toml", "", "\"observer.s\" = [1.5]"),
            ),
            (
                "pl_seeds_zero",
                plan("pl_base.toml", "", okf).replace("seeds = 1", "seeds = 0"),
            ),
            (
                "pl_seeds_neg",
                plan("pl_base.toml", "", okf).replace("seeds = 1", "seeds = -1"),
            ),
            (
                "pl_seeds_huge",
                plan("pl_base.toml", "", okf).replace("seeds = 1", "seeds = 18446744073709551615"),
            ),
            (
                "pl_seeds_empty",
                plan("pl_base.toml", "", okf).replace("seeds = 1", "seeds = []"),
            ),
            (
                "pl_ctl_empty",
                plan("pl_base.toml", "", okf).replace("[\"raw\"]", "[]"),
            ),
            (
                "pl_ctl_bad",
                plan("pl_base.toml", "", okf).replace("[\"raw\"]", "[\"r2d2\"]"),
            ),
            (
                "pl_baseline_bad",
                plan("pl_base.toml", "", okf).replace("baseline = \"raw\"", "baseline = \"pd\""),
            ),
            (
                "pl_decisive_bad",
                plan("pl_base.toml", "decisive = \"speed\"", okf),
            ),
            (
                "pl_joint_bad",
                plan("pl_base.toml", "decisive_joint = 99", okf),
            ),
            ("pl_unknown", plan("pl_base.toml", "bogus = 1", okf)),
            (
                "pl_deep",
                format!(
                    "{}x = {}1{}\n",
                    plan("pl_base.toml", "", okf),
                    "[".repeat(100_000),
                    "]".repeat(100_000)
                ),
            ),
        ];
        for (name, text) in plans {
            w(&format!("{name}.toml"), text);
        }
        // validate --out targets.
        w("user_file.txt", "precious\n");
        std::fs::create_dir_all(dir.join("user_dir")).unwrap();
        w("user_dir/notes.txt", "precious notes\n");
        Fixtures { dir }
    }
}

fn cases(fx: &Fixtures) -> Vec<Case> {
    let mut v: Vec<Case> = Vec::new();
    let ops = [
        "bernstein",
        "bk",
        "ks",
        "q-bk",
        "alpha-bk",
        "lambda-bk",
        "bks",
        "stancu",
        "durrmeyer",
        "genuine-durrmeyer",
    ];
    let needs = |op: &str| -> Vec<&'static str> {
        match op {
            "q-bk" => vec!["--q", "0.5"],
            "alpha-bk" => vec!["--shape-alpha", "0.5"],
            "lambda-bk" => vec!["--shape-lambda", "-0.3"],
            _ => vec![],
        }
    };
    // approx: --n hostile, per operator.
    for op in ops {
        for n in BAD_UINT.iter().chain(&["2", "100000", "5000000"]) {
            let mut a = vec!["approx", "--operator", op, "--n", n];
            a.extend(needs(op));
            a.extend(["--function", "exp(x)", "--x", "0.5", "--json"]);
            v.push(Case::new(format!("approx {op} --n {n}"), &a).mention("--n"));
        }
    }
    // moments: --n hostile.
    for op in ops {
        for n in ["0", "9223372036854775807", "1000000000", "100000"] {
            let mut a = vec!["moments", "--operator", op, "--n", n];
            a.extend(needs(op));
            a.extend(["--x", "0.5", "--json"]);
            v.push(Case::new(format!("moments {op} --n {n}"), &a).mention("--n"));
        }
    }
    // User operators of the open design (issue 18): no parameters; --n range; table1 --operator.
    for op in ["durrmeyer", "genuine-durrmeyer"] {
        for (flag, val) in [
            ("--q", "0.5"),
            ("--shape-alpha", "0.5"),
            ("--stancu-a", "0"),
            ("--lambdas", "0"),
        ] {
            let arg = format!("{flag}={val}");
            let a = [
                "approx",
                "--operator",
                op,
                "--n",
                "6",
                &arg,
                "--function",
                "x",
                "--x",
                "0.5",
            ];
            v.push(Case::new(format!("approx {op} {arg}"), &a).mention(flag));
        }
        for n in ["2044", "4000"] {
            let a = [
                "approx",
                "--operator",
                op,
                "--n",
                n,
                "--function",
                "x",
                "--x",
                "0.5",
            ];
            v.push(Case::new(format!("approx {op} --n {n}"), &a).mention("--n"));
        }
    }
    for o in ["", "durrmeyer2", "bk", "DURRMEYER", "durrmeyer,durrmeyer"] {
        let a = [
            "table1",
            "--n",
            "6",
            "--grid",
            "11",
            "--operator",
            o,
            "--json",
        ];
        v.push(Case::new(format!("table1 --operator `{o}`"), &a).mention("--operator"));
    }
    v.push(
        Case::new(
            "table1 --operator durrmeyer twice".to_string(),
            &[
                "table1",
                "--n",
                "6",
                "--grid",
                "11",
                "--operator",
                "durrmeyer",
                "--operator",
                "durrmeyer",
            ],
        )
        .mention("--operator"),
    );
    // approx: --grid and --x.
    for g in BAD_UINT {
        v.push(
            Case::new(
                format!("approx --grid {g}"),
                &[
                    "approx",
                    "--operator",
                    "bk",
                    "--n",
                    "6",
                    "--function",
                    "x",
                    "--grid",
                    g,
                ],
            )
            .mention("--grid"),
        );
    }
    let long_x = vec!["0.5"; 20_000].join(",");
    for x in [
        "",
        ",",
        "1,,2",
        "nan",
        "1e400",
        "-0.1",
        "1.1",
        "0.5,abc",
        "inf",
        long_x.as_str(),
    ] {
        v.push(
            Case::new(
                format!("approx --x `{}`", &x[..x.len().min(20)]),
                &[
                    "approx",
                    "--operator",
                    "bk",
                    "--n",
                    "6",
                    "--function",
                    "x",
                    "--x",
                    x,
                ],
            )
            .mention("--x"),
        );
    }
    // Shape parameters.
    for (op, flag) in [
        ("q-bk", "--q"),
        ("alpha-bk", "--shape-alpha"),
        ("lambda-bk", "--shape-lambda"),
        ("ks", "--stancu-a"),
        ("ks", "--stancu-b"),
        ("stancu", "--polya"),
        ("stancu", "--node-beta"),
        ("stancu", "--node-gamma"),
    ] {
        for val in BAD_FLOAT {
            let arg = format!("{flag}={val}");
            let mut a = vec!["approx", "--operator", op, "--n", "6"];
            // Replace a required flag by the hostile one.
            let req = needs(op);
            if req.first() != Some(&flag) {
                a.extend(req);
            }
            a.push(&arg);
            a.extend(["--function", "x", "--x", "0.5", "--json"]);
            v.push(Case::new(format!("approx {op} {arg}"), &a).mention(flag));
        }
    }
    for sp in ["0", "1000000000", "18446744073709551615"] {
        v.push(
            Case::new(
                format!("approx stancu --schurer-p {sp}"),
                &[
                    "approx",
                    "--operator",
                    "stancu",
                    "--n",
                    "6",
                    "--schurer-p",
                    sp,
                    "--function",
                    "x",
                    "--x",
                    "0.5",
                ],
            )
            .mention("--schurer-p"),
        );
    }
    let many_l = vec!["0"; 20_000].join(",");
    for l in [
        "",
        "1,2",
        "nan,0,0,0,0",
        "1e300,0,0,0,0",
        "-2,4,5.5,4,-2,0",
        many_l.as_str(),
    ] {
        v.push(
            Case::new(
                format!("approx bks --lambdas `{}`", &l[..l.len().min(16)]),
                &[
                    "approx",
                    "--operator",
                    "bks",
                    "--n",
                    "6",
                    &format!("--lambdas={l}"),
                    "--function",
                    "x",
                    "--x",
                    "0.5",
                ],
            )
            .mention("--lambdas"),
        );
    }
    // --function hostile, in approx (JSON and text) and table1.
    for (label, e) in bad_exprs() {
        for json in [true, false] {
            let mut a = vec![
                "approx",
                "--operator",
                "bks",
                "--n",
                "6",
                "--function",
                e.as_str(),
                "--x",
                "0,0.5,1",
            ];
            if json {
                a.push("--json");
            }
            v.push(Case::new(format!("approx {label} json={json}"), &a).mention("--function"));
        }
        v.push(
            Case::new(
                format!("table1 {label}"),
                &[
                    "table1",
                    "--function",
                    e.as_str(),
                    "--n",
                    "6",
                    "--grid",
                    "101",
                    "--json",
                ],
            )
            .mention("--function"),
        );
    }
    // --samples files.
    let samples: &[(&str, bool)] = &[
        ("ok.csv", false),
        ("empty.csv", false),
        ("header.csv", false),
        ("one.csv", false),
        ("nan.csv", false),
        ("inf.csv", false),
        ("unsorted.csv", false),
        ("dup.csv", false),
        ("three.csv", false),
        ("garbage.csv", false),
        ("crlf.csv", false),
        ("huge_vals.csv", false),
        ("wide_t.csv", false),
        ("long_line.csv", false),
        ("binary.csv", false),
        ("rows300k.csv", false),
        ("sparse.csv", true),
        ("zero.csv", true),
        ("fifo.csv", true),
        ("adir.toml", false),
        ("missing.csv", false),
    ];
    for (name, hostile) in samples {
        for json in [true, false] {
            let path = fx.p(name);
            let mut a = vec![
                "approx",
                "--operator",
                "bk",
                "--n",
                "6",
                "--samples",
                path.as_str(),
                "--grid",
                "11",
            ];
            if json {
                a.push("--json");
            }
            let mut c = Case::new(format!("approx --samples {name} json={json}"), &a).mention(name);
            if *hostile {
                c = c.hostile_file();
            }
            v.push(c);
        }
    }
    // tune.
    for s in BAD_FLOAT
        .iter()
        .chain(&["0.99999", "0.999999999", "1e-9", "1", "0.55"])
    {
        v.push(
            Case::new(
                format!("tune --s {s}"),
                &["tune", &format!("--s={s}"), "--json"],
            )
            .mention("--s"),
        );
    }
    for l in BAD_FLOAT.iter().chain(&["1e-300", "1e300", "4"]) {
        v.push(
            Case::new(
                format!("tune --lambda {l}"),
                &["tune", &format!("--lambda={l}"), "--json"],
            )
            .mention("--lambda"),
        );
    }
    for dt in BAD_FLOAT.iter().chain(&["1e-12", "1e6"]) {
        for json in [true, false] {
            let mut a = vec!["tune", "--s", "0.55"];
            let arg = format!("--dt={dt}");
            a.push(&arg);
            if json {
                a.push("--json");
            }
            v.push(Case::new(format!("tune --dt {dt} json={json}"), &a).mention("--dt"));
        }
    }
    v.push(Case::new("tune no args", &["tune"]).mention("--s"));
    v.push(Case::new("tune both", &["tune", "--s", "0.5", "--lambda", "1"]).mention("--s"));
    // table1.
    for n in [
        "", "0", "1", "2.5", "nan", "1e300", "-6", "1000000", "100000", "6,,40",
    ] {
        v.push(
            Case::new(
                format!("table1 --n `{n}`"),
                &["table1", &format!("--n={n}"), "--grid", "11", "--json"],
            )
            .mention("--n"),
        );
    }
    for g in BAD_UINT.iter().chain(&["1"]) {
        v.push(
            Case::new(
                format!("table1 --grid {g}"),
                &["table1", "--n", "6", "--grid", g, "--json"],
            )
            .mention("--grid"),
        );
    }
    for c in ["0", "2", "1000000", "18446744073709551615"] {
        let d = fx.p("curves_out");
        v.push(
            Case::new(
                format!("table1 --curves-n-max {c}"),
                &[
                    "table1",
                    "--n",
                    "6",
                    "--grid",
                    "11",
                    "--curves",
                    d.as_str(),
                    "--curves-n-max",
                    c,
                ],
            )
            .mention("--curves-n-max"),
        );
    }
    for (flag, val) in [
        ("--bks-paper-like", "nope"),
        ("--lambda-range", "nope"),
        ("--objective", "nope"),
        ("--stancu-a", "nan"),
        ("--stancu-b", "-1"),
    ] {
        v.push(
            Case::new(
                format!("table1 {flag} {val}"),
                &[
                    "table1",
                    "--n",
                    "6",
                    "--grid",
                    "11",
                    &format!("{flag}={val}"),
                ],
            )
            .mention(flag),
        );
    }
    {
        let f = fx.p("user_file.txt");
        let mut c = Case::new(
            "table1 --curves onto a file",
            &[
                "table1",
                "--n",
                "6",
                "--grid",
                "11",
                "--curves",
                f.as_str(),
                "--curves-n-max",
                "3",
            ],
        )
        .mention("--curves");
        c.preserve.push(fx.dir.join("user_file.txt"));
        v.push(c);
    }
    // dynamics.
    let six = "0,0,0,0,0,0";
    for (flag, val) in [
        ("--q", ""),
        ("--q", "1,2"),
        ("--q", "nan,0,0,0,0,0"),
        ("--q", "1e300,0,0,0,0,0"),
        ("--qd", "1e154,1e154,0,0,0,0"),
        ("--qd", "1e200,0,0,0,0,0"),
        ("--qd", "inf,0,0,0,0,0"),
        ("--qdd", "1e308,1e308,0,0,0,0"),
        ("--qdd", "1,2,3"),
        ("--tau", "1e308,1e308,1e308,0,0,0"),
        ("--tau", "abc"),
    ] {
        for json in [true, false] {
            let mut a: Vec<String> = vec!["dynamics".into(), "--robot".into(), "puma560".into()];
            for f in ["--q", "--qd"] {
                if f != flag {
                    a.push(format!("{f}={six}"));
                }
            }
            a.push(format!("{flag}={val}"));
            if flag != "--qdd" && flag != "--tau" {
                a.push(format!("--qdd={six}"));
            }
            if json {
                a.push("--json".into());
            }
            let a: Vec<&str> = a.iter().map(String::as_str).collect();
            v.push(Case::new(format!("dynamics {flag}={val} json={json}"), &a).mention(flag));
        }
    }
    v.push(Case::new("dynamics no args", &["dynamics"]).mention("--robot"));
    v.push(
        Case::new(
            "dynamics both",
            &[
                "dynamics", "--robot", "planar2", "--q", "0,0", "--qd", "0,0", "--qdd", "0,0",
                "--tau", "0,0",
            ],
        )
        .mention("--qdd"),
    );
    let robots: &[(&str, bool)] = &[
        ("rb_ok.toml", false),
        ("rb_heavy.toml", false),
        ("rb_neg_mass.toml", false),
        ("rb_nan.toml", false),
        ("rb_big_a.toml", false),
        ("rb_nolinks.toml", false),
        ("rb_zero_links.toml", false),
        ("rb_many.toml", false),
        ("rb_unknown.toml", false),
        ("rb_gravity.toml", false),
        ("rb_type.toml", false),
        ("rb_inertia.toml", false),
        ("zero.toml", true),
        ("urandom.toml", true),
        ("fifo.toml", true),
        ("sparse.toml", true),
        ("adir.toml", false),
        ("dangling.toml", false),
        ("sc_deep.toml", false),
        ("sc_binary.toml", false),
        ("missing.toml", false),
    ];
    for (name, hostile) in robots {
        for mode in ["--qdd", "--tau"] {
            for json in [true, false] {
                let path = fx.p(name);
                let mut a = vec![
                    "dynamics",
                    "--robot",
                    path.as_str(),
                    "--q",
                    "0.1,0.2",
                    "--qd",
                    "1,1",
                    mode,
                    "1,1",
                ];
                if json {
                    a.push("--json");
                }
                let mut c = Case::new(format!("dynamics --robot {name} {mode} json={json}"), &a)
                    .mention(name);
                if *hostile {
                    c = c.hostile_file();
                }
                v.push(c);
            }
        }
    }
    // simulate.
    for d in BAD_FLOAT.iter().chain(&["1e5", "3600", "1e-9", "0.0001"]) {
        v.push(
            Case::new(
                format!("simulate --duration {d}"),
                &[
                    "simulate",
                    "--case",
                    "2",
                    "--controller",
                    "raw",
                    &format!("--duration={d}"),
                    "--json",
                ],
            )
            .mention("--duration"),
        );
    }
    for case in ["0", "5", "-1", "abc", "255", "256"] {
        v.push(
            Case::new(
                format!("simulate --case {case}"),
                &["simulate", &format!("--case={case}"), "--duration", "0.1"],
            )
            .mention("--case"),
        );
    }
    for ctl in [
        "pd",
        "raw",
        "bks-smooth",
        "bks-adaptive",
        "tdo-smc",
        "ndob",
        "oracle",
        "nope",
        "",
    ] {
        for json in [true, false] {
            let mut a = vec![
                "simulate",
                "--case",
                "1",
                "--controller",
                ctl,
                "--duration",
                "0.2",
            ];
            if json {
                a.push("--json");
            }
            v.push(
                Case::new(format!("simulate --controller `{ctl}` json={json}"), &a)
                    .mention("--controller"),
            );
        }
    }
    let mut scen_names: Vec<String> = std::fs::read_dir(&fx.dir)
        .unwrap()
        .filter_map(|e| e.ok())
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .filter(|n| n.starts_with("sc_"))
        .collect();
    scen_names.sort();
    scen_names.extend(
        [
            "zero.toml",
            "urandom.toml",
            "fifo.toml",
            "sparse.toml",
            "adir.toml",
            "dangling.toml",
            "rb_ok.toml",
            "missing.toml",
        ]
        .map(String::from),
    );
    for name in &scen_names {
        let hostile =
            ["zero.toml", "urandom.toml", "fifo.toml", "sparse.toml"].contains(&name.as_str());
        for json in [true, false] {
            let path = fx.p(name);
            let mut a = vec![
                "simulate",
                "--scenario",
                path.as_str(),
                "--controller",
                "raw",
            ];
            if json {
                a.push("--json");
            }
            let mut c =
                Case::new(format!("simulate --scenario {name} json={json}"), &a).mention(name);
            if hostile {
                c = c.hostile_file();
            }
            v.push(c);
        }
    }
    // Commands without their required arguments name what is missing.
    v.push(Case::new("approx no args", &["approx"]).mention("--operator"));
    v.push(
        Case::new(
            "approx no source",
            &["approx", "--operator", "bk", "--n", "6", "--x", "0.5"],
        )
        .mention("--function"),
    );
    v.push(
        Case::new(
            "approx no points",
            &["approx", "--operator", "bk", "--n", "6", "--function", "x"],
        )
        .mention("--x"),
    );
    v.push(Case::new("moments no args", &["moments"]).mention("--operator"));
    v.push(Case::new("simulate no source", &["simulate"]).mention("--scenario"));
    v.push(Case::new("unknown command", &["frobnicate"]).mention("frobnicate"));
    v.push(
        Case::new(
            "approx unknown op",
            &[
                "approx",
                "--operator",
                "zz",
                "--n",
                "6",
                "--function",
                "x",
                "--x",
                "0.5",
            ],
        )
        .mention("--operator"),
    );
    v.push(
        Case::new(
            "approx foreign flag",
            &[
                "approx",
                "--operator",
                "bk",
                "--n",
                "6",
                "--q",
                "0.5",
                "--function",
                "x",
                "--x",
                "0.5",
            ],
        )
        .mention("--q"),
    );
    // stdout failures, text and JSON, for every command.
    let good: Vec<(&str, Vec<&str>)> = vec![
        (
            "approx",
            vec![
                "approx",
                "--operator",
                "bks",
                "--n",
                "6",
                "--function",
                "exp(x)",
                "--grid",
                "2001",
            ],
        ),
        (
            "moments",
            vec!["moments", "--operator", "ks", "--n", "10", "--x", "0.2,0.7"],
        ),
        ("tune", vec!["tune", "--s", "0.55"]),
        ("table1", vec!["table1", "--n", "6", "--grid", "101"]),
        (
            "dynamics",
            vec![
                "dynamics", "--robot", "puma560", "--q", six, "--qd", six, "--qdd", six,
            ],
        ),
        (
            "simulate",
            vec![
                "simulate",
                "--case",
                "2",
                "--controller",
                "raw",
                "--duration",
                "0.2",
            ],
        ),
    ];
    for (name, args) in &good {
        for json in [false, true] {
            for out in [Out::Pipe, Out::Closed, Out::Full] {
                let mut a = args.clone();
                if json {
                    a.push("--json");
                }
                let mut c = Case::new(format!("{name} stdout={out:?} json={json}"), &a).out(out);
                if out == Out::Full {
                    c = c.mention("stdout");
                }
                v.push(c);
            }
        }
    }
    for json in [false, true] {
        let mut a = vec!["--help"];
        if json {
            a = vec!["approx", "--help"];
        }
        v.push(Case::new(format!("help stdout=Closed {json}"), &a).out(Out::Closed));
    }
    // loop (issue 13): every numeric flag, names, stdout.
    for sv in BAD_FLOAT
        .iter()
        .chain(&["1", "1.5", "-0.5", "0.9999999999999999"])
    {
        v.push(
            Case::new(
                format!("loop --s {sv}"),
                &[
                    "loop",
                    "--controller",
                    "bks-smooth",
                    &format!("--s={sv}"),
                    "--json",
                ],
            )
            .mention("--s"),
        );
    }
    for d in BAD_FLOAT.iter().chain(&["1e5", "2", "-1e-3"]) {
        v.push(
            Case::new(
                format!("loop --dt {d}"),
                &[
                    "loop",
                    "--controller",
                    "raw",
                    &format!("--dt={d}"),
                    "--json",
                ],
            )
            .mention("--dt"),
        );
    }
    for m in BAD_UINT.iter().chain(&["1", "6", "100001", "250"]) {
        for ctl in ["bks-smooth", "bks-adaptive", "raw"] {
            v.push(
                Case::new(
                    format!("loop {ctl} --window {m}"),
                    &[
                        "loop",
                        "--controller",
                        ctl,
                        &format!("--window={m}"),
                        "--json",
                    ],
                )
                .mention("--window"),
            );
        }
    }
    for ctl in [
        "pd",
        "raw",
        "bks-smooth",
        "bks-adaptive",
        "bks-predict",
        "bks-composite",
        "boxcar",
        "lsq-predict",
        "oracle",
        "tdo-smc",
        "ndob",
        "nope",
        "",
    ] {
        for lk in ["paper", "direct"] {
            for json in [true, false] {
                let mut a = vec!["loop", "--loop", lk, "--controller", ctl];
                if json {
                    a.push("--json");
                }
                v.push(
                    Case::new(format!("loop {lk} --controller `{ctl}` json={json}"), &a)
                        .mention("--controller"),
                );
            }
        }
    }
    for lk in ["", "Paper", "sideways", "paper,direct"] {
        v.push(
            Case::new(
                format!("loop --loop `{lk}`"),
                &["loop", &format!("--loop={lk}"), "--controller", "raw"],
            )
            .mention("--loop"),
        );
    }
    v.push(Case::new("loop no args", &["loop"]).mention("--controller"));
    for json in [false, true] {
        for out in [Out::Pipe, Out::Closed, Out::Full] {
            let mut a = vec!["loop", "--controller", "bks-smooth"];
            if json {
                a.push("--json");
            }
            let mut c = Case::new(format!("loop stdout={out:?} json={json}"), &a).out(out);
            if out == Out::Full {
                c = c.mention("stdout");
            }
            v.push(c);
        }
    }
    // sweep (issue 14): plan files, --shard, --out, stdout. Each case gets its own --out.
    let sweep_out = |label: &str| {
        let clean: String = label
            .chars()
            .map(|ch| if ch.is_ascii_alphanumeric() { ch } else { '_' })
            .collect();
        fx.p(&format!("swout_{clean}"))
    };
    let mut plan_names: Vec<String> = std::fs::read_dir(&fx.dir)
        .unwrap()
        .filter_map(|e| e.ok())
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .filter(|n| n.starts_with("pl_") && n != "pl_ok.toml" && n != "pl_base.toml")
        .collect();
    plan_names.sort();
    let dev_plans = [
        "zero.toml",
        "urandom.toml",
        "fifo.toml",
        "sparse.toml",
        "adir.toml",
        "dangling.toml",
        "missing.toml",
        "sc_ok.toml",
        "rb_ok.toml",
        "sc_binary.toml",
    ];
    plan_names.extend(dev_plans.map(String::from));
    for name in &plan_names {
        let hostile = ["zero.toml", "urandom.toml", "fifo.toml", "sparse.toml"]
            .contains(&name.as_str())
            || [
                "pl_base_zero.toml",
                "pl_base_fifo.toml",
                "pl_base_sparse.toml",
            ]
            .contains(&name.as_str());
        for json in [true, false] {
            let label = format!("sweep {name} json={json}");
            let (path, out) = (fx.p(name), sweep_out(&label));
            let mut a = vec!["sweep", path.as_str(), "--out", out.as_str()];
            if json {
                a.push("--json");
            }
            // Errors about the base scenario name the base file or `sweep.base`; all others the plan.
            let mention = if name.starts_with("pl_base_") {
                "sweep.base"
            } else {
                name.as_str()
            };
            let mut c = Case::new(label, &a).mention(mention);
            c.preserve.push(fx.dir.join(name));
            if hostile {
                c = c.hostile_file();
            }
            v.push(c);
        }
    }
    for dev in ["/dev/zero", "/dev/null", "/dev/stdin", "/proc/self/mem"] {
        let label = format!("sweep PLAN={dev}");
        let out = sweep_out(&label);
        v.push(
            Case::new(label, &["sweep", dev, "--out", out.as_str()])
                .mention(dev)
                .hostile_file(),
        );
    }
    let ok_plan = fx.p("pl_ok.toml");
    for sh in [
        "",
        "0/4",
        "5/4",
        "1/0",
        "0/0",
        "a/b",
        "1",
        "/",
        "1/",
        "/2",
        "-1/2",
        "1/-2",
        "1/2/3",
        "1.5/2",
        "1/18446744073709551616",
        "18446744073709551615/18446744073709551615",
        "1 /2",
        "nan/nan",
        "１/２",
    ] {
        let label = format!("sweep --shard `{sh}`");
        let out = sweep_out(&label);
        v.push(
            Case::new(
                label,
                &[
                    "sweep",
                    ok_plan.as_str(),
                    "--out",
                    out.as_str(),
                    &format!("--shard={sh}"),
                ],
            )
            .mention("--shard"),
        );
    }
    for bad in ["", "/proc/version/x", "/dev/null", "/dev/full"] {
        v.push(
            Case::new(
                format!("sweep --out `{bad}`"),
                &["sweep", ok_plan.as_str(), "--out", bad],
            )
            .mention("--out"),
        );
    }
    {
        let f = fx.p("user_file.txt");
        let mut c = Case::new(
            "sweep --out FILE",
            &["sweep", ok_plan.as_str(), "--out", f.as_str()],
        )
        .mention("--out");
        c.preserve.push(fx.dir.join("user_file.txt"));
        v.push(c);
        let d = fx.p("user_dir");
        let mut c = Case::new(
            "sweep --out non-sweep dir",
            &["sweep", ok_plan.as_str(), "--out", d.as_str()],
        )
        .mention("--out");
        c.preserve.push(fx.dir.join("user_dir/notes.txt"));
        v.push(c);
    }
    v.push(Case::new("sweep no args", &["sweep"]).mention("PLAN"));
    v.push(Case::new("sweep merge no dirs", &["sweep", "merge", "--out", "x"]).mention("DIR"));
    for json in [false, true] {
        for out in [Out::Pipe, Out::Closed, Out::Full] {
            let label = format!("sweep stdout={out:?} json={json}");
            let o = sweep_out(&label);
            let mut a = vec!["sweep", ok_plan.as_str(), "--out", o.as_str()];
            if json {
                a.push("--json");
            }
            let mut c = Case::new(label, &a).out(out);
            if out == Out::Full {
                c = c.mention("stdout");
            }
            v.push(c);
        }
    }
    // validate --out: never destroys, refuses before running the suite.
    {
        let f = fx.p("user_file.txt");
        let mut c = Case::new(
            "validate --out FILE",
            &["validate", "--quick", "--out", f.as_str()],
        )
        .mention("--out");
        c.preserve.push(fx.dir.join("user_file.txt"));
        c.timeout = 10; // must be refused before the suite runs
        c.refuse_early = true;
        v.push(c);
        let d = fx.p("user_dir");
        let mut c = Case::new(
            "validate --out non-report dir",
            &["validate", "--quick", "--out", d.as_str()],
        )
        .mention("--out");
        c.preserve.push(fx.dir.join("user_dir/notes.txt"));
        c.timeout = 10;
        c.refuse_early = true;
        v.push(c);
        for bad in ["", "/proc/version/x", "/dev/null", "/"] {
            let mut c = Case::new(
                format!("validate --out `{bad}`"),
                &["validate", "--quick", "--out", bad],
            )
            .mention("--out");
            c.timeout = 10;
            c.refuse_early = true;
            v.push(c);
        }
        for s in ["0", "18446744073709551615", "100000000", "abc"] {
            let d = fx.p("seeds_out");
            let mut c = Case::new(
                format!("validate --seeds {s}"),
                &["validate", "--quick", "--seeds", s, "--out", d.as_str()],
            )
            .mention("--seeds");
            c.timeout = 10;
            c.refuse_early = true;
            v.push(c);
        }
    }
    v
}

#[test]
fn hostile_inputs_never_panic_abort_hang_or_lie() {
    // BKS_HOSTILE_BIN runs the same cases against another build (e.g. an older commit).
    let bin = std::env::var_os("BKS_HOSTILE_BIN")
        .map(PathBuf::from)
        .unwrap_or_else(|| PathBuf::from(env!("CARGO_BIN_EXE_bks")));
    let fx = Fixtures::build();
    let all = cases(&fx);
    let only = std::env::var("BKS_HOSTILE_FILTER").ok();
    let all: Vec<Case> = all
        .into_iter()
        .filter(|c| only.as_deref().is_none_or(|f| c.label.contains(f)))
        .collect();
    let next = AtomicUsize::new(0);
    let results: Mutex<Vec<(usize, Outcome)>> = Mutex::new(Vec::new());
    let workers = std::thread::available_parallelism()
        .map_or(2, |n| n.get())
        .clamp(1, 4);
    let t0 = Instant::now();
    std::thread::scope(|s| {
        for _ in 0..workers {
            s.spawn(|| loop {
                let i = next.fetch_add(1, Ordering::SeqCst);
                if i >= all.len() {
                    break;
                }
                let o = run_case(&bin, &fx.dir, &all[i]);
                results.lock().unwrap().push((i, o));
            });
        }
    });
    let mut results = results.into_inner().unwrap();
    results.sort_by_key(|r| r.0);
    let mut counts: BTreeMap<Class, usize> = BTreeMap::new();
    let mut report = String::new();
    let mut slowest = (0.0, String::new());
    for (i, o) in &results {
        *counts.entry(o.class).or_default() += 1;
        if o.secs > slowest.0 {
            slowest = (o.secs, all[*i].label.clone());
        }
        if o.class != Class::Clean {
            report.push_str(&format!(
                "{:?}: {} — {}\n",
                o.class, all[*i].label, o.detail
            ));
        }
    }
    let mut summary = format!(
        "hostile-input suite: {} cases in {:.1} s ({workers} workers; slowest {:.2} s: {})\n",
        all.len(),
        t0.elapsed().as_secs_f64(),
        slowest.0,
        slowest.1
    );
    for class in [
        Class::Clean,
        Class::Panic,
        Class::Abort,
        Class::StackOverflow,
        Class::Hang,
        Class::UnboundedRead,
        Class::SilentNonFinite,
        Class::Contract,
    ] {
        summary.push_str(&format!(
            "  {:?}: {}\n",
            class,
            counts.get(&class).copied().unwrap_or(0)
        ));
    }
    summary.push_str(&report);
    eprintln!("{summary}");
    let summary_path = std::env::var_os("BKS_HOSTILE_SUMMARY")
        .map(PathBuf::from)
        .unwrap_or_else(|| PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("hostile-summary.txt"));
    let _ = std::fs::write(summary_path, &summary);
    let _ = std::fs::remove_dir_all(&fx.dir);
    let failures = results
        .iter()
        .filter(|(_, o)| o.class != Class::Clean)
        .count();
    assert!(
        all.len() >= 300 || only.is_some(),
        "only {} cases",
        all.len()
    );
    assert_eq!(failures, 0, "{summary}");
}
