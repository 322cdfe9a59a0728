//! The convex programs of SPEC §2.4, solved with clarabel (interior point):
//!
//! * [`Objective::MaxAbs`] — the LP  min_{u,t} t  s.t.  −t ≤ a_g + Σ_i c_{g,i} u_i ≤ t (every
//!   grid point g), lo_i/s_i ≤ u_i ≤ hi_i/s_i;
//! * [`Objective::LeastSquares`] — the QP  min_u (1/M) Σ_g (a_g + Σ_i c_{g,i} u_i)²  in the box.
//!
//! Here a, c, s are those of [`AffineResidual`] (θ_i = s_i u_i). Clarabel's form is
//! min ½zᵀPz + qᵀz s.t. Az + s = b, s ∈ K with K = the nonnegative cone
//! (`SupportedConeT::NonnegativeConeT`) for every row. The LP is solved by constraint exchange
//! (a subset of grid rows, grown by the worst violators until the whole grid is satisfied;
//! see `exchange_lp`), which is exact to the solver tolerance and keeps each LP small. The returned parameters are projected
//! into the box (an interior-point iterate may overshoot a bound by ≈ tolerance·s_i) and the
//! reported errors are recomputed with the real operator [`crate::Operator::new`] (positive
//! policy), not taken from the model.

use super::{AffineResidual, OptimizeError, ShapeProblem};
use crate::error::Interval;
use crate::functional::Target;
use crate::operator::{Operator, OperatorSpec};
use clarabel::algebra::CscMatrix;
use clarabel::solver::{
    DefaultSettingsBuilder, DefaultSolver, IPSolver, SolverStatus, SupportedConeT,
};

/// What "best shape" means.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Objective {
    /// Minimise the maximum absolute error on the grid (a linear program; SPEC §2.4).
    #[default]
    MaxAbs,
    /// Minimise the mean squared error on the grid (a quadratic program).
    LeastSquares,
}

impl Objective {
    /// `max-abs` or `least-squares`.
    pub fn name(&self) -> &'static str {
        match self {
            Objective::MaxAbs => "max-abs",
            Objective::LeastSquares => "least-squares",
        }
    }
}

/// Default relative/absolute tolerance on the duality gap and feasibility
/// (clarabel's `tol_gap_abs`, `tol_gap_rel`, `tol_feas`).
pub const DEFAULT_TOLERANCE: f64 = 1e-9;
/// Default iteration limit (clarabel's default).
pub const DEFAULT_MAX_ITER: u32 = 200;

/// Solver options.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SolveOptions {
    /// The objective.
    pub objective: Objective,
    /// Gap and feasibility tolerance (see [`DEFAULT_TOLERANCE`]).
    pub tolerance: f64,
    /// Iteration limit.
    pub max_iter: u32,
}

impl Default for SolveOptions {
    fn default() -> Self {
        Self {
            objective: Objective::MaxAbs,
            tolerance: DEFAULT_TOLERANCE,
            max_iter: DEFAULT_MAX_ITER,
        }
    }
}

impl SolveOptions {
    /// Default options with the given objective.
    pub fn with_objective(objective: Objective) -> Self {
        Self {
            objective,
            ..Self::default()
        }
    }
}

/// Solver outcome accepted as a solution.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SolveStatus {
    /// Clarabel's `Solved`: all tolerances met.
    Solved,
    /// Clarabel's `AlmostSolved`: the reduced tolerances (≈ 5·10⁻⁵) met.
    AlmostSolved,
}

impl SolveStatus {
    /// `solved` or `almost-solved`.
    pub fn name(&self) -> &'static str {
        match self {
            SolveStatus::Solved => "solved",
            SolveStatus::AlmostSolved => "almost-solved",
        }
    }
}

/// The best shape found.
#[derive(Debug, Clone, PartialEq)]
pub struct Optimum {
    /// θ*, inside the box.
    pub params: Vec<f64>,
    /// The operator at θ*.
    pub spec: OperatorSpec,
    /// max_g |L_θ* f(x_g) − f(x_g)|, recomputed with the operator.
    pub max_abs_error: f64,
    /// √((1/M) Σ_g (L_θ* f(x_g) − f(x_g))²), recomputed with the operator.
    pub rms_error: f64,
    /// The solver's objective: t* (LP) or the mean squared error (QP).
    pub objective: f64,
    /// Which objective was minimised.
    pub objective_kind: Objective,
    /// Solver status.
    pub status: SolveStatus,
    /// Interior-point iterations.
    pub iterations: u32,
    /// Largest overshoot of a bound by the raw iterate, in units of the scaled parameter u
    /// (0 when the iterate was already inside the box).
    pub projection: f64,
}

