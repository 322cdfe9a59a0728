//! Controllers (SPEC §4): the paper's controller (26)–(28) with the observer (27) and a
//! pluggable D̂ ([`PaperController`]), the baselines [`TdoSmc`] (stand-in for \[14\]) and
//! [`Ndob`] (Chen 2000), and construction by CLI name ([`build_controller`]).
//!
//! All controllers implement [`crate::Controller`], run on the position measurement only
//! (`ControlInput::q_measured`; only `oracle` reads `truth`), use computed torque on the
//! nominal model and are allocation-free per step.

#![allow(clippy::needless_range_loop)] // joint-indexed loops over several fixed-size arrays read as the equations

pub mod build;
pub mod error;
pub mod ndob;
pub mod paper;
pub mod settings;
pub mod tdo_smc;

pub use build::{
    build_controller, build_controller_with, paper_config, paper_config_with, run_named,
    AnyController, CONTROLLER_NAMES,
};
pub use error::ControlError;
pub use ndob::{Ndob, NdobConfig};
pub use paper::{DhatSource, PaperConfig, PaperController, PaperGains};
pub use settings::{
    ControlSettings, ControllerSettings, EstimatorSettings, LoopKind, ObserverSettings,
};
pub use tdo_smc::{TdoSmc, TdoSmcConfig};
