//! Noise variance-reduction factors of the α-β-γ observer (SPEC §3): the steady-state variance
//! of each estimate when the measurement is white noise of variance σ_v² (no signal).

use crate::gains::Gains;
use nalgebra::{Matrix3, SMatrix, SVector, Vector3};

/// Steady-state variances of the filtered estimates for white measurement noise, normalised to
/// be dimensionless: `position` = var(θ̂)/σ_v², `velocity` = var(ω̂)·T²/σ_v²,
/// `acceleration` = var(â)·T⁴/σ_v².
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct VarianceReduction {
    /// var(θ̂)/σ_v².
    pub position: f64,
    /// var(ω̂)·T²/σ_v².
    pub velocity: f64,
    /// var(â)·T⁴/σ_v².
    pub acceleration: f64,
}

impl VarianceReduction {
    /// The physical variances [var θ̂, var ω̂, var â] for noise σ_v and period T.
    pub fn variances(&self, sigma_v: f64, dt: f64) -> [f64; 3] {
        let v = sigma_v * sigma_v;
        [
            self.position * v,
            self.velocity * v / (dt * dt),
            self.acceleration * v / dt.powi(4),
        ]
    }
}

/// Variance-reduction factors from the discrete Lyapunov equation Σ = AΣAᵀ + KKᵀ of
/// x̂(k) = A x̂(k−1) + K v(k), A = (I−KH)F, solved exactly as the 9×9 linear system
/// (I − A⊗A) vec Σ = vec KKᵀ in the dimensionless state [θ, Tω, T²a/2] (A′ = F′ − [α β γ]ᵀ[1 1 1]).
/// `None` only if that system is singular, which cannot happen for a stable design (|zᵢzⱼ| < 1).
pub fn variance_reduction(g: &Gains) -> Option<VarianceReduction> {
    let k = Vector3::new(g.alpha(), g.beta(), g.gamma());
    let f = Matrix3::new(1.0, 1.0, 1.0, 0.0, 1.0, 2.0, 0.0, 0.0, 1.0);
    let a = f - k * Vector3::new(1.0, 1.0, 1.0).transpose();
    let mut m = SMatrix::<f64, 9, 9>::identity();
    let mut rhs = SVector::<f64, 9>::zeros();
    // vec is column-major: index (i, j) ↦ i + 3j; (A⊗A)[(i+3j), (p+3q)] = A[i,p]·A[j,q].
    for i in 0..3 {
        for j in 0..3 {
            rhs[i + 3 * j] = k[i] * k[j];
            for p in 0..3 {
                for q in 0..3 {
                    m[(i + 3 * j, p + 3 * q)] -= a[(i, p)] * a[(j, q)];
                }
            }
        }
    }
    let sol = m.lu().solve(&rhs)?;
    Some(VarianceReduction {
        position: sol[0],
        velocity: sol[4],
        acceleration: 4.0 * sol[8],
    })
}
