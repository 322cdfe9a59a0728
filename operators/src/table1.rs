//! Table 1 of the paper as a procedure, not as numbers (SPEC §2.4), and the error-vs-n curves
//! behind it (SPEC §2.3).
//!
//! The paper reports the max absolute error of an unstated "D̂(t)" for BK, q-BK (q = 0.6),
//! α-BK (α = 0.5), λ-BK (λ = −0.3) and BKS at n = 6 and 40, without the grid, the Stancu
//! shift, or BKS's λ at n = 40; no simple test function reproduces its BK row. [`run_table1`]
//! computes the same table for **stated** functions, parameters and grid, with rows
//!
//! | operator | variants |
//! |---|---|
//! | `bk` | — |
//! | `q-bk` | q = 0.6 (the paper's; does not converge, SPEC §2.2 item 3) and q_n = 1 − 1/n² |
//! | `alpha-bk` | α = 0.5 and α* (optimal) |
//! | `lambda-bk` | λ = −0.3 and λ* (optimal) |
//! | `bks` | the paper's λ (n = 6: (−2, 4, 5.5, 4, −2); n ≠ 6: [`BksPaperLike`]) and λ* |
//!
//! next to the paper's numbers ([`PAPER_TABLE1`], caveat [`CAVEAT`]). The optimal rows solve
//! the LP of [`crate::optimize`] on the same grid (parameters inside the positivity box).
//!
//! Defaults (all stated, all configurable in [`Table1Config`]): the functions of
//! [`default_functions`] — sin(10x), exp(x), sin(2πx), |x − 0.5| and the Case 2 disturbance of
//! SPEC §4 on joint 2, −50·h(t; 6, 8), over t ∈ [0, 10] s mapped to x = t/10
//! ([`case2_joint2`]); n ∈ {6, 40}; a uniform 2001-point grid on [0, 1]; classical
//! Kantorovich cells (Stancu shifts a = b = 0) for every cell operator.

use crate::convergence::{self, Verdict};
use crate::error::Interval;
use crate::functional::{Func, Monomial, Target};
use crate::operator::{Operator, OperatorSpec};
use crate::optimize::{
    self, AffineResidual, BksPaperLike, LambdaRange, Objective, OptimizeError, ShapeFamily,
    ShapeProblem, SolveOptions, SolveStatus,
};
use std::f64::consts::PI;
use std::fmt;
use std::sync::Arc;

/// The paper's Table 1: (operator CLI name, max error at n = 6, at n = 40).
pub const PAPER_TABLE1: [(&str, f64, f64); 5] = [
    ("bk", 0.89441, 0.31056),
    ("q-bk", 1.08117, 1.07137),
    ("alpha-bk", 0.80731, 0.30193),
    ("lambda-bk", 0.87743, 0.30175),
    ("bks", 0.71316, 0.24901),
];

/// The caveat printed with every reproduction (SPEC §2.4).
pub const CAVEAT: &str = "The paper never states the function D̂(t), the grid, the Stancu shift, \
nor BKS's λ for n = 40, and no simple test function reproduces its BK row (SPEC §2.4): its \
numbers are printed for reference only and are not comparable with these rows, which are the \
same procedure applied to stated functions, parameters and grid.";

/// The paper's Table 1 value for `operator` (CLI name) at `n` (only n = 6 and n = 40 exist).
pub fn paper_value(operator: &str, n: usize) -> Option<f64> {
    let row = PAPER_TABLE1.iter().find(|r| r.0 == operator)?;
    match n {
        6 => Some(row.1),
        40 => Some(row.2),
        _ => None,
    }
}

/// The raised-cosine unit pulse h(t; t0, t1) of SPEC §4 with edge width w lying inside
/// [t0, t1] (the controller crate's convention): ½(1 − cos(π(t − t0)/w)) on [t0, t0 + w],
/// 1 on [t0 + w, t1 − w], ½(1 − cos(π(t1 − t)/w)) on [t1 − w, t1], 0 outside.
pub fn raised_cosine_pulse(t: f64, t0: f64, t1: f64, w: f64) -> f64 {
    if t <= t0 || t >= t1 {
        0.0
    } else if t < t0 + w {
        0.5 * (1.0 - (PI * (t - t0) / w).cos())
    } else if t > t1 - w {
        0.5 * (1.0 - (PI * (t1 - t) / w).cos())
    } else {
        1.0
    }
}