/// Builds the residual model of `problem` for `f` on `grid` and solves it
/// ([`AffineResidual::new`] then [`solve`]).
pub fn optimize_shape<T: Target + ?Sized>(
    problem: &ShapeProblem,
    f: &T,
    grid: &[f64],
    options: &SolveOptions,
) -> Result<Optimum, OptimizeError> {
    let model = AffineResidual::new(problem, f, grid)?;
    solve(problem, &model, options)
}

struct Csc {
    colptr: Vec<usize>,
    rowval: Vec<usize>,
    nzval: Vec<f64>,
}

impl Csc {
    fn new() -> Self {
        Self {
            colptr: vec![0],
            rowval: Vec::new(),
            nzval: Vec::new(),
        }
    }
    fn push(&mut self, row: usize, v: f64) {
        self.rowval.push(row);
        self.nzval.push(v);
    }
    fn end_column(&mut self) {
        self.colptr.push(self.rowval.len());
    }
    fn build(self, m: usize, n: usize) -> CscMatrix<f64> {
        CscMatrix::new(m, n, self.colptr, self.rowval, self.nzval)
    }
}

/// Solves the program of `options.objective` for a model built from `problem` (same grid,
/// same f). Errors: [`OptimizeError::Infeasible`] (empty box), [`OptimizeError::SolverFailed`]
/// (iteration limit, numerical trouble), [`OptimizeError::Setup`], or an operator error when
/// the answer is re-evaluated.
pub fn solve(
    problem: &ShapeProblem,
    model: &AffineResidual,
    options: &SolveOptions,
) -> Result<Optimum, OptimizeError> {
    let p = problem.dim();
    let cols = model.columns();
    let bounds = problem.bounds();
    if cols.len() != p {
        return Err(crate::Error::WrongCount {
            name: "model columns",
            expected: p,
            got: cols.len(),
        }
        .into());
    }
    let (params, objective, status, iterations, projection) = solve_model(model, bounds, options)?;
    let spec = problem.spec(&params);
    let (max_abs_error, rms_error) = errors_of(&spec, model)?;
    Ok(Optimum {
        params,
        spec,
        max_abs_error,
        rms_error,
        objective,
        objective_kind: options.objective,
        status,
        iterations,
        projection,
    })
}

/// θ*, objective, status, iterations and bound overshoot of the program of `options` for
/// `model` in the box `bounds` (shared by [`solve`] and [`optimize_affine`]).
fn solve_model(
    model: &AffineResidual,
    bounds: &[Interval],
    options: &SolveOptions,
) -> Result<(Vec<f64>, f64, SolveStatus, u32, f64), OptimizeError> {
    let p = bounds.len();
    let m = model.grid().len();
    let cols = model.columns();
    let a = model.base();
    let s = model.scale();
    let upper: Vec<f64> = bounds.iter().zip(s).map(|(b, s)| b.hi / s).collect();
    let lower: Vec<f64> = bounds.iter().zip(s).map(|(b, s)| b.lo / s).collect();

    let (x, obj_val, status, iterations) = match options.objective {
        Objective::MaxAbs => exchange_lp(model, &lower, &upper, options)?,
        Objective::LeastSquares => {
            let w = 2.0 / m as f64;
            let mut pc = Csc::new();
            for k in 0..p {
                for i in 0..=k {
                    let v: f64 = cols[i].iter().zip(&cols[k]).map(|(x, y)| x * y).sum();
                    pc.push(i, w * v);
                }
                pc.end_column();
            }
            let q: Vec<f64> = cols
                .iter()
                .map(|c| w * c.iter().zip(a).map(|(x, y)| x * y).sum::<f64>())
                .collect();
            let (at, b) = box_rows(p, p, &lower, &upper);
            run(&pc.build(p, p), &q, &at, &b, options)?
        }
    };
    let mut projection: f64 = 0.0;
    let params: Vec<f64> = (0..p)
        .map(|i| {
            let u = x[i];
            let uc = u.clamp(lower[i], upper[i]);
            projection = projection.max((u - uc).abs());
            (uc * s[i]).clamp(bounds[i].lo, bounds[i].hi)
        })
        .collect();
    let objective = match options.objective {
        Objective::MaxAbs => x[p],
        Objective::LeastSquares => obj_val + a.iter().map(|v| v * v).sum::<f64>() / m as f64,
    };
    Ok((params, objective, status, iterations, projection))
}

