//! `bks table1` command-line contract (DESIGN §3): one JSON object with rows (operator, n,
//! params, max_abs_error), exit status 2 with one stderr line on bad input, nothing written.

mod common;
use common::{json, run_text as bks};

#[test]
fn json_rows_have_the_contract_keys_and_closed_form_values() {
    let v = json(&["table1", "--json", "--n", "6,40", "--function", "x"]);
    let rows = v["rows"].as_array().unwrap();
    // Without --optimize: BK, q-BK ×2, α-BK, λ-BK, BKS per n.
    assert_eq!(rows.len(), 2 * 6);
    for r in rows {
        for k in [
            "operator",
            "n",
            "params",
            "max_abs_error",
            "paper_max_abs_error",
            "label",
        ] {
            assert!(r.get(k).is_some(), "missing {k} in {r}");
        }
        assert_ne!(r["variant"], "optimal");
    }
    // BK on f(x) = x: K(e1) = (nx + ½)/(n+1) (SPEC §2.3), error ½/(n+1).
    for n in [6u64, 40] {
        let bk = rows
            .iter()
            .find(|r| r["operator"] == "bk" && r["n"] == n)
            .unwrap();
        let e = bk["max_abs_error"].as_f64().unwrap();
        assert!((e - 0.5 / (n as f64 + 1.0)).abs() < 1e-13, "n={n}: {e}");
    }
    let bk6 = rows
        .iter()
        .find(|r| r["operator"] == "bk" && r["n"] == 6)
        .unwrap();
    assert_eq!(bk6["paper_max_abs_error"].as_f64(), Some(0.89441));
    let bks6 = rows
        .iter()
        .find(|r| r["operator"] == "bks" && r["n"] == 6)
        .unwrap();
    assert_eq!(
        bks6["params"]["lambdas"],
        serde_json::json!([-2.0, 4.0, 5.5, 4.0, -2.0])
    );
    assert!(v["caveat"].as_str().unwrap().contains("SPEC §2.4"));
    assert_eq!(v["paper_table1"].as_array().unwrap().len(), 5);
    assert_eq!(v["grid"], 2001);
}

#[test]
fn optimize_adds_rows_that_are_never_worse() {
    let v = json(&[
        "table1",
        "--json",
        "--optimize",
        "--n",
        "6",
        "--function",
        "sin(10*x)",
        "--function",
        "abs(x-0.5)",
    ]);
    let rows = v["rows"].as_array().unwrap();
    assert_eq!(rows.len(), 2 * 9);
    let mut checked = 0;
    for r in rows.iter().filter(|r| r["variant"] == "optimal") {
        let paper = rows
            .iter()
            .find(|p| {
                p["variant"] == "paper"
                    && p["operator"] == r["operator"]
                    && p["function"] == r["function"]
            })
            .unwrap();
        let (eo, ep) = (
            r["max_abs_error"].as_f64().unwrap(),
            paper["max_abs_error"].as_f64().unwrap(),
        );
        // Clarabel's gap tolerance 1e-9 (relative), ×10 for projection and equilibration.
        assert!(eo <= ep + 1e-8 * (1.0 + ep), "{}: {eo} > {ep}", r["label"]);
        assert!(r["solver"]["status"].as_str().unwrap().contains("solved"));
        checked += 1;
    }
    assert_eq!(checked, 2 * 3);
}

#[test]
fn bad_input_exits_2_with_one_line_and_writes_nothing() {
    let dir = std::env::temp_dir().join(format!("bks-table1-bad-{}", std::process::id()));
    let d = dir.to_str().unwrap();
    for (args, needle) in [
        (vec!["table1", "--n", "1"], "--n"),
        (vec!["table1", "--n", "6,x"], "--n"),
        (vec!["table1", "--n", "2.5"], "--n"),
        (vec!["table1", "--function", "sin("], "--function"),
        (
            vec!["table1", "--bks-paper-like", "foo"],
            "--bks-paper-like",
        ),
        (vec!["table1", "--lambda-range", "wide"], "--lambda-range"),
        (vec!["table1", "--objective", "l1"], "--objective"),
        (vec!["table1", "--grid", "1"], "--grid"),
        (vec!["table1", "--stancu-a", "0.5"], "--stancu-a"),
        (
            vec!["table1", "--curves", d, "--curves-n-max", "2"],
            "--curves-n-max",
        ),
        (vec!["table1", "--curves", d, "--n", "0"], "--n"),
    ] {
        let (code, out, err) = bks(&args);
        assert_eq!(code, 2, "{args:?}: stdout {out}");
        assert!(out.is_empty(), "{args:?}: stdout {out}");
        assert_eq!(err.trim().lines().count(), 1, "{args:?}: {err}");
        assert!(err.contains(needle), "{args:?}: {err}");
    }
    assert!(!dir.exists(), "nothing may be written on bad input");
}

#[test]
fn curves_are_written_as_csv_and_svg() {
    let dir = std::env::temp_dir().join(format!("bks-table1-curves-{}", std::process::id()));
    let d = dir.to_str().unwrap();
    let v = json(&[
        "table1",
        "--json",
        "--n",
        "6",
        "--function",
        "x",
        "--curves",
        d,
        "--curves-n-max",
        "12",
    ]);
    let files = v["curves"]["files"].as_array().unwrap();
    assert_eq!(files.len(), 2);
    let csv = std::fs::read_to_string(dir.join("curves.csv")).unwrap();
    let mut lines = csv.lines();
    assert!(lines
        .next()
        .unwrap()
        .starts_with("function,operator,variant,label,n,max_abs_error"));
    // 6 fixed-parameter curves × n = 2..12, plus 3 optimal curves at n = 2..12.
    assert_eq!(lines.count(), 6 * 11 + 3 * 11);
    let svg = std::fs::read_to_string(dir.join("curves_0.svg")).unwrap();
    assert!(svg.starts_with("<svg"), "{}", &svg[..40.min(svg.len())]);
    assert!(svg.contains("rate"));
    // q-BK with q = 0.6 stalls at (1 − q)/2 = 0.2 for f(x) = x (SPEC §2.2 item 3).
    let rates = v["curves"]["rates"].as_array().unwrap();
    let q = rates
        .iter()
        .find(|r| r["operator"] == "q-bk" && r["variant"] == "paper")
        .unwrap();
    assert_eq!(q["verdict"], "DoesNotConverge");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn human_output_prints_the_paper_column_and_caveat() {
    let (code, out, err) = bks(&["table1", "--n", "6", "--function", "exp(x)"]);
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("0.89441"), "{out}");
    assert!(out.contains("Caveat"), "{out}");
}