/// The Case 2 disturbance of SPEC §4 on joint 2, −50·h(t; 6, 8) N·m with 0.1 s edges, over
/// t ∈ [0, 10] s mapped to x = t/10 ∈ [0, 1].
pub fn case2_joint2(x: f64) -> f64 {
    -50.0 * raised_cosine_pulse(10.0 * x, 6.0, 8.0, 0.1)
}

/// A named test function f: [0, 1] → ℝ (thread-safe, cheaply clonable).
#[derive(Clone)]
pub struct NamedFunction {
    name: String,
    f: Arc<dyn Fn(f64) -> f64 + Send + Sync>,
}

impl fmt::Debug for NamedFunction {
    fn fmt(&self, fm: &mut fmt::Formatter<'_>) -> fmt::Result {
        fm.debug_struct("NamedFunction")
            .field("name", &self.name)
            .finish_non_exhaustive()
    }
}

impl NamedFunction {
    /// A function with its display name (e.g. the expression it was parsed from).
    pub fn new(name: impl Into<String>, f: impl Fn(f64) -> f64 + Send + Sync + 'static) -> Self {
        Self {
            name: name.into(),
            f: Arc::new(f),
        }
    }
    /// The name.
    pub fn name(&self) -> &str {
        &self.name
    }
    /// f(x).
    pub fn eval(&self, x: f64) -> f64 {
        (self.f)(x)
    }
}

/// The default functions: `sin(10*x)`, `exp(x)`, `sin(2*pi*x)`, `abs(x-0.5)` and
/// `case2_joint2` ([`case2_joint2`]).
pub fn default_functions() -> Vec<NamedFunction> {
    vec![
        NamedFunction::new("sin(10*x)", |x: f64| (10.0 * x).sin()),
        NamedFunction::new("exp(x)", f64::exp),
        NamedFunction::new("sin(2*pi*x)", |x: f64| (2.0 * PI * x).sin()),
        NamedFunction::new("abs(x-0.5)", |x: f64| (x - 0.5).abs()),
        NamedFunction::new("case2_joint2", case2_joint2),
    ]
}

/// The convergent q schedule q_n = 1 − 1/n² (SPEC §2.2 item 3).
pub fn q_schedule(n: usize) -> f64 {
    1.0 - 1.0 / (n as f64 * n as f64)
}

/// Configuration of [`run_table1`] (and, through [`CurvesConfig`], of [`error_curves`]).
#[derive(Debug, Clone)]
pub struct Table1Config {
    /// Test functions (default [`default_functions`]).
    pub functions: Vec<NamedFunction>,
    /// Degrees (default 6 and 40; each ≥ 2).
    pub ns: Vec<usize>,
    /// Number of uniform grid points on [0, 1] (default 2001; ≥ 2).
    pub grid: usize,
    /// Add the optimal-shape rows (default true).
    pub optimize: bool,
    /// Stancu shift a of the α-BK, λ-BK and BKS cells (default 0).
    pub stancu_a: f64,
    /// Stancu shift b (default 0).
    pub stancu_b: f64,
    /// The paper's fixed q of q-BK (0.6).
    pub q: f64,
    /// The paper's α of α-BK (0.5).
    pub shape_alpha: f64,
    /// The paper's λ of λ-BK (−0.3).
    pub shape_lambda: f64,
    /// BKS λ at n ≠ 6 (default [`BksPaperLike::BoxFraction`]).
    pub bks_paper_like: BksPaperLike,
    /// Range of λ-BK's λ in the optimisation (default [`LambdaRange::Positivity`]).
    pub lambda_range: LambdaRange,
    /// Solver options (default: the LP, [`Objective::MaxAbs`]).
    pub solve: SolveOptions,
    /// Further operators (user operators of the open design, issue 18), one row per function
    /// and n each, after the built-in rows (default none).
    pub extra: Vec<ExtraOperator>,
}

