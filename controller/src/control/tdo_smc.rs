//! Baseline **stand-in** for \[14\] (Razmjooei et al. 2022): a time-varying-gain disturbance
//! observer with a finite-time sliding-mode law. The original's equations are not available to
//! this project; this is a design in its spirit, labelled as a stand-in.
//!
//! # Equations (per joint, rad, s)
//! Errors from the α-β-γ estimates (s = 0.55): e = θ̂ − q_d, ė = ω̂ − q̇_d.
//!
//! * Sliding variable: σ = ė + λ e.
//! * Finite-time (power-rate) reaching law: u = q̈_d − λ ė − k₁ σ − k₂ |σ|^r sign σ − D̂,
//!   0 < r < 1; with D̂ = D, σ̇ = −k₁σ − k₂|σ|^r sign σ reaches σ = 0 in finite time
//!   t ≤ ln(1 + k₁|σ(0)|^{1−r}/k₂)/(k₁(1 − r)), and then e → 0 with rate λ. The law is
//!   continuous (no switching), so chattering stays bounded by the sampling.
//! * Time-varying-gain disturbance observer: dD̂/dt = L(t)(D − D̂) with
//!   L(t) = L₀ + (L_∞ − L₀)(1 − e^{−t/τ_L}): a low initial gain suppresses the start-up peaking
//!   of the observer, the gain then rises to L_∞. Realised without acceleration measurement in
//!   the discrete velocity-difference form (inputs held over a period, L frozen per period):
//!   D̂(k) = D̂(k−1) + (1 − e^{−L(t_k)T})·[(ω̂(k) − ω̂(k−1))/T − u(k−1) − D̂(k−1)].
//!
//! Defaults: λ = 5 − √11 ≈ 1.683 s⁻¹ and k₁ = 5 + √11 ≈ 8.317 s⁻¹, so that the linear part
//! (λk₁ = 14 = K_p, λ + k₁ = 10 = K_d) equals Table 2's PD gains; k₂ = 2 (rad/s)^{1−r}/s, r = 0.5;
//! L₀ = 20 s⁻¹, L_∞ = 200 s⁻¹, τ_L = 0.3 s. Torque: τ = M0(θ̂)u + C0(θ̂, ω̂)ω̂ + G0(θ̂).

use super::error::{check_positive, check_range, ControlError};
use super::paper::check_input;
use crate::controller::{ControlInput, Controller};
use crate::dynamics::rnea;
use crate::observer::AbgBank;
use crate::robot::{Data, Model, MAX_DOF};
use crate::Error;

/// Parameters of [`TdoSmc`] (module docs for units and defaults).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TdoSmcConfig {
    /// Surface slope λ, s⁻¹.
    pub lambda: f64,
    /// Linear reaching gain k₁, s⁻¹.
    pub k1: f64,
    /// Power-rate reaching gain k₂.
    pub k2: f64,
    /// Power r ∈ (0, 1).
    pub r: f64,
    /// Initial observer gain L₀, s⁻¹.
    pub l0: f64,
    /// Final observer gain L_∞, s⁻¹.
    pub l_inf: f64,
    /// Gain time constant τ_L, s.
    pub tau_l: f64,
    /// α-β-γ s.
    pub s: f64,
}

impl Default for TdoSmcConfig {
    fn default() -> Self {
        let r11 = 11f64.sqrt();
        Self {
            lambda: 5.0 - r11,
            k1: 5.0 + r11,
            k2: 2.0,
            r: 0.5,
            l0: 20.0,
            l_inf: 200.0,
            tau_l: 0.3,
            s: 0.55,
        }
    }
}

/// The TDO-SMC stand-in controller. Allocation-free per step.
#[derive(Debug, Clone)]
pub struct TdoSmc {
    n: usize,
    cfg: TdoSmcConfig,
    dt: f64,
    abg: AbgBank,
    data: Data,
    v_prev: [f64; MAX_DOF],
    u_prev: [f64; MAX_DOF],
    d_hat: [f64; MAX_DOF],
    started: bool,
}

impl TdoSmc {
    /// Builds the controller.
    ///
    /// # Errors
    /// Any gain not finite > 0, r ∉ (0, 1), L_∞ < L₀, and the errors of [`AbgBank::new`].
    pub fn new(cfg: &TdoSmcConfig, nominal: &Model, dt: f64) -> Result<Self, ControlError> {
        let n = nominal.dof();
        check_positive("tdo_lambda", cfg.lambda, "finite > 0 s^-1")?;
        check_positive("tdo_k1", cfg.k1, "finite > 0 s^-1")?;
        check_positive("tdo_k2", cfg.k2, "finite > 0")?;
        check_range(
            "tdo_r",
            cfg.r,
            f64::MIN_POSITIVE,
            1.0 - f64::EPSILON,
            "0 < r < 1",
        )?;
        check_positive("tdo_l0", cfg.l0, "finite > 0 s^-1")?;
        check_range(
            "tdo_l_inf",
            cfg.l_inf,
            cfg.l0,
            f64::MAX,
            ">= tdo_l0, finite",
        )?;
        check_positive("tdo_tau_l", cfg.tau_l, "finite > 0 s")?;
        let abg = AbgBank::new(n, cfg.s, dt)?;
        Ok(Self {
            n,
            cfg: *cfg,
            dt,
            abg,
            data: Data::new(nominal),
            v_prev: [0.0; MAX_DOF],
            u_prev: [0.0; MAX_DOF],
            d_hat: [0.0; MAX_DOF],
            started: false,
        })
    }
}

impl Controller for TdoSmc {
    fn name(&self) -> &'static str {
        "tdo-smc"
    }

    fn control(&mut self, x: &ControlInput<'_>, tau: &mut [f64]) -> Result<(), Error> {
        let n = self.n;
        check_input(n, x, tau)?;
        let (qh, vh, _raw) = self.abg.advance(x.q_measured, x.qd_d, &self.u_prev);
        let mut u = [0.0; MAX_DOF];
        let c = &self.cfg;
        let l = c.l0 + (c.l_inf - c.l0) * (1.0 - (-x.t / c.tau_l).exp());
        let g = 1.0 - (-l * self.dt).exp();
        for j in 0..n {
            if self.started {
                let acc = (vh[j] - self.v_prev[j]) / self.dt;
                self.d_hat[j] += g * (acc - self.u_prev[j] - self.d_hat[j]);
            }
            let e = qh[j] - x.q_d[j];
            let ed = vh[j] - x.qd_d[j];
            let sigma = ed + c.lambda * e;
            u[j] = x.qdd_d[j]
                - c.lambda * ed
                - c.k1 * sigma
                - c.k2 * sigma.abs().powf(c.r) * sigma.signum()
                - self.d_hat[j];
            self.v_prev[j] = vh[j];
            self.u_prev[j] = u[j];
        }
        self.started = true;
        rnea(x.nominal, &mut self.data, &qh[..n], &vh[..n], &u[..n], tau)
    }

    fn estimate(&self) -> Option<&[f64]> {
        Some(&self.d_hat[..self.n])
    }
}
