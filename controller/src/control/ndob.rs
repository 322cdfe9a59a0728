//! Baseline: nonlinear disturbance observer with computed torque (Chen, Ballance, Gawthrop,
//! O'Reilly, "A nonlinear disturbance observer for robotic manipulators", IEEE TIE 47(4), 2000),
//! in acceleration (computed-torque) form.
//!
//! # Equations
//! Chen's observer for M(q)q̈ + N(q, q̇) = τ + τ_d is ż = −L z + L(N − τ − p(q̇)),
//! τ̂_d = z + p(q̇), with L = X⁻¹M⁻¹ and dp/dq̇ = L M. Applied to the computed-torque plant
//! q̈ = u + D (SPEC §4) with the choice L = c·I, p(q̇) = c q̇ (Chen's design with X = M0⁻¹/c in
//! acceleration units), the observer is
//!
//! ```text
//! ż = −c z − c (c q̇ + u),   D̂ = z + c q̇     ⇒   dD̂/dt = c (D − D̂)
//! ```
//!
//! a first-order lag of bandwidth c on D, needing no acceleration measurement. q̇ is not
//! measured here (position is the only measurement): it is the α-β-γ velocity ω̂ (s = 0.55).
//! Discretised exactly for inputs held over the period: z(k) = φ z(k−1) − (1 − φ)(c ω̂(k−1) +
//! u(k−1)), φ = e^{−cT}, D̂(k) = z(k) + c ω̂(k); z(0) = −c ω̂(0) so that D̂(0) = 0.
//!
//! Control: u = q̈_d − K_d(ω̂ − q̇_d) − K_p(θ̂ − q_d) − D̂, τ = M0(θ̂)u + C0(θ̂, ω̂)ω̂ + G0(θ̂).
//! Defaults: K_p = 14, K_d = 10 (Table 2, for a like-for-like comparison), c = 200 s⁻¹
//! (5 ms time constant, slower than the α-β-γ's raw estimate so that ω̂'s noise is attenuated).
//! The original paper is public; this is its acceleration-form specialisation, not a copy of
//! its experiments.

use super::error::{check_positive, ControlError};
use super::paper::{check_input, PaperGains};
use crate::controller::{ControlInput, Controller};
use crate::dynamics::rnea;
use crate::observer::AbgBank;
use crate::robot::{Data, Model, MAX_DOF};
use crate::Error;

/// Parameters of [`Ndob`].
#[derive(Debug, Clone, PartialEq)]
pub struct NdobConfig {
    /// K_p, K_d (μ_d unused).
    pub gains: PaperGains,
    /// Observer bandwidth c, s⁻¹.
    pub c: f64,
    /// α-β-γ s for θ̂, ω̂.
    pub s: f64,
}

impl NdobConfig {
    /// K_p = 14, K_d = 10, c = 200 s⁻¹, s = 0.55.
    ///
    /// # Errors
    /// n ∉ 1..=8.
    pub fn default_for(n: usize) -> Result<Self, ControlError> {
        Ok(Self {
            gains: PaperGains::table2(n)?,
            c: 200.0,
            s: 0.55,
        })
    }
}

/// The NDOB computed-torque controller (module docs). Allocation-free per step.
#[derive(Debug, Clone)]
pub struct Ndob {
    n: usize,
    gains: PaperGains,
    c: f64,
    phi: f64,
    abg: AbgBank,
    data: Data,
    z: [f64; MAX_DOF],
    v_prev: [f64; MAX_DOF],
    u_prev: [f64; MAX_DOF],
    d_hat: [f64; MAX_DOF],
    started: bool,
}

impl Ndob {
    /// Builds the controller.
    ///
    /// # Errors
    /// DOF mismatch, c not finite > 0, and the errors of [`AbgBank::new`].
    pub fn new(cfg: &NdobConfig, nominal: &Model, dt: f64) -> Result<Self, ControlError> {
        let n = nominal.dof();
        if cfg.gains.dof() != n {
            return Err(Error::WrongLength {
                what: "controller gains",
                expected: n,
                got: cfg.gains.dof(),
            }
            .into());
        }
        let c = check_positive("ndob_c", cfg.c, "finite > 0 s^-1")?;
        let abg = AbgBank::new(n, cfg.s, dt)?;
        Ok(Self {
            n,
            gains: cfg.gains,
            c,
            phi: (-c * dt).exp(),
            abg,
            data: Data::new(nominal),
            z: [0.0; MAX_DOF],
            v_prev: [0.0; MAX_DOF],
            u_prev: [0.0; MAX_DOF],
            d_hat: [0.0; MAX_DOF],
            started: false,
        })
    }
}

impl Controller for Ndob {
    fn name(&self) -> &'static str {
        "ndob"
    }

    fn control(&mut self, x: &ControlInput<'_>, tau: &mut [f64]) -> Result<(), Error> {
        let n = self.n;
        check_input(n, x, tau)?;
        let (qh, vh, _raw) = self.abg.advance(x.q_measured, x.qd_d, &self.u_prev);
        let mut u = [0.0; MAX_DOF];
        let (c, phi) = (self.c, self.phi);
        for j in 0..n {
            if self.started {
                self.z[j] = phi * self.z[j] - (1.0 - phi) * (c * self.v_prev[j] + self.u_prev[j]);
            } else {
                self.z[j] = -c * vh[j];
            }
            self.d_hat[j] = self.z[j] + c * vh[j];
            u[j] = x.qdd_d[j]
                - self.gains.kd(j) * (vh[j] - x.qd_d[j])
                - self.gains.kp(j) * (qh[j] - x.q_d[j])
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
