//! `bks approx` / `bks moments` through the binary (DESIGN §3): JSON keys, golden values, and
//! the exit-2 one-line contract for every bad input of issue 2.

mod common;
use common::{assert_exit2 as assert_bad, run_text as bks};

/// Exit 2, nothing on stdout, exactly one non-empty line on stderr containing `needle`.
fn tmp_file(name: &str, text: &str) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("bks-cli-operators-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p
}

#[test]
fn approx_json_golden_bks() {
    let (code, out, err) = bks(&[
        "approx",
        "--operator",
        "bks",
        "--n",
        "6",
        "--function",
        "exp(x)",
        "--x",
        "0,0.3,0.5,1",
        "--json",
    ]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    for key in ["operator", "n", "x", "value", "exact", "max_abs_error"] {
        assert!(v.get(key).is_some(), "missing {key}");
    }
    assert_eq!(v["operator"], "bks");
    let want = [
        1.07495496426575,
        1.3836912039271,
        1.68758552767209,
        2.53304370252769,
    ];
    for (i, w) in want.iter().enumerate() {
        let got = v["value"][i].as_f64().unwrap();
        assert!((got - w).abs() < 1e-12, "{got} vs {w}");
    }
}

#[test]
fn approx_bk_grid_and_samples() {
    let (code, out, _) = bks(&[
        "approx",
        "--operator",
        "bk",
        "--n",
        "6",
        "--function",
        "exp(x)",
        "--grid",
        "5",
        "--json",
    ]);
    assert_eq!(code, 0);
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(v["x"].as_array().unwrap().len(), 5);
    // Samples of a linear function: the interpolant is exact, so BK of it equals BK of the line.
    let csv = tmp_file("line.csv", "t,f\n0,1\n0.5,2\n1,3\n");
    let (code, out, err) = bks(&[
        "approx",
        "--operator",
        "bk",
        "--n",
        "4",
        "--samples",
        csv.to_str().unwrap(),
        "--x",
        "0.25",
        "--json",
    ]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    // BK(e1; x) = (n x + 1/2)/(n+1) (SPEC §2.3), f = 1 + 2t.
    let want = 1.0 + 2.0 * (4.0 * 0.25 + 0.5) / 5.0;
    assert!((v["value"][0].as_f64().unwrap() - want).abs() < 1e-14);
}

#[test]
fn moments_json_keys_and_values() {
    let (code, out, err) = bks(&[
        "moments",
        "--operator",
        "ks",
        "--n",
        "10",
        "--stancu-a",
        "0.5",
        "--stancu-b",
        "1",
        "--x",
        "0.2,0.7",
        "--json",
    ]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    for key in ["x", "k", "applied", "closed_form"] {
        assert!(v.get(key).is_some(), "missing {key}");
    }
    // K(e1; x) = (n x + a + 1/2)/N, N = n + b + 1 (SPEC §2.3), computed here by hand.
    let e1 = (10.0 * 0.2 + 0.5 + 0.5) / 12.0;
    assert!((v["applied"][0][1].as_f64().unwrap() - e1).abs() < 1e-14);
    assert!((v["closed_form"][0][1].as_f64().unwrap() - e1).abs() < 1e-14);
    let (code, out, _) = bks(&[
        "moments",
        "--operator",
        "q-bk",
        "--n",
        "5",
        "--q",
        "0.6",
        "--x",
        "0.5",
        "--json",
    ]);
    assert_eq!(code, 0);
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    // q-BK has closed forms for every k (Phillips' q-difference form); they match the applied
    // moments (k = 0..4).
    for k in 0..5 {
        let (a, c) = (
            v["applied"][0][k].as_f64().unwrap(),
            v["closed_form"][0][k].as_f64().unwrap(),
        );
        assert!((a - c).abs() <= 1e-13, "k = {k}: applied {a} closed {c}");
    }
}

#[test]
fn bad_lambda_outside_box() {
    assert_bad(
        &[
            "approx",
            "--operator",
            "bks",
            "--n",
            "6",
            "--lambdas=-2,4,11,4,-2",
            "--function",
            "x",
            "--x",
            "0.5",
        ],
        "--lambdas",
    );
}

#[test]
fn bad_lambda_count() {
    assert_bad(
        &[
            "approx",
            "--operator",
            "bks",
            "--n",
            "6",
            "--lambdas=1,2",
            "--function",
            "x",
            "--x",
            "0.5",
        ],
        "expected 5",
    );
}

#[test]
fn bad_a_greater_than_b() {
    assert_bad(
        &[
            "approx",
            "--operator",
            "ks",
            "--n",
            "6",
            "--stancu-a",
            "2",
            "--stancu-b",
            "1",
            "--function",
            "x",
            "--x",
            "0.5",
        ],
        "stancu_a",
    );
}

#[test]
fn bad_q_zero() {
    assert_bad(
        &[
            "approx",
            "--operator",
            "q-bk",
            "--n",
            "6",
            "--q",
            "0",
            "--function",
            "x",
            "--x",
            "0.5",
        ],
        "--q",
    );
}

#[test]
fn bad_n_zero() {
    assert_bad(
        &[
            "approx",
            "--operator",
            "bk",
            "--n",
            "0",
            "--function",
            "x",
            "--x",
            "0.5",
        ],
        "--n",
    );
    assert_bad(
        &["moments", "--operator", "bk", "--n", "0", "--x", "0.5"],
        "--n",
    );
}

#[test]
fn bad_x_nan_and_outside() {
    assert_bad(
        &[
            "approx",
            "--operator",
            "bk",
            "--n",
            "6",
            "--function",
            "x",
            "--x",
            "NaN",
        ],
        "--x",
    );
    assert_bad(
        &[
            "approx",
            "--operator",
            "bk",
            "--n",
            "6",
            "--function",
            "x",
            "--x",
            "0.5,1.5",
        ],
        "--x",
    );
    assert_bad(
        &["moments", "--operator", "bk", "--n", "6", "--x=-0.1"],
        "--x",
    );
}

#[test]
fn bad_function() {
    assert_bad(
        &[
            "approx",
            "--operator",
            "bk",
            "--n",
            "6",
            "--function",
            "exp(x",
            "--x",
            "0.5",
        ],
        "--function",
    );
    assert_bad(
        &[
            "approx",
            "--operator",
            "bk",
            "--n",
            "6",
            "--function",
            "y + 1",
            "--x",
            "0.5",
        ],
        "--function",
    );
}

#[test]
fn bad_samples_csv() {
    for (name, text, needle) in [
        ("nonnum.csv", "0,1\n0.5,abc\n1,2\n", "line 2"),
        ("order.csv", "0,1\n0.5,2\n0.4,3\n", "line 3"),
        ("few.csv", "0,1\n", "at least 2"),
        ("nan.csv", "0,1\n0.5,NaN\n1,2\n", "line 2"),
    ] {
        let p = tmp_file(name, text);
        assert_bad(
            &[
                "approx",
                "--operator",
                "bk",
                "--n",
                "6",
                "--samples",
                p.to_str().unwrap(),
                "--x",
                "0.5",
            ],
            needle,
        );
    }
}

#[test]
fn bad_flag_for_operator_and_unknown_operator() {
    assert_bad(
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
        "--q",
    );
    assert_bad(
        &[
            "approx",
            "--operator",
            "foo",
            "--n",
            "6",
            "--function",
            "x",
            "--x",
            "0.5",
        ],
        "--operator",
    );
}
