//! # bks-observer-tuning
//!
//! The one-knob α-β-γ observer of the paper's section 3.3, in the reading fixed by SPEC §3.
//!
//! * [`Gains`] — the gains (49), (51), (52) from s ∈ (0, 1) or from the tracking index λ (50).
//! * [`s_from_tracking_index`], [`tracking_index_from_s`] — the s ↔ λ relation, accurate for every
//!   λ > 0; [`s_from_tracking_index_paper`] keeps the paper's (53) as a reference.
//! * [`AbgObserver`] — the allocation-free runtime observer with a known input acceleration whose
//!   third state is the residual (disturbance) acceleration.
//!
//! State vector x = [θ, ω, a] (position, velocity, acceleration), measurement y = Hx = θ,
//! constant-acceleration transition F = [[1, T, T²/2], [0, 1, T], [0, 0, 1]], gain K of (49).

#![cfg_attr(not(test), warn(clippy::unwrap_used))]

pub mod error;
pub mod gains;
pub mod jury;
pub mod observer;
pub mod poles;
pub mod riccati;
pub mod s_lambda;
pub mod transfer;
pub mod variance;

pub use error::{Error, Result};
pub use gains::Gains;
pub use jury::{jury_stable, jury_stable_gains, s_is_stable, STABLE_S_INTERVAL};
pub use observer::AbgObserver;
pub use poles::{
    characteristic_polynomial, characteristic_polynomial_54, closed_form_poles, cubic_roots,
    eigenvalue_poles, polynomial_poles, transition_matrix, verify_poles, PoleVerification, C64,
};
pub use riccati::{kalman_gain_for_tracking_index, steady_state_kalman_gain, KalmanSteadyState};
pub use s_lambda::{
    s_from_tracking_index, s_from_tracking_index_paper, tracking_index_from_s,
    PAPER_FORMULA_MAX_LAMBDA,
};
pub use transfer::TransferFunction;
pub use variance::{variance_reduction, VarianceReduction};
