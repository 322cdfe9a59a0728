//! The two-mass servo joint (paper section 3.3; brief of issue 5 item 5).
//!
//! ```text
//! T_s = K_s(θ_m − θ_l) + c_s(ω_m − ω_l)          shaft torque
//! J₁ θ̈_m = T_e − T_s − b₁ ω_m                     motor side (the model behind (44), (45))
//! J₂ θ̈_l = T_s − T_L − b₂ ω_l                     load side  (the model behind (46), (47))
//! ```
//!
//! State (θ_m, ω_m, θ_l, ω_l) in rad, rad/s; inputs T_e (electromagnetic torque, known from the
//! q-axis current) and T_L (load torque, the disturbance) in N·m. Only θ_m is measured (motor
//! encoder). Everything is **motor-referred**: load inertia J₂ = J_load/N², load damping
//! b₂ = b_load/N², shaft stiffness K_s = K_hd/N², load angle θ_l = N·(output angle), load torque
//! T_L = (output torque)/N, for a gear ratio N.

use super::{non_negative, positive, ServoError};
use serde::{Deserialize, Serialize};

/// Physical parameters of the two-mass joint, motor-referred (module docs), as scenario data.
///
/// Defaults ([`TwoMassParams::harmonic_drive`]): a 200 W-class servo motor with a size-25,
/// 100:1 harmonic drive and a robot-link load:
///
/// | field | value | origin |
/// |---|---|---|
/// | `j1` | 2.0e-4 kg·m² | rotor + wave generator; PUMA 560 J_m = 200e-6 (SPEC §4 table) |
/// | `b1` | 1.0e-3 N·m·s/rad | motor viscous; PUMA 560 B = 0.8e-3…1.5e-3 (SPEC §4 table) |
/// | `j2` | 1.5e-4 kg·m² | link inertia 1.5 kg·m² at the output, / N² = 1e4 |
/// | `b2` | 5.0e-4 N·m·s/rad | 5 N·m·s/rad at the output, / N² |
/// | `ks` | 3.1 N·m/rad | harmonic-drive torsional stiffness ≈ 3.1e4 N·m/rad at the output (order of a size-25 catalogue K1), / N² |
/// | `cs` | 1.6e-3 N·m·s/rad | damping ratio ζ = c_s/(2 ω_r J_eq) ≈ 0.05 (harmonic drives: 0.05–0.1) |
///
/// Resonance ω_r = √(K_s(1/J₁ + 1/J₂)) = 190 rad/s (30.3 Hz); anti-resonance √(K_s/J₂) =
/// 144 rad/s (22.9 Hz). The numbers are representative, not a specific product.
///
/// Validation ([`TwoMassParams::validate`]): J₁, J₂, K_s finite and > 0; b₁, b₂, c_s finite and
/// ≥ 0 (c_s = 0 is the undamped shaft; (48) then degenerates to Δθ = T̂_s/K_s).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct TwoMassParams {
    /// Motor inertia J₁, kg·m².
    pub j1: f64,
    /// Motor viscous friction b₁, N·m·s/rad.
    pub b1: f64,
    /// Load inertia J₂ (motor-referred), kg·m².
    pub j2: f64,
    /// Load viscous friction b₂ (motor-referred), N·m·s/rad.
    pub b2: f64,
    /// Shaft stiffness K_s (motor-referred), N·m/rad.
    pub ks: f64,
    /// Shaft damping c_s (motor-referred), N·m·s/rad.
    pub cs: f64,
}

impl Default for TwoMassParams {
    fn default() -> Self {
        Self::harmonic_drive()
    }
}

impl TwoMassParams {
    /// The documented default joint (type docs): a 100:1 harmonic-drive joint, resonance 30.3 Hz.
    pub const fn harmonic_drive() -> Self {
        Self {
            j1: 2.0e-4,
            b1: 1.0e-3,
            j2: 1.5e-4,
            b2: 5.0e-4,
            ks: 3.1,
            cs: 1.6e-3,
        }
    }

    /// Checks the ranges of the type docs.
    ///
    /// Errors: [`ServoError::InvalidParameter`] naming the first bad field.
    pub fn validate(&self) -> Result<(), ServoError> {
        positive("j1", self.j1)?;
        positive("j2", self.j2)?;
        positive("ks", self.ks)?;
        non_negative("b1", self.b1)?;
        non_negative("b2", self.b2)?;
        non_negative("cs", self.cs)?;
        Ok(())
    }

    /// J₁ + J₂, the rigid-body inertia, kg·m² (b₀ = 1/(J₁ + J₂) of the ESO baseline).
    pub fn total_inertia(&self) -> f64 {
        self.j1 + self.j2
    }

    /// b₁ + b₂, the rigid-body viscous friction, N·m·s/rad.
    pub fn total_damping(&self) -> f64 {
        self.b1 + self.b2
    }

    /// The resonance ω_r = √(K_s(1/J₁ + 1/J₂)), rad/s.
    pub fn resonance(&self) -> f64 {
        (self.ks * (1.0 / self.j1 + 1.0 / self.j2)).sqrt()
    }

