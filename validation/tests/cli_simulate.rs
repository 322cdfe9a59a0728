//! `bks simulate` contract (DESIGN §3): JSON keys and per-joint lengths; bad input exits 2 with
//! one line on stderr naming the flag; nothing on stdout then.

mod common;
use common::{assert_exit2, run as bks};

#[test]
fn json_has_the_contract_keys_with_one_value_per_joint() {
    for name in [
        "pd",
        "raw",
        "bks-smooth",
        "bks-adaptive",
        "tdo-smc",
        "ndob",
        "oracle",
    ] {
        let out = bks(&[
            "simulate",
            "--case",
            "3",
            "--controller",
            name,
            "--duration",
            "0.5",
            "--json",
        ]);
        assert!(
            out.status.success(),
            "{name}: {}",
            String::from_utf8_lossy(&out.stderr)
        );
        let text = String::from_utf8(out.stdout).unwrap();
        assert_eq!(
            text.trim_end().lines().count(),
            1,
            "exactly one JSON object"
        );
        let v: serde_json::Value = serde_json::from_str(&text).unwrap();
        assert_eq!(v["case"], 3);
        assert_eq!(v["controller"], name);
        assert!(v["wall_time_s"].as_f64().unwrap() > 0.0);
        let m = &v["metrics"];
        for key in [
            "rms_error",
            "max_error",
            "window_rms_error",
            "estimation_rms_error",
            "settling_time_s",
            "effort",
            "chattering",
        ] {
            assert_eq!(m[key].as_array().map(Vec::len), Some(6), "{name} {key}");
        }
        for key in [
            "rms_error",
            "max_error",
            "estimation_rms_error",
            "effort",
            "chattering",
        ] {
            assert!(
                m[key]
                    .as_array()
                    .unwrap()
                    .iter()
                    .all(|x| x.as_f64().is_some_and(f64::is_finite)),
                "{name} {key}"
            );
        }
        // the run ends at 0.5 s, before the case-3 window [5, 9] s
        assert!(m["window_rms_error"]
            .as_array()
            .unwrap()
            .iter()
            .all(|x| x.is_null()));
        // start offset 0.05 rad on joints 1–3 bounds the whole-run max error from below
        assert!(m["max_error"][0].as_f64().unwrap() >= 0.05 - 1e-12);
    }
}

#[test]
fn window_metrics_appear_when_the_run_covers_the_window() {
    let dir = std::env::temp_dir().join(format!("bks_cli_sim_{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let f = dir.join("short.toml");
    std::fs::write(
        &f,
        "duration = 1.0\n[disturbance]\ncase = 1\nwindow = [0.3, 0.6]\n",
    )
    .unwrap();
    let out = bks(&[
        "simulate",
        "--scenario",
        f.to_str().unwrap(),
        "--controller",
        "raw",
        "--noise",
        "--json",
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["case"], 1);
    assert!(v["metrics"]["window_rms_error"]
        .as_array()
        .unwrap()
        .iter()
        .all(|x| x.as_f64().is_some_and(|e| e > 0.0)));
    let table = bks(&[
        "simulate",
        "--scenario",
        f.to_str().unwrap(),
        "--controller",
        "ndob",
    ]);
    assert!(table.status.success());
    assert!(String::from_utf8(table.stdout)
        .unwrap()
        .contains("window_rms_error"));
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn bad_input_exits_2_with_one_line() {
    assert_exit2(&["simulate"], "--scenario");
    assert_exit2(&["simulate", "--case", "5"], "--case");
    assert_exit2(&["simulate", "--case", "0"], "--case");
    assert_exit2(
        &["simulate", "--case", "1", "--controller", "pid"],
        "--controller",
    );
    assert_exit2(
        &["simulate", "--case", "1", "--scenario", "x.toml"],
        "--scenario",
    );
    assert_exit2(
        &["simulate", "--case", "1", "--duration=-1", "--json"],
        "--duration",
    );
    assert_exit2(
        &["simulate", "--case", "1", "--duration", "nan"],
        "--duration",
    );
    assert_exit2(
        &["simulate", "--case", "1", "--duration", "0.0015"],
        "duration",
    );
    assert_exit2(
        &["simulate", "--scenario", "/nonexistent/bks.toml"],
        "--scenario",
    );
    let dir = std::env::temp_dir().join(format!("bks_cli_bad_{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let f = dir.join("bad.toml");
    std::fs::write(&f, "duration = 1.0\nbogus = 3\n").unwrap();
    assert_exit2(&["simulate", "--scenario", f.to_str().unwrap()], "bogus");
    std::fs::remove_dir_all(&dir).ok();
}

/// A long run shows progress on a terminal, and only there (issue 17): run under `script`
/// (a pseudo-terminal; util-linux) the 150-s run (150 000 control steps ≥ the 100 000-step
/// threshold) draws the bar on stderr; the same run into a pipe prints nothing on stderr.
#[test]
fn long_runs_draw_progress_on_a_terminal_only() {
    let bin = env!("CARGO_BIN_EXE_bks");
    let args = "simulate --case 2 --controller raw --duration 150 --json";
    let tty = std::process::Command::new("script")
        .args(["-qec", &format!("{bin} {args} >/dev/null"), "/dev/null"])
        .env("TERM", "xterm")
        .output();
    let tty = match tty {
        Ok(o) => o,
        Err(e) => panic!("`script` (util-linux) is needed for this test: {e}"),
    };
    assert!(
        tty.status.success(),
        "{}",
        String::from_utf8_lossy(&tty.stderr)
    );
    let shown = String::from_utf8_lossy(&tty.stdout);
    assert!(
        shown.contains("bks simulate (steps)"),
        "no progress bar: {shown:?}"
    );
    let piped = bks(&args.split(' ').collect::<Vec<_>>());
    assert!(piped.status.success());
    assert!(
        piped.stderr.is_empty(),
        "{}",
        String::from_utf8_lossy(&piped.stderr)
    );
    // A short run draws nothing even on a terminal.
    let short = std::process::Command::new("script")
        .args([
            "-qec",
            &format!("{bin} simulate --case 2 --controller raw --duration 1 --json >/dev/null"),
            "/dev/null",
        ])
        .env("TERM", "xterm")
        .output()
        .unwrap();
    assert!(!String::from_utf8_lossy(&short.stdout).contains("bks simulate"));
}

/// Found by the `scenario_toml` fuzz target (fuzz/seeds/scenario_toml/regression-…): a user
/// string with a newline came back inside a `ScenarioError`, whose text must be one line.
/// The library error is one line (the newline shown escaped), and so is the CLI's.
#[test]
fn a_newline_inside_an_echoed_string_stays_one_line() {
    let text = "robot = \"pu\\nma\"\n";
    let path = std::path::Path::new("nl.toml");
    let lim = bks_validation::limits::Limits::new(false);
    let e = bks_validation::cli::simulate::check_scenario_text(text, path, &lim)
        .unwrap_err()
        .to_string();
    assert!(
        !e.contains('\n') && e.starts_with("nl.toml") && e.contains("pu\\nma"),
        "{e}"
    );
    let d = std::env::temp_dir().join(format!("bks-nl-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    let f = d.join("nl.toml");
    std::fs::write(&f, text).unwrap();
    assert_exit2(&["simulate", "--scenario", f.to_str().unwrap()], "pu\\nma");
    let _ = std::fs::remove_dir_all(&d);
}
