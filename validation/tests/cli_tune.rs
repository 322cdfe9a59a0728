//! `bks tune` end to end (DESIGN §3 contract): the golden row as JSON, the readable table, and
//! exit status 2 with one line on stderr (naming the flag) for every bad input.

mod common;
use common::json_ok as json_of;

/// `bks tune args…`.
fn bks(args: &[&str]) -> std::process::Output {
    let mut all = vec!["tune"];
    all.extend_from_slice(args);
    common::run(&all)
}

/// Golden values are printed with 12–16 significant digits; JSON round-trips f64 exactly, so the
/// only error is the library's rounding (≤ 8ε relative for gains, ≲ 1e-15 for poles).
const GOLDEN_TOL: f64 = 1e-12;

fn num(v: &serde_json::Value, key: &str) -> f64 {
    v[key]
        .as_f64()
        .unwrap_or_else(|| panic!("{key} missing in {v}"))
}

fn close(a: f64, b: f64) -> bool {
    (a - b).abs() <= GOLDEN_TOL * b.abs().max(1.0)
}

#[test]
fn golden_row_as_json() {
    for args in [
        vec!["--s", "0.55", "--json"],
        vec!["--s", "0.55", "--dt", "0.001", "--json"],
        vec!["--lambda", "0.21378299120234604", "--json"], // 729/3410
    ] {
        let v = json_of(&bks(&args));
        for key in [
            "s",
            "tracking_index",
            "alpha",
            "beta",
            "gamma",
            "gain",
            "poles",
            "pole_moduli",
            "spectral_radius",
            "stable",
            "dc_gain",
        ] {
            assert!(v.get(key).is_some(), "{key} missing");
        }
        assert!(close(num(&v, "s"), 0.55));
        assert!(close(num(&v, "tracking_index"), 729.0 / 3410.0));
        assert!(close(num(&v, "alpha"), 0.6975));
        assert!(close(num(&v, "beta"), 0.405));
        assert!(close(num(&v, "gamma"), 729.0 / 12400.0));
        let gain: Vec<f64> = v["gain"]
            .as_array()
            .unwrap()
            .iter()
            .map(|x| x.as_f64().unwrap())
            .collect();
        let want = [0.6975, 405.0, 117_580.645_161_290_3];
        for i in 0..3 {
            assert!(
                (gain[i] - want[i]).abs() <= GOLDEN_TOL * want[i],
                "{gain:?}"
            );
        }
        let poles: Vec<(f64, f64)> = v["poles"]
            .as_array()
            .unwrap()
            .iter()
            .map(|p| (p[0].as_f64().unwrap(), p[1].as_f64().unwrap()))
            .collect();
        assert_eq!(poles.len(), 3);
        for (re, im) in [
            (0.55, 0.0),
            (0.644_354_838_710, 0.367_160_512_353),
            (0.644_354_838_710, -0.367_160_512_353),
        ] {
            assert!(
                poles
                    .iter()
                    .any(|p| (p.0 - re).abs() <= GOLDEN_TOL && (p.1 - im).abs() <= GOLDEN_TOL),
                "pole {re} {im}j not in {poles:?}"
            );
        }
        assert!((num(&v, "spectral_radius") - 0.741_619_848_710).abs() <= GOLDEN_TOL);
        assert_eq!(v["stable"], serde_json::Value::Bool(true));
        assert!((num(&v, "dc_gain") - 1.0).abs() <= GOLDEN_TOL);
        assert_eq!(v["pole_moduli"].as_array().unwrap().len(), 3);
    }
}

#[test]
fn readable_table_without_json() {
    let out = bks(&["--s", "0.55"]);
    assert!(out.status.success());
    let text = String::from_utf8(out.stdout).unwrap();
    assert!(text.contains("117580.6451612903"), "{text}");
    assert!(text.contains("0.644354838710"), "{text}");
}

#[test]
fn bad_input_exits_2_with_one_line_naming_the_flag() {
    let cases: &[(&[&str], &str)] = &[
        (&["--lambda", "-1"], "--lambda"),
        (&["--lambda=0"], "--lambda"),
        (&["--lambda", "NaN"], "--lambda"),
        (&["--lambda", "inf"], "--lambda"),
        (&["--s", "1.5"], "--s"),
        (&["--s", "0"], "--s"),
        (&["--s", "1"], "--s"),
        (&["--s=-0.2"], "--s"),
        (&["--s", "NaN"], "--s"),
        (&["--s", "0.5", "--dt", "0"], "--dt"),
        (&["--s", "0.5", "--dt=-0.001"], "--dt"),
        (&["--s", "0.5", "--dt", "NaN"], "--dt"),
        (&["--s", "0.5", "--lambda", "1"], "--lambda"),
        (&[], "--lambda"),
        (&["--s", "abc"], "--s"),
        (&["--s", "0.5", "--lambda", "1", "--json"], "--s"),
    ];
    for (args, flag) in cases {
        let out = bks(args);
        assert_eq!(out.status.code(), Some(2), "{args:?}");
        let err = String::from_utf8(out.stderr).unwrap();
        assert_eq!(
            err.trim_end().lines().count(),
            1,
            "{args:?}: stderr {err:?}"
        );
        assert!(err.contains(flag), "{args:?}: {err:?} does not name {flag}");
        assert!(out.stdout.is_empty(), "{args:?}: partial stdout");
    }
}