/// An operator family n ↦ L_n added to [`run_table1`] (any [`Operator`], e.g. from
/// [`Operator::from_parts`]).
#[derive(Clone)]
pub struct ExtraOperator {
    /// Row operator name (e.g. `durrmeyer`).
    pub name: &'static str,
    /// Row label.
    pub label: String,
    /// The family.
    pub make: std::sync::Arc<dyn Fn(usize) -> crate::Result<Operator> + Send + Sync>,
}

impl std::fmt::Debug for ExtraOperator {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("ExtraOperator")
            .field("name", &self.name)
            .field("label", &self.label)
            .finish()
    }
}

impl Default for Table1Config {
    fn default() -> Self {
        Self {
            functions: default_functions(),
            ns: vec![6, 40],
            grid: 2001,
            optimize: true,
            stancu_a: 0.0,
            stancu_b: 0.0,
            q: 0.6,
            shape_alpha: 0.5,
            shape_lambda: -0.3,
            bks_paper_like: BksPaperLike::BoxFraction,
            lambda_range: LambdaRange::Positivity,
            solve: SolveOptions::default(),
            extra: Vec::new(),
        }
    }
}

/// A parameter value: a scalar (q, α, λ) or a list (BKS λ_j).
#[derive(Debug, Clone, PartialEq)]
pub enum ParamValue {
    /// One number.
    Scalar(f64),
    /// A vector.
    List(Vec<f64>),
}

/// One named parameter of a row (SPEC §1 names).
#[derive(Debug, Clone, PartialEq)]
pub struct Param {
    /// `q`, `shape_alpha`, `shape_lambda`, `lambdas`, `stancu_a`, `stancu_b`.
    pub name: &'static str,
    /// Its value.
    pub value: ParamValue,
}

/// Which parameter choice a row uses.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Variant {
    /// The paper's parameters (BK has none; BKS at n ≠ 6 uses [`BksPaperLike`]).
    Paper,
    /// q-BK with the convergent schedule q_n = 1 − 1/n².
    Convergent,
    /// The optimal shape from the LP (or QP) of [`crate::optimize`].
    Optimal,
    /// A user operator of [`Table1Config::extra`] (not compared as "the paper's parameters").
    User,
}

impl Variant {
    /// `paper`, `convergent`, `optimal`, `user`.
    pub fn name(&self) -> &'static str {
        match self {
            Variant::Paper => "paper",
            Variant::Convergent => "convergent",
            Variant::Optimal => "optimal",
            Variant::User => "user",
        }
    }
}

/// Solver report of an optimal row.
#[derive(Debug, Clone, PartialEq)]
pub struct SolverReport {
    /// Objective minimised.
    pub objective: Objective,
    /// Solver status.
    pub status: SolveStatus,
    /// Interior-point iterations.
    pub iterations: u32,
    /// The solver's objective value (t* for the LP).
    pub objective_value: f64,
}

/// One row of the reproduced Table 1.
#[derive(Debug, Clone, PartialEq)]
pub struct Table1Row {
    /// The function's name.
    pub function: String,
    /// Operator CLI name (`bk`, `q-bk`, `alpha-bk`, `lambda-bk`, `bks`).
    pub operator: &'static str,
    /// Parameter choice.
    pub variant: Variant,
    /// Human-readable label, e.g. `α-BK (α = 0.5)`.
    pub label: String,
    /// Degree.
    pub n: usize,
    /// Parameters (SPEC §1 names).
    pub params: Vec<Param>,
    /// max_g |L_n f(x_g) − f(x_g)| on the grid.
    pub max_abs_error: f64,
    /// The paper's Table 1 number for this operator and n (rows of every variant carry it,
    /// for side-by-side printing; see [`CAVEAT`]).
    pub paper_max_abs_error: Option<f64>,
    /// Present for [`Variant::Optimal`] rows.
    pub solver: Option<SolverReport>,
}

