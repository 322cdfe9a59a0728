//! The preallocated workspace [`Data`] (DESIGN §4: Pinocchio's `rnea(model, data, …)`).

use super::model::{Model, MAX_DOF};
use nalgebra::{Matrix3, Vector3};

/// Mutable scratch space for the dynamics kernels of one [`Model`]. Fixed-size arrays of
/// [`MAX_DOF`] entries: creating it and using it never touches the heap. A `Data` remembers the
/// DOF of the model it was made for; kernels reject a mismatched pair with
/// [`crate::Error::WrongLength`].
#[derive(Debug, Clone)]
pub struct Data {
    pub(crate) n: usize,
    /// sin θ_i, cos θ_i at the q of the last kernel call (θ = q + offset); after the mass-matrix
    /// kernels entry 0 is NaN (M does not depend on θ_1, which they skip).
    pub(crate) st: [f64; MAX_DOF],
    pub(crate) ct: [f64; MAX_DOF],
    // RNEA
    pub(crate) rot: [Matrix3<f64>; MAX_DOF],
    pub(crate) fm: [Vector3<f64>; MAX_DOF],
    pub(crate) nm: [Vector3<f64>; MAX_DOF],
    // CRBA
    pub(crate) axis: [Vector3<f64>; MAX_DOF],
    pub(crate) origin: [Vector3<f64>; MAX_DOF],
    /// p_{i} × z_{i} (linear part of joint i's motion subspace at the base origin).
    pub(crate) lin: [Vector3<f64>; MAX_DOF],
    pub(crate) h: [Vector3<f64>; MAX_DOF],
    pub(crate) jo: [Matrix3<f64>; MAX_DOF],
    pub(crate) mass: [f64; MAX_DOF],
    /// Mass matrix / its Cholesky factor (row-major, stride MAX_DOF).
    pub(crate) mm: [[f64; MAX_DOF]; MAX_DOF],
}

impl Data {
    /// A workspace sized for `model`.
    pub fn new(model: &Model) -> Self {
        let z3 = Vector3::zeros();
        Data {
            n: model.dof(),
            st: [0.0; MAX_DOF],
            ct: [1.0; MAX_DOF],
            rot: [Matrix3::identity(); MAX_DOF],
            fm: [z3; MAX_DOF],
            nm: [z3; MAX_DOF],
            axis: [z3; MAX_DOF],
            origin: [z3; MAX_DOF],
            lin: [z3; MAX_DOF],
            h: [z3; MAX_DOF],
            jo: [Matrix3::zeros(); MAX_DOF],
            mass: [0.0; MAX_DOF],
            mm: [[0.0; MAX_DOF]; MAX_DOF],
        }
    }

    /// The DOF this workspace was made for.
    pub fn dof(&self) -> usize {
        self.n
    }
}
