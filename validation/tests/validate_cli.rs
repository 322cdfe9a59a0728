//! `bks validate` end to end: the `--quick` run writes a complete report whose summary names
//! every claim with a verdict computed from numbers; the synthetic must-win / must-lose /
//! lag-only loops (`--synthetic`), driven through the same CLI path, get the verdicts they were
//! built for (a suite that accepts any verdict fails here); bad input exits with status 2, one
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
    // Validation v2: C2 and C3 comparisons each carry n >= 5 paired seeds and an interval.
    for id in ["C2", "C3"] {
        let c = v["claims"]
            .as_array()
            .unwrap()
            .iter()
            .find(|c| c["id"] == id)
            .unwrap();
        for cmp in c["comparisons"].as_array().unwrap() {
            let iv = &cmp["interval"];
            assert!(iv["n"].as_u64().unwrap() >= 5, "{id}: {cmp}");
            assert!(iv["ci_lo"].as_f64().unwrap() <= iv["ci_hi"].as_f64().unwrap());
        }
    }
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

/// `bks validate --synthetic MODE --json`: the verdicts of C2, C3, C8 (others not measured).
fn synthetic(mode: &str) -> serde_json::Value {
    let base = tmp(&format!("syn-{mode}"));
    let out = base.join("report");
    let o = bks()
        .args(["validate", "--synthetic", mode, "--json", "--out"])
        .arg(&out)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert!(out.join("report.md").is_file());
    let _ = std::fs::remove_dir_all(&base);
    v
}

fn claim<'a>(v: &'a serde_json::Value, id: &str) -> &'a serde_json::Value {
    v["claims"]
        .as_array()
        .unwrap()
        .iter()
        .find(|c| c["id"] == id)
        .unwrap()
}

#[test]
fn synthetic_suites_get_the_verdicts_they_were_built_for() {
    let win = synthetic("must-win");
    for id in ["C2", "C3", "C8"] {
        assert_eq!(claim(&win, id)["verdict"], "holds", "must-win {id}");
    }
    for id in ["C1", "C4", "C5", "C6", "C7"] {
        assert_eq!(claim(&win, id)["verdict_kind"], "not_measured", "{id}");
    }
    // Every C2 comparison carries its interval and n (5 paired seeds with --synthetic's default).
    for c in claim(&win, "C2")["comparisons"].as_array().unwrap() {
        let iv = &c["interval"];
        assert!(iv["n"].as_u64().unwrap() >= 5, "{c}");
        assert!(iv["ci_hi"].as_f64().unwrap() < 0.0, "{c}");
        assert_eq!(iv["outcome"], "better");
    }
    let lose = synthetic("must-lose");
    for id in ["C2", "C3", "C8"] {
        assert_eq!(
            claim(&lose, id)["verdict"],
            "does not hold",
            "must-lose {id}"
        );
    }
    let lag = synthetic("lag-only");
    let c2 = claim(&lag, "C2")["verdict"].as_str().unwrap();
    assert!(
        c2.starts_with("holds only when reading = bks-predict and loop = direct")
            && c2.contains("the gain is from lag removal, not from BKS"),
        "{c2}"
    );
    assert_eq!(claim(&lag, "C3")["verdict"], "does not hold");
}

#[test]
fn bad_input_exits_2_with_one_line_and_writes_nothing() {
    let base = tmp("bad");
    let out = base.join("report");
    for args in [
        vec!["--seeds", "0"],
        vec!["--seeds", "many"],
        vec!["--bogus"],
        vec!["--synthetic", "must-tie"],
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
