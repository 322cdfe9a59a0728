//! Claims C1 (Table 1 as a procedure) and C7 (D_k → 0) from `bks-operators` (SPEC §2.3–2.4).
//!
//! # C1 — Table 1
//! The paper never states D̂(t), the grid, the Stancu shift, nor λ for n = 40, so Table 1 is
//! reproduced as a **procedure** (SPEC §2.4) by `bks_operators::table1::run_table1` with its
//! documented defaults: stated functions (sin 10x, eˣ, sin 2πx, |x − ½|, the case-2 joint-2
//! disturbance), n ∈ {6, 40}, a 2001-point grid, Stancu a = b = 0, the paper's parameters (BKS at
//! n = 40: the paper's vector transported by its relative position in the positivity box), and
//! every operator at its LP-optimal shape, fitted on that grid. Every row is **re-scored on a
//! held-out grid** of [`C1_HELD_OUT_GRID`] points. Rule: per (shapes, function, n), BKS must be
//! below the best competitor by more than [`C1_FLOOR_RTOL`] relative (the LP's tolerance); shapes ∈ {paper,
//! optimal, optimal vs contained (BKS* against BK, the corner of its own box, [`bks_bk_corner`])}.
//! The rows state their number of free shape parameters (BKS: n − 1; α-, λ-, q-BK: 1; BK: 0).
//! A comparison where both sides attain their max error at an endpoint with the same endpoint
//! error ([`floor_binds`]: every operator here reproduces the first/last cell mean at x = 0/1
//! whatever its shape) is **undecidable** and left out of the verdict, listed in the evidence.
//!
//! # C7 — the BKS correction D_k and the rate (16)
//! D_k(x) = BKS_n(e_k; x) − KS_n(e_k; x) (the correction the extended basis adds to the moments,
//! the paper's (16)–(17)), k = 1..4, with exact cell integrals, for bounded λ: the families
//! λ ≡ 0 and λ_j ≡ 1 (inside the positivity box for every n ≥ 3), sup over a 501-point grid.
//! Inside the box |D_k| ≤ k/(n+1) for every λ (printed next to each value), so plain "→ 0" holds
//! by construction; the test is the **rate (16) states**: O(n⁻²) for k ≥ 2, D_1 ≡ 0. The
//! exponent is fitted by least squares over the fixed tail [`C7_TAIL`] = {40, 80, 160, 320}
//! (contained in both the `--quick` and the full degree lists, so both decide identically) and
//! decided on its 95 % interval ([`c7_outcome`]).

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

/// Points of the held-out grid on which C1 scores every row (the shapes are fitted on the
/// 2001-point grid of `Table1Config`; 1999 and 2001 uniform points share only 0, ½ and 1).
pub const C1_HELD_OUT_GRID: usize = 1999;

/// Relative tolerance of C1's ties (the endpoint-floor test and the decision margin): the LP's
/// optimal shapes are solved to an absolute and relative duality gap of 1e-9
/// (`bks_operators::optimize::DEFAULT_TOLERANCE`); over the smallest error in the table (≈ 0.03)
/// the absolute 1e-9 is 3.3e-8 relative, ×3 for the re-scoring on the held-out grid: 1e-7.
/// Differences below it are solver noise, not a ranking.
pub const C1_FLOOR_RTOL: f64 = 1e-7;

/// One operator's error on a grid: the max over the grid and the larger endpoint error.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GridError {
    /// max_g |L_n f(x_g) − f(x_g)|.
    pub max_abs_error: f64,
    /// max(|L_n f(0) − f(0)|, |L_n f(1) − f(1)|).
    pub endpoint_error: f64,
}

/// The error of `spec` on `f` over `grid` (which must contain 0 and 1).
pub fn grid_error(spec: &OperatorSpec, f: &t1::NamedFunction, grid: &[f64]) -> Result<GridError> {
    let op = Operator::new(spec.clone()).map_err(|e| oe("held-out operator", e))?;
    let p = op
        .prepare(&t1::Robust(f))
        .map_err(|e| oe("held-out prepare", e))?;
    let err = |x: f64| -> Result<f64> {
        Ok((p.eval(x).map_err(|e| oe("held-out eval", e))? - f.eval(x)).abs())
    };
    let mut max = 0.0f64;
    for &x in grid {
        max = max.max(err(x)?);
    }
    Ok(GridError {
        max_abs_error: max,
        endpoint_error: err(0.0)?.max(err(1.0)?),
    })
}

/// True when a comparison cannot be decided by any shape: both operators attain their max error
/// at an endpoint, and the endpoint errors agree (every Kantorovich-type operator here reproduces
/// the first/last cell mean at x = 0/1 whatever its shape), within [`C1_FLOOR_RTOL`].
pub fn floor_binds(a: GridError, b: GridError) -> bool {
    let on = |g: GridError| g.max_abs_error <= g.endpoint_error * (1.0 + C1_FLOOR_RTOL);
    let same = (a.endpoint_error - b.endpoint_error).abs()
        <= C1_FLOOR_RTOL * a.endpoint_error.max(b.endpoint_error);
    on(a) && on(b) && same
}

