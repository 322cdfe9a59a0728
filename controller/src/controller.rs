//! The [`Controller`] trait: one control step per call; the [`crate::Simulator`] owns time,
//! recording and termination (DESIGN §4 "the executor owns the loop").
//!
//! At control instant t_k = k·dt the simulator hands the controller a [`ControlInput`] and
//! applies the returned torque τ_k as a zero-order hold over [t_k, t_k + dt). A real controller
//! may use only `q_measured`, the reference, `dt`, `t` and the nominal model; the `truth` field
//! is for the `oracle` controller (and for diagnostics) only.

use crate::robot::Model;
use crate::sim::plant::{Plant, PlantWorkspace};
use crate::Error;

/// Everything a controller sees at one control instant.
#[derive(Debug, Clone, Copy)]
pub struct ControlInput<'a> {
    /// Control step index k (t = k·dt).
    pub k: usize,
    /// Time t_k, s.
    pub t: f64,
    /// Control period dt, s.
    pub dt: f64,
    /// Measured position q + measurement noise (when on), rad: the only measurement.
    pub q_measured: &'a [f64],
    /// Reference q_d(t_k), rad.
    pub q_d: &'a [f64],
    /// Reference q̇_d(t_k), rad/s.
    pub qd_d: &'a [f64],
    /// Reference q̈_d(t_k), rad/s².
    pub qdd_d: &'a [f64],
    /// The nominal model (M0, C0, G0 of (2)) the controller may use.
    pub nominal: &'a Model,
    /// Ground truth — **oracle only**.
    pub truth: Truth<'a>,
}

/// Ground truth at the control instant: true state and the exact lumped disturbance D of (5)
/// (acceleration form, [`crate::sim::plant`]). Only the `oracle` controller may use it.
#[derive(Debug, Clone, Copy)]
pub struct Truth<'a> {
    /// True position q, rad.
    pub q: &'a [f64],
    /// True velocity q̇, rad/s.
    pub qd: &'a [f64],
    /// Time, s.
    pub t: f64,
    plant: &'a Plant,
}

impl<'a> Truth<'a> {
    pub(crate) fn new(plant: &'a Plant, q: &'a [f64], qd: &'a [f64], t: f64) -> Self {
        Truth { q, qd, t, plant }
    }

    /// The plant (true and nominal models, τ_d).
    pub fn plant(&self) -> &'a Plant {
        self.plant
    }

    /// True D for the computed-torque input u (τ = M0 u + C0 q̇ + G0): D = q̈_true − u, rad/s².
    /// `ws` is the caller's preallocated [`PlantWorkspace`]. Allocation-free.
    ///
    /// # Errors
    /// As [`Plant::lumped_disturbance_for_u`].
    pub fn disturbance_for_u(
        &self,
        ws: &mut PlantWorkspace,
        u: &[f64],
        d: &mut [f64],
    ) -> Result<(), Error> {
        self.plant
            .lumped_disturbance_for_u(ws, self.q, self.qd, u, self.t, d)
    }

    /// True D for an applied torque τ (N·m): D = q̈_true − M0⁻¹(τ − C0q̇ − G0), rad/s².
    ///
    /// # Errors
    /// As [`Plant::lumped_disturbance`].
    pub fn disturbance_for_torque(
        &self,
        ws: &mut PlantWorkspace,
        tau: &[f64],
        d: &mut [f64],
    ) -> Result<(), Error> {
        self.plant
            .lumped_disturbance(ws, self.q, self.qd, tau, self.t, d)
    }

    /// The torque producing true acceleration `qdd` now: τ = M q̈ + C q̇ + G + F − τ_d(t).
    ///
    /// # Errors
    /// As [`Plant::true_inverse_dynamics`].
    pub fn inverse_dynamics(
        &self,
        ws: &mut PlantWorkspace,
        qdd: &[f64],
        tau: &mut [f64],
    ) -> Result<(), Error> {
        self.plant
            .true_inverse_dynamics(ws, self.q, self.qd, qdd, self.t, tau)
    }
}

/// A discrete-time controller advanced one step per call by the simulator.
pub trait Controller {
    /// Short name (CLI `--controller NAME`, DESIGN §3).
    fn name(&self) -> &'static str;

    /// Computes the torque τ_k (N·m, n entries) for the instant described by `input`.
    /// Called once per control period, in order, k = 0, 1, ….
    ///
    /// # Errors
    /// Any [`Error`]; the simulator stops and returns it.
    fn control(&mut self, input: &ControlInput<'_>, tau_out: &mut [f64]) -> Result<(), Error>;

    /// The current disturbance estimate D̂ (rad/s², acceleration form, n entries) for
    /// recording, or `None` if the controller has no estimator.
    fn estimate(&self) -> Option<&[f64]> {
        None
    }
}

impl<C: Controller + ?Sized> Controller for &mut C {
    fn name(&self) -> &'static str {
        (**self).name()
    }
    fn control(&mut self, input: &ControlInput<'_>, tau_out: &mut [f64]) -> Result<(), Error> {
        (**self).control(input, tau_out)
    }
    fn estimate(&self) -> Option<&[f64]> {
        (**self).estimate()
    }
}

impl<C: Controller + ?Sized> Controller for Box<C> {
    fn name(&self) -> &'static str {
        (**self).name()
    }
    fn control(&mut self, input: &ControlInput<'_>, tau_out: &mut [f64]) -> Result<(), Error> {
        (**self).control(input, tau_out)
    }
    fn estimate(&self) -> Option<&[f64]> {
        (**self).estimate()
    }
}
