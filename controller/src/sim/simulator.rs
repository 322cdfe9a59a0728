//! The closed-loop simulator: owns time, the plant integration, the zero-order-hold control
//! loop, recording and termination (DESIGN §4).
//!
//! Control step k (t_k = k·dt_c, k = 0..N−1, N = duration/dt_c):
//! 1. reference q_d, q̇_d, q̈_d at t_k; measured position q + noise (if on);
//! 2. `controller.control(..)` → τ_k (checked finite);
//! 3. if k is a multiple of `record_every`: record t_k, q, q̇, q_meas, q_d, q̇_d, q̈_d, τ_k,
//!    τ_d(t_k), u_k = M0⁻¹(τ_k − C0q̇ − G0), the true D(t_k) of (5) for τ_k, and D̂;
//! 4. integrate the plant over [t_k, t_{k+1}] with τ_k held (ZOH) and τ_d(t) evaluated at every
//!    stage: RK4 with dt_c/dt_p fixed substeps, or adaptive Dormand–Prince;
//! 5. check the state: non-finite or beyond [`Limits`] → [`Error::Diverged`].

use super::integrator::{dp_integrate, rk4_step, DpState, IntegratorSpec};
use super::plant::{Plant, PlantWorkspace};
use super::recording::Recording;
use super::scenario::Limits;
use crate::controller::{ControlInput, Controller, Truth};
use crate::error::check_vec;
use crate::noise::MeasurementNoise;
use crate::robot::MAX_DOF;
use crate::trajectory::Trajectory;
use crate::Error;

/// Timing and integration settings of a run.
#[derive(Debug, Clone, PartialEq)]
pub struct SimConfig {
    /// Duration, s (> 0, an integer multiple of `control_dt`).
    pub duration: f64,
    /// Control period, s (> 0).
    pub control_dt: f64,
    /// RK4 step (must divide `control_dt`) or initial Dormand–Prince step, s.
    pub plant_dt: f64,
    /// Integrator.
    pub integrator: IntegratorSpec,
    /// Record every k-th control step (≥ 1).
    pub record_every: usize,
    /// Runaway limits.
    pub limits: Limits,
}

/// Relative tolerance for "is an integer multiple" checks of the time grid: the ratios are
/// formed from decimal inputs, whose rounding is a few ε; 1e-9 accepts those and rejects any
/// real mismatch.
const GRID_RTOL: f64 = 1e-9;

fn integer_ratio(what: &'static str, num: f64, den: f64) -> Result<usize, Error> {
    let r = num / den;
    let k = r.round();
    if k.is_nan() || k < 1.0 || (r - k).abs() > GRID_RTOL * k {
        return Err(Error::InvalidParameter {
            what,
            index: 0,
            value: r,
            allowed: "a positive integer ratio",
        });
    }
    Ok(k as usize)
}

/// The simulator (module docs). Build it with [`crate::Scenario::build`] or [`Simulator::new`],
/// then call [`Simulator::step`] per control period or [`Simulator::run`].
#[derive(Debug, Clone)]
pub struct Simulator {
    plant: Plant,
    reference: Trajectory,
    cfg: SimConfig,
    n: usize,
    steps: usize,
    substeps: usize,
    k: usize,
    q: [f64; MAX_DOF],
    qd: [f64; MAX_DOF],
    tau: [f64; MAX_DOF],
    meas: Option<MeasurementNoise>,
    ws: PlantWorkspace,
    dp: Option<DpState>,
    recording: Recording,
}