/// BKS's λ at the corner of its positivity box where every correction coefficient c_j, c'_j of
/// the Bernstein-coefficient form (SPEC §1.6) vanishes, so BKS = KS (= BK at a = b = 0):
/// λ_i = C(n−1, i) in the lower half (i + 1 ≤ m = ⌊n/2⌋), C(n−1, i + 1) above.
pub fn bks_bk_corner(n: usize) -> Vec<f64> {
    let c = |n: usize, k: usize| -> f64 {
        (0..k).fold(1.0, |acc, i| acc * (n - i) as f64 / (i + 1) as f64)
    };
    let m = n / 2;
    (0..n - 1)
        .map(|i| if i < m { c(n - 1, i) } else { c(n - 1, i + 1) })
        .collect()
}

/// The coefficient map T of `spec` (G = T F, SPEC §2.2 item 6 and the α-/λ-BK forms) as dense
/// rows, degree-elevated to at least `degree` (c'_j = j/(d+1)·c_{j−1} + (1 − j/(d+1))·c_j).
fn coefficient_map(spec: OperatorSpec, degree: usize) -> Result<Vec<Vec<f64>>> {
    let op = Operator::with_policy(spec, bks_operators::ShapePolicy::AllowNonpositive)
        .map_err(|e| oe("containment", e))?;
    let t = op.coeff_map();
    let mut rows: Vec<Vec<f64>> = (0..t.rows())
        .map(|j| (0..t.cols()).map(|k| t.entry(j, k)).collect())
        .collect();
    while rows.len() < degree + 1 {
        let d = rows.len() - 1;
        let up = (0..=d + 1)
            .map(|j| {
                let w = j as f64 / (d + 1) as f64;
                (0..rows[0].len())
                    .map(|k| {
                        let lo = if j > 0 { rows[j - 1][k] } else { 0.0 };
                        let hi = if j <= d { rows[j][k] } else { 0.0 };
                        w * lo + (1.0 - w) * hi
                    })
                    .collect()
            })
            .collect();
        rows = up;
    }
    Ok(rows)
}

/// Whether another shape family lies inside BKS's (issue 20, C1 "the best operator it
/// contains"): the relative Frobenius distance min_λ ‖T_BKS(λ) − T_other‖_F / ‖T_other‖_F over
/// **all** λ ∈ ℝ^{n−1} (not only the box) between the coefficient maps of the two operators,
/// on the same Kantorovich–Stancu cells of `other`, both at the larger degree. Two operators on
/// the same cells are equal iff their maps are (F ↦ cell means is onto ℝ^{n+1} and the Bernstein
/// polynomials are a basis), and T_BKS is affine in λ, so this is an exact least-squares problem:
/// 0 up to rounding ⇔ contained. BK (α-BK at α = 1, λ-BK at λ = 0) gives 0 (the corner
/// [`bks_bk_corner`]); for n ≥ 3, α-BK with α ≠ 1 (its G_j mixes F_{j+1} where BKS's lower
/// half cannot) and λ-BK with λ ≠ 0 (degree n + 1) do not. At n = 2 α-BK **is** a BKS
/// (G₁ = αF₁ + (1−α)(F₀+F₂)/2 is BKS's middle row with λ₀ = α), which the test uses as a
/// control away from the BK corner.
///
/// # Errors
/// `other` is not an α-BK or λ-BK spec, or an operator cannot be built.
pub fn distance_to_bks_family(other: OperatorSpec) -> Result<f64> {
    let (n, a, b) = match other {
        OperatorSpec::AlphaBk {
            n,
            stancu_a,
            stancu_b,
            ..
        }
        | OperatorSpec::LambdaBk {
            n,
            stancu_a,
            stancu_b,
            ..
        } => (n, stancu_a, stancu_b),
        _ => {
            return Err(ValidationError::component(
                "operators containment",
                "only alpha-bk and lambda-bk specs are compared with BKS",
            ))
        }
    };
    let bks = |lambdas: Vec<f64>| OperatorSpec::Bks {
        n,
        lambdas,
        stancu_a: a,
        stancu_b: b,
    };
    let flat = |m: Vec<Vec<f64>>| m.into_iter().flatten().collect::<Vec<f64>>();
    let other_map = coefficient_map(other, n)?;
    let deg = other_map.len() - 1; // n, or n + 1 for λ-BK
    let t_other = flat(other_map);
    let t0 = flat(coefficient_map(bks(vec![0.0; n - 1]), deg)?);
    // v minus its projection on the orthonormal q (modified Gram–Schmidt, twice).
    let project_out = |v: &mut [f64], q: &[Vec<f64>]| {
        for _ in 0..2 {
            for u in q {
                let p: f64 = v.iter().zip(u).map(|(x, y)| x * y).sum();
                v.iter_mut().zip(u).for_each(|(x, y)| *x -= p * y);
            }
        }
    };
    let norm = |v: &[f64]| v.iter().map(|x| x * x).sum::<f64>().sqrt();
    // Columns vec(T(s_i e_i) − T(0)), orthonormalised. The step
    // s_i is the extent of the positivity box (as in `AffineResidual`): with s_i = 1 the
    // difference would be ≈ 1/C(n, j) (1e-11 at n = 40) and lose its digits to cancellation.
    let boxes = bks_operators::optimize::positivity_bounds(
        bks_operators::optimize::ShapeFamily::Bks,
        n,
        bks_operators::optimize::LambdaRange::Positivity,
    );
    let mut q: Vec<Vec<f64>> = Vec::new();
    for (i, bx) in boxes.iter().enumerate() {
        let mut e = vec![0.0; n - 1];
        e[i] = bx.lo.abs().max(bx.hi.abs()).max(1.0);
        let mut c: Vec<f64> = flat(coefficient_map(bks(e), deg)?)
            .iter()
            .zip(&t0)
            .map(|(x, y)| x - y)
            .collect();
        project_out(&mut c, &q);
        let len = norm(&c);
        if len > 0.0 {
            q.push(c.into_iter().map(|x| x / len).collect());
        }
    }
    let mut r: Vec<f64> = t_other.iter().zip(&t0).map(|(x, y)| x - y).collect();
    project_out(&mut r, &q);
    Ok(norm(&r) / norm(&t_other))
}

