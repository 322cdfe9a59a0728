//! # bks-controller
//!
//! The plant side of the bks toolkit (SPEC §4): robot models, rigid-body dynamics, reference
//! trajectories, disturbances and noise, the nominal-vs-true model split, and a closed-loop
//! simulator that owns the loop. Observers, estimators and the paper's controllers build on the
//! [`Controller`] trait (modules `observer/`, `estimator/`, `control/`, `servo/` are reserved for
//! them).
//!
//! ## Models and dynamics (Model/Data split)
//! - [`Model`]: immutable standard-DH revolute chain (masses, COMs, inertia tensors, armature
//!   G²J_m, viscous + Coulomb friction switchable via [`Friction`]); presets
//!   [`robot::presets::puma560`] and [`robot::presets::planar2`]; TOML files via
//!   [`Model::from_toml_str`]. At most [`MAX_DOF`] joints.
//! - [`Data`]: preallocated workspace; every kernel in [`dynamics`] is
//!   `fn(&Model, &mut Data, inputs…, out: &mut [f64]) -> Result<(), Error>` and allocation-free:
//!   [`dynamics::rnea`] (τ = Mq̈ + Cq̇ + G + F), [`dynamics::gravity`],
//!   [`dynamics::coriolis_vector`] (Cq̇), [`dynamics::coriolis_matrix`] (Christoffel C),
//!   [`dynamics::friction`], [`dynamics::bias`], [`dynamics::mass_matrix`] (CRBA),
//!   [`dynamics::forward_dynamics`] (Cholesky), [`dynamics::solve_mass`], [`dynamics::energy`].
//!
//! ## The lumped disturbance D of (5) — acceleration form
//! With the nominal model (M0, C0, G0, no friction; [`nominal::nominal_model`]) and a computed
//! torque τ = M0(q)·u + C0(q,q̇)q̇ + G0(q), the plant gives q̈ = u + D, i.e.
//! **D := q̈_true − M0⁻¹(τ − C0q̇ − G0)**, q̈_true from the true model with friction and τ_d(t).
//! Exact, allocation-free evaluations: [`Plant::lumped_disturbance`] (given τ),
//! [`Plant::lumped_disturbance_for_u`] (given u), [`Plant::lumped_disturbance_torque`]
//! (torque form D_τ = M0·D). The simulator records D at every recorded sample for the applied
//! ZOH torque ([`Signal::D`]), next to u ([`Signal::U`]) and the controller's D̂
//! ([`Signal::DHat`]).
//!
//! ## Closed loop
//! - [`Controller`]: `control(&mut self, &ControlInput, tau_out)` once per control period, and
//!   `estimate() -> Option<&[f64]>` (D̂ for recording). [`ControlInput`] carries t, dt, the
//!   **measured** position (noise when on), the reference q_d, q̇_d, q̈_d, the nominal model,
//!   and a [`Truth`] (true q, q̇, exact D for any u or τ) that only the oracle may use.
//! - Reference controllers: [`ComputedTorquePd`] (`pd`, D̂ = 0) and [`OracleComputedTorque`]
//!   (`oracle`, true D fed in).
//! - [`Scenario`] (serde, `deny_unknown_fields`; defaults = SPEC §4 reference run) →
//!   [`Scenario::build`] → [`Simulator`]; [`Simulator::step`] / [`Simulator::run`] →
//!   [`Recording`] (time vector + per-signal matrices, [`Recording::write_csv`]).
//!   Fixed-step RK4 plant with a ZOH controller at its own rate, or adaptive Dormand–Prince as a
//!   cross-check; stops with [`Error::Diverged`] on non-finite or runaway state.
//!
//! ```
//! use bks_controller::{ComputedTorquePd, Scenario, Signal};
//! let scenario = Scenario { duration: 0.1, ..Scenario::default() }; // SPEC §4 reference run
//! let mut sim = scenario.build()?;
//! let mut pd = ComputedTorquePd::new(sim.plant().nominal(), &[400.0; 6], &[40.0; 6])?;
//! sim.run(&mut pd)?;
//! let rec = sim.recording();
//! assert_eq!(rec.len(), 100);
//! let d_joint2: Vec<f64> = rec.joint(Signal::D, 1).collect();
//! # Ok::<(), bks_controller::Error>(())
//! ```

// Index loops mirror the equations (q̈_i, M_ij, …) in the numerical kernels.
#![allow(clippy::needless_range_loop)]

pub mod analysis;
pub mod computed_torque;
pub mod control;
pub mod controller;
pub mod disturbance;
pub mod dynamics;
pub mod error;
pub mod estimator;
pub mod noise;
pub mod nominal;
pub mod observer;
pub mod robot;
pub mod servo;
pub mod sim;
pub mod trajectory;

pub use computed_torque::{ComputedTorquePd, OracleComputedTorque};
pub use control::{
    build_controller, build_controller_with, AnyController, ControlError, LoopKind,
    CONTROLLER_NAMES,
};
pub use controller::{ControlInput, Controller, Truth};
pub use error::Error;
pub use robot::{Data, Friction, LinkParams, Model, MAX_DOF};
pub use sim::{Plant, PlantWorkspace, Recording, Scenario, Signal, SimConfig, Simulator};
