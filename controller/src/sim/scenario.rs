//! Scenario data (serde, `deny_unknown_fields`): everything that defines one closed-loop run
//! except the controller. Defaults reproduce SPEC §4's reference run on the PUMA 560.
//!
//! ```toml
//! robot = "puma560"            # preset, or give an inline [robot_model] (crate::robot::toml)
//! duration = 10.0              # s
//! control_dt = 1e-3            # s (1 kHz)
//! plant_dt = 5e-4              # s, RK4 step; must divide control_dt
//! integrator = { kind = "rk4" }   # or { kind = "dormand_prince", rtol = 1e-9, atol = 1e-12 }
//! record_every = 1             # record every k-th control step
//! friction = { viscous = true, coulomb = true }   # true plant's friction; add smoothing = v_s
//!                              # (rad/s) for tanh(q̇/v_s) Coulomb instead of sign
//! initial_offset = [0.05, 0.05, 0.05, 0.0, 0.0, 0.0]   # q(0) − q_d(0), rad
//!
//! [nominal]                    # M0: masses/inertias × U[1 − spread, 1 + spread], no friction
//! seed = 1
//! spread = 0.2
//! armature = false             # true: G²J_m perturbed too
//!
//! [reference]                  # crate::trajectory::TrajectorySpec
//! kind = "reference_run"
//!
//! [disturbance]                # crate::disturbance::DisturbanceSpec
//! case = 2
//!
//! [noise]                      # crate::noise::NoiseSpec
//! vibration = false
//! measurement = false
//!
//! [limits]                     # runaway detection → Error::Diverged
//! q_max = 1000.0
//! qd_max = 1000.0
//!
//! [observer]                   # crate::control::settings (controller-side keys; all optional)
//! s = 0.55
//! [controller]
//! loop = "paper"
//! [estimator]
//! window = 42
//! ```

use super::integrator::IntegratorSpec;
use super::plant::Plant;
use super::simulator::{SimConfig, Simulator};
use crate::control::settings::{
    ControlSettings, ControllerSettings, EstimatorSettings, ObserverSettings,
};
use crate::disturbance::{Disturbance, DisturbanceSpec};
use crate::noise::{MeasurementNoise, NoiseSpec, VibrationNoise};
use crate::nominal::{nominal_model, NominalSpec};
use crate::robot::{presets, Friction, Model, ModelFile};
use crate::trajectory::{Trajectory, TrajectorySpec};
use crate::Error;
use serde::{Deserialize, Serialize};

/// Runaway limits: the run stops with [`Error::Diverged`] when |q_j| > `q_max` (rad) or
/// |q̇_j| > `qd_max` (rad/s), or any state entry is non-finite.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Limits {
    /// Position bound, rad (default 1000).
    #[serde(default = "big")]
    pub q_max: f64,
    /// Velocity bound, rad/s (default 1000).
    #[serde(default = "big")]
    pub qd_max: f64,
}

fn big() -> f64 {
    1000.0
}

impl Default for Limits {
    fn default() -> Self {
        Limits {
            q_max: 1000.0,
            qd_max: 1000.0,
        }
    }
}

/// One closed-loop run (module docs show the TOML form).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Scenario {
    /// Preset robot name (`puma560`, `planar2`); ignored when `robot_model` is given.
    #[serde(default = "puma")]
    pub robot: String,
    /// Inline user model (takes precedence over `robot`).
    #[serde(default)]
    pub robot_model: Option<ModelFile>,
    /// Duration, s.
    #[serde(default = "ten")]
    pub duration: f64,
    /// Control period, s.
    #[serde(default = "ms")]
    pub control_dt: f64,
    /// Plant step (RK4) or initial step (Dormand–Prince), s.
    #[serde(default = "half_ms")]
    pub plant_dt: f64,
    /// Integrator.
    #[serde(default)]
    pub integrator: IntegratorSpec,
    /// Record every k-th control step (≥ 1).
    #[serde(default = "one")]
    pub record_every: usize,
    /// Friction of the true plant.
    #[serde(default = "fric")]
    pub friction: Friction,
    /// Nominal-model perturbation.
    #[serde(default)]
    pub nominal: NominalSpec,
    /// Reference trajectory.
    #[serde(default)]
    pub reference: TrajectorySpec,
    /// q(0) − q_d(0), rad (default 0.05 on joints 1–3, 0 elsewhere).
    #[serde(default)]
    pub initial_offset: Option<Vec<f64>>,
    /// q̇(0) − q̇_d(0), rad/s (default 0).
    #[serde(default)]
    pub initial_velocity_offset: Option<Vec<f64>>,
    /// External disturbance case.
    #[serde(default)]
    pub disturbance: DisturbanceSpec,
    /// Noise.
    #[serde(default)]
    pub noise: NoiseSpec,
    /// Runaway limits.
    #[serde(default)]
    pub limits: Limits,
    /// `[observer]` keys (crate::control::settings).
    #[serde(default)]
    pub observer: ObserverSettings,
    /// `[controller]` keys (crate::control::settings).
    #[serde(default)]
    pub controller: ControllerSettings,
    /// `[estimator]` keys (crate::control::settings).
    #[serde(default)]
    pub estimator: EstimatorSettings,
}