/// The best shape of a user operator family (issue 18 item 2).
#[derive(Debug, Clone, PartialEq)]
pub struct AffineOptimum {
    /// θ* inside the box.
    pub params: Vec<f64>,
    /// max_g |L_θ* f(x_g) − f(x_g)|, recomputed with `make(θ*)`.
    pub max_abs_error: f64,
    /// RMS error on the grid, recomputed.
    pub rms_error: f64,
    /// The solver's objective.
    pub objective: f64,
    /// Solver status.
    pub status: SolveStatus,
    /// Interior-point iterations.
    pub iterations: u32,
}

/// Optimal shapes θ ∈ `bounds` of any operator family `make(θ)` affine in θ (the clarabel
/// LP/QP of SPEC §2.4 on the model of [`AffineResidual::from_family`]), errors recomputed
/// with the operator at θ*. Errors: as [`AffineResidual::from_family`] (not affine,
/// θ-dependent functional, grid) and as [`solve`].
pub fn optimize_affine<T: Target + ?Sized>(
    make: &dyn Fn(&[f64]) -> crate::Result<Operator>,
    bounds: &[Interval],
    f: &T,
    grid: &[f64],
    options: &SolveOptions,
) -> Result<AffineOptimum, OptimizeError> {
    if let Some((i, b)) = bounds
        .iter()
        .enumerate()
        .find(|(_, b)| !(b.lo.is_finite() && b.hi.is_finite() && b.lo <= b.hi))
    {
        return Err(OptimizeError::BoundsOutsideBox {
            index: i,
            lo: b.lo,
            hi: b.hi,
            box_lo: f64::MIN,
            box_hi: f64::MAX,
        });
    }
    let model = AffineResidual::from_family(make, bounds, f, grid)?;
    let (params, objective, status, iterations, _) = solve_model(&model, bounds, options)?;
    let prep = make(&params)?.prepare_values(model.functional_values())?;
    let (mut mx, mut ss) = (0.0_f64, 0.0);
    for (&x, &fx) in model.grid().iter().zip(model.target_values()) {
        let e = prep.eval(x)? - fx;
        mx = mx.max(e.abs());
        ss += e * e;
    }
    Ok(AffineOptimum {
        params,
        max_abs_error: mx,
        rms_error: (ss / model.grid().len() as f64).sqrt(),
        objective,
        status,
        iterations,
    })
}

/// (max, rms) of L f − f on the model's grid for the positive operator `spec`, with the
/// model's functional values (so the same F is used for every θ).
pub fn errors_of(spec: &OperatorSpec, model: &AffineResidual) -> Result<(f64, f64), OptimizeError> {
    let op = Operator::new(spec.clone())?;
    let prep = op.prepare_values(model.functional_values())?;
    let (mut mx, mut ss) = (0.0_f64, 0.0);
    for (&x, &fx) in model.grid().iter().zip(model.target_values()) {
        let e = prep.eval(x)? - fx;
        mx = mx.max(e.abs());
        ss += e * e;
    }
    Ok((mx, (ss / model.grid().len() as f64).sqrt()))
}

/// The 2p box rows u_i ≤ upper_i, −u_i ≤ −lower_i on the first p of `ncols` variables.
fn box_rows(p: usize, ncols: usize, lower: &[f64], upper: &[f64]) -> (CscMatrix<f64>, Vec<f64>) {
    let mut at = Csc::new();
    for i in 0..ncols {
        if i < p {
            at.push(i, 1.0);
            at.push(p + i, -1.0);
        }
        at.end_column();
    }
    let mut b = upper.to_vec();
    b.extend(lower.iter().map(|v| -v));
    (at.build(2 * p, ncols), b)
}

/// One clarabel solve with every row in the nonnegative cone; returns (x, objective, status,
/// iterations) or the typed failure.
fn run(
    pm: &CscMatrix<f64>,
    q: &[f64],
    am: &CscMatrix<f64>,
    b: &[f64],
    options: &SolveOptions,
) -> Result<(Vec<f64>, f64, SolveStatus, u32), OptimizeError> {
    let cones = [SupportedConeT::NonnegativeConeT(b.len())];
    let settings = DefaultSettingsBuilder::default()
        .verbose(false)
        .max_iter(options.max_iter)
        .tol_gap_abs(options.tolerance)
        .tol_gap_rel(options.tolerance)
        .tol_feas(options.tolerance)
        .build()
        .map_err(|e| OptimizeError::Setup(e.to_string()))?;
    let mut solver = DefaultSolver::new(pm, q, am, b, &cones, settings)
        .map_err(|e| OptimizeError::Setup(e.to_string()))?;
    solver.solve();
    let sol = &solver.solution;
    let status = match sol.status {
        SolverStatus::Solved => SolveStatus::Solved,
        SolverStatus::AlmostSolved => SolveStatus::AlmostSolved,
        SolverStatus::PrimalInfeasible | SolverStatus::AlmostPrimalInfeasible => {
            return Err(OptimizeError::Infeasible {
                status: sol.status.to_string(),
            })
        }
        other => {
            return Err(OptimizeError::SolverFailed {
                status: other.to_string(),
                iterations: sol.iterations,
            })
        }
    };
    Ok((sol.x.clone(), sol.obj_val, status, sol.iterations))
}

