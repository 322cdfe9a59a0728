//! Claims C1 (Table 1 as a procedure) and C7 (D_k → 0) from `bks-operators` (SPEC §2.3–2.4).
//!
//! # C1 — Table 1
//! The paper never states D̂(t), the grid, the Stancu shift, nor λ for n = 40, so Table 1 is
//! reproduced as a **procedure** on stated functions (SPEC §2.4), on [0, 1]:
//! * `exp`: f(x) = eˣ;
//! * `sin`: f(x) = sin(2πx);
//! * `case2`: the case-2 joint-1 disturbance 30·h(t; 6, 8) on the window t ∈ [5, 9] mapped to
//!   x = (t − 5)/4 (a pulse on [0.25, 0.75] with raised-cosine edges of width 0.025).
//!
//! Operators and parameters (all with classical cells, Stancu a = b = 0): BK; q-BK with q = 0.6;
//! α-BK with α = 0.5; λ-BK with λ = −0.3; BKS with the paper's λ = (−2, 4, 5.5, 4, −2) at n = 6
//! and λ = 0 at n = 40 (the paper gives no vector for n = 40; λ = 0 is the only parameter-free
//! choice and is stated as such). Error: max |L_n f − f| on the 1001-point uniform grid.
//! Rule: per (function, n), BKS must be strictly below the best of the other four
//! ([`DecisionRule::DETERMINISTIC`]).
//!
//! # C7 — the BKS correction D_k → 0
//! D_k(x) = BKS_n(e_k; x) − KS_n(e_k; x) (the correction the extended basis adds to the moments,
//! the paper's (16)–(17)), k = 1..4, with exact cell integrals, for bounded λ: the families
//! λ ≡ 0 and λ_j ≡ 1 (inside the positivity box for every n ≥ 3), n ∈ {5, 10, 20, 40, 80, 160,
//! 320}, sup over a 501-point grid. Rule: the sup must fall at least 10× from the first to the
//! last n (a 64-fold increase of n); the fitted rate p (D ~ n^−p) is reported.

use super::Part;
use crate::error::{Result, ValidationError};
use crate::report::svg::{Figure, LineChart, Series};
use crate::report::{NamedFigure, Section, Table};
use crate::verdict::{claim_text, ClaimResult, Comparison, DecisionRule};
use bks_operators::{convergence, Monomial, Operator, OperatorSpec};
use serde_json::json;
use std::f64::consts::PI;

fn oe(what: &str, e: impl std::fmt::Display) -> ValidationError {
    ValidationError::component(&format!("operators {what}"), e)
}

/// The case-2 joint-1 disturbance mapped to [0, 1] (module docs).
pub fn case2_pulse(x: f64) -> f64 {
    let t = 5.0 + 4.0 * x;
    let (t0, t1, w) = (6.0, 8.0, 0.1);
    let h = if t <= t0 || t >= t1 {
        0.0
    } else if t < t0 + w {
        0.5 * (1.0 - (PI * (t - t0) / w).cos())
    } else if t > t1 - w {
        0.5 * (1.0 - (PI * (t1 - t) / w).cos())
    } else {
        1.0
    };
    30.0 * h
}

