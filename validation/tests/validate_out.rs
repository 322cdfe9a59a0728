//! `bks validate --out` never destroys anything, and the suite is deterministic (issue 17):
//! * two `--quick` runs give a byte-identical `summary.json` apart from the documented `timings`
//!   section (C8 included: its verdict is decided on a cost model, not on wall-clock time); the
//!   second run replaces the first report in one step and leaves no staging directory;
//! * stale staging directories of dead processes are removed;
//! * a regular file, a symlink, a directory that is not a report, and a report holding a user's
//!   file are refused before the suite runs (in well under the suite's run time), untouched.

use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::Instant;

fn bks() -> Command {
    Command::new(env!("CARGO_BIN_EXE_bks"))
}

fn tmp(tag: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("bks-validate-out-{tag}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn summary_without_timings(dir: &Path) -> serde_json::Value {
    let mut v: serde_json::Value =
        serde_json::from_slice(&std::fs::read(dir.join("summary.json")).unwrap()).unwrap();
    let o = v.as_object_mut().unwrap();
    assert!(
        o.remove("timings").is_some(),
        "summary.json has a timings section"
    );
    v
}

/// The bytes of `summary.json` with the `timings` object cut out (it holds only numbers, so
/// its first `}` closes it): what must be byte-identical between two runs (issue 15).
fn bytes_without_timings(dir: &Path) -> Vec<u8> {
    let b = std::fs::read(dir.join("summary.json")).unwrap();
    let key = b"\"timings\": {";
    let start = b
        .windows(key.len())
        .position(|w| w == key)
        .expect("summary.json has a timings section");
    let end = start + b[start..].iter().position(|&c| c == b'}').unwrap() + 1;
    assert!(
        !b[start + key.len()..end].contains(&b'{'),
        "timings holds only numbers"
    );
    [&b[..start], &b[end..]].concat()
}

/// First differing path between two JSON values (for a readable failure).
fn first_diff(a: &serde_json::Value, b: &serde_json::Value, path: &str) -> Option<String> {
    use serde_json::Value as V;
    match (a, b) {
        (V::Object(x), V::Object(y)) => {
            for (k, va) in x {
                match y.get(k) {
                    None => return Some(format!("{path}.{k} missing in run 2")),
                    Some(vb) => {
                        if let Some(d) = first_diff(va, vb, &format!("{path}.{k}")) {
                            return Some(d);
                        }
                    }
                }
            }
            y.keys()
                .find(|k| !x.contains_key(*k))
                .map(|k| format!("{path}.{k} missing in run 1"))
        }
        (V::Array(x), V::Array(y)) if x.len() == y.len() => x
            .iter()
            .zip(y)
            .enumerate()
            .find_map(|(i, (p, q))| first_diff(p, q, &format!("{path}[{i}]"))),
        _ if a == b => None,
        _ => Some(format!("{path}: {a} vs {b}")),
    }
}

#[test]
fn two_quick_runs_agree_apart_from_timings_and_replace_atomically() {
    let base = tmp("det");
    let out = base.join("report");
    // Leftovers of killed runs (pid 4194304 exceeds the kernel's pid_max: never alive).
    let stale = base.join(".report.bks-staging-4194304");
    std::fs::create_dir(&stale).unwrap();
    let legacy = base.join("report.tmp-4194304");
    std::fs::create_dir(&legacy).unwrap();
    std::fs::write(legacy.join("summary.json"), "{}").unwrap();
    let run = || {
        let o = bks()
            .args(["validate", "--quick", "--json", "--out"])
            .arg(&out)
            .output()
            .unwrap();
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        (summary_without_timings(&out), bytes_without_timings(&out))
    };
    let (first, first_bytes) = run();
    assert!(!stale.exists() && !legacy.exists(), "stale staging removed");
    let t: serde_json::Value =
        serde_json::from_slice(&std::fs::read(out.join("summary.json")).unwrap()).unwrap();
    assert!(t["timings"]["c8.raw.whole_step_s"].as_f64().unwrap() > 0.0);
    let (second, second_bytes) = run();
    if let Some(d) = first_diff(&first, &second, "") {
        panic!("summary.json differs between two --quick runs outside `timings`: {d}");
    }
    // Not only the same values: the same bytes (key order, number formatting) outside timings.
    assert!(
        first_bytes == second_bytes,
        "summary.json bytes differ outside `timings`"
    );
    // The validation-v2 fields are part of what must agree (not in `timings`).
    for key in [
        "c2_comparisons",
        "c3_comparisons",
        "c8_estimator_flops_per_step",
    ] {
        assert!(
            first["metrics"][key].is_array() || first["metrics"][key].is_object(),
            "metrics.{key} present"
        );
    }
    assert!(first["metrics"]["c2_comparisons"][0]["ci_lo"].is_f64());
    assert!(first["metrics"]["manipulator_medians"][0]["attributable_error_rad"].is_null());
    assert!(t["timings"]["c8.bks-smooth.time_ratio"].as_f64().unwrap() > 0.0);
    let c8 = first["claims"]
        .as_array()
        .unwrap()
        .iter()
        .find(|c| c["id"] == "C8")
        .unwrap();
    assert!(
        c8["rule"]
            .as_str()
            .unwrap()
            .contains("deterministic cost model"),
        "{c8}"
    );
    // Only the report is left: no staging, no moved-aside copy.
    let entries: Vec<String> = std::fs::read_dir(&base)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    assert_eq!(entries, ["report"], "{entries:?}");
    assert!(out.join(".bks-report").is_file());
    let _ = std::fs::remove_dir_all(&base);
}

#[test]
fn refuses_what_is_not_a_report_before_running_the_suite() {
    let base = tmp("refuse");
    let file = base.join("notes.txt");
    std::fs::write(&file, "precious").unwrap();
    let dir = base.join("mine");
    std::fs::create_dir(&dir).unwrap();
    std::fs::write(dir.join("thesis.tex"), "precious").unwrap();
    let link = base.join("link");
    std::os::unix::fs::symlink(&dir, &link).unwrap();
    // A previous report (a marker listing its files) into which the user put a file.
    let rep = base.join("rep");
    std::fs::create_dir(&rep).unwrap();
    std::fs::write(
        rep.join(".bks-report"),
        "bks validate report v1\nsummary.json\n",
    )
    .unwrap();
    std::fs::write(rep.join("summary.json"), "{}").unwrap();
    std::fs::write(rep.join("mine.txt"), "precious").unwrap();
    for (target, needle) in [
        (&file, "not a directory"),
        (&dir, "not a bks report"),
        (&link, "symbolic link"),
        (&rep, "holds `mine.txt`"),
    ] {
        let t0 = Instant::now();
        let o = bks()
            .args(["validate", "--quick", "--out"])
            .arg(target)
            .output()
            .unwrap();
        let secs = t0.elapsed().as_secs_f64();
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{}: {err}", target.display());
        assert_eq!(err.lines().count(), 1, "{err}");
        assert!(err.contains("--out") && err.contains(needle), "{err}");
        // The quick suite takes seconds; a refusal before it starts takes milliseconds.
        assert!(secs < 2.0, "refused only after {secs:.1} s: {err}");
    }
    assert_eq!(std::fs::read_to_string(&file).unwrap(), "precious");
    assert_eq!(
        std::fs::read_to_string(dir.join("thesis.tex")).unwrap(),
        "precious"
    );
    assert_eq!(
        std::fs::read_to_string(rep.join("mine.txt")).unwrap(),
        "precious"
    );
    assert_eq!(
        std::fs::read_to_string(rep.join("summary.json")).unwrap(),
        "{}"
    );
    let stray = std::fs::read_dir(&base)
        .unwrap()
        .flatten()
        .filter(|e| e.file_name().to_string_lossy().contains("staging"))
        .count();
    assert_eq!(stray, 0, "no staging directory left by a refusal");
    let _ = std::fs::remove_dir_all(&base);
}
