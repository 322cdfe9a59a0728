//! The one-knob α-β-γ gains (49), (51), (52).

use crate::error::{Error, Result};
use crate::s_lambda::{check_lambda, check_resolution, check_s, solve_su};

/// Validated observer gains of the α-β-γ observer (SPEC §3).
///
/// Built from the design parameter s ∈ (0, 1) (52):
/// α = 1 − s², β = 2(1 − s)², γ = (1 − s)³/(1 + s), and the sampling period T > 0 (s). The gain
/// vector (49) is K = [α, β/T, 2γ/T²] (units 1, s⁻¹, s⁻²). These are the relations (51):
/// γ = β²/(4α), λ = 2γ/s, β = 4 − 4√(1−α) − 2α, and the steady-state Kalman gain of the
/// constant-acceleration model with tracking index λ = T²σ_w/σ_v (50) (see [`crate::riccati`]).
///
/// All fields are private; a `Gains` value always satisfies 0 < s < 1 and T > 0 finite, so every
/// observer built from it is stable.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Gains {
    s: f64,
    one_minus_s: f64,
    dt: f64,
    alpha: f64,
    beta: f64,
    gamma: f64,
}

/// Validates a sampling period: finite and strictly positive.
pub(crate) fn check_dt(dt: f64) -> Result<f64> {
    if dt.is_finite() && dt > 0.0 {
        Ok(dt)
    } else {
        Err(Error::SampleTime { value: dt })
    }
}

impl Gains {
    /// Gains from the design parameter s (52) and the sampling period `dt` = T in seconds (49).
    ///
    /// Errors: [`Error::S`] unless 0 < s < 1; [`Error::SampleTime`] unless T is finite and > 0.
    pub fn from_s(s: f64, dt: f64) -> Result<Self> {
        let s = check_s(s)?;
        let dt = check_dt(dt)?;
        // Exact for s ≥ ½ (Sterbenz); one rounding (≤ ε/2 relative, u > ½) otherwise.
        let u = 1.0 - s;
        Ok(Self {
            s,
            one_minus_s: u,
            dt,
            // (1−s)(1+s) rather than 1−s², which loses digits as s → 1.
            alpha: u * (1.0 + s),
            beta: 2.0 * u * u,
            gamma: u * u * u / (1.0 + s),
        })
    }

    /// Gains from the tracking index λ (50) via s = s(λ) (SPEC §3, [`crate::s_from_tracking_index`]).
    ///
    /// The solver returns s **and** u = 1 − s: the smaller one (its primary unknown) rounded once
    /// after a double-double Newton step (≤ ε/2 plus a negligible remainder), the other from one
    /// subtraction (≤ ε). The gains are formed without the cancellation 1 − s:
    /// α = u(1+s), β = 2u², γ = λs/2 (= (1−s)³/(1+s) by (51)–(52)). Error bounds (ε = 2^-52,
    /// each rounding ≤ ε/2 relative): α ≤ 2ε, β ≤ 2.5ε, γ ≤ 1.5ε — all below 1e-15 for every
    /// accepted λ (measured against 60-digit mpmath values on [1e-12, 1e12]: α 2.4e-16,
    /// β 2.9e-16, γ 1.6e-16; `tests/edges.rs`). Forming
    /// them from u = 1 − s after rounding s, as before, cost ε/(1−s) (γ: 8.7e-13 at λ = 1.6e-12).
    ///
    /// Errors: [`Error::TrackingIndex`] unless λ is finite and > 0;
    /// [`Error::TrackingIndexBelowResolution`] if λ < [`crate::s_lambda::MIN_TRACKING_INDEX`]
    /// (s would round to 1); [`Error::SampleTime`] unless T is finite and > 0.
    pub fn from_tracking_index(lambda: f64, dt: f64) -> Result<Self> {
        let lambda = check_lambda(lambda)?;
        let dt = check_dt(dt)?;
        let (s, u) = solve_su(lambda);
        check_resolution(lambda, u)?;
        // λ ≥ MIN_TRACKING_INDEX puts s in (0, 1); check rather than assume.
        let s = check_s(s)?;
        Ok(Self {
            s,
            one_minus_s: u,
            dt,
            alpha: u * (1.0 + s),
            beta: 2.0 * u * u,
            gamma: 0.5 * lambda * s,
        })
    }

    /// The design parameter s = √(1−α) (52), in (0, 1).
    pub fn s(&self) -> f64 {
        self.s
    }

    /// u = 1 − s (52), to ≤ 2ε relative error: from the solver for [`Gains::from_tracking_index`]
    /// (not from the rounded s, which would cost ε/u), exact for [`Gains::from_s`] with s ≥ ½.
    pub fn one_minus_s(&self) -> f64 {
        self.one_minus_s
    }

    /// The sampling period T (s) of (49).
    pub fn dt(&self) -> f64 {
        self.dt
    }

    /// α = 1 − s² (52), dimensionless position gain.
    pub fn alpha(&self) -> f64 {
        self.alpha
    }

    /// β = 2(1 − s)² (52), dimensionless velocity gain (K₂ = β/T).
    pub fn beta(&self) -> f64 {
        self.beta
    }

    /// γ = (1 − s)³/(1 + s) (52), dimensionless acceleration gain (K₃ = 2γ/T²).
    pub fn gamma(&self) -> f64 {
        self.gamma
    }

    /// The gain vector (49) K = [α, β/T, 2γ/T²] in units [1, s⁻¹, s⁻²].
    pub fn gain(&self) -> [f64; 3] {
        let t = self.dt;
        [self.alpha, self.beta / t, 2.0 * self.gamma / (t * t)]
    }

    /// The tracking index λ = 2γ/s = 2(1−s)³/(s(1+s)) of (50)–(51).
    pub fn tracking_index(&self) -> f64 {
        2.0 * self.gamma / self.s
    }
}
