//! Baseline: Gao's bandwidth-tuned linear extended-state observer (SPEC §4 baselines; Gao,
//! "Scaling and bandwidth-parameterization based controller tuning", ACC 2003).
//!
//! Plant model (rigid joint): ÿ = b₀u + f, y = θ_m the encoder reading, u = T_e, b₀ = 1/(J₁ + J₂),
//! f the **total disturbance** (everything not b₀u: load torque, friction, shaft compliance).
//! Extended state z = [z₁, z₂, z₃] ≈ [y, ẏ, f]. The continuous ESO
//! ż = A z + B b₀ u + L (y − z₁) with L = [3ω_o, 3ω_o², ω_o³] has all three poles at −ω_o.
//!
//! **Discretisation** (Miklosovic, Radke, Gao, "Discrete implementation and generalization of the
//! extended state observer", ACC 2006, the *current* estimator): the extended plant is
//! discretised exactly under zero-order hold, F = [[1, T, T²/2], [0, 1, T], [0, 0, 1]],
//! Γ = [T²/2, T, 0]ᵀ b₀; the estimator predicts z̃(k) = F z(k−1) + Γ u(k−1) and corrects with the
//! current measurement, z(k) = z̃(k) + L_d (y(k) − z̃₁(k)), with the continuous poles mapped by
//! z = e^{sT}: all three error poles at p = e^{−ω_o T}, which gives
//!
//! ```text
//! L_d = [1 − p³,  (3/(2T))(1 − p)²(1 + p),  (1 − p)³/T²]
//! ```
//!
//! (from det(zI − (I − L_d H)F) = (z − p)³; as T → 0, L_d → [3ω_o T, 3ω_o² T, ω_o³ T], the
//! continuous gains times T). The structure is that of the α-β-γ filter with known input; only
//! the pole placement differs (a triple real pole instead of s, √s e^{±jφ}).
//!
//! Load estimates (the ESO has no load model): θ̂_l = z₁, ω̂_l = z₂ (rigid joint), and
//! T̂_L = −(J₁ + J₂) z₃ − (b₁ + b₂) z₂ (for rigid motion the total disturbance is
//! f = −(T_L + (b₁ + b₂)ω)/(J₁ + J₂); the known viscous part is removed so both observers use
//! the same nominal knowledge). Allocation-free.

use super::plant::TwoMassParams;
use super::{positive, ServoError};

/// The discrete linear ESO of the module docs.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Eso {
    b0: f64,
    omega_o: f64,
    dt: f64,
    pole: f64,
    l: [f64; 3],
    inertia: f64,
    damping: f64,
    z: [f64; 3],
}

impl Eso {
    /// An ESO with input gain b₀ (rad/s² per N·m), bandwidth ω_o (rad/s) and period `dt` = T (s).
    /// T̂_L is then −z₃/b₀ ([`Eso::load_torque`]). At rest at zero.
    ///
    /// Errors: [`ServoError::InvalidParameter`] unless b₀, ω_o, T are finite and > 0.
    pub fn new(b0: f64, omega_o: f64, dt: f64) -> Result<Self, ServoError> {
        positive("eso b0", b0)?;
        positive("eso bandwidth omega_o", omega_o)?;
        positive("eso sample time", dt)?;
        let p = (-omega_o * dt).exp();
        let u = 1.0 - p;
        // 1 − p³ = (1 − p)(1 + p + p²), without cancellation for small ω_o T.
        let l = [
            u * (1.0 + p + p * p),
            1.5 / dt * u * u * (1.0 + p),
            u * u * u / (dt * dt),
        ];
        Ok(Self {
            b0,
            omega_o,
            dt,
            pole: p,
            l,
            inertia: 1.0 / b0,
            damping: 0.0,
            z: [0.0; 3],
        })
    }

    /// The ESO for the rigid-body model of `model`: b₀ = 1/(J₁ + J₂), and T̂_L with the known
    /// viscous term (b₁ + b₂)z₂ removed (module docs).
    ///
    /// Errors: as [`Eso::new`], and [`ServoError::InvalidParameter`] for a bad model.
    pub fn for_plant(model: &TwoMassParams, omega_o: f64, dt: f64) -> Result<Self, ServoError> {
        model.validate()?;
        let mut eso = Self::new(1.0 / model.total_inertia(), omega_o, dt)?;
        eso.inertia = model.total_inertia();
        eso.damping = model.total_damping();
        Ok(eso)
    }

    /// Sets z = [position, velocity, total disturbance] (rad, rad/s, rad/s²).
    pub fn reset(&mut self, position: f64, velocity: f64, total_disturbance: f64) {
        self.z = [position, velocity, total_disturbance];
    }

    /// One predict–correct step (module docs): `measured_position` = y(k) (rad), `input` =
    /// u(k−1) = T_e(k−1) (N·m) held over the last interval. No allocation.
    #[inline]
    pub fn step(&mut self, measured_position: f64, input: f64) {
        let t = self.dt;
        let a = self.b0 * input + self.z[2];
        let p = self.z[0] + t * self.z[1] + 0.5 * t * t * a;
        let v = self.z[1] + t * a;
        let r = measured_position - p;
        self.z = [
            p + self.l[0] * r,
            v + self.l[1] * r,
            self.z[2] + self.l[2] * r,
        ];
    }

    /// z₁, the position estimate, rad.
    pub fn position(&self) -> f64 {
        self.z[0]
    }

    /// z₂, the velocity estimate, rad/s.
    pub fn velocity(&self) -> f64 {
        self.z[1]
    }

    /// z₃, the total-disturbance estimate f̂, rad/s².
    pub fn total_disturbance(&self) -> f64 {
        self.z[2]
    }

    /// T̂_L = −(J₁ + J₂) z₃ − (b₁ + b₂) z₂ (module docs), N·m.
    pub fn load_torque(&self) -> f64 {
        -self.inertia * self.z[2] - self.damping * self.z[1]
    }

    /// The discrete gains L_d (module docs), units [1, s⁻¹, s⁻²].
    pub fn gains(&self) -> [f64; 3] {
        self.l
    }

    /// Gao's continuous gains [3ω_o, 3ω_o², ω_o³] (s⁻¹, s⁻², s⁻³).
    pub fn continuous_gains(&self) -> [f64; 3] {
        let w = self.omega_o;
        [3.0 * w, 3.0 * w * w, w * w * w]
    }

    /// The triple error pole p = e^{−ω_o T}.
    pub fn pole(&self) -> f64 {
        self.pole
    }

    /// The bandwidth ω_o, rad/s.
    pub fn bandwidth(&self) -> f64 {
        self.omega_o
    }

    /// The input gain b₀, rad/s² per N·m.
    pub fn b0(&self) -> f64 {
        self.b0
    }

    /// ω_o = −ln(ρ)/T: the ESO bandwidth whose triple pole equals a given pole modulus ρ ∈ (0, 1)
    /// (used to match the chain's dominant pole, [`super::ObserverChain::dominant_pole_modulus`]).
    ///
    /// Errors: [`ServoError::InvalidParameter`] unless 0 < ρ < 1 and T > 0.
    pub fn bandwidth_for_pole(rho: f64, dt: f64) -> Result<f64, ServoError> {
        positive("eso sample time", dt)?;
        if !(rho > 0.0 && rho < 1.0) {
            return Err(ServoError::InvalidParameter {
                what: "pole modulus",
                value: rho,
                allowed: "0 < rho < 1",
            });
        }
        Ok(-rho.ln() / dt)
    }
}
