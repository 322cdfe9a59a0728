//! Claims C1 (Table 1 as a procedure) and C7 (D_k → 0) from `bks-operators` (SPEC §2.3–2.4).
//!
//! # C1 — Table 1
//! The paper never states D̂(t), the grid, the Stancu shift, nor λ for n = 40, so Table 1 is
//! reproduced as a **procedure** (SPEC §2.4) by `bks_operators::table1::run_table1` with its
//! documented defaults: stated functions (sin 10x, eˣ, sin 2πx, |x − ½|, the case-2 joint-2
//! disturbance), n ∈ {6, 40}, a 2001-point grid, Stancu a = b = 0, the paper's parameters (BKS at
//! n = 40: the paper's vector transported by its relative position in the positivity box), and
//! every operator at its LP-optimal shape. Rule: per (shapes, function, n), BKS must be strictly
//! below the best of the other operators ([`DecisionRule::DETERMINISTIC`]).
//!
//! # C7 — the BKS correction D_k → 0
//! D_k(x) = BKS_n(e_k; x) − KS_n(e_k; x) (the correction the extended basis adds to the moments,
//! the paper's (16)–(17)), k = 1..4, with exact cell integrals, for bounded λ: the families
//! λ ≡ 0 and λ_j ≡ 1 (inside the positivity box for every n ≥ 3), n ∈ {5, 10, 20, 40, 80, 160,
//! 320} (up to 80 with `--quick`), sup over a 501-point grid. Rule: the sup at the last n is at
//! most half the first, and the rate p of D ~ n^−p fitted on the second half of the sequence
//! is ≥ 1/4 (`convergence::CONVERGES_RATE`).

use super::Part;
use crate::error::{Result, ValidationError};
use crate::report::svg::{Figure, LineChart, Series};
use crate::report::{NamedFigure, Section, Table};
use crate::verdict::{claim_text, ClaimResult, Comparison, DecisionRule};
use bks_operators::table1 as t1;
use bks_operators::{convergence, Monomial, Operator, OperatorSpec};
use serde_json::json;

fn oe(what: &str, e: impl std::fmt::Display) -> ValidationError {
    ValidationError::component(&format!("operators {what}"), e)
}

