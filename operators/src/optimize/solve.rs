//! The convex programs of SPEC §2.4, solved with clarabel (interior point):
//!
//! * [`Objective::MaxAbs`] — the LP  min_{u,t} t  s.t.  −t ≤ a_g + Σ_i c_{g,i} u_i ≤ t (every
//!   grid point g), lo_i/s_i ≤ u_i ≤ hi_i/s_i;
//! * [`Objective::LeastSquares`] — the QP  min_u (1/M) Σ_g (a_g + Σ_i c_{g,i} u_i)²  in the box.
//!
//! Here a, c, s are those of [`AffineResidual`] (θ_i = s_i u_i). Clarabel's form is
//! min ½zᵀPz + qᵀz s.t. Az + s = b, s ∈ K with K = the nonnegative cone
//! (`SupportedConeT::NonnegativeConeT`) for every row. The returned parameters are projected
//! into the box (an interior-point iterate may overshoot a bound by ≈ tolerance·s_i) and the
//! reported errors are recomputed with the real operator [`crate::Operator::new`] (positive
//! policy), not taken from the model.

use super::{AffineResidual, OptimizeError, ShapeProblem};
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
    let m = model.grid().len();
    let cols = model.columns();
    let a = model.base();
    let s = model.scale();
    let bounds = problem.bounds();
    if cols.len() != p {
        return Err(crate::Error::WrongCount {
            name: "model columns",
            expected: p,
            got: cols.len(),
        }
        .into());
    }
    let upper: Vec<f64> = bounds.iter().zip(s).map(|(b, s)| b.hi / s).collect();
    let lower: Vec<f64> = bounds.iter().zip(s).map(|(b, s)| b.lo / s).collect();

    let (pm, q, am, b, nvar) = match options.objective {
        Objective::MaxAbs => {
            let rows = 2 * m + 2 * p;
            let mut at = Csc::new();
            for (i, c) in cols.iter().enumerate() {
                for (g, &v) in c.iter().enumerate() {
                    at.push(g, v);
                }
                for (g, &v) in c.iter().enumerate() {
                    at.push(m + g, -v);
                }
                at.push(2 * m + i, 1.0);
                at.push(2 * m + p + i, -1.0);
                at.end_column();
            }
            for g in 0..2 * m {
                at.push(g, -1.0);
            }
            at.end_column();
            let mut b: Vec<f64> = a.iter().map(|v| -v).collect();
            b.extend_from_slice(a);
            b.extend_from_slice(&upper);
            b.extend(lower.iter().map(|v| -v));
            let mut q = vec![0.0; p + 1];
            q[p] = 1.0;
            (
                CscMatrix::<f64>::zeros((p + 1, p + 1)),
                q,
                at.build(rows, p + 1),
                b,
                p + 1,
            )
        }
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
            let mut at = Csc::new();
            for i in 0..p {
                at.push(i, 1.0);
                at.push(p + i, -1.0);
                at.end_column();
            }
            let mut b = upper.clone();
            b.extend(lower.iter().map(|v| -v));
            (pc.build(p, p), q, at.build(2 * p, p), b, p)
        }
    };
    let cones = [SupportedConeT::NonnegativeConeT(b.len())];
    let settings = DefaultSettingsBuilder::default()
        .verbose(false)
        .max_iter(options.max_iter)
        .tol_gap_abs(options.tolerance)
        .tol_gap_rel(options.tolerance)
        .tol_feas(options.tolerance)
        .build()
        .map_err(|e| OptimizeError::Setup(e.to_string()))?;
    let mut solver = DefaultSolver::new(&pm, &q, &am, &b, &cones, settings)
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
    debug_assert_eq!(sol.x.len(), nvar);
    let mut projection: f64 = 0.0;
    let params: Vec<f64> = (0..p)
        .map(|i| {
            let u = sol.x[i];
            let uc = u.clamp(lower[i], upper[i]);
            projection = projection.max((u - uc).abs());
            (uc * s[i]).clamp(bounds[i].lo, bounds[i].hi)
        })
        .collect();
    let objective = match options.objective {
        Objective::MaxAbs => sol.x[p],
        Objective::LeastSquares => sol.obj_val + a.iter().map(|v| v * v).sum::<f64>() / m as f64,
    };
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
        iterations: sol.iterations,
        projection,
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
