//! `bks validate` end to end: the `--quick` run writes a complete report whose summary names
//! every claim with a verdict computed from numbers, and bad input exits with status 2, one
//! line on stderr, and nothing written.

use std::path::PathBuf;
use std::process::Command;

fn bks() -> Command {
    Command::new(env!("CARGO_BIN_EXE_bks"))
}

fn tmp(tag: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("bks-validate-{tag}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    d
}

#[test]
fn validate_quick_writes_the_whole_report() {
    let base = tmp("quick");
    let out = base.join("report");
    let o = bks()
        .args(["validate", "--quick", "--json", "--out"])
        .arg(&out)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let stdout = String::from_utf8(o.stdout).unwrap();
    assert_eq!(stdout.lines().count(), 1, "exactly one JSON object");
    let v: serde_json::Value = serde_json::from_str(&stdout).unwrap();
    let ids: Vec<&str> = v["claims"]
        .as_array()
        .unwrap()
        .iter()
        .map(|c| c["id"].as_str().unwrap())
        .collect();
    assert_eq!(ids, ["C1", "C2", "C3", "C4", "C5", "C6", "C7", "C8"]);
    for c in v["claims"].as_array().unwrap() {
        let kind = c["verdict_kind"].as_str().unwrap();
        assert!(["holds", "does_not_hold", "holds_only_when", "not_measured"].contains(&kind));
        assert!(!c["evidence"].as_str().unwrap().is_empty());
        if kind != "not_measured" {
            assert!(
                c["id"] == "C6" || !c["comparisons"].as_array().unwrap().is_empty(),
                "{}",
                c["id"]
            );
        }
    }
    assert!(v["timings"]["total"].as_f64().unwrap() > 0.0);
    let files = v["files"].as_array().unwrap();
    assert!(files.len() >= 20, "{files:?}");
    for f in files {
        assert!(out.join(f.as_str().unwrap()).is_file(), "{f}");
    }
    for f in [
        "summary.json",
        "report.md",
        "index.html",
        "fig05_case1.svg",
        "fig11_servo_proposed.svg",
        "signals_case2.csv",
    ] {
        assert!(out.join(f).is_file(), "{f}");
    }
    // The file on disk is the same summary (without the two CLI-only keys).
    let disk: serde_json::Value =
        serde_json::from_slice(&std::fs::read(out.join("summary.json")).unwrap()).unwrap();
    assert_eq!(disk["claims"], v["claims"]);
    // No staging directory is left behind.
    let entries: Vec<_> = std::fs::read_dir(&base)
        .unwrap()
        .map(|e| e.unwrap().file_name())
        .collect();
    assert_eq!(entries.len(), 1, "{entries:?}");
    let _ = std::fs::remove_dir_all(&base);
}

#[test]
fn bad_input_exits_2_with_one_line_and_writes_nothing() {
    let base = tmp("bad");
    let out = base.join("report");
    for args in [
        vec!["--seeds", "0"],
        vec!["--seeds", "many"],
        vec!["--bogus"],
    ] {
        let o = bks()
            .arg("validate")
            .args(&args)
            .arg("--out")
            .arg(&out)
            .output()
            .unwrap();
        assert_eq!(o.status.code(), Some(2), "{args:?}");
        let err = String::from_utf8(o.stderr).unwrap();
        assert_eq!(err.trim_end().lines().count(), 1, "{args:?}: {err}");
        assert!(err.starts_with("bks: "), "{err}");
        assert!(!out.exists() && !base.exists(), "{args:?} wrote something");
    }
    let o = bks().args(["validate", "--out", ""]).output().unwrap();
    assert_eq!(o.status.code(), Some(2));
}
