//! [`OptimizeError`]: the typed errors of the shape optimisation (DESIGN §4: one
//! `#[non_exhaustive]` thiserror enum with numeric payloads; it wraps [`crate::Error`]).

/// Errors of [`crate::optimize`] and [`crate::table1`].
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum OptimizeError {
    /// An operator could not be built or evaluated (bad n, Stancu shifts, non-finite f, ...).
    #[error(transparent)]
    Operator(#[from] crate::Error),
    /// The evaluation grid is empty (at least one point of [0, 1] is needed).
    #[error("grid: no points (allowed: at least 1 point of [0, 1])")]
    EmptyGrid,
    /// A user box for shape parameter `index` is not a finite subset of its positivity box.
    #[error(
        "bounds[{index}] = [{lo}, {hi}] is not a finite subset of the positivity box \
         [{box_lo}, {box_hi}]"
    )]
    BoundsOutsideBox {
        /// Parameter index j.
        index: usize,
        /// Requested lower bound.
        lo: f64,
        /// Requested upper bound.
        hi: f64,
        /// Positivity-box lower end.
        box_lo: f64,
        /// Positivity-box upper end.
        box_hi: f64,
    },
    /// The solver certified that no parameter vector satisfies the constraints (an empty box).
    #[error("the shape-parameter program is infeasible (solver status {status})")]
    Infeasible {
        /// Clarabel's status (`PrimalInfeasible` or `AlmostPrimalInfeasible`).
        status: String,
    },
    /// The solver stopped without a solution (iteration limit, numerical error, no progress).
    #[error("the solver failed: status {status} after {iterations} iterations")]
    SolverFailed {
        /// Clarabel's status.
        status: String,
        /// Iterations performed.
        iterations: u32,
    },
    /// The solver rejected the problem data or the settings (a bug, reported verbatim).
    #[error("solver setup: {0}")]
    Setup(String),
    /// The operator family is not affine in its shapes (or its functional values depend on
    /// them): the affine model misses L_θ f by `residual` > `tolerance` at the test point.
    #[error("the operator family is not affine in its shapes: model error {residual} > tolerance {tolerance}")]
    NotAffine {
        /// Largest model error on the grid.
        residual: f64,
        /// Allowed.
        tolerance: f64,
    },
    /// A test-function expression was rejected (used by front ends of [`crate::table1`]).
    #[error("function {name}: {message}")]
    Function {
        /// The expression or name.
        name: String,
        /// What is wrong.
        message: String,
    },
}
