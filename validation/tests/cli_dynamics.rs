//! `bks dynamics` end to end (DESIGN §3 contract): JSON keys, SPEC §4 golden values, forward ∘
//! inverse, model files, and exit status 2 with one stderr line on bad input.

mod common;
use common::{json, run as bks};

fn vec_of(v: &serde_json::Value) -> Vec<f64> {
    v.as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect()
}

const QN: &str = "0,0.7853981633974483,3.141592653589793,0,0.7853981633974483,0";

/// SPEC §4 golden values, to 1e-4 N·m (as in issue 4).
const GOLDEN_TOL: f64 = 1e-4;

#[test]
fn puma560_inverse_dynamics_matches_spec_golden_values() {
    let v = json(&[
        "dynamics",
        "--robot",
        "puma560",
        "--q",
        QN,
        "--qd",
        "1,1,1,1,1,1",
        "--qdd",
        "1,1,1,1,1,1",
        "--json",
    ]);
    let tau = vec_of(&v["tau"]);
    let want = [32.4952, 60.867, 17.7436, 1.45452, 1.29911, 0.713781];
    for i in 0..6 {
        assert!(
            (tau[i] - want[i]).abs() <= GOLDEN_TOL,
            "tau[{i}] = {}",
            tau[i]
        );
    }
    let g = vec_of(&v["gravity"]);
    let want = [0.0, 31.6399, 6.0351, 0.0, 0.0283, 0.0];
    for i in 0..6 {
        assert!(
            (g[i] - want[i]).abs() <= GOLDEN_TOL,
            "gravity[{i}] = {}",
            g[i]
        );
    }
    let m = v["mass_matrix"].as_array().unwrap();
    assert_eq!(m.len(), 6);
    for (i, row) in m.iter().enumerate() {
        for (j, x) in row.as_array().unwrap().iter().enumerate() {
            assert_eq!(*x, m[j][i], "symmetric");
        }
    }
    assert_eq!(v["mode"], "inverse");
}

#[test]
fn forward_dynamics_inverts_inverse_dynamics() {
    let v = json(&[
        "dynamics",
        "--robot",
        "puma560",
        "--q",
        QN,
        "--qd",
        "1,1,1,1,1,1",
        "--qdd=0.5,-1,2,0,3,-0.25",
        "--json",
    ]);
    let tau: Vec<String> = vec_of(&v["tau"]).iter().map(|x| format!("{x:e}")).collect();
    let arg = format!("--tau={}", tau.join(","));
    let w = json(&[
        "dynamics",
        "--robot",
        "puma560",
        "--q",
        QN,
        "--qd",
        "1,1,1,1,1,1",
        &arg,
        "--json",
    ]);
    let qdd = vec_of(&w["qdd"]);
    // cond(M) ≲ 1e3 and JSON round-trips f64 exactly: 1e3 · 64ε · max|q̈|
    for (a, b) in qdd.iter().zip([0.5, -1.0, 2.0, 0.0, 3.0, -0.25]) {
        assert!(
            (a - b).abs() <= 1e3 * 64.0 * f64::EPSILON * 3.0,
            "{a} vs {b}"
        );
    }
    assert_eq!(w["mode"], "forward");
}

#[test]
fn planar2_mass_matrix_and_model_files() {
    let v = json(&[
        "dynamics", "--robot", "planar2", "--q", "0.3,0.5", "--qd", "0,0", "--qdd", "0,0", "--json",
    ]);
    let c = 0.5f64.cos();
    let m = &v["mass_matrix"];
    assert!((m[0][0].as_f64().unwrap() - (1.5 + c)).abs() < 1e-14);
    assert!((m[0][1].as_f64().unwrap() - (0.25 + 0.5 * c)).abs() < 1e-14);
    assert!((m[1][1].as_f64().unwrap() - 0.25).abs() < 1e-14);
    // the same arm from a user TOML file
    let dir = std::env::temp_dir().join(format!("bks-cli-dyn-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("arm.toml");
    std::fs::write(
        &path,
        bks_controller::robot::presets::planar2()
            .to_toml_string()
            .unwrap(),
    )
    .unwrap();
    let w = json(&[
        "dynamics",
        "--robot",
        path.to_str().unwrap(),
        "--q",
        "0.3,0.5",
        "--qd",
        "0,0",
        "--qdd",
        "0,0",
        "--json",
    ]);
    assert_eq!(w["mass_matrix"], v["mass_matrix"]);
    assert_eq!(w["tau"], v["tau"]);
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn readable_table_without_json() {
    let out = bks(&[
        "dynamics", "--robot", "planar2", "--q", "0,0", "--qd", "0,0", "--qdd", "0,0",
    ]);
    assert!(out.status.success());
    let text = String::from_utf8(out.stdout).unwrap();
    assert!(text.contains("mass matrix"));
}

#[test]
fn bad_input_exits_2_with_one_line_and_no_stdout() {
    let cases: &[(&[&str], &str)] = &[
        (
            &[
                "--robot",
                "puma560",
                "--q",
                "0,0,0",
                "--qd",
                "0,0,0,0,0,0",
                "--qdd",
                "0,0,0,0,0,0",
            ],
            "--q",
        ),
        (
            &["--robot", "nope", "--q", "0", "--qd", "0", "--qdd", "0"],
            "--robot",
        ),
        (
            &[
                "--robot", "planar2", "--q", "0,NaN", "--qd", "0,0", "--qdd", "0,0",
            ],
            "--q",
        ),
        (
            &[
                "--robot", "planar2", "--q", "0,0", "--qd", "0,x", "--qdd", "0,0",
            ],
            "--qd",
        ),
        (
            &[
                "--robot", "planar2", "--q", "0,0", "--qd", "0,0", "--qdd", "0,0", "--tau", "0,0",
            ],
            "--tau",
        ),
        (
            &["--robot", "planar2", "--q", "0,0", "--qd", "0,0"],
            "--qdd",
        ),
        (
            &["--robot", "planar2", "--q", "0,0", "--qdd", "0,0"],
            "--qd",
        ),
        (
            &[
                "--robot", "planar2", "--q", "0,0", "--qd", "0,0", "--tau", "1,inf",
            ],
            "--tau",
        ),
    ];
    for (args, flag) in cases {
        let mut full = vec!["dynamics"];
        full.extend_from_slice(args);
        full.push("--json");
        let out = bks(&full);
        assert_eq!(out.status.code(), Some(2), "{args:?}");
        assert!(out.stdout.is_empty(), "{args:?}: stdout must be empty");
        let err = String::from_utf8(out.stderr).unwrap();
        assert_eq!(err.trim_end().lines().count(), 1, "{args:?}: {err}");
        assert!(err.contains(flag), "{args:?}: `{err}` should name {flag}");
    }
}