/// The reproduced table.
#[derive(Debug, Clone, PartialEq)]
pub struct Table1 {
    /// Grid points used (uniform on [0, 1]).
    pub grid: usize,
    /// Stancu shift a used for α-BK, λ-BK, BKS.
    pub stancu_a: f64,
    /// Stancu shift b.
    pub stancu_b: f64,
    /// The BKS choice at n ≠ 6.
    pub bks_paper_like: BksPaperLike,
    /// Rows, grouped by function then n, in the order of the module table.
    pub rows: Vec<Table1Row>,
}

impl Table1 {
    /// The rows of `function` at `n`.
    pub fn rows_for<'a>(
        &'a self,
        function: &'a str,
        n: usize,
    ) -> impl Iterator<Item = &'a Table1Row> + 'a {
        self.rows
            .iter()
            .filter(move |r| r.function == function && r.n == n)
    }

    /// The row with the smallest error among the paper-parameter rows of the five operators
    /// (the comparison of claim C1: BK, q-BK q = 0.6, α-BK 0.5, λ-BK −0.3, BKS), or among all
    /// rows when `include_all` (convergent q_n and optimal shapes too).
    pub fn smallest(&self, function: &str, n: usize, include_all: bool) -> Option<&Table1Row> {
        self.rows
            .iter()
            .filter(|r| r.function == function && r.n == n)
            .filter(|r| include_all || r.variant == Variant::Paper)
            .min_by(|a, b| a.max_abs_error.total_cmp(&b.max_abs_error))
    }
}

fn scalar(name: &'static str, v: f64) -> Param {
    Param {
        name,
        value: ParamValue::Scalar(v),
    }
}

fn shape_params(family: ShapeFamily, theta: &[f64], a: f64, b: f64) -> Vec<Param> {
    let mut p = vec![match family {
        ShapeFamily::Bks => Param {
            name: "lambdas",
            value: ParamValue::List(theta.to_vec()),
        },
        _ => scalar(family.param_name(), theta[0]),
    }];
    p.push(scalar("stancu_a", a));
    p.push(scalar("stancu_b", b));
    p
}

fn fmt_list(v: &[f64]) -> String {
    let s: Vec<String> = v.iter().map(|x| format!("{:.4}", x)).collect();
    format!("({})", s.join(", "))
}

fn shape_label(
    family: ShapeFamily,
    variant: Variant,
    theta: &[f64],
    choice: BksPaperLike,
    n: usize,
) -> String {
    let (name, sym) = match family {
        ShapeFamily::AlphaBk => ("α-BK", "α"),
        ShapeFamily::LambdaBk => ("λ-BK", "λ"),
        ShapeFamily::Bks => ("BKS", "λ"),
    };
    match (family, variant) {
        (ShapeFamily::Bks, Variant::Paper) if n == 6 => {
            "BKS (paper λ = (−2, 4, 5.5, 4, −2))".into()
        }
        (ShapeFamily::Bks, Variant::Paper) => format!(
            "BKS (paper-like λ: {})",
            match choice {
                BksPaperLike::BoxFraction => "box-fraction",
                BksPaperLike::Zero => "zero",
            }
        ),
        (ShapeFamily::Bks, _) if theta.len() <= 7 => {
            format!("BKS (optimal λ* = {})", fmt_list(theta))
        }
        (ShapeFamily::Bks, _) => "BKS (optimal λ*, see params)".into(),
        (_, Variant::Optimal) => format!("{name} (optimal {sym}* = {:.6})", theta[0]),
        _ => format!("{name} ({sym} = {})", theta[0]),
    }
}

/// Sub-cell width of the fallback composite 2-point Gauss–Legendre rule.
pub const NARROW_CELL: f64 = 1e-6;
/// Most sub-cells of the fallback rule per cell.
const FALLBACK_MAX_PIECES: usize = 100_000;