fn puma() -> String {
    "puma560".into()
}
fn ten() -> f64 {
    10.0
}
fn ms() -> f64 {
    1e-3
}
fn half_ms() -> f64 {
    5e-4
}
fn one() -> usize {
    1
}
fn fric() -> Friction {
    Friction::ON
}

impl Default for Scenario {
    /// SPEC §4 reference run: PUMA 560, 10 s, 1 kHz control, RK4 at 0.5 ms, friction on,
    /// nominal seed 1 (±20 %), no disturbance, no noise.
    fn default() -> Self {
        Scenario {
            robot: puma(),
            robot_model: None,
            duration: 10.0,
            control_dt: 1e-3,
            plant_dt: 5e-4,
            integrator: IntegratorSpec::Rk4,
            record_every: 1,
            friction: Friction::ON,
            nominal: NominalSpec::default(),
            reference: TrajectorySpec::default(),
            initial_offset: None,
            initial_velocity_offset: None,
            disturbance: DisturbanceSpec::default(),
            noise: NoiseSpec::default(),
            limits: Limits::default(),
            observer: ObserverSettings::default(),
            controller: ControllerSettings::default(),
            estimator: EstimatorSettings::default(),
        }
    }
}

impl Scenario {
    /// Parses a scenario from TOML (unknown keys are errors).
    ///
    /// # Errors
    /// [`Error::Parse`].
    pub fn from_toml_str(text: &str) -> Result<Self, Error> {
        toml::from_str(text).map_err(|e| Error::Parse {
            what: "scenario",
            message: e.message().to_string(),
        })
    }

    /// The `[observer]`, `[controller]` and `[estimator]` keys together.
    pub fn control_settings(&self) -> ControlSettings {
        ControlSettings {
            observer: self.observer,
            controller: self.controller.clone(),
            estimator: self.estimator,
        }
    }

    /// The true robot model (with this scenario's friction switch).
    ///
    /// # Errors
    /// [`Error::UnknownRobot`] and the errors of [`Model::new`].
    pub fn true_model(&self) -> Result<Model, Error> {
        self.friction.validate()?;
        let m = match &self.robot_model {
            Some(f) => Model::new(&f.name, &f.link, f.gravity, f.friction)?,
            None => presets::by_name(&self.robot)?,
        };
        Ok(m.with_friction(self.friction))
    }

    /// Builds the plant (true model, nominal model, disturbance, vibration noise).
    ///
    /// # Errors
    /// Any validation error of the parts.
    pub fn plant(&self) -> Result<Plant, Error> {
        let truth = self.true_model()?;
        let n = truth.dof();
        let nominal = nominal_model(&truth, &self.nominal)?;
        let dist = Disturbance::new(&self.disturbance, n)?;
        let vib = if self.noise.vibration {
            let grid = 0.5 * self.plant_dt;
            Some(VibrationNoise::new(
                &self.noise,
                n,
                grid,
                self.duration + self.control_dt,
            )?)
        } else {
            None
        };
        Plant::new(truth, nominal, dist, vib)
    }

    /// Builds the simulator for this scenario (validates everything).
    ///
    /// # Errors
    /// Any validation error; see [`Simulator::new`].
    pub fn build(&self) -> Result<Simulator, Error> {
        let plant = self.plant()?;
        let n = plant.dof();
        let reference = Trajectory::new(&self.reference, n)?;
        let (mut q0, mut qd0, mut x) = (
            [0.0; crate::MAX_DOF],
            [0.0; crate::MAX_DOF],
            [0.0; crate::MAX_DOF],
        );
        reference.eval(0.0, &mut q0, &mut qd0, &mut x);
        let off = match &self.initial_offset {
            Some(o) => o.clone(),
            None => (0..n).map(|i| if i < 3 { 0.05 } else { 0.0 }).collect(),
        };
        crate::error::check_vec("initial_offset", &off, n)?;
        let voff = self
            .initial_velocity_offset
            .clone()
            .unwrap_or_else(|| vec![0.0; n]);
        crate::error::check_vec("initial_velocity_offset", &voff, n)?;
        for i in 0..n {
            q0[i] += off[i];
            qd0[i] += voff[i];
        }
        let meas = if self.noise.measurement {
            Some(MeasurementNoise::new(
                self.noise.measurement_sigma,
                self.noise.measurement_seed,
            )?)
        } else {
            None
        };
        let cfg = SimConfig {
            duration: self.duration,
            control_dt: self.control_dt,
            plant_dt: self.plant_dt,
            integrator: self.integrator.clone(),
            record_every: self.record_every,
            limits: self.limits,
        };
        Simulator::new(plant, reference, cfg, &q0[..n], &qd0[..n], meas)
    }
}
