//! Each operator at its best shape (SPEC §2.4, issue 6).
//!
//! α-BK, λ-BK and BKS are affine in their shape parameters θ (SPEC §2.2 items 4–6: the
//! Bernstein coefficients are G = T(θ)F with T affine in θ), so on a grid x_1..x_M
//!
//! * "minimise the maximum error, θ in its positivity box" is a **linear program**
//!   ([`Objective::MaxAbs`]), and
//! * "minimise the mean squared error in the box" is a **quadratic program**
//!   ([`Objective::LeastSquares`]),
//!
//! both solved with clarabel. [`ShapeProblem`] states the family, n, the Stancu shifts and the
//! box (from the operators' own ranges: α ∈ [0,1]; λ ∈ [−n,1] or the literature's [−1,1];
//! BKS's corrected (12)); [`AffineResidual`] tabulates the residual in affine form;
//! [`optimize_shape`] returns θ*, the achieved error (recomputed with the operator), and the
//! solver status; failures are typed ([`OptimizeError`]).
//!
//! ```
//! use bks_operators::optimize::{optimize_shape, ShapeFamily, ShapeProblem, SolveOptions};
//! use bks_operators::Func;
//! let grid: Vec<f64> = (0..201).map(|i| i as f64 / 200.0).collect();
//! let pb = ShapeProblem::new(ShapeFamily::AlphaBk, 6)?;
//! let opt = optimize_shape(&pb, &Func(|x: f64| (10.0 * x).sin()), &grid, &SolveOptions::default())?;
//! assert!(pb.contains(&opt.params));
//! # Ok::<(), bks_operators::optimize::OptimizeError>(())
//! ```

mod affine;
mod error;
mod problem;
mod solve;

pub use affine::{AffineResidual, AFFINE_TOL};
pub use error::OptimizeError;
pub use problem::{
    bks_paper_like, positivity_bounds, BksPaperLike, LambdaRange, ShapeFamily, ShapeProblem,
};
pub use solve::{
    errors_of, optimize_affine, optimize_shape, solve, AffineOptimum, Objective, Optimum,
    SolveOptions, SolveStatus, DEFAULT_MAX_ITER, DEFAULT_TOLERANCE,
};
