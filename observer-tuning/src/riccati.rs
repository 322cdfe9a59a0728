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
//! **Range: all of λ ∈ [1e-12, 1e12] (issue 16).** For large λ, P ≈ λ²·ggᵀ/4 and the gains'
//! departures from the deadbeat limit [1, 2, 1] (≈ 8/λ) sit in parts of P of relative size
//! 1/λ, so f64 rounding costs ~ελ in the gains and, near λ ≈ 2.5e8, the doubling no longer
//! settles at all (its changes wander between 1e-9 and 5e-7). The doubling's iterate is
//! therefore only a *start*: it is finished by Newton's method on the DARE (Kleinman 1968;
//! Hewer 1971) with the solution stored and the residual
//! R(P) = F P Fᵀ − F P h hᵀ P Fᵀ/(hᵀP h + 1) + Q − P evaluated in double-double arithmetic
//! (`crate::dd`, ~2⁻¹⁰⁶), and the correction from the Stein equation
//! ΔP − A_c ΔP A_cᵀ = R(P), A_c = F(I − k hᵀ), solved in f64 (a 9×9 LU): classical iterative
//! refinement with an extended-precision residual, so each step gains ~16 digits until the
//! residual's own rounding (≲ 2⁻¹⁰⁰·‖P‖·cond) is reached. The gains k = P h/(hᵀP h + 1) are
//! formed in double-double and rounded once. Measured against 60-digit values
//! (tests/riccati.rs): ≤ 1 ulp-level error on every reference λ in [1e-12, 1e12].
//! (Until issue 16 the doubling stopped after one iteration for large λ, during the transient
//! in which the changes start below the tolerance and double, and returned the deadbeat gain,
//! wrong by 8/λ; after the first fix it refused λ ≳ 2.5e8 with
//! [`Error::RiccatiNotConverged`].)

use crate::dd::Dd;
use crate::error::{Error, Result};
use crate::gains::check_dt;
use crate::s_lambda::check_lambda;
use nalgebra::{Matrix3, SMatrix, SVector, Vector3};

/// SDA stops when the relative change of P (Frobenius) falls below this — at an iteration
/// after the first whose change is not larger than the previous one (see
/// [`kalman_gain_for_tracking_index`]).
pub const RICCATI_TOLERANCE: f64 = 1e-15;
/// SDA iteration cap; each iteration squares the convergence factor, so 64 doublings reach
/// ρ^(2⁶⁴) for any stable closed loop.
pub const RICCATI_MAX_ITERATIONS: usize = 64;
/// Cap on the double-double Newton refinement steps that finish the doubling (module docs);
/// Newton is quadratic near the solution and ~1 bit per step far from it (the start for λ > 1e6
/// is the gain of λ = 1e6); the steps used are reported in [`KalmanSteadyState`].
pub const RICCATI_MAX_REFINEMENTS: usize = 80;
/// The refinement is accepted once its relative correction ‖ΔP‖/‖P‖ has stopped shrinking
/// (the double-double residual's rounding floor, ≈ 2⁻¹⁰⁶·cond: measured ≈ 1e-21 at λ = 1e10)
/// at or below this, 100× below f64's half-ulp (1.1e-16), so the rounded gains do not depend
/// on it.
pub const RICCATI_REFINED_TOLERANCE: f64 = 1e-18;