    /// The shaft torque T_s = K_s(θ_m − θ_l) + c_s(ω_m − ω_l), N·m.
    pub fn shaft_torque(&self, x: &TwoMassState) -> f64 {
        self.ks * (x.theta_m - x.theta_l) + self.cs * (x.omega_m - x.omega_l)
    }

    /// The state derivative of the module-docs equations for torques T_e, T_L (N·m).
    pub fn derivative(&self, x: &TwoMassState, t_e: f64, t_l: f64) -> TwoMassState {
        let t_s = self.shaft_torque(x);
        TwoMassState {
            theta_m: x.omega_m,
            omega_m: (t_e - t_s - self.b1 * x.omega_m) / self.j1,
            theta_l: x.omega_l,
            omega_l: (t_s - t_l - self.b2 * x.omega_l) / self.j2,
        }
    }
}

/// The plant state (θ_m, ω_m, θ_l, ω_l): rad, rad/s, rad, rad/s (motor-referred).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct TwoMassState {
    /// Motor angle θ_m, rad.
    pub theta_m: f64,
    /// Motor speed ω_m, rad/s.
    pub omega_m: f64,
    /// Load angle θ_l (motor-referred), rad.
    pub theta_l: f64,
    /// Load speed ω_l (motor-referred), rad/s.
    pub omega_l: f64,
}

impl TwoMassState {
    fn axpy(&self, h: f64, d: &TwoMassState) -> TwoMassState {
        TwoMassState {
            theta_m: self.theta_m + h * d.theta_m,
            omega_m: self.omega_m + h * d.omega_m,
            theta_l: self.theta_l + h * d.theta_l,
            omega_l: self.omega_l + h * d.omega_l,
        }
    }

    /// True if all four entries are finite.
    pub fn is_finite(&self) -> bool {
        self.theta_m.is_finite()
            && self.omega_m.is_finite()
            && self.theta_l.is_finite()
            && self.omega_l.is_finite()
    }

    /// The static equilibrium at rest under a constant load torque T_L balanced by T_e = T_L:
    /// θ_m = `theta_m`, θ_l = θ_m − T_L/K_s, ω = 0.
    pub fn equilibrium(params: &TwoMassParams, theta_m: f64, load_torque: f64) -> Self {
        Self {
            theta_m,
            omega_m: 0.0,
            theta_l: theta_m - load_torque / params.ks,
            omega_l: 0.0,
        }
    }
}

/// The two-mass plant integrated by classical RK4 with a fixed step `h` (s).
///
/// T_e is held constant over a step (zero-order hold from the controller); T_L(t) is evaluated
/// at the RK4 stage times t, t + h/2, t + h (so a smooth or band-limited T_L is integrated to
/// fourth order). Allocation-free.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TwoMassPlant {
    params: TwoMassParams,
    h: f64,
}

impl TwoMassPlant {
    /// A plant with validated parameters and RK4 step `h` in s.
    ///
    /// Errors: [`ServoError::InvalidParameter`] for a bad parameter (see
    /// [`TwoMassParams::validate`]) or `h` not finite and > 0.
    pub fn new(params: TwoMassParams, h: f64) -> Result<Self, ServoError> {
        params.validate()?;
        positive("plant step", h)?;
        Ok(Self { params, h })
    }

    /// The parameters.
    pub fn params(&self) -> &TwoMassParams {
        &self.params
    }

    /// The RK4 step h, s.
    pub fn step_size(&self) -> f64 {
        self.h
    }

    /// One RK4 step from time `t` (s): x(t) → x(t + h), with T_e held and T_L = `load_torque(τ)`.
    #[inline]
    pub fn step<F: FnMut(f64) -> f64>(
        &self,
        x: &mut TwoMassState,
        t: f64,
        t_e: f64,
        mut load_torque: F,
    ) {
        let (p, h) = (&self.params, self.h);
        let tl0 = load_torque(t);
        let tl_half = load_torque(t + 0.5 * h);
        let tl1 = load_torque(t + h);
        let k1 = p.derivative(x, t_e, tl0);
        let k2 = p.derivative(&x.axpy(0.5 * h, &k1), t_e, tl_half);
        let k3 = p.derivative(&x.axpy(0.5 * h, &k2), t_e, tl_half);
        let k4 = p.derivative(&x.axpy(h, &k3), t_e, tl1);
        let w = h / 6.0;
        x.theta_m += w * (k1.theta_m + 2.0 * k2.theta_m + 2.0 * k3.theta_m + k4.theta_m);
        x.omega_m += w * (k1.omega_m + 2.0 * k2.omega_m + 2.0 * k3.omega_m + k4.omega_m);
        x.theta_l += w * (k1.theta_l + 2.0 * k2.theta_l + 2.0 * k3.theta_l + k4.theta_l);
        x.omega_l += w * (k1.omega_l + 2.0 * k2.omega_l + 2.0 * k3.omega_l + k4.omega_l);
    }
}
