//! # bks-observer-tuning
//!
//! The one-knob α-β-γ observer of the paper's section 3.3, in the reading fixed by SPEC §3.
//!
//! | module | what | equations |
//! |---|---|---|
//! | [`gains`] | [`Gains`] from s ∈ (0, 1) or from λ > 0, K = [α, β/T, 2γ/T²] | (49), (51), (52) |
//! | [`s_lambda`] | s ↔ λ and u = 1 − s ↔ λ, to 2ε for every λ > 0; the paper's Cardano form as reference | (50), (53) |
//! | [`poles`] | closed form, eigenvalues of (I−KH)F, roots of the corrected (54) | (54) |
//! | [`eigen3`] | allocation-free 3×3 real Schur (Francis QR) kernel for the eigenvalue route | |
//! | [`jury`] | Jury's test for any (α, β, γ), and on the factored (54) for s (exact near z = 1); the stability region 0 < s < 1 | |
//! | [`transfer`] | θ̂/θ (55), ω̂/θ, â/θ, filtered and predicted; 1 − G_θ = s²(z−1)³/D | (55) |
//! | [`riccati`] | the steady-state Kalman gain of the constant-acceleration model = K | (50) |
//! | [`variance`] | noise variance-reduction factors | |
//! | [`observer`] | [`AbgObserver`], the runtime step with a known input acceleration | (44) |
//!
//! State x = [θ, ω, a] (position, velocity, acceleration), measurement y = Hx = θ, transition
//! F = [[1, T, T²/2], [0, 1, T], [0, 0, 1]], filter x̂(k) = (I−KH)F x̂(k−1) + K y(k).
//! In the dimensionless state [θ, Tω, T²a/2] the gain is [α, β, γ] and
//! `F′ = [[1,1,1],[0,1,2],[0,0,1]]`, so nothing but the output scaling depends on T.
//!
//! **Transfer functions.** With w = z − 1, (zI − F′)⁻¹ = I/w + N/w² + N²/w³ (F′ = I + N) and
//! Sherman–Morrison on zI − F′ + K′[1 1 1] give z(zI − A′)⁻¹K′ = z·v(w)/D(w) with
//! v = [αw² + (β+γ)w + 2γ, βw² + 2γw, γw²] and D = w³ + (α+β+γ)w² + (β+3γ)w + 2γ, which is
//! z³ + (α+β+γ−3)z² + (3−2α−β+γ)z + (α−1). Then D − z·v₁ = (1−α)w³: the (z−1)³ factor.
//!
//! **Errata handled** (SPEC §3): (53)'s σ is η; (54)'s constant term is s³ + s², not s³ + s³
//! (with the printed one, G_θ(1) = 2(1−s)²/(2(1−s)² + s²) ≠ 1 — see
//! [`poles::characteristic_polynomial_54_as_printed`]).
//!
//! Every input is validated at construction and rejected with a typed [`Error`]; nothing panics
//! on bad input and nothing is clamped.

#![deny(missing_docs)]
#![cfg_attr(not(test), warn(clippy::unwrap_used))]

mod dd;
pub mod eigen3;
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
pub use jury::{jury_stable, jury_stable_gains, jury_stable_s, s_is_stable, STABLE_S_INTERVAL};
pub use observer::AbgObserver;
pub use poles::{
    balanced_transition_matrix, characteristic_polynomial, characteristic_polynomial_54,
    closed_form_poles, cubic_roots, eigenvalue_poles, eigenvalue_poles_nalgebra, polynomial_poles,
    transition_matrix, verify_poles, PoleVerification, C64,
};
pub use riccati::{kalman_gain_for_tracking_index, steady_state_kalman_gain, KalmanSteadyState};
pub use s_lambda::{
    one_minus_s_from_tracking_index, s_from_tracking_index, s_from_tracking_index_paper,
    tracking_index_from_s, MIN_TRACKING_INDEX, PAPER_FORMULA_MAX_LAMBDA,
};
pub use transfer::TransferFunction;
pub use variance::{variance_reduction, VarianceReduction};