/// A [`NamedFunction`] as a [`Target`] with a fallback where the adaptive quadrature gives up:
/// its 1e-15 *relative* tolerance (of ∫|f| over the cell) is unattainable when f carries
/// absolute rounding noise and is small on the cell — e.g. sin(2πx) near x = 1 on the narrow
/// q-cells of q-BK with q = 0.6 (widths ∝ q^k) — and it reports [`crate::Error::Quadrature`].
/// The fallback is the composite 2-point Gauss rule on K = ⌈|I|/[`NARROW_CELL`]⌉ pieces of
/// half-width h ≤ 5·10⁻⁷: error ≤ h⁴ max|f⁗|/135 ≈ 5·10⁻²⁸ max|f⁗| per unit length.
/// Used by Table 1 (SPEC §2.4) and by the accuracy benchmarks.
pub struct Robust<'a>(pub &'a NamedFunction);

impl Target for Robust<'_> {
    fn value(&self, t: f64) -> crate::Result<f64> {
        Func(|x: f64| self.0.eval(x)).value(t)
    }
    fn cell_mean(&self, lo: f64, hi: f64) -> crate::Result<f64> {
        match Func(|x: f64| self.0.eval(x)).cell_mean(lo, hi) {
            Err(crate::Error::Quadrature { .. }) => {
                let k = ((hi - lo) / NARROW_CELL)
                    .ceil()
                    .clamp(1.0, FALLBACK_MAX_PIECES as f64) as usize;
                let w = (hi - lo) / k as f64;
                let d = 0.5 * w / 3f64.sqrt();
                let mut sum = 0.0;
                for i in 0..k {
                    let c = lo + (i as f64 + 0.5) * w;
                    sum += self.value(c - d)? + self.value(c + d)?;
                }
                Ok(sum / (2 * k) as f64)
            }
            other => other,
        }
    }
}

/// The uniform grid of `m` points, validated (m ≥ 2).
fn grid_of(m: usize) -> Result<Vec<f64>, OptimizeError> {
    Ok(convergence::uniform_grid(m)?)
}

fn sup_error(op: &Operator, f: &NamedFunction, grid: &[f64]) -> Result<f64, OptimizeError> {
    let p = op.prepare(&Robust(f))?;
    Ok(convergence::sup_error(&p, |x| f.eval(x), grid)?)
}

fn check_ns(ns: &[usize]) -> Result<(), OptimizeError> {
    if ns.is_empty() {
        return Err(crate::Error::WrongCount {
            name: "n",
            expected: 1,
            got: 0,
        }
        .into());
    }
    if let Some(&n) = ns.iter().find(|&&n| n < 2) {
        return Err(crate::Error::OutOfRange {
            name: "n",
            value: n as f64,
            allowed: Interval::at_least(2.0),
        }
        .into());
    }
    Ok(())
}

