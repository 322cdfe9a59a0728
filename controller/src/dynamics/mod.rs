//! Rigid-body dynamics of the plant (1) (SPEC §4): RNEA inverse dynamics ([`rnea`]), the
//! mass matrix by CRBA ([`crba`]), forward dynamics by Cholesky ([`forward`]). Every kernel takes
//! `&Model` and `&mut Data`, validates lengths and finiteness, and never allocates.

pub mod crba;
pub mod forward;
pub mod rnea;

pub use crba::{energy, mass_matrix};
pub use forward::{forward_dynamics, solve_mass};
pub use rnea::{bias, coriolis_matrix, coriolis_vector, friction, gravity, rnea};