/// Runs the Table 1 procedure of `bks_operators::table1` and decides C1 from its rows.
fn c1(part: &mut Part) -> Result<()> {
    let cfg = t1::Table1Config::default();
    let table = t1::run_table1(&cfg).map_err(|e| oe("table1", e))?;
    let fnames: Vec<String> = cfg.functions.iter().map(|f| f.name().to_string()).collect();
    let ops = ["bk", "q-bk", "alpha-bk", "lambda-bk", "bks"];
    let err_of = |f: &str, n: usize, op: &str, v: t1::Variant| {
        table
            .rows_for(f, n)
            .find(|r| r.operator == op && r.variant == v)
            .map(|r| r.max_abs_error)
    };
    let mut tab = Table::new(
        format!(
            "Table 1 as a procedure: max |L_n f - f| on {} uniform points, Stancu a = b = 0; paper parameters, then optimal shapes (*)",
            table.grid
        ),
        &["function", "n", "BK", "q-BK q=0.6", "alpha-BK 0.5", "lambda-BK -0.3", "BKS paper", "alpha-BK*", "lambda-BK*", "BKS*", "paper BKS"],
    );
    let mut comps = Vec::new();
    let mut ev = Vec::new();
    let cell = |v: Option<f64>| v.map(|x| format!("{x:.5}")).unwrap_or_else(|| "—".into());
    for f in &fnames {
        for &n in &cfg.ns {
            use t1::Variant::{Convergent, Optimal, Paper};
            let paper_row: Vec<Option<f64>> =
                ops.iter().map(|op| err_of(f, n, op, Paper)).collect();
            tab.row(vec![
                f.clone(),
                n.to_string(),
                cell(paper_row[0]),
                cell(paper_row[1]),
                cell(paper_row[2]),
                cell(paper_row[3]),
                cell(paper_row[4]),
                cell(err_of(f, n, "alpha-bk", Optimal)),
                cell(err_of(f, n, "lambda-bk", Optimal)),
                cell(err_of(f, n, "bks", Optimal)),
                cell(t1::paper_value("bks", n)),
            ]);
            // Paper parameters: BKS vs the best of the other four.
            fn best_other(cands: Vec<(&'static str, Option<f64>)>) -> Option<(&'static str, f64)> {
                cands
                    .into_iter()
                    .filter_map(|(o, v)| v.map(|v| (o, v)))
                    .min_by(|a, b| a.1.total_cmp(&b.1))
            }
            let n_s = n.to_string();
            if let (Some(b), Some((bo, bv))) = (
                paper_row[4],
                best_other((0..4).map(|i| (ops[i], paper_row[i])).collect()),
            ) {
                comps.push(Comparison::new(
                    &[("shapes", "paper"), ("function", f), ("n", &n_s)],
                    "max abs error, BKS vs best other operator",
                    &[b],
                    &[bv],
                    DecisionRule::DETERMINISTIC,
                )?);
                ev.push(format!(
                    "{f} n={n} paper shapes: BKS {b:.4} vs {bo} {bv:.4}"
                ));
            }
            // Every operator at its best shape (LP optimum; BK has none, q-BK also with q_n).
            if let (Some(b), Some((bo, bv))) = (
                err_of(f, n, "bks", Optimal),
                best_other(vec![
                    ("bk", paper_row[0]),
                    ("q-bk", paper_row[1]),
                    ("q-bk q_n", err_of(f, n, "q-bk", Convergent)),
                    ("alpha-bk*", err_of(f, n, "alpha-bk", Optimal)),
                    ("lambda-bk*", err_of(f, n, "lambda-bk", Optimal)),
                ]),
            ) {
                comps.push(Comparison::new(
                    &[("shapes", "optimal"), ("function", f), ("n", &n_s)],
                    "max abs error, BKS* vs best other operator at its best shape",
                    &[b],
                    &[bv],
                    DecisionRule::DETERMINISTIC,
                )?);
                ev.push(format!(
                    "{f} n={n} optimal shapes: BKS* {b:.4} vs {bo} {bv:.4}"
                ));
            }
        }
    }
    part.claims.push(ClaimResult::from_comparisons(
        "C1",
        claim_text("C1"),
        "per (shapes, function, n): BKS max error strictly below the smallest of BK, q-BK, alpha-BK, lambda-BK (1e-9 relative); 'paper' = the paper's parameters (BKS at n = 40: the paper's vector transported by its box fraction), 'optimal' = every operator at its LP-optimal shape",
        format!("{}.", ev.join("; ")),
        comps,
    ));
    // Figure: the five operators (paper parameters) at n = 40 on the case-2 disturbance.
    let grid = convergence::uniform_grid(1001).map_err(|e| oe("grid", e))?;
    let fcase = t1::case2_joint2;
    let mut chart = LineChart::new(
        "case-2 joint-2 disturbance, operators at n = 40",
        "x = t / 10 s",
        "f, L_40 f",
    )
    .with(Series::new(
        "f",
        grid.clone(),
        grid.iter().map(|&x| fcase(x)).collect(),
    ));
    let case_name = fnames
        .iter()
        .find(|f| f.contains("case2"))
        .cloned()
        .unwrap_or_default();
    for row in table
        .rows_for(&case_name, 40)
        .filter(|r| r.variant == t1::Variant::Paper)
    {
        let spec = spec_of(row);
        if let Some(spec) = spec {
            let op = Operator::new(spec).map_err(|e| oe("figure operator", e))?;
            let p = op.prepare_fn(fcase).map_err(|e| oe("figure prepare", e))?;
            let ys: Vec<f64> = grid
                .iter()
                .map(|&x| p.eval(x))
                .collect::<std::result::Result<_, _>>()
                .map_err(|e| oe("eval", e))?;
            chart = chart.with(Series::new(row.label.clone(), grid.clone(), ys).dashed());
        }
    }
    let name = "fig01_table1_case2";
    part.figures.push(NamedFigure {
        name: name.into(),
        caption: "Table 1 procedure: the five operators (paper parameters) at n = 40 on the case-2 disturbance of joint 2".into(),
        svg: Figure::new("Table 1 procedure: approximation of the case-2 disturbance", vec![chart.size(900.0, 380.0)], 1).render(name)?,
    });
    part.sections.push(Section {
        title: "Operators: Table 1 as a procedure (C1)".into(),
        paragraphs: vec![format!(
            "Computed by bks_operators::table1 (functions: {}). {}",
            fnames.join(", "),
            t1::CAVEAT
        )],
        tables: vec![tab],
        figures: vec![name.into()],
    });
    let rows_json: Vec<serde_json::Value> = table
        .rows
        .iter()
        .map(|r| json!({"function": r.function, "operator": r.operator, "variant": r.variant.name(), "label": r.label, "n": r.n, "max_abs_error": r.max_abs_error, "paper": r.paper_max_abs_error}))
        .collect();
    part.metrics.insert("c1_table1".into(), json!(rows_json));
    Ok(())
}

/// The operator of a Table 1 row (paper-parameter rows only).
fn spec_of(row: &t1::Table1Row) -> Option<OperatorSpec> {
    let scalar = |name: &str| {
        row.params
            .iter()
            .find(|p| p.name == name)
            .and_then(|p| match &p.value {
                t1::ParamValue::Scalar(v) => Some(*v),
                t1::ParamValue::List(_) => None,
            })
    };
    let (a, b) = (
        scalar("stancu_a").unwrap_or(0.0),
        scalar("stancu_b").unwrap_or(0.0),
    );
    let n = row.n;
    Some(match row.operator {
        "bk" => OperatorSpec::Bk { n },
        "q-bk" => OperatorSpec::QBk { n, q: scalar("q")? },
        "alpha-bk" => OperatorSpec::AlphaBk {
            n,
            shape_alpha: scalar("shape_alpha")?,
            stancu_a: a,
            stancu_b: b,
        },
        "lambda-bk" => OperatorSpec::LambdaBk {
            n,
            shape_lambda: scalar("shape_lambda")?,
            stancu_a: a,
            stancu_b: b,
        },
        "bks" => OperatorSpec::Bks {
            n,
            lambdas: row
                .params
                .iter()
                .find(|p| p.name == "lambdas")
                .and_then(|p| match &p.value {
                    t1::ParamValue::List(v) => Some(v.clone()),
                    t1::ParamValue::Scalar(_) => None,
                })?,
            stancu_a: a,
            stancu_b: b,
        },
        _ => return None,
    })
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
    // "→ 0": halved over the sequence and a fitted rate p >= CONVERGES_RATE (= 1/4, half the
    // slowest rate of a convergent positive operator), as in bks_operators::convergence::study.
    let rule = DecisionRule::new(0.5, 0.0)?;
    let min_rate = convergence::CONVERGES_RATE;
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
            let h = (ns.len() / 2).min(ns.len() - 2);
            let rate = convergence::fitted_rate(&ns[h..], &sups[h..]);
            let comp = Comparison::new(
                &[("family", fam), ("k", &k.to_string())],
                &format!("sup |D_k| at n = {} vs n = {}", ns[ns.len() - 1], ns[0]),
                &[sups[sups.len() - 1]],
                &[sups[0]],
                rule,
            )?;
            let mut comp = comp;
            if rate < min_rate && comp.result.outcome == crate::verdict::Outcome::Better {
                comp.result.outcome = crate::verdict::Outcome::NoClearDifference;
            }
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
        &format!(
            "D_k = BKS_n(e_k) - KS_n(e_k), bounded lambda families; holds per (family, k) if sup |D_k| at n = {} is at most half its value at n = {} and the rate p of D ~ n^-p fitted on the second half of the sequence is >= {}",
            ns[ns.len() - 1],
            ns[0],
            min_rate
        ),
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
    fn c1_and_c7_are_measured() {
        let p = run(true).unwrap();
        assert_eq!(p.claims.len(), 2);
        for c in &p.claims {
            assert_ne!(c.verdict_kind, "not_measured", "{}", c.id);
            assert!(!c.comparisons.is_empty());
        }
    }
}