/// Computes the table of the module docs for every function of `cfg` and every n.
/// Errors: n < 2, grid < 2, invalid parameters (q ∉ (0,1], α ∉ [0,1], λ ∉ [−n,1], Stancu
/// shifts), a non-finite function value, a failed solve.
pub fn run_table1(cfg: &Table1Config) -> Result<Table1, OptimizeError> {
    check_ns(&cfg.ns)?;
    let grid = grid_of(cfg.grid)?;
    let (a, b) = (cfg.stancu_a, cfg.stancu_b);
    let mut rows = Vec::new();
    for f in &cfg.functions {
        let target = Robust(f);
        for &n in &cfg.ns {
            let mut push = |operator: &'static str,
                            variant: Variant,
                            label: String,
                            params: Vec<Param>,
                            err: f64,
                            solver: Option<SolverReport>| {
                rows.push(Table1Row {
                    function: f.name().to_string(),
                    operator,
                    variant,
                    label,
                    n,
                    params,
                    max_abs_error: err,
                    paper_max_abs_error: paper_value(operator, n),
                    solver,
                })
            };
            let bk = Operator::new(OperatorSpec::Bk { n })?;
            push(
                "bk",
                Variant::Paper,
                "BK".into(),
                vec![],
                sup_error(&bk, f, &grid)?,
                None,
            );
            let q = Operator::new(OperatorSpec::QBk { n, q: cfg.q })?;
            push(
                "q-bk",
                Variant::Paper,
                format!("q-BK (q = {})", cfg.q),
                vec![scalar("q", cfg.q)],
                sup_error(&q, f, &grid)?,
                None,
            );
            let qn = q_schedule(n);
            let q = Operator::new(OperatorSpec::QBk { n, q: qn })?;
            push(
                "q-bk",
                Variant::Convergent,
                format!("q-BK (q_n = 1 − 1/n² = {qn:.6})"),
                vec![scalar("q", qn)],
                sup_error(&q, f, &grid)?,
                None,
            );
            for family in [
                ShapeFamily::AlphaBk,
                ShapeFamily::LambdaBk,
                ShapeFamily::Bks,
            ] {
                let pb = ShapeProblem::new(family, n)?
                    .with_stancu(a, b)
                    .with_lambda_range(cfg.lambda_range);
                let model = AffineResidual::new(&pb, &target, &grid)?;
                let paper = match family {
                    ShapeFamily::AlphaBk => vec![cfg.shape_alpha],
                    ShapeFamily::LambdaBk => vec![cfg.shape_lambda],
                    ShapeFamily::Bks => pb.paper_params(cfg.bks_paper_like),
                };
                let (e, _) = optimize::errors_of(&pb.spec(&paper), &model)?;
                push(
                    family.name(),
                    Variant::Paper,
                    shape_label(family, Variant::Paper, &paper, cfg.bks_paper_like, n),
                    shape_params(family, &paper, a, b),
                    e,
                    None,
                );
                if cfg.optimize {
                    let opt = optimize::solve(&pb, &model, &cfg.solve)?;
                    push(
                        family.name(),
                        Variant::Optimal,
                        shape_label(family, Variant::Optimal, &opt.params, cfg.bks_paper_like, n),
                        shape_params(family, &opt.params, a, b),
                        opt.max_abs_error,
                        Some(SolverReport {
                            objective: opt.objective_kind,
                            status: opt.status,
                            iterations: opt.iterations,
                            objective_value: opt.objective,
                        }),
                    );
                }
            }
            for extra in &cfg.extra {
                let op = (extra.make)(n)?;
                push(
                    extra.name,
                    Variant::User,
                    extra.label.clone(),
                    vec![],
                    sup_error(&op, f, &grid)?,
                    None,
                );
            }
        }
    }
    Ok(Table1 {
        grid: cfg.grid,
        stancu_a: a,
        stancu_b: b,
        bks_paper_like: cfg.bks_paper_like,
        rows,
    })
}

/// Configuration of [`error_curves`].
#[derive(Debug, Clone)]
pub struct CurvesConfig {
    /// Functions, operator parameters, solver options (its `ns` and `grid` are not used).
    pub table: Table1Config,
    /// Smallest degree (default 2).
    pub n_min: usize,
    /// Largest degree (default 200).
    pub n_max: usize,
    /// Grid points of the sup-norm (default 1001).
    pub grid: usize,
    /// Degrees at which the Shisha–Mond estimate is evaluated (default: 2..10, then every 10th
    /// up to n_max; each costs an O(4001²·δ) modulus-of-continuity estimate).
    pub bound_ns: Vec<usize>,
    /// Degrees at which the optimal shapes are solved (default: 2..=20, 30, 40, 60, 80, 100,
    /// 150, 200 clipped to the range; empty: no optimal curves).
    pub optimal_ns: Vec<usize>,
}

impl Default for CurvesConfig {
    fn default() -> Self {
        Self {
            table: Table1Config::default(),
            n_min: 2,
            n_max: 200,
            grid: 1001,
            bound_ns: (2..10).chain((1..=20).map(|k| 10 * k)).collect(),
            optimal_ns: (2..=20).chain([30, 40, 60, 80, 100, 150, 200]).collect(),
        }
    }
}