/// The steady-state Kalman filter of the constant-acceleration model.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct KalmanSteadyState {
    /// K in physical units [1, s⁻¹, s⁻²], comparable to [`crate::Gains::gain`].
    pub gain: [f64; 3],
    /// The dimensionless gains [K₁, T·K₂, T²K₃/2], comparable to [α, β, γ].
    pub dimensionless: [f64; 3],
    /// A-priori error covariance in the dimensionless state, in units of σ_v².
    pub predicted_covariance: Matrix3<f64>,
    /// SDA iterations used (the start of the refinement).
    pub iterations: usize,
    /// Double-double Newton refinement steps used (module docs).
    pub refinement_steps: usize,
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
    // The start: the doubling's solution at min(λ, SDA_START_MAX_LAMBDA), where it converges
    // in f64 to the stabilising solution; its gain is therefore stabilising, and Newton from a
    // stabilising gain (Hewer's iteration) stays stabilising and converges monotonically to
    // the stabilising solution at λ (module docs). Starting from the doubling's own iterate at
    // large λ does not: at λ = 2.8e8 it gave β = 2 + 2.8e-8, the solution with the pole just
    // outside z = −1 (the stabilising one has β = 2 − 2.8e-8).
    let (x, iterations, change) = sda(lambda.min(SDA_START_MAX_LAMBDA))?;
    if !x.iter().all(|v| v.is_finite()) || x[(0, 0)] <= 0.0 {
        return Err(Error::RiccatiNotConverged {
            iterations,
            residual: change,
            tolerance: RICCATI_TOLERANCE,
        });
    }
    let (p, refinement_steps) = refine(lambda, &x, iterations)?;
    let den = p[0][0].add(Dd::from(1.0));
    let kd = [0, 1, 2].map(|i| p[i][0].div(den).to_f64());
    Ok(KalmanSteadyState {
        gain: [kd[0], kd[1] / dt, 2.0 * kd[2] / (dt * dt)],
        dimensionless: kd,
        predicted_covariance: Matrix3::from_fn(|i, j| p[i][j].to_f64()),
        iterations,
        refinement_steps,
    })
}

/// Largest λ at which the f64 doubling is used as the start (it converges there with room to
/// spare: it settles up to ≈ 1e8, tests/riccati.rs).
const SDA_START_MAX_LAMBDA: f64 = 1e6;

/// The structure-preserving doubling in f64 (module docs): the last iterate, the iterations
/// run and the last relative change. The iterate is returned even when the stopping rule was
/// not met within [`RICCATI_MAX_ITERATIONS`]; the caller's refinement decides convergence.
fn sda(lambda: f64) -> Result<(Matrix3<f64>, usize, f64)> {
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
    let mut iterations = RICCATI_MAX_ITERATIONS;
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
        if !change.is_finite() {
            break;
        }
        x = 0.5 * (x_next + x_next.transpose());
        gg = 0.5 * (g_next + g_next.transpose());
        a = a_next;
        // A small change alone is not convergence: for large λ the doubling first goes through
        // a transient whose changes *double* each iteration from far below the tolerance (at
        // λ = 1.6e8: 8.8e-16, 1.9e-14, 3.5e-14, … 2.3e-8, then quadratic decay to 0 at
        // iteration 28); stopping at iteration 1 gave gains wrong by 5e-8 (issue 16). So also
        // require a change no larger than the previous one, i.e. the decaying phase.
        let decaying = change <= previous;
        previous = change;
        if it > 1 && decaying && change <= RICCATI_TOLERANCE {
            iterations = it;
            break;
        }
    }
    Ok((x, iterations, change))
}

type Dd3 = [[Dd; 3]; 3];

/// F′ of the dimensionless model (module docs): small integers, exact.
const F_DIMLESS: [[f64; 3]; 3] = [[1.0, 1.0, 1.0], [0.0, 1.0, 2.0], [0.0, 0.0, 1.0]];

