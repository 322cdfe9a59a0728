//! Controllers by their CLI name (DESIGN §3): [`build_controller`] and [`AnyController`].

use super::error::ControlError;
use super::ndob::{Ndob, NdobConfig};
use super::paper::{DhatSource, PaperConfig, PaperController};
use super::tdo_smc::{TdoSmc, TdoSmcConfig};
use crate::controller::{ControlInput, Controller};
use crate::estimator::{BksAdaptiveConfig, BksSmoothConfig, EstimatorSpec};
use crate::robot::Model;
use crate::sim::{Recording, Scenario};
use crate::Error;

/// The `--controller` names, in DESIGN §3 order.
pub const CONTROLLER_NAMES: [&str; 7] = [
    "pd",
    "raw",
    "bks-smooth",
    "bks-adaptive",
    "tdo-smc",
    "ndob",
    "oracle",
];

/// Any controller of [`build_controller`] (static dispatch).
#[derive(Debug, Clone)]
pub enum AnyController {
    /// `pd`, `raw`, `bks-smooth`, `bks-adaptive`, `oracle`: the paper's controller (26)–(28).
    Paper(Box<PaperController>),
    /// `tdo-smc`.
    TdoSmc(Box<TdoSmc>),
    /// `ndob`.
    Ndob(Box<Ndob>),
}

/// The paper configuration (Table 2 preset) used for the name `name` ∈ {pd, raw, bks-smooth,
/// bks-adaptive, oracle}, for callers that want to change a parameter before building.
///
/// # Errors
/// [`ControlError::UnknownController`] for other names; n ∉ 1..=8.
pub fn paper_config(name: &str, n: usize) -> Result<PaperConfig, ControlError> {
    let dhat = match name {
        "pd" => DhatSource::Estimator(EstimatorSpec::None),
        "raw" => DhatSource::Estimator(EstimatorSpec::Raw),
        "bks-smooth" => DhatSource::Estimator(EstimatorSpec::BksSmooth(BksSmoothConfig::default())),
        "bks-adaptive" => {
            DhatSource::Estimator(EstimatorSpec::BksAdaptive(BksAdaptiveConfig::default()))
        }
        "oracle" => DhatSource::Oracle,
        _ => {
            return Err(ControlError::UnknownController {
                name: name.to_string(),
            })
        }
    };
    PaperConfig::table2(n, dhat)
}

/// Builds the controller `name` (one of [`CONTROLLER_NAMES`]) with its documented defaults for
/// the nominal model `nominal` at control period `dt` (s):
/// * `pd`, `raw`, `bks-smooth`, `bks-adaptive`, `oracle` — [`PaperController`] with the Table 2
///   preset and D̂ = 0, the α-β-γ residual, reading (a), reading (b), the true D;
/// * `tdo-smc` — [`TdoSmc`] with [`TdoSmcConfig::default`];
/// * `ndob` — [`Ndob`] with [`NdobConfig::default_for`].
///
/// # Errors
/// [`ControlError::UnknownController`], and any construction error.
pub fn build_controller(
    name: &str,
    nominal: &Model,
    dt: f64,
) -> Result<AnyController, ControlError> {
    let n = nominal.dof();
    Ok(match name {
        "tdo-smc" => AnyController::TdoSmc(Box::new(TdoSmc::new(
            &TdoSmcConfig::default(),
            nominal,
            dt,
        )?)),
        "ndob" => AnyController::Ndob(Box::new(Ndob::new(
            &NdobConfig::default_for(n)?,
            nominal,
            dt,
        )?)),
        _ => AnyController::Paper(Box::new(PaperController::new(
            &paper_config(name, n)?,
            nominal,
            dt,
        )?)),
    })
}

/// Builds `scenario`, runs the controller `name` (defaults of [`build_controller`]) to the end
/// and returns the [`Recording`] (q, q̇, q_meas, q_d, q̇_d, q̈_d, τ, τ_d, u, D, D̂ at every
/// recorded control step).
///
/// # Errors
/// Scenario validation, [`ControlError::UnknownController`], construction errors, and the
/// simulator's runtime errors (e.g. `Error::Diverged`) as [`ControlError::Model`].
pub fn run_named(scenario: &Scenario, name: &str) -> Result<Recording, ControlError> {
    let mut sim = scenario.build()?;
    let mut ctl = build_controller(name, sim.plant().nominal(), scenario.control_dt)?;
    sim.run(&mut ctl)?;
    Ok(sim.into_recording())
}

impl Controller for AnyController {
    fn name(&self) -> &'static str {
        match self {
            AnyController::Paper(c) => c.name(),
            AnyController::TdoSmc(c) => c.name(),
            AnyController::Ndob(c) => c.name(),
        }
    }
    #[inline]
    fn control(&mut self, input: &ControlInput<'_>, tau_out: &mut [f64]) -> Result<(), Error> {
        match self {
            AnyController::Paper(c) => c.control(input, tau_out),
            AnyController::TdoSmc(c) => c.control(input, tau_out),
            AnyController::Ndob(c) => c.control(input, tau_out),
        }
    }
    fn estimate(&self) -> Option<&[f64]> {
        match self {
            AnyController::Paper(c) => c.estimate(),
            AnyController::TdoSmc(c) => c.estimate(),
            AnyController::Ndob(c) => c.estimate(),
        }
    }
}