/// One error-vs-n curve.
#[derive(Debug, Clone, PartialEq)]
pub struct Curve {
    /// Function name.
    pub function: String,
    /// Operator CLI name.
    pub operator: &'static str,
    /// Parameter choice.
    pub variant: Variant,
    /// Legend label.
    pub label: String,
    /// Degrees.
    pub ns: Vec<usize>,
    /// Sup-norm errors on the grid.
    pub errors: Vec<f64>,
    /// Shisha–Mond *estimate* 2ω̂(f; √(max_g μ2(x_g))) where evaluated (SPEC §2.3; the
    /// inequality holds for these positive operators with L(e0) = 1, but ω̂ is estimated on a
    /// 4001-point grid — a lower estimate of ω, so this is an estimate of the bound, not a
    /// guaranteed bound; see [`convergence`]'s module docs and
    /// [`convergence::shisha_mond_bound`]). The field (and the CLI's `shisha_mond_bound`
    /// CSV column) keeps its name for compatibility.
    pub shisha_mond: Vec<Option<f64>>,
    /// Fitted rate p (error ≈ C n^−p) over the second half of the sequence
    /// ([`convergence::fitted_rate`]).
    pub rate: f64,
    /// Verdict ([`convergence::study`]'s rule).
    pub verdict: Verdict,
}

/// The Shisha–Mond estimate of `op` for f over `grid`: the pointwise bound 2ω(f; √μ2(x)) is
/// nondecreasing in μ2, so its sup over the grid is 2ω(f; √max_g μ2(x_g)), ω estimated (from
/// below) by [`convergence::modulus_of_continuity`] on 4001 nodes — an estimate, not a
/// guaranteed bound (issue 16 item 8), with
/// μ2(x) = L(e2)(x) − 2x L(e1)(x) + x² L(e0)(x) from exact cell means ([`Monomial`]).
pub fn shisha_mond_sup(
    op: &Operator,
    f: &NamedFunction,
    grid: &[f64],
) -> Result<f64, OptimizeError> {
    let e: Vec<_> = (0..3)
        .map(|k| op.prepare(&Monomial { k, shift: 0.0 }))
        .collect::<Result<_, _>>()?;
    let mut mu: f64 = 0.0;
    for &x in grid {
        let m2 = e[2].eval(x)? - 2.0 * x * e[1].eval(x)? + x * x * e[0].eval(x)?;
        mu = mu.max(m2);
    }
    Ok(2.0 * convergence::modulus_of_continuity(|x| f.eval(x), mu.max(0.0).sqrt(), 4001)?)
}

fn verdict_of(errors: &[f64], rate: f64) -> Verdict {
    let halved = errors[errors.len() - 1] <= 0.5 * errors[0];
    if rate >= convergence::CONVERGES_RATE && halved {
        Verdict::Converges
    } else if rate < convergence::STALLS_RATE {
        Verdict::DoesNotConverge
    } else {
        Verdict::Inconclusive
    }
}