type Func = (&'static str, fn(f64) -> f64);

const FUNCS: [Func; 3] = [("exp", f64::exp), ("sin", sin2pi), ("case2", case2_pulse)];

fn sin2pi(x: f64) -> f64 {
    (2.0 * PI * x).sin()
}

/// The five operators of Table 1 at degree n (module docs).
pub fn table1_specs(n: usize) -> Vec<(&'static str, String, OperatorSpec)> {
    let bks_lambdas = if n == 6 {
        vec![-2.0, 4.0, 5.5, 4.0, -2.0]
    } else {
        vec![0.0; n - 1]
    };
    let bks_label = if n == 6 {
        "lambda = (-2, 4, 5.5, 4, -2)".to_string()
    } else {
        "lambda = 0 (not stated in the paper)".to_string()
    };
    vec![
        ("BK", "a = b = 0".into(), OperatorSpec::Bk { n }),
        ("q-BK", "q = 0.6".into(), OperatorSpec::QBk { n, q: 0.6 }),
        (
            "alpha-BK",
            "alpha = 0.5".into(),
            OperatorSpec::AlphaBk {
                n,
                shape_alpha: 0.5,
                stancu_a: 0.0,
                stancu_b: 0.0,
            },
        ),
        (
            "lambda-BK",
            "lambda = -0.3".into(),
            OperatorSpec::LambdaBk {
                n,
                shape_lambda: -0.3,
                stancu_a: 0.0,
                stancu_b: 0.0,
            },
        ),
        (
            "BKS",
            bks_label,
            OperatorSpec::Bks {
                n,
                lambdas: bks_lambdas,
                stancu_a: 0.0,
                stancu_b: 0.0,
            },
        ),
    ]
}

const PAPER: [(&str, f64, f64); 5] = [
    ("BK", 0.89441, 0.31056),
    ("q-BK", 1.08117, 1.07137),
    ("alpha-BK", 0.80731, 0.30193),
    ("lambda-BK", 0.87743, 0.30175),
    ("BKS", 0.71316, 0.24901),
];

fn c1(part: &mut Part) -> Result<()> {
    let grid = convergence::uniform_grid(1001).map_err(|e| oe("grid", e))?;
    let mut table = Table::new(
        "Table 1 as a procedure: max |L_n f - f| on 1001 points (paper's numbers for its unstated D_hat beside)",
        &["operator", "parameters", "n", "exp", "sin", "case2", "paper"],
    );
    let mut comps = Vec::new();
    let mut ev = Vec::new();
    let mut rows_json = Vec::new();
    let mut fig_series: Vec<Series> = Vec::new();
    let mut failures: Vec<String> = Vec::new();
    for n in [6usize, 40] {
        let specs = table1_specs(n);
        // A failing evaluation (an operator-crate error) is reported in its cell and leaves that
        // operator out of the comparison; it is never replaced by a number.
        let mut errs: Vec<[std::result::Result<f64, String>; 3]> = Vec::new();
        for (name, params, spec) in specs.iter() {
            let op = Operator::new(spec.clone()).map_err(|e| oe(&format!("{name} n = {n}"), e))?;
            let mut row: [std::result::Result<f64, String>; 3] =
                [Err(String::new()), Err(String::new()), Err(String::new())];
            for (fi, (fname, f)) in FUNCS.iter().enumerate() {
                let r = op
                    .prepare_fn(*f)
                    .and_then(|p| {
                        let e = convergence::sup_error(&p, *f, &grid)?;
                        if n == 40 && *fname == "case2" {
                            let ys: Vec<f64> = grid
                                .iter()
                                .map(|&x| p.eval(x))
                                .collect::<std::result::Result<_, _>>()?;
                            fig_series.push(Series::new(
                                format!("{name} n = 40"),
                                grid.clone(),
                                ys,
                            ));
                        }
                        Ok(e)
                    })
                    .map_err(|e| e.to_string());
                rows_json.push(match &r {
                    Ok(v) => json!({"operator": name, "n": n, "function": fname, "params": params, "max_abs_error": v}),
                    Err(e) => json!({"operator": name, "n": n, "function": fname, "params": params, "error": e}),
                });
                if let Err(e) = &r {
                    failures.push(format!("{name} n={n} {fname}: {e}"));
                }
                row[fi] = r;
            }
            let paper = PAPER
                .iter()
                .find(|p| p.0 == *name)
                .map(|p| if n == 6 { p.1 } else { p.2 })
                .unwrap_or(f64::NAN);
            let cell = |r: &std::result::Result<f64, String>| match r {
                Ok(v) => format!("{v:.5}"),
                Err(_) => "error (see text)".to_string(),
            };
            table.row(vec![
                name.to_string(),
                params.clone(),
                n.to_string(),
                cell(&row[0]),
                cell(&row[1]),
                cell(&row[2]),
                format!("{paper:.5}"),
            ]);
            errs.push(row);
        }
        let bks = specs.len() - 1;
        for (fi, (fname, _)) in FUNCS.iter().enumerate() {
            let Ok(bks_err) = errs[bks][fi].clone() else {
                continue;
            };
            let others: Vec<(usize, f64)> = (0..bks)
                .filter_map(|i| errs[i][fi].clone().ok().map(|v| (i, v)))
                .collect();
            let Some(&(best_i, best)) = others.iter().min_by(|a, b| a.1.total_cmp(&b.1)) else {
                continue;
            };
            let c = Comparison::new(
                &[("function", fname), ("n", &n.to_string())],
                "max abs error, BKS vs best other operator",
                &[bks_err],
                &[best],
                DecisionRule::DETERMINISTIC,
            )?;
            ev.push(format!(
                "{fname} n={n}: BKS {bks_err:.4} vs best other {} {best:.4}",
                specs[best_i].0
            ));
            comps.push(c);
        }
    }
    if !failures.is_empty() {
        ev.push(format!(
            "left out after an operators error: {}",
            failures.join("; ")
        ));
    }
    part.claims.push(ClaimResult::from_comparisons(
        "C1",
        claim_text("C1"),
        "per (function, n): BKS max error strictly below the smallest of BK, q-BK, alpha-BK, lambda-BK (1e-9 relative)",
        format!("{}.", ev.join("; ")),
        comps,
    ));
    let exact: Vec<f64> = grid.iter().map(|&x| case2_pulse(x)).collect();
    let mut chart = LineChart::new(
        "case-2 pulse: operators at n = 40",
        "x (window time, normalised)",
        "f, L_40 f",
    )
    .with(Series::new("f", grid.clone(), exact));
    for s in fig_series {
        chart = chart.with(s.dashed());
    }
    let name = "fig01_table1_case2";
    part.figures.push(NamedFigure {
        name: name.into(),
        caption: "Table 1 procedure: the five operators at n = 40 on the case-2 disturbance pulse"
            .into(),
        svg: Figure::new(
            "Table 1 procedure: approximation of the case-2 pulse",
            vec![chart.size(900.0, 360.0)],
            1,
        )
        .render(name)?,
    });
    part.sections.push(Section {
        title: "Operators: Table 1 as a procedure (C1)".into(),
        paragraphs: vec![
            "The paper's D_hat(t), grid, Stancu shift and n = 40 shape vector are not stated, so the table is a procedure on stated functions (SPEC §2.4): exp(x), sin(2 pi x) and the case-2 disturbance pulse mapped to [0, 1]. The paper's numbers are printed beside for reference only; they are not comparable cell by cell.".into(),
        ],
        tables: vec![table],
        figures: vec![name.into()],
    });
    if !failures.is_empty() {
        if let Some(sec) = part.sections.last_mut() {
            sec.paragraphs.push(format!("Evaluation errors reported by bks-operators (those cells are left out of the comparison): {}.", failures.join("; ")));
        }
    }
    part.metrics.insert("c1_table1".into(), json!(rows_json));
    Ok(())
}

fn sup_correction(n: usize, lambdas: Vec<f64>, k: u32, grid: &[f64]) -> Result<f64> {
    let bks = Operator::new(OperatorSpec::Bks {
        n,
        lambdas,
        stancu_a: 0.0,
        stancu_b: 0.0,
    })
    .map_err(|e| oe(&format!("BKS n = {n}"), e))?;
    let ks = Operator::new(OperatorSpec::Ks {
        n,
        stancu_a: 0.0,
        stancu_b: 0.0,
    })
    .map_err(|e| oe(&format!("KS n = {n}"), e))?;
    let m = Monomial { k, shift: 0.0 };
    let pb = bks.prepare(&m).map_err(|e| oe("prepare", e))?;
    let pk = ks.prepare(&m).map_err(|e| oe("prepare", e))?;
    let mut sup: f64 = 0.0;
    for &x in grid {
        let d = pb.eval(x).map_err(|e| oe("eval", e))? - pk.eval(x).map_err(|e| oe("eval", e))?;
        sup = sup.max(d.abs());
    }
    Ok(sup)
}

fn c7(quick: bool, part: &mut Part) -> Result<()> {
    let ns: Vec<usize> = if quick {
        vec![5, 10, 20, 40, 80]
    } else {
        vec![5, 10, 20, 40, 80, 160, 320]
    };
    let grid = convergence::uniform_grid(501).map_err(|e| oe("grid", e))?;
    let families: [(&str, f64); 2] = [("lambda = 0", 0.0), ("lambda_j = 1", 1.0)];
    let rule = DecisionRule::new(0.9, 0.0)?;
    let mut comps = Vec::new();
    let mut ev = Vec::new();
    let mut table = Table::new(
        "sup_x |D_k(x)| = sup |BKS_n(e_k) - KS_n(e_k)|",
        &[
            &["family", "k"][..],
            &ns.iter()
                .map(|n| format!("n={n}"))
                .collect::<Vec<_>>()
                .iter()
                .map(String::as_str)
                .collect::<Vec<_>>()[..],
            &["rate p"],
        ]
        .concat(),
    );
    let mut panels = Vec::new();
    let mut js = Vec::new();
    for (fam, c) in families {
        let mut chart = LineChart::new(
            format!("log10 sup |D_k|, {fam}"),
            "log10 n",
            "log10 sup |D_k|",
        );
        for k in 1..=4u32 {
            let sups: Vec<f64> = ns
                .iter()
                .map(|&n| sup_correction(n, vec![c; n - 1], k, &grid))
                .collect::<Result<_>>()?;
            let rate = convergence::fitted_rate(&ns, &sups);
            let comp = Comparison::new(
                &[("family", fam), ("k", &k.to_string())],
                &format!("sup |D_k| at n = {} vs n = {}", ns[ns.len() - 1], ns[0]),
                &[sups[sups.len() - 1]],
                &[sups[0]],
                rule,
            )?;
            ev.push(format!(
                "{fam}, k={k}: {:.2e} -> {:.2e} (p = {rate:.2})",
                sups[0],
                sups[sups.len() - 1]
            ));
            comps.push(comp);
            let mut row = vec![fam.to_string(), k.to_string()];
            row.extend(sups.iter().map(|v| format!("{v:.3e}")));
            row.push(format!("{rate:.3}"));
            table.row(row);
            js.push(json!({"family": fam, "k": k, "n": ns, "sup_abs_d": sups, "rate": rate}));
            chart = chart.with(Series::new(
                format!("k = {k}"),
                ns.iter().map(|&n| (n as f64).log10()).collect(),
                sups.iter().map(|v| v.max(1e-300).log10()).collect(),
            ));
        }
        panels.push(chart.size(560.0, 320.0));
    }
    part.claims.push(ClaimResult::from_comparisons(
        "C7",
        claim_text("C7"),
        &format!("D_k = BKS_n(e_k) - KS_n(e_k), bounded lambda families; holds per (family, k) if sup |D_k| falls at least 10x from n = {} to n = {}", ns[0], ns[ns.len() - 1]),
        format!("{}.", ev.join("; ")),
        comps,
    ));
    let name = "fig_c7_moment_correction";
    part.figures.push(NamedFigure {
        name: name.into(),
        caption: "C7: the BKS moment correction D_k against n (log-log)".into(),
        svg: Figure::new("BKS moment correction D_k -> 0", panels, 2).render(name)?,
    });
    part.sections.push(Section {
        title: "Operators: the moment correction D_k (C7)".into(),
        paragraphs: vec!["D_k(x) = BKS_n(e_k; x) - KS_n(e_k; x) with exact cell integrals, on 501 points, Stancu a = b = 0.".into()],
        tables: vec![table],
        figures: vec![name.into()],
    });
    part.metrics
        .insert("c7_moment_correction".into(), json!(js));
    Ok(())
}

/// Runs C1 and C7.
pub fn run(quick: bool) -> Result<Part> {
    let mut part = Part::default();
    c1(&mut part)?;
    c7(quick, &mut part)?;
    part.components
        .insert("operators".into(), "available".into());
    Ok(part)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn case2_pulse_shape() {
        assert_eq!(case2_pulse(0.0), 0.0);
        assert_eq!(case2_pulse(0.5), 30.0);
        assert!((case2_pulse(0.25 + 0.0125) - 15.0).abs() < 1e-9);
        assert_eq!(case2_pulse(1.0), 0.0);
    }

    #[test]
    fn c1_and_c7_are_measured() {
        let p = run(true).unwrap();
        assert_eq!(p.claims.len(), 2);
        for c in &p.claims {
            assert_ne!(c.verdict_kind, "not_measured", "{}", c.id);
            assert!(!c.comparisons.is_empty());
        }
    }
}