/// Initial number of grid rows of the exchange LP (at least 8 per variable).
const EXCHANGE_START: usize = 128;
/// Maximum exchange rounds before [`OptimizeError::SolverFailed`].
const EXCHANGE_ROUNDS: usize = 50;

/// The max-abs LP by constraint exchange: solve on a subset S of the grid, evaluate the
/// residual on the whole grid, add the worst violators, repeat. The LP on S is a relaxation
/// (t*_S ≤ t*), so once max_g |r_g(u_S)| ≤ t*_S (1 + 10 tol) + 10 tol the iterate is optimal
/// for the whole grid to that accuracy. Each LP has |S| ≪ M dense rows (the full 2M-row LP
/// with dense columns makes the sparse KKT factorisation of clarabel slow).
fn exchange_lp(
    model: &AffineResidual,
    lower: &[f64],
    upper: &[f64],
    options: &SolveOptions,
) -> Result<(Vec<f64>, f64, SolveStatus, u32), OptimizeError> {
    let cols = model.columns();
    let a = model.base();
    let (m, p) = (a.len(), cols.len());
    let start = EXCHANGE_START.max(8 * (p + 1)).min(m);
    let mut active: Vec<usize> = (0..start)
        .map(|k| {
            if start == 1 {
                0
            } else {
                k * (m - 1) / (start - 1)
            }
        })
        .collect();
    active.dedup();
    let mut in_set = vec![false; m];
    for &g in &active {
        in_set[g] = true;
    }
    let mut iterations = 0;
    let mut worst = SolveStatus::Solved;
    for _ in 0..EXCHANGE_ROUNDS {
        let k = active.len();
        let rows = 2 * k + 2 * p;
        let mut at = Csc::new();
        for (i, c) in cols.iter().enumerate() {
            for (r, &g) in active.iter().enumerate() {
                at.push(r, c[g]);
            }
            for (r, &g) in active.iter().enumerate() {
                at.push(k + r, -c[g]);
            }
            at.push(2 * k + i, 1.0);
            at.push(2 * k + p + i, -1.0);
            at.end_column();
        }
        for r in 0..2 * k {
            at.push(r, -1.0);
        }
        at.end_column();
        let mut b: Vec<f64> = active.iter().map(|&g| -a[g]).collect();
        b.extend(active.iter().map(|&g| a[g]));
        b.extend_from_slice(upper);
        b.extend(lower.iter().map(|v| -v));
        let mut q = vec![0.0; p + 1];
        q[p] = 1.0;
        let pm = CscMatrix::<f64>::zeros((p + 1, p + 1));
        let (x, obj, status, it) = run(&pm, &q, &at.build(rows, p + 1), &b, options)?;
        iterations += it;
        if status == SolveStatus::AlmostSolved {
            worst = status;
        }
        let t = x[p];
        let u: Vec<f64> = (0..p).map(|i| x[i].clamp(lower[i], upper[i])).collect();
        let slack = 10.0 * options.tolerance * (1.0 + t.abs());
        let r: Vec<f64> = (0..m)
            .map(|g| (a[g] + cols.iter().zip(&u).map(|(c, ui)| c[g] * ui).sum::<f64>()).abs())
            .collect();
        // Violators that are local maxima of |r| first (one per error peak), then the rest.
        let peak = |g: usize| (g == 0 || r[g] >= r[g - 1]) && (g + 1 == m || r[g] >= r[g + 1]);
        let mut viol: Vec<(bool, f64, usize)> = (0..m)
            .filter(|&g| !in_set[g] && r[g] > t + slack)
            .map(|g| (peak(g), r[g], g))
            .collect();
        if viol.is_empty() {
            return Ok((x, obj, worst, iterations));
        }
        viol.sort_by(|x, y| y.0.cmp(&x.0).then(y.1.total_cmp(&x.1)));
        for &(_, _, g) in viol.iter().take(4 * (p + 1)) {
            in_set[g] = true;
            active.push(g);
        }
    }
    Err(OptimizeError::SolverFailed {
        status: "exchange did not converge".into(),
        iterations,
    })
}
