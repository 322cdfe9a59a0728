//! The crate's one error type (DESIGN §4: one typed, `#[non_exhaustive]` enum per library crate).

/// Every way an input to this crate can be rejected. Each variant names the parameter, carries
/// the offending value and states the allowed range in its message (one line, no trailing dot).
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// The tracking index λ of (50) must be finite and strictly positive.
    #[error("tracking_index = {value} is out of range; allowed: finite λ > 0")]
    TrackingIndex {
        /// The rejected λ.
        value: f64,
    },
    /// The tracking index is so small that s = 1 − u is within half an ulp of 1: the f64 nearest
    /// to s is 1.0, so s ∈ (0, 1) cannot be returned (SPEC §3; u itself is available from
    /// [`crate::s_lambda::one_minus_s_from_tracking_index`]).
    #[error("tracking_index = {value:e} is out of range; allowed: λ ≥ {min:e} (here 1 − s = {one_minus_s:e}, so s rounds to 1 in f64)")]
    TrackingIndexBelowResolution {
        /// The rejected λ.
        value: f64,
        /// [`crate::s_lambda::MIN_TRACKING_INDEX`].
        min: f64,
        /// u = 1 − s for this λ (to ≤ 2ε relative).
        one_minus_s: f64,
    },
    /// The design parameter s = √(1−α) of (52) must lie in the open interval (0, 1).
    #[error("s = {value} is out of range; allowed: 0 < s < 1")]
    S {
        /// The rejected s.
        value: f64,
    },
    /// The sampling period T of (49) must be finite and strictly positive (seconds).
    #[error("dt = {value} is out of range; allowed: finite T > 0 (seconds)")]
    SampleTime {
        /// The rejected T.
        value: f64,
    },
    /// The paper's closed form (53) is real only for 0 < λ ≤ 12√3.
    #[error("tracking_index = {value} is outside the range of the paper's formula (53); allowed: 0 < λ ≤ {max}")]
    ReferenceFormulaRange {
        /// The rejected λ.
        value: f64,
        /// 12√3, the largest λ for which (53) is real.
        max: f64,
    },
    /// A general observer gain (α, β or γ) or a polynomial coefficient is not finite.
    #[error("{parameter} = {value} is not finite; allowed: a finite number")]
    NonFinite {
        /// Which parameter.
        parameter: &'static str,
        /// Its value.
        value: f64,
    },
    /// A noise standard deviation (σ_w, σ_v) must be finite and strictly positive.
    #[error("{parameter} = {value} is out of range; allowed: finite σ > 0")]
    NoiseLevel {
        /// `sigma_w` or `sigma_v`.
        parameter: &'static str,
        /// Its value.
        value: f64,
    },
    /// A polynomial's leading coefficient is zero (or it has fewer than two coefficients).
    #[error("polynomial of length {len} has leading coefficient {leading}; allowed: degree ≥ 1, nonzero leading coefficient")]
    DegeneratePolynomial {
        /// Number of coefficients given.
        len: usize,
        /// The leading coefficient.
        leading: f64,
    },
    /// The doubling iteration for the Riccati equation did not converge.
    #[error("Riccati doubling did not converge in {iterations} iterations (relative change {residual}); allowed: convergence to {tolerance}")]
    RiccatiNotConverged {
        /// Iterations run.
        iterations: usize,
        /// Last relative change of the solution.
        residual: f64,
        /// The convergence threshold.
        tolerance: f64,
    },
    /// nalgebra's real Schur iteration (the reference eigenvalue route) did not converge within
    /// its bound ([`crate::poles::SCHUR_MAX_ITERATIONS`]; unbounded, it can loop forever).
    #[error("nalgebra's Schur decomposition did not converge in {iterations} iterations (on the matrix or its transpose); allowed: convergence (the kernel route eigenvalue_poles answers)")]
    SchurNotConverged {
        /// The iteration bound per attempt.
        iterations: usize,
    },
    /// The closed-loop matrix is not stable (spectral radius ≥ 1), so a steady state does not exist.
    #[error("spectral radius = {value} is out of range; allowed: < 1 (a stable observer)")]
    Unstable {
        /// The spectral radius found.
        value: f64,
    },
}

/// `Result` with this crate's [`Error`].
pub type Result<T> = core::result::Result<T, Error>;
