//! # bks-controller
//!
//! Manipulator dynamics, disturbances, observers, estimators, controllers and the simulator
//! (SPEC §4).