/// Newton's method on the DARE from the doubling's iterate `x0`, P and R(P) in double-double,
/// the Stein correction in f64 (module docs). Returns P and the steps used.
fn refine(lambda: f64, x0: &Matrix3<f64>, sda_iterations: usize) -> Result<(Dd3, usize)> {
    let f = F_DIMLESS;
    let lam2 = Dd::prod(lambda, lambda);
    let gv = [0.5, 1.0, 0.5];
    // Q = λ²·ggᵀ: the products of gv are powers of two, so each entry is exact.
    let q: Dd3 = std::array::from_fn(|i| {
        std::array::from_fn(|j| Dd {
            hi: lam2.hi * gv[i] * gv[j],
            lo: lam2.lo * gv[i] * gv[j],
        })
    });
    let mut p: Dd3 =
        std::array::from_fn(|i| std::array::from_fn(|j| Dd::from(0.5 * (x0[(i, j)] + x0[(j, i)]))));
    let norm = |m: &Dd3| -> f64 { m.iter().flatten().map(|v| v.hi * v.hi).sum::<f64>().sqrt() };
    let mut previous = f64::INFINITY;
    let mut rel = f64::INFINITY;
    for step in 1..=RICCATI_MAX_REFINEMENTS {
        // FP (F has entries 0, 1, 2: exact multiples).
        let fp: Dd3 = std::array::from_fn(|i| {
            std::array::from_fn(|j| {
                (0..3).fold(Dd::ZERO, |acc, k| {
                    if f[i][k] == 0.0 {
                        acc
                    } else {
                        acc.add(p[k][j].mul(Dd::from(f[i][k])))
                    }
                })
            })
        });
        let den = p[0][0].add(Dd::from(1.0));
        let m = [fp[0][0], fp[1][0], fp[2][0]]; // F P h
        let mut r = [[0.0f64; 3]; 3];
        for i in 0..3 {
            for j in 0..3 {
                let fpf = (0..3).fold(Dd::ZERO, |acc, k| {
                    if f[j][k] == 0.0 {
                        acc
                    } else {
                        acc.add(fp[i][k].mul(Dd::from(f[j][k])))
                    }
                });
                let cross = m[i].mul(m[j]).div(den);
                r[i][j] = fpf.sub(cross).add(q[i][j]).sub(p[i][j]).to_f64();
            }
        }
        // A_c = F(I − k hᵀ) = F − (F k) e₁ᵀ, k = P h/(hᵀ P h + 1), in f64.
        let den_f = den.to_f64();
        let fk = [0, 1, 2].map(|i| m[i].to_f64() / den_f);
        let ac: [[f64; 3]; 3] = std::array::from_fn(|i| {
            std::array::from_fn(|j| f[i][j] - if j == 0 { fk[i] } else { 0.0 })
        });
        // (I − A_c ⊗ A_c) vec(ΔP) = vec(R), row-major vec: (i, j) ↦ 3i + j.
        let mut big = SMatrix::<f64, 9, 9>::identity();
        for i in 0..3 {
            for j in 0..3 {
                for k in 0..3 {
                    for l in 0..3 {
                        big[(3 * i + j, 3 * k + l)] -= ac[i][k] * ac[j][l];
                    }
                }
            }
        }
        let rhs = SVector::<f64, 9>::from_fn(|idx, _| r[idx / 3][idx % 3]);
        let dp = big
            .lu()
            .solve(&rhs)
            .filter(|d| d.iter().all(|v| v.is_finite()))
            .ok_or(Error::RiccatiNotConverged {
                iterations: sda_iterations + step,
                residual: f64::NAN,
                tolerance: RICCATI_REFINED_TOLERANCE,
            })?;
        let mut dnorm = 0.0;
        for i in 0..3 {
            for j in 0..3 {
                let d = 0.5 * (dp[3 * i + j] + dp[3 * j + i]);
                dnorm += d * d;
                p[i][j] = p[i][j].add(Dd::from(d));
            }
        }
        rel = dnorm.sqrt() / norm(&p);
        // Done when the correction is negligible, or when it has stopped shrinking (the
        // residual's rounding floor) at a level that no longer moves the f64 gains.
        if rel <= 1e-30 || (rel <= RICCATI_REFINED_TOLERANCE && rel > 0.5 * previous) {
            return Ok((p, step));
        }
        previous = rel;
    }
    if rel <= RICCATI_REFINED_TOLERANCE {
        return Ok((p, RICCATI_MAX_REFINEMENTS));
    }
    Err(Error::RiccatiNotConverged {
        iterations: sda_iterations + RICCATI_MAX_REFINEMENTS,
        residual: rel,
        tolerance: RICCATI_REFINED_TOLERANCE,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The doubling's stopping rule: at λ = 1.6e8 its relative changes start at 8.8e-16 (below
    /// the tolerance) and double for ~22 iterations before they decay; the pre-issue-16 rule
    /// stopped at iteration 1 (the deadbeat limit, gains wrong by 8/λ). It must run through the
    /// transient and settle in its decaying phase.
    #[test]
    fn doubling_does_not_stop_in_its_transient() {
        let (x, iterations, change) = sda(1.585e8).unwrap();
        assert!(
            iterations > 20 && iterations < RICCATI_MAX_ITERATIONS,
            "{iterations}"
        );
        assert!(change <= RICCATI_TOLERANCE);
        // β of the doubling's P, to the f64 doubling's own accuracy 4ελ (≈ 1.4e-7 here), against
        // 2 − 8/λ·½ … : the deadbeat value 2 is excluded (|β − 2| ≈ 2.5e-8·… must show).
        let beta = x[(1, 0)] / (x[(0, 0)] + 1.0);
        assert!(beta < 2.0, "{beta}");
    }
}
