//! Disturbance estimators D̂ of the paper's controller (SPEC §4), behind one interface
//! ([`DisturbanceEstimator`]), each allocation-free per step:
//!
//! | name | what | SPEC §4 |
//! |---|---|---|
//! | `none` ([`NoEstimate`]) | D̂ = 0 | "D̂ = 0, also reported" |
//! | `raw` ([`RawEstimate`]) | D̂ = α-β-γ residual acceleration | without BKS |
//! | `bks-smooth` ([`BksSmooth`]) | positive unit-DC FIR of the raw estimate over a restarting window | reading (a) |
//! | `bks-adaptive` ([`BksAdaptive`]) | D̂ = Ŵᵀ Z(τ), Lyapunov gradient law in s₁ with leakage or projection | reading (b) |
//! | `bks-predict` ([`FirEstimator`]) | BKS at the window's newest end + slope from the operator's own evaluations, lag-corrected to D(k) | reading (a′) |
//! | `bks-composite` ([`BksAdaptive`] with κ) | (b) driven by s₁ and the prediction error r − ŴᵀZ | reading (b′) |
//! | `boxcar` ([`FirEstimator`]) | moving average over the same window | control for (a) |
//! | `lsq-predict` ([`FirEstimator`]) | least-squares line over the window, extrapolated like (a′) | control for (a′) |
//!
//! Operators (BKS with the paper's λ, Stancu (34), …) come from `bks-operators`; the window
//! machinery (weights on window samples, restart rules) is in [`window`].

#![allow(clippy::needless_range_loop)] // joint-indexed loops over several fixed-size arrays read as the equations

pub mod bks_adaptive;
pub mod bks_smooth;
pub mod fir;
pub mod simple;
pub mod spec;
pub mod traits;
pub mod window;

pub use bks_adaptive::{
    BksAdaptive, BksAdaptiveConfig, WeightLaw, COMPOSITE_BOUND, COMPOSITE_KAPPA,
};
pub use bks_smooth::{BksSmooth, BksSmoothConfig};
pub use fir::{residual_lag_samples, FirConfig, FirEstimator, FirKind, FirTable};
pub use simple::{NoEstimate, RawEstimate};
pub use spec::{stancu_paper, Estimator, EstimatorSpec};
pub use traits::{DisturbanceEstimator, EstimatorInput};
pub use window::{RestartRule, Restarter, WindowWeights};