impl Simulator {
    /// Validates the configuration and the initial state (q0 rad, qd0 rad/s), and preallocates
    /// the recording.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] for non-positive times, a duration that is not a multiple of
    /// `control_dt`, a `plant_dt` that does not divide `control_dt` (RK4), `record_every` = 0,
    /// bad tolerances or limits; [`Error::WrongLength`] / [`Error::NonFinite`] for the state or
    /// a reference of the wrong DOF.
    pub fn new(
        plant: Plant,
        reference: Trajectory,
        config: SimConfig,
        q0: &[f64],
        qd0: &[f64],
        measurement: Option<MeasurementNoise>,
    ) -> Result<Self, Error> {
        let n = plant.dof();
        check_vec("q0", q0, n)?;
        check_vec("qd0", qd0, n)?;
        if reference.dof() != n {
            return Err(Error::WrongLength {
                what: "reference DOF",
                expected: n,
                got: reference.dof(),
            });
        }
        let bad = |what, value, allowed| {
            Err(Error::InvalidParameter {
                what,
                index: 0,
                value,
                allowed,
            })
        };
        for (what, v) in [
            ("duration", config.duration),
            ("control_dt", config.control_dt),
            ("plant_dt", config.plant_dt),
        ] {
            if !(v > 0.0 && v.is_finite()) {
                return bad(what, v, "finite, > 0 s");
            }
        }
        let steps = integer_ratio("duration / control_dt", config.duration, config.control_dt)?;
        let substeps = match config.integrator {
            IntegratorSpec::Rk4 => {
                integer_ratio("control_dt / plant_dt", config.control_dt, config.plant_dt)?
            }
            IntegratorSpec::DormandPrince { .. } => 1,
        };
        if config.record_every == 0 {
            return bad("record_every", 0.0, ">= 1");
        }
        let l = config.limits;
        if l.q_max.is_nan() || l.qd_max.is_nan() || l.q_max <= 0.0 || l.qd_max <= 0.0 {
            return bad("limits", l.q_max.min(l.qd_max), "> 0");
        }
        let dp = match config.integrator {
            IntegratorSpec::Rk4 => None,
            IntegratorSpec::DormandPrince { rtol, atol } => {
                if !(rtol > 0.0 && rtol.is_finite()) {
                    return bad("rtol", rtol, "finite, > 0");
                }
                if !(atol > 0.0 && atol.is_finite()) {
                    return bad("atol", atol, "finite, > 0");
                }
                Some(DpState {
                    h: config.plant_dt,
                    rtol,
                    atol,
                })
            }
        };
        let samples = steps.div_ceil(config.record_every);
        let (mut q, mut qd) = ([0.0; MAX_DOF], [0.0; MAX_DOF]);
        q[..n].copy_from_slice(q0);
        qd[..n].copy_from_slice(qd0);
        let ws = PlantWorkspace::new(&plant);
        Ok(Simulator {
            plant,
            reference,
            cfg: config,
            n,
            steps,
            substeps,
            k: 0,
            q,
            qd,
            tau: [0.0; MAX_DOF],
            meas: measurement,
            ws,
            dp,
            recording: Recording::with_capacity(n, samples),
        })
    }

    /// The plant.
    pub fn plant(&self) -> &Plant {
        &self.plant
    }

    /// Replaces the plant's external disturbance from now on ([`Plant::set_disturbance`]): the
    /// fork of a reference run into a case run (same seed, same noise realisation, same state,
    /// recording and RNG streams up to this step). Exactly equal to running the case from
    /// t = 0 when called at a step k with k·dt_c ≤ t0 of the new case (τ_d vanishes for
    /// t ≤ t0, so the steps before are identical).
    ///
    /// # Errors
    /// As [`Plant::set_disturbance`].
    pub fn set_disturbance(
        &mut self,
        disturbance: crate::disturbance::Disturbance,
    ) -> Result<(), Error> {
        self.plant.set_disturbance(disturbance)
    }

    /// The configuration.
    pub fn config(&self) -> &SimConfig {
        &self.cfg
    }

    /// Number of joints.
    pub fn dof(&self) -> usize {
        self.n
    }

    /// Control steps done so far.
    pub fn steps_done(&self) -> usize {
        self.k
    }

    /// Total control steps N of the run.
    pub fn total_steps(&self) -> usize {
        self.steps
    }

    /// Current time k·dt_c, s.
    pub fn time(&self) -> f64 {
        self.k as f64 * self.cfg.control_dt
    }

    /// Current true position (rad) and velocity (rad/s).
    pub fn state(&self) -> (&[f64], &[f64]) {
        (&self.q[..self.n], &self.qd[..self.n])
    }

    /// The recording so far.
    pub fn recording(&self) -> &Recording {
        &self.recording
    }

    /// Consumes the simulator, returning the recording.
    pub fn into_recording(self) -> Recording {
        self.recording
    }

    fn check_state(limits: &Limits, t: f64, q: &[f64], qd: &[f64]) -> Result<(), Error> {
        for j in 0..q.len() {
            if !q[j].is_finite()
                || !qd[j].is_finite()
                || q[j].abs() > limits.q_max
                || qd[j].abs() > limits.qd_max
            {
                return Err(Error::Diverged { t, joint: j });
            }
        }
        Ok(())
    }