/// Error-vs-n curves for every function and operator of the table (paper parameters, q_n,
/// and — at `optimal_ns` — the optimal shapes), with fitted rates, verdicts and the
/// Shisha–Mond estimate.
pub fn error_curves(cfg: &CurvesConfig) -> Result<Vec<Curve>, OptimizeError> {
    let t = &cfg.table;
    if cfg.n_min < 2 || cfg.n_max < cfg.n_min + 1 {
        return Err(crate::Error::OutOfRange {
            name: "n_max",
            value: cfg.n_max as f64,
            allowed: Interval::at_least((cfg.n_min.max(2) + 1) as f64),
        }
        .into());
    }
    let grid = grid_of(cfg.grid)?;
    let ns: Vec<usize> = (cfg.n_min..=cfg.n_max).collect();
    let (a, b) = (t.stancu_a, t.stancu_b);
    let mut out = Vec::new();
    for f in &t.functions {
        type Make<'a> = Box<dyn Fn(usize) -> crate::Result<Operator> + 'a>;
        let fixed: Vec<(&'static str, Variant, String, Make)> = vec![
            (
                "bk",
                Variant::Paper,
                "BK".into(),
                Box::new(|n| Operator::new(OperatorSpec::Bk { n })),
            ),
            (
                "q-bk",
                Variant::Paper,
                format!("q-BK (q = {})", t.q),
                Box::new(|n| Operator::new(OperatorSpec::QBk { n, q: t.q })),
            ),
            (
                "q-bk",
                Variant::Convergent,
                "q-BK (q_n = 1 − 1/n²)".into(),
                Box::new(|n| {
                    Operator::new(OperatorSpec::QBk {
                        n,
                        q: q_schedule(n),
                    })
                }),
            ),
            (
                "alpha-bk",
                Variant::Paper,
                format!("α-BK (α = {})", t.shape_alpha),
                Box::new(|n| {
                    Operator::new(OperatorSpec::AlphaBk {
                        n,
                        shape_alpha: t.shape_alpha,
                        stancu_a: a,
                        stancu_b: b,
                    })
                }),
            ),
            (
                "lambda-bk",
                Variant::Paper,
                format!("λ-BK (λ = {})", t.shape_lambda),
                Box::new(|n| {
                    Operator::new(OperatorSpec::LambdaBk {
                        n,
                        shape_lambda: t.shape_lambda,
                        stancu_a: a,
                        stancu_b: b,
                    })
                }),
            ),
            (
                "bks",
                Variant::Paper,
                shape_label(ShapeFamily::Bks, Variant::Paper, &[], t.bks_paper_like, 0),
                Box::new(|n| {
                    Operator::new(OperatorSpec::Bks {
                        n,
                        lambdas: optimize::bks_paper_like(n, t.bks_paper_like),
                        stancu_a: a,
                        stancu_b: b,
                    })
                }),
            ),
        ];
        for (operator, variant, label, make) in fixed {
            // convergence::study's procedure, with the narrow-cell-safe target.
            let errors = ns
                .iter()
                .map(|&n| sup_error(&make(n)?, f, &grid))
                .collect::<Result<Vec<_>, _>>()?;
            let h = (ns.len() / 2).min(ns.len() - 2);
            let rate = convergence::fitted_rate(&ns[h..], &errors[h..]);
            let mut bound = vec![None; ns.len()];
            for &m in &cfg.bound_ns {
                if let Some(i) = ns.iter().position(|&k| k == m) {
                    bound[i] = Some(shisha_mond_sup(&make(m)?, f, &grid)?);
                }
            }
            out.push(Curve {
                function: f.name().to_string(),
                operator,
                variant,
                label,
                ns: ns.clone(),
                verdict: verdict_of(&errors, rate),
                errors,
                shisha_mond: bound,
                rate,
            });
        }
        let opt_ns: Vec<usize> = cfg
            .optimal_ns
            .iter()
            .copied()
            .filter(|n| (cfg.n_min..=cfg.n_max).contains(n))
            .collect();
        if opt_ns.len() >= 2 {
            let target = Robust(f);
            for family in [
                ShapeFamily::AlphaBk,
                ShapeFamily::LambdaBk,
                ShapeFamily::Bks,
            ] {
                let (mut errors, mut bound) = (Vec::new(), Vec::new());
                for &n in &opt_ns {
                    let pb = ShapeProblem::new(family, n)?
                        .with_stancu(a, b)
                        .with_lambda_range(t.lambda_range);
                    let opt = optimize::optimize_shape(&pb, &target, &grid, &t.solve)?;
                    errors.push(opt.max_abs_error);
                    bound.push(if cfg.bound_ns.contains(&n) {
                        Some(shisha_mond_sup(&Operator::new(opt.spec)?, f, &grid)?)
                    } else {
                        None
                    });
                }
                let h = (opt_ns.len() / 2).min(opt_ns.len() - 2);
                let rate = convergence::fitted_rate(&opt_ns[h..], &errors[h..]);
                out.push(Curve {
                    function: f.name().to_string(),
                    operator: family.name(),
                    variant: Variant::Optimal,
                    label: match family {
                        ShapeFamily::AlphaBk => "α-BK (optimal α*)".into(),
                        ShapeFamily::LambdaBk => "λ-BK (optimal λ*)".into(),
                        ShapeFamily::Bks => "BKS (optimal λ*)".into(),
                    },
                    verdict: verdict_of(&errors, rate),
                    ns: opt_ns.clone(),
                    errors,
                    shisha_mond: bound,
                    rate,
                });
            }
        }
    }
    Ok(out)
}