/// One C1 comparison set: shapes label, BKS's error, the competitors, the metric text.
type C1Set<'a> = (
    &'a str,
    Option<GridError>,
    Vec<(&'static str, Option<GridError>)>,
    &'a str,
);

/// Number of free shape parameters of a Table 1 operator at degree n.
fn free_params(op: &str, n: usize) -> usize {
    match op {
        "bk" => 0,
        "bks" => n - 1,
        _ => 1,
    }
}

/// Runs the Table 1 procedure of `bks_operators::table1` and decides C1 from its rows, scored on
/// the held-out grid.
fn c1(part: &mut Part) -> Result<()> {
    let cfg = t1::Table1Config::default();
    let table = t1::run_table1(&cfg).map_err(|e| oe("table1", e))?;
    let fnames: Vec<String> = cfg.functions.iter().map(|f| f.name().to_string()).collect();
    let held = convergence::uniform_grid(C1_HELD_OUT_GRID).map_err(|e| oe("grid", e))?;
    let ops = ["bk", "q-bk", "alpha-bk", "lambda-bk", "bks"];
    // Held-out errors of every row (re-evaluated from the row's parameters).
    let mut held_err = std::collections::HashMap::new();
    for row in &table.rows {
        let f = cfg
            .functions
            .iter()
            .find(|f| f.name() == row.function)
            .ok_or_else(|| oe("table1", "row of an unknown function"))?;
        let spec = spec_of(row).ok_or_else(|| oe("table1", "row without parameters"))?;
        held_err.insert(
            (
                row.function.clone(),
                row.n,
                row.operator,
                row.variant.name(),
            ),
            grid_error(&spec, f, &held)?,
        );
    }
    let err_of = |f: &str, n: usize, op: &'static str, v: t1::Variant| -> Option<GridError> {
        held_err.get(&(f.to_string(), n, op, v.name())).copied()
    };
    let fit_of = |f: &str, n: usize, op: &str, v: t1::Variant| {
        table
            .rows_for(f, n)
            .find(|r| r.operator == op && r.variant == v)
            .map(|r| r.max_abs_error)
    };
    let mut tab = Table::new(
        format!(
            "Table 1 as a procedure: max |L_n f - f| on a held-out grid of {C1_HELD_OUT_GRID} uniform points (optimal shapes (*) fitted on the {}-point grid; fitted-grid value of BKS* in brackets), Stancu a = b = 0; paper parameters, then optimal shapes. Free shape parameters: BK 0, q-BK 1, alpha-BK 1, lambda-BK 1, BKS n-1 (5 at n = 6, 39 at n = 40)",
            table.grid
        ),
        &["function", "n", "BK [0]", "q-BK q=0.6 [1]", "alpha-BK 0.5 [1]", "lambda-BK -0.3 [1]", "BKS paper [n-1]", "alpha-BK* [1]", "lambda-BK* [1]", "BKS* [n-1] (fit grid)", "endpoint floor", "paper BKS"],
    );
    let mut comps = Vec::new();
    let mut ev = Vec::new();
    let mut undecidable = Vec::new();
    let cell = |v: Option<GridError>| {
        v.map(|x| format!("{:.5}", x.max_abs_error))
            .unwrap_or_else(|| "—".into())
    };
    fn best_other(
        cands: Vec<(&'static str, Option<GridError>)>,
    ) -> Option<(&'static str, GridError)> {
        cands
            .into_iter()
            .filter_map(|(o, v)| v.map(|v| (o, v)))
            .min_by(|a, b| a.1.max_abs_error.total_cmp(&b.1.max_abs_error))
    }
    for f in &fnames {
        for &n in &cfg.ns {
            use t1::Variant::{Convergent, Optimal, Paper};
            let paper_row: Vec<Option<GridError>> =
                ops.iter().map(|op| err_of(f, n, op, Paper)).collect();
            let bks_opt = err_of(f, n, "bks", Optimal);
            let floor = paper_row[0].map(|g| g.endpoint_error);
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
                format!(
                    "{} ({})",
                    cell(bks_opt),
                    fit_of(f, n, "bks", Optimal).map_or("—".into(), |v| format!("{v:.5}"))
                ),
                floor.map_or("—".into(), |v| format!("{v:.5}")),
                t1::paper_value("bks", n).map_or("—".into(), |v| format!("{v:.5}")),
            ]);
            let n_s = n.to_string();
            let sets: [C1Set; 3] = [
                (
                    "paper",
                    paper_row[4],
                    (0..4).map(|i| (ops[i], paper_row[i])).collect(),
                    "max abs error on the held-out grid, BKS (paper parameters) vs best other operator",
                ),
                (
                    "optimal",
                    bks_opt,
                    vec![
                        ("bk", paper_row[0]),
                        ("q-bk", paper_row[1]),
                        ("q-bk q_n", err_of(f, n, "q-bk", Convergent)),
                        ("alpha-bk*", err_of(f, n, "alpha-bk", Optimal)),
                        ("lambda-bk*", err_of(f, n, "lambda-bk", Optimal)),
                    ],
                    "max abs error on the held-out grid, BKS* vs best other operator at its best shape",
                ),
                (
                    "optimal vs contained",
                    bks_opt,
                    vec![("bk (BKS box corner)", paper_row[0])],
                    "max abs error on the held-out grid, BKS* vs the best operator its box contains (BK, the corner where BKS = KS)",
                ),
            ];
            for (shapes, cand, others, metric) in sets {
                let (Some(b), Some((bo, bv))) = (cand, best_other(others)) else {
                    continue;
                };
                if floor_binds(b, bv) {
                    undecidable.push(format!(
                        "{shapes}/{f}/n={n} (both at the endpoint floor {:.4})",
                        b.endpoint_error
                    ));
                    continue;
                }
                comps.push(Comparison::new(
                    &[("shapes", shapes), ("function", f), ("n", &n_s)],
                    metric,
                    &[b.max_abs_error],
                    &[bv.max_abs_error],
                    DecisionRule::new(C1_FLOOR_RTOL, 0.0)?,
                )?);
                ev.push(format!(
                    "{f} n={n} {shapes}: BKS {:.4} vs {bo} {:.4}",
                    b.max_abs_error, bv.max_abs_error
                ));
            }
        }
    }
    let mut evidence = format!("{}.", ev.join("; "));
    if !undecidable.is_empty() {
        evidence.push_str(&format!(
            " Undecidable (no shape can move the endpoint floor; left out of the verdict): {}.",
            undecidable.join("; ")
        ));
    }
    part.claims.push(ClaimResult::from_comparisons(
        "C1",
        claim_text("C1"),
        &format!("per (shapes, function, n), on a held-out grid of {C1_HELD_OUT_GRID} points: BKS max error below the smallest of the competitors by more than 1e-7 relative (the LP's solver tolerance, C1_FLOOR_RTOL); 'paper' = the paper's parameters (BKS at n = 40: the paper's vector transported by its box fraction), 'optimal' = every operator at its LP-optimal shape fitted on the {}-point grid, 'optimal vs contained' = BKS* vs BK, the corner of its box; a cell where both sides attain their max at an endpoint with the same endpoint error (the cell-mean floor no shape changes) is undecidable and left out", table.grid),
        evidence,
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
    // Which competitors BKS's family contains (issue 20): BK only.
    let mut contained = Vec::new();
    let mut contained_json = serde_json::Map::new();
    for n in [6usize, 40] {
        for (name, spec) in [
            (
                "alpha-BK (alpha = 0.5)",
                OperatorSpec::AlphaBk {
                    n,
                    shape_alpha: 0.5,
                    stancu_a: 0.0,
                    stancu_b: 0.0,
                },
            ),
            (
                "lambda-BK (lambda = -0.3)",
                OperatorSpec::LambdaBk {
                    n,
                    shape_lambda: -0.3,
                    stancu_a: 0.0,
                    stancu_b: 0.0,
                },
            ),
        ] {
            let d = distance_to_bks_family(spec)?;
            contained.push(format!("{name}, n = {n}: {d:.3e}"));
            contained_json.insert(format!("{name}, n = {n}"), json!(d));
        }
    }
    part.metrics.insert(
        "c1_distance_to_bks_family".into(),
        serde_json::Value::Object(contained_json),
    );
    part.sections.push(Section {
        title: "Operators: Table 1 as a procedure (C1)".into(),
        paragraphs: vec![format!(
            "Computed by bks_operators::table1 (functions: {}); every row re-scored on the held-out grid. Free shape parameters are in brackets in the header: BKS* has n - 1 against 1 for alpha-BK*/lambda-BK*, and contains BK as a corner of its box. BK is the only competitor BKS's family contains: the relative distance min over all lambda in R^(n-1) of |T_BKS(lambda) - T| (Frobenius norm of the coefficient maps G = T F on the same cells; 0 iff the operator is a BKS) is {}, so 'BKS* vs the best operator it contains' is BKS* vs BK. Undecidable cells: {}. {}",
            fnames.join(", "),
            contained.join("; "),
            if undecidable.is_empty() { "none".to_string() } else { undecidable.join("; ") },
            t1::CAVEAT
        )],
        tables: vec![tab],
        figures: vec![name.into()],
    });
    let rows_json: Vec<serde_json::Value> = table
        .rows
        .iter()
        .map(|r| {
            let h = err_of(&r.function, r.n, r.operator, r.variant);
            json!({"function": r.function, "operator": r.operator, "variant": r.variant.name(), "label": r.label, "n": r.n, "free_shape_parameters": free_params(r.operator, r.n), "max_abs_error_fit_grid": r.max_abs_error, "max_abs_error_held_out": h.map(|g| g.max_abs_error), "endpoint_error": h.map(|g| g.endpoint_error), "paper": r.paper_max_abs_error})
        })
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

/// The degrees of C7: the fit uses only [`C7_TAIL`], which both runs contain, so `--quick` and
/// the full run decide identically (the full run adds small n for the table only).
fn c7_ns(quick: bool) -> Vec<usize> {
    if quick {
        vec![5, 40, 80, 160, 320]
    } else {
        vec![5, 10, 20, 40, 80, 160, 320]
    }
}

/// The tail of n over which the exponent of (16) is fitted.
pub const C7_TAIL: [usize; 4] = [40, 80, 160, 320];

/// The rate (16) states for k ≥ 2: sup |D_k| = O(n⁻²).
pub const C7_PAPER_RATE: f64 = 2.0;

/// Two-sided 97.5 % Student-t quantiles for 1..=8 degrees of freedom.
const T975: [f64; 8] = [12.706, 4.303, 3.182, 2.776, 2.571, 2.447, 2.365, 2.306];

/// Least-squares fit of ln e = c − p ln n over the points: (p, 95 % interval of p). Needs ≥ 3
/// points with e > 0; errors otherwise (named `what`).
pub fn fit_rate_ci(ns: &[usize], es: &[f64]) -> Result<(f64, f64, f64)> {
    let m = ns.len();
    if m < 3
        || m != es.len()
        || m - 2 > T975.len()
        || es.iter().any(|e| !(*e > 0.0 && e.is_finite()))
    {
        return Err(ValidationError::BadParameter {
            name: "C7 rate fit points".into(),
            value: m as f64,
            allowed: "3..=10 points with finite error > 0".into(),
        });
    }
    let xs: Vec<f64> = ns.iter().map(|&n| (n as f64).ln()).collect();
    let ys: Vec<f64> = es.iter().map(|e| e.ln()).collect();
    let mf = m as f64;
    let mx = xs.iter().sum::<f64>() / mf;
    let my = ys.iter().sum::<f64>() / mf;
    let sxx: f64 = xs.iter().map(|x| (x - mx).powi(2)).sum();
    let sxy: f64 = xs.iter().zip(&ys).map(|(x, y)| (x - mx) * (y - my)).sum();
    let slope = sxy / sxx;
    let rss: f64 = xs
        .iter()
        .zip(&ys)
        .map(|(x, y)| (y - my - slope * (x - mx)).powi(2))
        .sum();
    let se = (rss / (mf - 2.0) / sxx).sqrt();
    let half = T975[m - 3] * se;
    Ok((-slope, -slope - half, -slope + half))
}

/// (p − [`C7_PAPER_RATE`]) / [`C7_PAPER_RATE`]: a fitted exponent as a relative shortfall from
/// the rate (16) states; 0 when there is no fit (D_k at rounding level, the claim's side).
fn shortfall(p: f64) -> f64 {
    if p.is_finite() {
        (p - C7_PAPER_RATE) / C7_PAPER_RATE
    } else {
        0.0
    }
}

/// The decision of C7 for one (family, k) from the rate fit (module docs):
/// k = 1: (16) says D_1 ≡ 0, so better iff every sup is at rounding level (`zero_tol`), worse
/// otherwise; k ≥ 2: better iff the fit's interval reaches [`C7_PAPER_RATE`] (hi ≥ 2) and is
/// decisive (width ≤ 1), worse iff it lies below (hi < 2), no clear difference otherwise.
pub fn c7_outcome(k: u32, sups: &[f64], zero_tol: f64, ci: (f64, f64)) -> crate::verdict::Outcome {
    use crate::verdict::Outcome;
    if k == 1 {
        return if sups.iter().all(|s| *s <= zero_tol) {
            Outcome::Better
        } else {
            Outcome::Worse
        };
    }
    let (lo, hi) = ci;
    if hi < C7_PAPER_RATE {
        Outcome::Worse
    } else if hi - lo <= 1.0 {
        Outcome::Better
    } else {
        Outcome::NoClearDifference
    }
}

fn c7(quick: bool, part: &mut Part) -> Result<()> {
    let ns = c7_ns(quick);
    let grid = convergence::uniform_grid(501).map_err(|e| oe("grid", e))?;
    let families: [(&str, f64); 2] = [("lambda = 0", 0.0), ("lambda_j = 1", 1.0)];
    let mut comps = Vec::new();
    let mut ev = Vec::new();
    let mut table = Table::new(
        "sup_x |D_k(x)| = sup |BKS_n(e_k) - KS_n(e_k)|, with the trivial bound k/(n+1) that holds for every lambda in the positivity box in brackets; rate p of sup |D_k| ~ n^-p fitted over n in {40, 80, 160, 320} with its 95 % interval; (16) states p = 2 (D_1 = 0)",
        &[
            &["family", "k"][..],
            &ns.iter()
                .map(|n| format!("n={n}"))
                .collect::<Vec<_>>()
                .iter()
                .map(String::as_str)
                .collect::<Vec<_>>()[..],
            &["rate p [95 % CI]", "(16)"],
        ]
        .concat(),
    );
    let mut panels = Vec::new();
    let mut js = Vec::new();
    let tail_idx: Vec<usize> = C7_TAIL
        .iter()
        .map(|t| ns.iter().position(|n| n == t))
        .collect::<Option<_>>()
        .ok_or_else(|| oe("C7 degrees", "tail not in the degree list"))?;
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
            let tail: Vec<f64> = tail_idx.iter().map(|&i| sups[i]).collect();
            // D is a difference of two O(1) sums of n + 1 terms: rounding ≤ 8 (n + 1) eps.
            let zero_tol = 8.0 * (C7_TAIL[C7_TAIL.len() - 1] + 1) as f64 * f64::EPSILON;
            let fit = if tail.iter().all(|v| *v > zero_tol) {
                Some(fit_rate_ci(&C7_TAIL, &tail)?)
            } else {
                None
            };
            let (p, lo, hi) = fit.unwrap_or((f64::INFINITY, f64::INFINITY, f64::INFINITY));
            let outcome = c7_outcome(k, &tail, zero_tol, (lo, hi));
            let last = ns.len() - 1;
            let bound = k as f64 / (ns[last] + 1) as f64;
            comps.push(Comparison {
                factors: vec![("family".into(), fam.into()), ("k".into(), k.to_string())],
                metric: format!("rate (16): shortfall (p - {C7_PAPER_RATE})/{C7_PAPER_RATE} of the fitted exponent p of sup |D_k| over n in {C7_TAIL:?} from the rate (16) states, with its 95 % interval (k = 1: (16) says D_1 = 0, shown against {C7_PAPER_RATE} as well; p itself is in the C7 table; candidate = sup |D_k| at n = {}, baseline = k/(n+1))", ns[last]),
                result: crate::verdict::PairedComparison {
                    outcome,
                    n: C7_TAIL.len(),
                    candidate_median: sups[last],
                    baseline_median: bound,
                    // On the relative scale of every other comparison (positive: the claim's
                    // side), so forest plots and headlines read right: p = 2 is 0, p = 1 is −50 %.
                    median_improvement: shortfall(p),
                    improvement_low: shortfall(lo),
                    improvement_high: shortfall(hi),
                    candidate_ahead: usize::from(sups[last] < bound),
                },
                interval: None,
            });
            let rate_txt = match fit {
                Some((p, lo, hi)) => format!("{p:.3} [{lo:.3}, {hi:.3}]"),
                None => "- (at rounding level)".into(),
            };
            let verdict_txt = match outcome {
                crate::verdict::Outcome::Better => "consistent",
                crate::verdict::Outcome::Worse => "fails",
                crate::verdict::Outcome::NoClearDifference => "undecided",
            };
            ev.push(format!(
                "{fam}, k={k}: sup |D| {:.2e} at n={} (bound {:.2e}), p = {rate_txt}: (16) {verdict_txt}",
                sups[last], ns[last], bound
            ));
            let mut row = vec![fam.to_string(), k.to_string()];
            row.extend(
                sups.iter()
                    .zip(&ns)
                    .map(|(v, &n)| format!("{v:.3e} ({:.2e})", k as f64 / (n + 1) as f64)),
            );
            row.push(rate_txt);
            row.push(verdict_txt.into());
            table.row(row);
            js.push(json!({"family": fam, "k": k, "n": ns, "sup_abs_d": sups, "trivial_bound": ns.iter().map(|&n| k as f64 / (n + 1) as f64).collect::<Vec<_>>(), "rate": fit.map(|f| f.0), "rate_ci": fit.map(|f| [f.1, f.2])}));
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
            "the rate (16) states, per (family, k): k = 1 holds iff sup |D_1| is at rounding level; k >= 2 holds iff the 95 % interval of the exponent p of sup |D_k| ~ n^-p, least-squares over n in {C7_TAIL:?} (t quantile, df = 2), reaches p = 2 and is at most 1 wide, fails iff it lies below 2. Inside the positivity box |D_k| <= k/(n+1) for every lambda, so plain '-> 0' holds by construction and is not the test. Same n-tail in --quick and the full run."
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
        paragraphs: vec!["D_k(x) = BKS_n(e_k; x) - KS_n(e_k; x) with exact cell integrals, on 501 points, Stancu a = b = 0. The trivial bound k/(n+1) is printed next to each value: '-> 0' alone is implied by positivity, so the verdict tests the rate the paper states in (16).".into()],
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

    fn alpha(n: usize, shape_alpha: f64) -> OperatorSpec {
        OperatorSpec::AlphaBk {
            n,
            shape_alpha,
            stancu_a: 0.0,
            stancu_b: 0.0,
        }
    }

    #[test]
    fn bks_contains_bk_but_neither_alpha_bk_nor_lambda_bk() {
        // Controls: BK (α = 1, λ = 0) is inside the family (the corner), so the measure reads
        // rounding there — the test below would pass for a family that contained the others.
        for n in [6, 7, 12, 40] {
            let d_bk_a = distance_to_bks_family(alpha(n, 1.0)).unwrap();
            let d_bk_l = distance_to_bks_family(lam(n, 0.0)).unwrap();
            assert!(
                d_bk_a < 1e-13 && d_bk_l < 1e-13,
                "n = {n}: {d_bk_a:e} {d_bk_l:e}"
            );
            // …and so is the corner itself, checked independently of the least squares: at
            // λ = bks_bk_corner the BKS map equals BK's entry by entry.
            let corner = coefficient_map(
                OperatorSpec::Bks {
                    n,
                    lambdas: bks_bk_corner(n),
                    stancu_a: 0.0,
                    stancu_b: 0.0,
                },
                n,
            )
            .unwrap();
            let bk = coefficient_map(alpha(n, 1.0), n).unwrap();
            for (r, s) in corner.iter().zip(&bk) {
                for (x, y) in r.iter().zip(s) {
                    assert!((x - y).abs() < 1e-12, "n = {n}");
                }
            }
        }
        // A containment that is not the BK corner: at n = 2, α-BK = BKS with λ₀ = α.
        for a in [0.0, 0.3, 0.5] {
            let d = distance_to_bks_family(alpha(2, a)).unwrap();
            assert!(d < 1e-13, "alpha-BK n = 2, alpha = {a}: {d:e}");
        }
        // Not contained: every α ≠ 1 of [0, 1] and every λ ≠ 0 tried (the paper's 0.5 and
        // −0.3 among them), at even and odd n. The distances are O(1 − α) and O(|λ|/n), far
        // above the 1e-13 of the controls.
        for n in [3, 6, 7, 12, 40] {
            for a in [0.0, 0.25, 0.5, 0.9] {
                let d = distance_to_bks_family(alpha(n, a)).unwrap();
                assert!(d > 1e-4, "alpha-BK n = {n}, alpha = {a}: {d:e}");
            }
            for l in [-1.0, -0.3, 0.5, 1.0] {
                let d = distance_to_bks_family(lam(n, l)).unwrap();
                assert!(d > 1e-5, "lambda-BK n = {n}, lambda = {l}: {d:e}");
            }
        }
        assert!(distance_to_bks_family(OperatorSpec::bks_paper()).is_err());
    }

    fn lam(n: usize, shape_lambda: f64) -> OperatorSpec {
        OperatorSpec::LambdaBk {
            n,
            shape_lambda,
            stancu_a: 0.0,
            stancu_b: 0.0,
        }
    }

    #[test]
    fn c1_floor_detection_binds_for_exp_and_not_for_sin() {
        let grid = convergence::uniform_grid(C1_HELD_OUT_GRID).unwrap();
        // e^x is convex and increasing: every operator's largest error is at x = 1, where each
        // reproduces the last cell mean (n + 1)∫ e^x over [n/(n+1), 1] whatever its shape.
        let exp = t1::NamedFunction::new("exp", f64::exp);
        let a = grid_error(&OperatorSpec::Bk { n: 6 }, &exp, &grid).unwrap();
        let b = grid_error(&lam(6, -0.3), &exp, &grid).unwrap();
        let mean = 7.0 * (1f64.exp() - (6.0f64 / 7.0).exp());
        assert!(
            (a.endpoint_error - (1f64.exp() - mean)).abs() < 1e-12,
            "{a:?}"
        );
        assert!(floor_binds(a, b), "{a:?} {b:?}");
        // sin 10x oscillates: the interior error dominates, the floor does not bind.
        let sin = t1::NamedFunction::new("sin10", |x: f64| (10.0 * x).sin());
        let a = grid_error(&OperatorSpec::Bk { n: 6 }, &sin, &grid).unwrap();
        let b = grid_error(&lam(6, -0.3), &sin, &grid).unwrap();
        assert!(a.max_abs_error > 1.1 * a.endpoint_error, "{a:?}");
        assert!(!floor_binds(a, b));
        // Same max, different endpoint errors: not the shared floor.
        let c = GridError {
            max_abs_error: 1.0,
            endpoint_error: 1.0,
        };
        let d = GridError {
            max_abs_error: 0.5,
            endpoint_error: 0.5,
        };
        assert!(!floor_binds(c, d) && floor_binds(c, c));
    }

    #[test]
    fn bks_at_its_box_corner_is_bk() {
        let f = t1::NamedFunction::new("sin10", |x: f64| (10.0 * x).sin());
        for n in [5usize, 6, 7, 40] {
            let bk = Operator::new(OperatorSpec::Bk { n })
                .unwrap()
                .prepare(&t1::Robust(&f))
                .unwrap();
            let bks = Operator::new(OperatorSpec::Bks {
                n,
                lambdas: bks_bk_corner(n),
                stancu_a: 0.0,
                stancu_b: 0.0,
            })
            .unwrap()
            .prepare(&t1::Robust(&f))
            .unwrap();
            for i in 0..=50 {
                let x = i as f64 / 50.0;
                let (u, v) = (bk.eval(x).unwrap(), bks.eval(x).unwrap());
                assert!((u - v).abs() < 1e-12, "n={n} x={x}: {u} vs {v}");
            }
        }
    }

    #[test]
    fn c7_quick_and_full_agree() {
        let (mut q, mut f) = (Part::default(), Part::default());
        c7(true, &mut q).unwrap();
        c7(false, &mut f).unwrap();
        let outs = |p: &Part| -> Vec<_> {
            p.claims[0]
                .comparisons
                .iter()
                .map(|c| (c.label(), c.result.outcome))
                .collect()
        };
        assert_eq!(outs(&q), outs(&f));
        assert_eq!(q.claims[0].verdict, f.claims[0].verdict);
    }

    #[test]
    fn c7_rate_fit_recovers_a_known_exponent_and_its_interval() {
        // Exact power law: p = 2 with a zero-width interval.
        let ns = C7_TAIL;
        let e: Vec<f64> = ns.iter().map(|&n| 3.0 / (n as f64).powi(2)).collect();
        let (p, lo, hi) = fit_rate_ci(&ns, &e).unwrap();
        assert!((p - 2.0).abs() < 1e-12 && (hi - lo) < 1e-9, "{p} {lo} {hi}");
        assert_eq!(
            c7_outcome(2, &e, 1e-13, (lo, hi)),
            crate::verdict::Outcome::Better
        );
        // p = 1 (the trivial bound's rate): fails (16).
        let e1: Vec<f64> = ns.iter().map(|&n| 1.0 / (n as f64 + 1.0)).collect();
        let (p, lo, hi) = fit_rate_ci(&ns, &e1).unwrap();
        assert!((p - 1.0).abs() < 0.02 && hi < 2.0, "{p} {lo} {hi}");
        assert_eq!(
            c7_outcome(2, &e1, 1e-13, (lo, hi)),
            crate::verdict::Outcome::Worse
        );
        // A noisy sequence (alternating ±40 %) around n^-2: interval wide, undecided.
        let e2: Vec<f64> = ns
            .iter()
            .enumerate()
            .map(|(i, &n)| (1.0 + if i % 2 == 0 { 0.4 } else { -0.4 }) / (n as f64).powi(2))
            .collect();
        let (_, lo, hi) = fit_rate_ci(&ns, &e2).unwrap();
        assert!(hi - lo > 1.0, "{lo} {hi}");
        // k = 1: zero at rounding level holds, anything larger fails.
        assert_eq!(
            c7_outcome(1, &[1e-16; 4], 1e-13, (0.0, 0.0)),
            crate::verdict::Outcome::Better
        );
        assert_eq!(
            c7_outcome(1, &[1e-3; 4], 1e-13, (0.0, 0.0)),
            crate::verdict::Outcome::Worse
        );
        assert!(fit_rate_ci(&ns[..2], &e[..2]).is_err());
        assert!(fit_rate_ci(&ns, &[0.0, 1.0, 1.0, 1.0]).is_err());
    }
}
