//! Helpers shared by the CLI integration tests: run the `bks` binary, read its one-line JSON
//! output, and check the bad-input contract of DESIGN §3 (exit status 2, nothing on stdout,
//! one line on stderr).
#![allow(dead_code)] // each test binary uses its own subset

use std::process::{Command, Output};

/// Runs `bks args…` and returns its output.
pub fn run(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_bks"))
        .args(args)
        .output()
        .expect("run bks")
}

/// Runs `bks args…`: (exit code, stdout, stderr); −1 if killed by a signal.
pub fn run_text(args: &[&str]) -> (i32, String, String) {
    let out = run(args);
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

/// The JSON value of a successful run that printed exactly one line.
pub fn json_ok(out: &Output) -> serde_json::Value {
    assert!(
        out.status.success(),
        "stderr: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = String::from_utf8(out.stdout.clone()).expect("UTF-8 stdout");
    assert_eq!(
        text.trim().lines().count(),
        1,
        "exactly one JSON object on one line: {text}"
    );
    serde_json::from_str(text.trim()).expect("valid JSON")
}

/// Runs `bks args…` and returns its JSON ([`json_ok`]).
pub fn json(args: &[&str]) -> serde_json::Value {
    json_ok(&run(args))
}

/// Exit status 2, empty stdout and exactly one non-empty stderr line that contains `needle`.
pub fn assert_exit2(args: &[&str], needle: &str) {
    let (code, out, err) = run_text(args);
    assert_eq!(code, 2, "args {args:?}: stderr {err}");
    assert!(out.is_empty(), "args {args:?}: stdout {out}");
    let lines: Vec<&str> = err.lines().filter(|l| !l.trim().is_empty()).collect();
    assert_eq!(lines.len(), 1, "args {args:?}: stderr {err}");
    assert!(
        lines[0].contains(needle),
        "args {args:?}: `{}` lacks `{needle}`",
        lines[0]
    );
}
