//! Simulation: the [`plant::Plant`] (true vs nominal model, τ_d, the exact lumped disturbance
//! D of (5)), integrators, the [`simulator::Simulator`] that owns the loop, its
//! [`recording::Recording`], and [`scenario::Scenario`] data.

pub mod integrator;
pub mod plant;
pub mod recording;
pub mod scenario;
pub mod simulator;

pub use integrator::IntegratorSpec;
pub use plant::{Plant, PlantWorkspace};
pub use recording::{Recording, Signal};
pub use scenario::{Limits, Scenario};
pub use simulator::{SimConfig, Simulator};
