//! Disturbance estimators D̂ of the paper's controller (SPEC §4), behind one interface
//! ([`DisturbanceEstimator`]), each allocation-free per step:
//!
//! | name | what | SPEC §4 |
//! |---|---|---|
//! | `none` ([`NoEstimate`]) | D̂ = 0 | "D̂ = 0, also reported" |
//! | `raw` ([`RawEstimate`]) | D̂ = α-β-γ residual acceleration | without BKS |
//! | `bks-smooth` ([`BksSmooth`]) | positive unit-DC FIR of the raw estimate over a restarting window | reading (a) |
//! | `bks-adaptive` ([`BksAdaptive`]) | D̂ = Ŵᵀ Z(τ), Lyapunov gradient law in s₁ with leakage or projection | reading (b) |
//!
//! Operators (BKS with the paper's λ, Stancu (34), …) come from `bks-operators`; the window
//! machinery (weights on window samples, restart rules) is in [`window`].

#![allow(clippy::needless_range_loop)] // joint-indexed loops over several fixed-size arrays read as the equations

pub mod bks_adaptive;
pub mod bks_smooth;
pub mod simple;
pub mod spec;
pub mod traits;
pub mod window;

pub use bks_adaptive::{BksAdaptive, BksAdaptiveConfig, WeightLaw};
pub use bks_smooth::{BksSmooth, BksSmoothConfig};
pub use simple::{NoEstimate, RawEstimate};
pub use spec::{stancu_paper, Estimator, EstimatorSpec};
pub use traits::{DisturbanceEstimator, EstimatorInput};
pub use window::{RestartRule, Restarter, WindowWeights};
