//! `bks loop` (issue 13 item 4): the JSON keys and values that can fail, the bad-input contract
//! (exit 2, one stderr line naming the flag) and a closed stdout.
//!
//! Expected values are computed here from the Table 2 gains (K_p = 14, K_d = 10, L_p = 10/3,
//! L_d = 17/3), not read back from the command: the `direct` loop's DC gain from the estimator
//! error to the tracking error is 1/K_p, the `paper` loop's (1/L_p)(1 + (K_d L_d + L_p)/K_p)
//! (SPEC §4).

mod common;
use common::{assert_exit2, json};
use std::process::{Command, Stdio};

/// Table 2 gains (SPEC §4, the "paper" preset).
const KP: f64 = 14.0;
const KD: f64 = 10.0;
const LP: f64 = 10.0 / 3.0;
const LD: f64 = 17.0 / 3.0;

/// The DC gain is the solution of a small linear system (faer, dim ≤ 48 here) whose condition
/// number is O(10²–10³); 1e-12 relative leaves ~4 decimal digits of margin over f64 rounding.
const DC_REL_TOL: f64 = 1e-12;

fn num(v: &serde_json::Value, key: &str) -> f64 {
    v[key]
        .as_f64()
        .unwrap_or_else(|| panic!("key {key} is not a number in {v}"))
}

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}

#[test]
fn direct_loop_dc_gain_is_one_over_kp() {
    let v = json(&["loop", "--loop", "direct", "--controller", "raw", "--json"]);
    assert_eq!(v["loop"], "direct");
    assert_eq!(num(&v, "kp"), KP);
    let dc = num(&v, "dc_gain_estimate_error_to_error");
    assert!(rel(dc, 1.0 / KP) < DC_REL_TOL, "dc {dc} vs {}", 1.0 / KP);
    assert_eq!(v["stable"], true);
}

#[test]
fn paper_loop_dc_gain_matches_spec_closed_form_and_keys_present() {
    let closed = (1.0 + (KD * LD + LP) / KP) / LP;
    assert!((closed - 1.585_714_285_714_285_7).abs() < 1e-15);
    for ctl in ["raw", "bks-smooth", "pd"] {
        let v = json(&["loop", "--controller", ctl, "--json"]);
        for key in [
            "loop",
            "controller",
            "s",
            "window",
            "dim",
            "poles",
            "spectral_radius",
            "stable",
            "dc_gain_estimate_error_to_error",
            "group_delay_samples",
            "frequency_response",
            "dt",
            "kp",
            "kd",
            "lp",
            "ld",
            "dc_gain_closed_form",
        ] {
            assert!(v.get(key).is_some(), "{ctl}: key {key} missing in {v}");
        }
        assert_eq!(v["loop"], "paper");
        assert_eq!(v["controller"], ctl);
        assert!(rel(num(&v, "lp"), LP) < 1e-15 && rel(num(&v, "ld"), LD) < 1e-15);
        assert_eq!(num(&v, "kd"), KD);
        let dc = num(&v, "dc_gain_estimate_error_to_error");
        assert!(rel(dc, closed) < DC_REL_TOL, "{ctl}: dc {dc} vs {closed}");
        assert!(rel(num(&v, "dc_gain_closed_form"), closed) < 1e-15);
        // Spectral radius is the largest pole modulus, and < 1 iff stable.
        let poles = v["poles"].as_array().expect("poles array");
        assert_eq!(poles.len() as u64, v["dim"].as_u64().unwrap());
        let rmax = poles
            .iter()
            .map(|p| p[0].as_f64().unwrap().hypot(p[1].as_f64().unwrap()))
            .fold(0.0, f64::max);
        let rho = num(&v, "spectral_radius");
        assert!((rmax - rho).abs() < 1e-12, "{ctl}: {rmax} vs {rho}");
        assert_eq!(v["stable"].as_bool().unwrap(), rho < 1.0);
        let fr = &v["frequency_response"];
        let (f, m) = (
            fr["freq_hz"].as_array().unwrap(),
            fr["magnitude"].as_array().unwrap(),
        );
        assert_eq!(f.len(), m.len());
        assert!(!f.is_empty());
        assert!(m
            .iter()
            .all(|x| x.as_f64().is_some_and(|x| x.is_finite() && x >= 0.0)));
    }
    let raw = json(&["loop", "--controller", "raw", "--json"]);
    assert_eq!(raw["stable"], true);
    assert!(raw["window"].is_null());
    let smooth = json(&[
        "loop",
        "--controller",
        "bks-smooth",
        "--window",
        "30",
        "--json",
    ]);
    assert_eq!(smooth["window"], 30);
    // The window adds its delay line to the state: dim grows with m.
    let smooth42 = json(&["loop", "--controller", "bks-smooth", "--json"]);
    assert!(smooth42["dim"].as_u64().unwrap() > smooth["dim"].as_u64().unwrap());
}

#[test]
fn bad_input_exits_2_naming_the_flag() {
    assert_exit2(
        &["loop", "--controller", "bks-smooth", "--window", "0"],
        "--window",
    );
    assert_exit2(&["loop", "--controller", "raw", "--s", "1.5"], "--s");
    assert_exit2(&["loop", "--controller", "raw", "--s", "NaN"], "--s");
    assert_exit2(&["loop", "--controller", "raw", "--s", "0"], "--s");
    assert_exit2(&["loop", "--controller", "raw", "--dt", "-1"], "--dt");
    assert_exit2(&["loop", "--controller", "r2d2"], "--controller");
    assert_exit2(&["loop", "--controller", "tdo-smc"], "--controller");
    assert_exit2(
        &["loop", "--loop", "sideways", "--controller", "raw"],
        "--loop",
    );
    assert_exit2(
        &["loop", "--controller", "raw", "--window", "5"],
        "--window",
    );
}

#[test]
fn closed_stdout_does_not_panic() {
    // As in hostile.rs: the reader end is dropped right after the spawn and the child waits
    // 0.2 s before it starts, so its first write meets a pipe without reader.
    for json_flag in [true, false] {
        let mut args = vec!["loop", "--controller", "bks-smooth"];
        if json_flag {
            args.push("--json");
        }
        let mut child = Command::new("sh")
            .arg("-c")
            .arg("sleep 0.2 && exec \"$0\" \"$@\"")
            .arg(env!("CARGO_BIN_EXE_bks"))
            .args(&args)
            .stdin(Stdio::null())
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .expect("spawn");
        drop(child.stdout.take());
        let out = child.wait_with_output().expect("wait");
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(!err.contains("panicked"), "{args:?}: {err}");
        let code = out.status.code();
        assert!(
            code.is_none() || matches!(code, Some(0) | Some(141)),
            "{args:?}: status {:?}, stderr {err}",
            out.status
        );
        assert_ne!(code, Some(101));
    }
}
