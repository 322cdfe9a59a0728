//! Observers of the paper's controller (SPEC §3–4): the output-feedback error observer (27)
//! ([`ErrorObserver`]) and the per-joint α-β-γ observer bank with known input
//! ([`AbgBank`], from `bks-observer-tuning`), whose residual-acceleration state is the raw
//! disturbance estimate of SPEC §4 reading (a).
//!
//! Both are allocation-free per step (fixed-size arrays of [`crate::MAX_DOF`] joints).

#![allow(clippy::needless_range_loop)] // joint-indexed loops over several fixed-size arrays read as the equations

pub mod abg_bank;
pub mod output_feedback;

pub use abg_bank::AbgBank;
pub use output_feedback::{ErrorObserver, ObserverGains, ObserverInput};