    /// Advances one control period (steps 1–5 of the module docs). Returns `Ok(false)` once the
    /// run is complete (and does nothing then). Allocation-free.
    ///
    /// # Errors
    /// The controller's error; [`Error::NonFinite`] (`what` = "controller torque") for a
    /// non-finite τ; [`Error::Diverged`]; [`Error::NotPositiveDefinite`];
    /// [`Error::StepTooSmall`].
    pub fn step<C: Controller + ?Sized>(&mut self, controller: &mut C) -> Result<bool, Error> {
        if self.k >= self.steps {
            return Ok(false);
        }
        let n = self.n;
        let dt = self.cfg.control_dt;
        let t = self.k as f64 * dt;
        let (mut qr, mut qdr, mut qddr) = ([0.0; MAX_DOF], [0.0; MAX_DOF], [0.0; MAX_DOF]);
        self.reference.eval(t, &mut qr, &mut qdr, &mut qddr);
        let mut qm = self.q;
        if let Some(m) = &mut self.meas {
            m.add(&mut qm[..n]);
        }
        {
            let input = ControlInput {
                k: self.k,
                t,
                dt,
                q_measured: &qm[..n],
                q_d: &qr[..n],
                qd_d: &qdr[..n],
                qdd_d: &qddr[..n],
                nominal: self.plant.nominal(),
                truth: Truth::new(&self.plant, &self.q[..n], &self.qd[..n], t),
            };
            controller.control(&input, &mut self.tau[..n])?;
        }
        if let Some(index) = self.tau[..n].iter().position(|v| !v.is_finite()) {
            return Err(Error::NonFinite {
                what: "controller torque",
                index,
            });
        }
        let plant = &self.plant;
        let ws = &mut self.ws;
        let tau = self.tau;
        let mut a1 = [0.0; MAX_DOF];
        plant.accel_unchecked(ws, &self.q[..n], &self.qd[..n], &tau[..n], t, &mut a1[..n])?;
        if self.k % self.cfg.record_every == 0 {
            let (mut d, mut u, mut td) = ([0.0; MAX_DOF], [0.0; MAX_DOF], [0.0; MAX_DOF]);
            plant.disturbance_from_accel(
                ws,
                &self.q[..n],
                &self.qd[..n],
                &tau[..n],
                &a1[..n],
                &mut d[..n],
                &mut u[..n],
            )?;
            plant.external_torque(t, &mut td[..n]);
            self.recording.push(
                t,
                [&self.q, &self.qd, &qm, &qr, &qdr, &qddr, &tau, &td, &u, &d],
                controller.estimate(),
            );
        }
        let limits = self.cfg.limits;
        match &mut self.dp {
            None => {
                let h = dt / self.substeps as f64;
                for s in 0..self.substeps {
                    let ts = t + s as f64 * h;
                    if s > 0 {
                        plant.accel_unchecked(
                            ws,
                            &self.q[..n],
                            &self.qd[..n],
                            &tau[..n],
                            ts,
                            &mut a1[..n],
                        )?;
                    }
                    // stages 2–4 reuse the first stage's sin θ, cos θ (angle addition)
                    let anchor = plant.trig_anchor(ws, &self.q[..n]);
                    let mut stage = |ts: f64, q: &[f64], v: &[f64], a: &mut [f64]| {
                        plant.accel_near_unchecked(ws, &anchor, q, v, &tau[..n], ts, a)
                    };
                    rk4_step(n, ts, h, &mut self.q, &mut self.qd, &a1, &mut stage)?;
                    Self::check_state(&limits, ts + h, &self.q[..n], &self.qd[..n])?;
                }
            }
            Some(st) => {
                let mut accel = |ts: f64, q: &[f64], v: &[f64], a: &mut [f64]| {
                    plant.accel_unchecked(ws, q, v, &tau[..n], ts, a)
                };
                let mut check =
                    |ts: f64, q: &[f64], v: &[f64]| Self::check_state(&limits, ts, q, v);
                dp_integrate(
                    n,
                    t,
                    t + dt,
                    &mut self.q,
                    &mut self.qd,
                    st,
                    &mut accel,
                    &mut check,
                )?;
            }
        }
        self.k += 1;
        Ok(true)
    }

    /// Runs to the end (calls [`Simulator::step`] until it returns `false`).
    ///
    /// # Errors
    /// As [`Simulator::step`].
    pub fn run<C: Controller + ?Sized>(&mut self, controller: &mut C) -> Result<(), Error> {
        while self.step(controller)? {}
        Ok(())
    }
}
