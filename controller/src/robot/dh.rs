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
/// Rx(α) then Rz(θ) — 8 multiplications, 4 for a snapped twist ([`AlphaKind`]).
#[inline(always)]
pub(crate) fn rot_mul(
    kind: AlphaKind,
    st: f64,
    ct: f64,
    sa: f64,
    ca: f64,
    v: &Vector3<f64>,
) -> Vector3<f64> {
    rz_mul(st, ct, &rx_mul(kind, sa, ca, v))
}

/// Rᵀ·v for R = Rz(θ)·Rx(α) (frame i−1 → frame i): Rz(θ)ᵀ then Rx(α)ᵀ — 8 multiplications,
/// 4 for a snapped twist.
#[inline(always)]
pub(crate) fn rot_tr_mul(
    kind: AlphaKind,
    st: f64,
    ct: f64,
    sa: f64,
    ca: f64,
    v: &Vector3<f64>,
) -> Vector3<f64> {
    let x = ct * v.x + st * v.y;
    let y = ct * v.y - st * v.x;
    match kind {
        AlphaKind::Zero => Vector3::new(x, y, v.z),
        AlphaKind::PlusHalfPi => Vector3::new(x, v.z, -y),
        AlphaKind::MinusHalfPi => Vector3::new(x, -v.z, y),
        AlphaKind::General => Vector3::new(x, ca * y + sa * v.z, ca * v.z - sa * y),
    }
}

/// How the kernels apply the constant DH twist rotation Rx(α) of a link (SPEC §4 standard
/// DH). A twist within [`ALPHA_SNAP`] rad of 0 or ±π/2 — the case of almost every industrial
/// arm, PUMA 560 included — is stored with exact sin/cos (0/1, ±1/0), and the kernels apply it
/// as a signed permutation instead of four multiplications. Because the general formula with
/// those exact values gives the same numbers (x·0 + y·1 = y), the specialisation changes no
/// result; the snap itself moves cos α by ≤ 1e-15 (cos(fl(π/2)) = 6.1e-17).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum AlphaKind {
    /// α = 0: Rx = identity.
    Zero,
    /// α = +π/2: (x, y, z) ↦ (x, −z, y).
    PlusHalfPi,
    /// α = −π/2: (x, y, z) ↦ (x, z, −y).
    MinusHalfPi,
    /// Any other twist: the full plane rotation.
    General,
}

/// Largest distance (rad) from 0 or ±π/2 at which a twist is snapped to that value.
pub(crate) const ALPHA_SNAP: f64 = 1e-15;

/// sin α, cos α and the [`AlphaKind`] of a twist (snapped within [`ALPHA_SNAP`]).
pub(crate) fn twist(alpha: f64) -> (f64, f64, AlphaKind) {
    use std::f64::consts::FRAC_PI_2;
    if alpha.abs() <= ALPHA_SNAP {
        (0.0, 1.0, AlphaKind::Zero)
    } else if (alpha - FRAC_PI_2).abs() <= ALPHA_SNAP {
        (1.0, 0.0, AlphaKind::PlusHalfPi)
    } else if (alpha + FRAC_PI_2).abs() <= ALPHA_SNAP {
        (-1.0, 0.0, AlphaKind::MinusHalfPi)
    } else {
        let (sa, ca) = alpha.sin_cos();
        (sa, ca, AlphaKind::General)
    }
}

/// Rx(α) v for a link's twist (y' = cos α y − sin α z, z' = sin α y + cos α z).
#[inline(always)]
pub(crate) fn rx_mul(kind: AlphaKind, sa: f64, ca: f64, v: &Vector3<f64>) -> Vector3<f64> {
    match kind {
        AlphaKind::Zero => *v,
        AlphaKind::PlusHalfPi => Vector3::new(v.x, -v.z, v.y),
        AlphaKind::MinusHalfPi => Vector3::new(v.x, v.z, -v.y),
        AlphaKind::General => Vector3::new(v.x, ca * v.y - sa * v.z, sa * v.y + ca * v.z),
    }
}

/// Rz(θ) v (x' = cos θ x − sin θ y, y' = sin θ x + cos θ y).
#[inline(always)]
pub(crate) fn rz_mul(st: f64, ct: f64, v: &Vector3<f64>) -> Vector3<f64> {
    Vector3::new(ct * v.x - st * v.y, st * v.x + ct * v.y, v.z)
}

/// Symmetric 3×3 matrix (six entries), for inertia tensors in the kernels.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Sym3 {
    pub xx: f64,
    pub yy: f64,
    pub zz: f64,
    pub xy: f64,
    pub xz: f64,
    pub yz: f64,
}

impl Sym3 {
    /// The zero matrix.
    pub const ZERO: Sym3 = Sym3 {
        xx: 0.0,
        yy: 0.0,
        zz: 0.0,
        xy: 0.0,
        xz: 0.0,
        yz: 0.0,
    };

    /// The upper triangle of `m` (assumed symmetric).
    #[inline(always)]
    pub fn from_matrix(m: &Matrix3<f64>) -> Self {
        Sym3 {
            xx: m[(0, 0)],
            yy: m[(1, 1)],
            zz: m[(2, 2)],
            xy: m[(0, 1)],
            xz: m[(0, 2)],
            yz: m[(1, 2)],
        }
    }

    /// self += o.
    #[inline(always)]
    pub fn add(&mut self, o: &Sym3) {
        self.xx += o.xx;
        self.yy += o.yy;
        self.zz += o.zz;
        self.xy += o.xy;
        self.xz += o.xz;
        self.yz += o.yz;
    }

    /// Rz(θ) S Rz(θ)ᵀ.
    #[inline(always)]
    pub fn rz_congruence(&self, st: f64, ct: f64) -> Sym3 {
        let (st2, ct2, sct) = (st * st, ct * ct, st * ct);
        let r = self;
        Sym3 {
            xx: ct2 * r.xx - 2.0 * sct * r.xy + st2 * r.yy,
            yy: st2 * r.xx + 2.0 * sct * r.xy + ct2 * r.yy,
            zz: r.zz,
            xy: sct * (r.xx - r.yy) + (ct2 - st2) * r.xy,
            xz: ct * r.xz - st * r.yz,
            yz: st * r.xz + ct * r.yz,
        }
    }

    /// Rx(α) S Rx(α)ᵀ for a link's twist (a signed permutation for the snapped kinds).
    #[inline(always)]
    pub fn rx_congruence(&self, kind: AlphaKind, sa: f64, ca: f64) -> Sym3 {
        let s = self;
        match kind {
            AlphaKind::Zero => *s,
            AlphaKind::PlusHalfPi => Sym3 {
                xx: s.xx,
                yy: s.zz,
                zz: s.yy,
                xy: -s.xz,
                xz: s.xy,
                yz: -s.yz,
            },
            AlphaKind::MinusHalfPi => Sym3 {
                xx: s.xx,
                yy: s.zz,
                zz: s.yy,
                xy: s.xz,
                xz: -s.xy,
                yz: -s.yz,
            },
            AlphaKind::General => {
                let (sa2, ca2, sca) = (sa * sa, ca * ca, sa * ca);
                Sym3 {
                    xx: s.xx,
                    yy: ca2 * s.yy - 2.0 * sca * s.yz + sa2 * s.zz,
                    zz: sa2 * s.yy + 2.0 * sca * s.yz + ca2 * s.zz,
                    xy: ca * s.xy - sa * s.xz,
                    xz: sa * s.xy + ca * s.xz,
                    yz: sca * (s.yy - s.zz) + (ca2 - sa2) * s.yz,
                }
            }
        }
    }
}
