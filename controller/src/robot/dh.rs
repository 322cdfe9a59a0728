//! Standard Denavit–Hartenberg links (SPEC §4 "standard DH").
//!
//! Link i is attached to frame i; its transform from frame i−1 is
//! A_i = Rz(θ_i) · Tz(d_i) · Tx(a_i) · Rx(α_i), θ_i = q_i + offset_i (revolute joints only).
//! The joint axis of joint i is z_{i−1}.

use nalgebra::{Matrix3, Vector3};
use serde::{Deserialize, Serialize};

/// Parameters of one revolute standard-DH link, as a user writes them (SI units).
///
/// This is plain data; [`crate::Model::new`] validates it. Friction follows the Robotics Toolbox
/// convention of SPEC §4: motor-side viscous `viscous` (B, N·m·s/rad) and Coulomb `coulomb`
/// (Tc⁺ ≥ 0, Tc⁻ ≤ 0, N·m) are referred to the link through the gear ratio `gear` (G), so the
/// friction torque opposing motion at the link is F(q̇) = |G|(B|G|q̇ + Tc^{sign q̇}),
/// with F(0) = B-term only (Tc contributes nothing at q̇ = 0). The motor armature adds G²·J_m to
/// the diagonal of the mass matrix.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LinkParams {
    /// Link offset d along z_{i−1}, m.
    pub d: f64,
    /// Link length a along x_i, m.
    pub a: f64,
    /// Link twist α about x_i, rad.
    pub alpha: f64,
    /// Joint-angle offset added to q_i, rad.
    #[serde(default)]
    pub offset: f64,
    /// Link mass, kg (≥ 0).
    pub mass: f64,
    /// Centre of mass in frame i, m.
    #[serde(default)]
    pub com: [f64; 3],
    /// Principal moments [Ixx, Iyy, Izz] about the COM in frame i's axes, kg·m².
    #[serde(default)]
    pub inertia: [f64; 3],
    /// Products of inertia [Ixy, Iyz, Ixz] about the COM, kg·m² (the tensor must be PSD).
    #[serde(default)]
    pub products: [f64; 3],
    /// Motor rotor inertia J_m, kg·m² (motor side, ≥ 0).
    #[serde(default)]
    pub jm: f64,
    /// Gear ratio G (motor turns per link turn; sign allowed, nonzero).
    #[serde(default = "one")]
    pub gear: f64,
    /// Motor-side viscous friction B, N·m·s/rad (≥ 0).
    #[serde(default)]
    pub viscous: f64,
    /// Motor-side Coulomb friction [Tc⁺ ≥ 0, Tc⁻ ≤ 0], N·m.
    #[serde(default)]
    pub coulomb: [f64; 2],
    /// Joint limits [lower, upper], rad (informational; the simulator does not clamp).
    #[serde(default)]
    pub qlim: Option<[f64; 2]>,
}

fn one() -> f64 {
    1.0
}

impl LinkParams {
    /// The inertia tensor about the COM in frame i (kg·m²), assembled from `inertia` and `products`.
    pub fn inertia_tensor(&self) -> Matrix3<f64> {
        let [ixx, iyy, izz] = self.inertia;
        let [ixy, iyz, ixz] = self.products;
        Matrix3::new(ixx, ixy, ixz, ixy, iyy, iyz, ixz, iyz, izz)
    }
}

/// Rotation part of A_i, R = Rz(θ)·Rx(α), given sin/cos of θ and α.
#[inline(always)]
pub(crate) fn dh_rotation(st: f64, ct: f64, sa: f64, ca: f64) -> Matrix3<f64> {
    Matrix3::new(ct, -st * ca, st * sa, st, ct * ca, -ct * sa, 0.0, sa, ca)
}

/// Origin of frame i expressed in frame i−1: [a cos θ, a sin θ, d].
#[inline(always)]
pub(crate) fn dh_origin(st: f64, ct: f64, a: f64, d: f64) -> Vector3<f64> {
    Vector3::new(a * ct, a * st, d)
}

/// R·v for R = Rz(θ)·Rx(α) (A_i's rotation, frame i → frame i−1) without forming R:
/// Rx(α) then Rz(θ), 8 multiplications.
#[inline(always)]
pub(crate) fn rot_mul(st: f64, ct: f64, sa: f64, ca: f64, v: &Vector3<f64>) -> Vector3<f64> {
    let y = ca * v.y - sa * v.z;
    let z = sa * v.y + ca * v.z;
    Vector3::new(ct * v.x - st * y, st * v.x + ct * y, z)
}

/// Rᵀ·v for R = Rz(θ)·Rx(α) (frame i−1 → frame i): Rz(θ)ᵀ then Rx(α)ᵀ, 8 multiplications.
#[inline(always)]
pub(crate) fn rot_tr_mul(st: f64, ct: f64, sa: f64, ca: f64, v: &Vector3<f64>) -> Vector3<f64> {
    let x = ct * v.x + st * v.y;
    let y = ct * v.y - st * v.x;
    Vector3::new(x, ca * y + sa * v.z, ca * v.z - sa * y)
}
