//! # bks-controller
//!
//! Manipulator dynamics, disturbances, observers, estimators, controllers and the simulator
//! (SPEC §4).

pub mod dynamics;
pub mod error;
pub mod robot;

pub use error::Error;
pub use robot::{Data, Friction, LinkParams, Model, MAX_DOF};
