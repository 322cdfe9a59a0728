//! Optimality cross-check (SPEC §3): the steady-state Kalman gain of the constant-acceleration
//! model from the discrete algebraic Riccati equation equals the one-knob gain K of (49)/(52).
//!
//! Model (Kalata's discrete Wiener-process-acceleration model): x(k+1) = F x(k) + Γ w(k),
//! y(k) = H x(k) + v(k), F = [[1, T, T²/2], [0, 1, T], [0, 0, 1]], Γ = [T²/2, T, 1]ᵀ, w the
//! acceleration increment with standard deviation σ_w, v the measurement noise σ_v. Its tracking
//! index is λ = T²σ_w/σ_v (50). The a-priori covariance P solves
//! P = F P Fᵀ − F P Hᵀ(H P Hᵀ + σ_v²)⁻¹ H P Fᵀ + σ_w² Γ Γᵀ and K = P Hᵀ (H P Hᵀ + σ_v²)⁻¹.
//!
//! Solved in the dimensionless state [θ, Tω, T²a/2]/σ_v, where `F′ = [[1,1,1],[0,1,2],[0,0,1]]`,
//! Γ′σ_w = λ·[½, 1, ½] and R = 1, by the structure-preserving doubling algorithm (SDA; Chu, Fan &
//! Lin 2005), which converges quadratically. nalgebra only; no other linear-algebra dependency.
//!
//! **Range.** The cross-check is sharp for small and moderate λ (measured against 60-digit
//! values: ≤ 5.5e-14 relative for λ ∈ [1e-12, 1], tests/riccati.rs). For large λ,
//! P ≈ λ²·ggᵀ/4 and the gains' departures from the deadbeat limit [1, 2, 1] (≈ 8/λ) sit in parts
//! of P of relative size 1/λ, so rounding costs ~ελ in the gains; above λ ≈ 1e8 (8/λ < 4ελ) this
//! formulation cannot resolve them, and near λ ≈ 2.5e8 the doubling no longer settles and
//! reports [`Error::RiccatiNotConverged`]. (Until issue 16 it stopped there after one
//! iteration, during the transient in which the changes start below the tolerance and double,
//! and returned the deadbeat gain, wrong by 8/λ.)

use crate::error::{Error, Result};
use crate::gains::check_dt;
use crate::s_lambda::check_lambda;
use nalgebra::{Matrix3, Vector3};

/// SDA stops when the relative change of P (Frobenius) falls below this — at an iteration
/// after the first whose change is not larger than the previous one (see
/// [`kalman_gain_for_tracking_index`]).
pub const RICCATI_TOLERANCE: f64 = 1e-15;
/// SDA iteration cap; each iteration squares the convergence factor, so 64 doublings reach
/// ρ^(2⁶⁴) for any stable closed loop.
pub const RICCATI_MAX_ITERATIONS: usize = 64;

/// The steady-state Kalman filter of the constant-acceleration model.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct KalmanSteadyState {
    /// K in physical units [1, s⁻¹, s⁻²], comparable to [`crate::Gains::gain`].
    pub gain: [f64; 3],
    /// The dimensionless gains [K₁, T·K₂, T²K₃/2], comparable to [α, β, γ].
    pub dimensionless: [f64; 3],
    /// A-priori error covariance in the dimensionless state, in units of σ_v².
    pub predicted_covariance: Matrix3<f64>,
    /// SDA iterations used.
    pub iterations: usize,
}

/// Steady-state Kalman gain for σ_w (acceleration increment per step, units/s²), σ_v
/// (measurement noise, units) and T (s).
///
/// Errors: [`Error::NoiseLevel`] unless σ_w, σ_v are finite and > 0; [`Error::SampleTime`];
/// [`Error::TrackingIndex`] if T²σ_w/σ_v under/overflows; [`Error::RiccatiNotConverged`].
pub fn steady_state_kalman_gain(sigma_w: f64, sigma_v: f64, dt: f64) -> Result<KalmanSteadyState> {
    for (parameter, value) in [("sigma_w", sigma_w), ("sigma_v", sigma_v)] {
        if !(value.is_finite() && value > 0.0) {
            return Err(Error::NoiseLevel { parameter, value });
        }
    }
    let dt = check_dt(dt)?;
    let lambda = check_lambda(dt * dt * sigma_w / sigma_v)?;
    kalman_gain_for_tracking_index(lambda, dt)
}

/// Steady-state Kalman gain for the tracking index λ (50) and period T (σ_v = 1, σ_w = λ/T²).
///
/// Errors: [`Error::TrackingIndex`], [`Error::SampleTime`], [`Error::RiccatiNotConverged`].
pub fn kalman_gain_for_tracking_index(lambda: f64, dt: f64) -> Result<KalmanSteadyState> {
    let lambda = check_lambda(lambda)?;
    let dt = check_dt(dt)?;
    let f = Matrix3::new(1.0, 1.0, 1.0, 0.0, 1.0, 2.0, 0.0, 0.0, 1.0);
    let g = Vector3::new(0.5, 1.0, 0.5) * lambda;
    let q = g * g.transpose();
    let h = Vector3::new(1.0, 0.0, 0.0);
    // SDA for X = AᵀX(I + GX)⁻¹A + Q with A = Fᵀ, G = HᵀR⁻¹H (R = 1).
    let mut a = f.transpose();
    let mut gg = h * h.transpose();
    let mut x = q;
    let id = Matrix3::identity();
    let mut change = f64::INFINITY;
    let mut previous = f64::INFINITY;
    for it in 1..=RICCATI_MAX_ITERATIONS {
        let w = (id + gg * x)
            .try_inverse()
            .ok_or(Error::RiccatiNotConverged {
                iterations: it,
                residual: f64::NAN,
                tolerance: RICCATI_TOLERANCE,
            })?;
        let a_w = a * w;
        let x_next = x + a.transpose() * x * w * a;
        let g_next = gg + a_w * gg * a.transpose();
        let a_next = a_w * a;
        change = (x_next - x).norm() / x_next.norm();
        x = 0.5 * (x_next + x_next.transpose());
        gg = 0.5 * (g_next + g_next.transpose());
        a = a_next;
        if !change.is_finite() {
            break;
        }
        // A small change alone is not convergence: for large λ the doubling first goes through
        // a transient whose changes *double* each iteration from far below the tolerance (at
        // λ = 1.6e8: 8.8e-16, 1.9e-14, 3.5e-14, … 2.3e-8, then quadratic decay to 0 at
        // iteration 28); stopping at iteration 1 gave gains wrong by 5e-8 (issue 16). So also
        // require a change no larger than the previous one, i.e. the decaying phase.
        let decaying = change <= previous;
        previous = change;
        if it > 1 && decaying && change <= RICCATI_TOLERANCE {
            let k = x.column(0) / (x[(0, 0)] + 1.0);
            let kd = [k[0], k[1], k[2]];
            return Ok(KalmanSteadyState {
                gain: [kd[0], kd[1] / dt, 2.0 * kd[2] / (dt * dt)],
                dimensionless: kd,
                predicted_covariance: x,
                iterations: it,
            });
        }
    }
    Err(Error::RiccatiNotConverged {
        iterations: RICCATI_MAX_ITERATIONS,
        residual: change,
        tolerance: RICCATI_TOLERANCE,
    })
}
