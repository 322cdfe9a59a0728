//! Second baseline, a **stand-in** for \[14\] (Razmjooei et al. 2022, not public): a
//! time-varying-gain disturbance observer on the rigid-joint model, in the spirit of the
//! manipulator stand-in `crate::control::tdo_smc` (same gain schedule and defaults).
//!
//! # Equations (motor-referred, rad, s, N·m)
//! * Position and velocity: a plain α-β-γ filter on the encoder (no known input, s = 0.55),
//!   θ̂, ω̂ (load = motor: rigid model).
//! * Rigid model (J₁ + J₂)ω̇ = T_e − (b₁ + b₂)ω − T_L, so the "measured" load torque over the
//!   last interval is T_L^m(k) = T_e(k−1) − (b₁ + b₂)ω̂(k) − (J₁ + J₂)(ω̂(k) − ω̂(k−1))/T.
//! * First-order observer dT̂_L/dt = L(t)(T_L − T̂_L) with the time-varying gain
//!   L(t) = L₀ + (L_∞ − L₀)(1 − e^{−t/τ_L}) (a low initial gain against start-up peaking),
//!   discretised exactly with L frozen over a period:
//!   T̂_L(k) = T̂_L(k−1) + (1 − e^{−L(t_k)T})·(T_L^m(k) − T̂_L(k−1)).
//!
//! Defaults: L₀ = 20 s⁻¹, L_∞ = 200 s⁻¹, τ_L = 0.3 s. Allocation-free.

use super::plant::TwoMassParams;
use super::{positive, ServoError};
use bks_observer_tuning::{AbgObserver, Gains};
use serde::{Deserialize, Serialize};

/// Settings of [`TvgDob`] (module docs).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct TvgDobConfig {
    /// Initial gain L₀, s⁻¹ (default 20).
    pub l0: f64,
    /// Final gain L_∞, s⁻¹ (default 200).
    pub l_inf: f64,
    /// Gain time constant τ_L, s (default 0.3).
    pub tau: f64,
    /// s of the α-β-γ position/velocity filter (default 0.55).
    pub s: f64,
}

impl Default for TvgDobConfig {
    fn default() -> Self {
        Self {
            l0: 20.0,
            l_inf: 200.0,
            tau: 0.3,
            s: 0.55,
        }
    }
}

/// The time-varying-gain disturbance observer (module docs).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TvgDob {
    cfg: TvgDobConfig,
    dt: f64,
    inertia: f64,
    damping: f64,
    abg: AbgObserver,
    steps: u64,
    load_torque: f64,
}

impl TvgDob {
    /// A stand-in observer for the rigid-body model of `model`, period `dt` (s).
    ///
    /// Errors: [`ServoError::InvalidParameter`] for a bad model or L₀, L_∞, τ_L not finite and
    /// > 0; [`ServoError::Gains`] for s or T out of range.
    pub fn new(model: &TwoMassParams, cfg: TvgDobConfig, dt: f64) -> Result<Self, ServoError> {
        model.validate()?;
        positive("tvg l0", cfg.l0)?;
        positive("tvg l_inf", cfg.l_inf)?;
        positive("tvg tau", cfg.tau)?;
        let abg = AbgObserver::new(Gains::from_s(cfg.s, dt)?);
        let mut o = Self {
            cfg,
            dt,
            inertia: model.total_inertia(),
            damping: model.total_damping(),
            abg,
            steps: 0,
            load_torque: 0.0,
        };
        o.reset(0.0);
        Ok(o)
    }

    /// Restarts at rest at the encoder reading `position` (rad), T̂_L = 0, t = 0.
    pub fn reset(&mut self, position: f64) {
        self.abg.reset(position, 0.0, 0.0);
        self.steps = 0;
        self.load_torque = 0.0;
    }

    /// One step with y(k) (rad) and T_e(k−1) (N·m) held over the last interval. No allocation.
    #[inline]
    pub fn step(&mut self, measured_position: f64, electromagnetic_torque: f64) {
        let w_prev = self.abg.velocity();
        self.abg.step(measured_position, 0.0);
        self.steps += 1;
        let w = self.abg.velocity();
        let t = self.steps as f64 * self.dt;
        let c = &self.cfg;
        let gain = c.l0 + (c.l_inf - c.l0) * (1.0 - (-t / c.tau).exp());
        let measured =
            electromagnetic_torque - self.damping * w - self.inertia * (w - w_prev) / self.dt;
        self.load_torque += (1.0 - (-gain * self.dt).exp()) * (measured - self.load_torque);
    }

    /// θ̂ (rad).
    pub fn position(&self) -> f64 {
        self.abg.position()
    }

    /// ω̂ (rad/s).
    pub fn velocity(&self) -> f64 {
        self.abg.velocity()
    }

    /// T̂_L (N·m).
    pub fn load_torque(&self) -> f64 {
        self.load_torque
    }
}
