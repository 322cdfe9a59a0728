//! The joint-space mass matrix M(q) of (1) by a composite-rigid-body algorithm in base-frame
//! coordinates, plus forward kinematics and the mechanical energy (used by the energy oracle).

use super::rnea::check_data;
use crate::error::{check_len, check_vec};
use crate::robot::dh::{dh_origin, dh_rotation};
use crate::robot::{Data, Model};
use crate::Error;
use nalgebra::{Matrix3, Vector3};

/// Forward kinematics into `data`: joint axes z_{i−1} and their origins, and for each link the
/// first moment h_i = m_i c_i and inertia J_i about the base origin, in base coordinates.
/// Uses the per-link rotations `data.rot` (A_i's rotation, as left by RNEA or
/// [`link_rotations`]); cos θ and sin θ are its (0,0) and (1,0) entries.
#[inline]
fn kinematics(model: &Model, data: &mut Data) {
    let mut rc = Matrix3::<f64>::identity();
    let mut p = Vector3::<f64>::zeros();
    for (i, l) in model.k().iter().enumerate() {
        let z: Vector3<f64> = rc.column(2).into_owned();
        data.axis[i] = z;
        data.origin[i] = p;
        data.lin[i] = p.cross(&z);
        let r = data.rot[i];
        let (ct, st) = (r[(0, 0)], r[(1, 0)]);
        p += rc * dh_origin(st, ct, l.a, l.d);
        rc *= r;
        let c = p + rc * l.com;
        let m = l.mass;
        let iw = if l.inertia_zero {
            Matrix3::zeros()
        } else {
            rc * l.inertia * rc.transpose()
        };
        // parallel axis: J_o = I_c + m(|c|² E − c cᵀ)
        let cc = c.dot(&c);
        let jo = iw + (Matrix3::from_diagonal_element(cc) - c * c.transpose()) * m;
        data.h[i] = c * m;
        data.jo[i] = jo;
        data.mass[i] = m;
    }
}

/// Fills `data.rot` with the DH rotations at q.
#[inline]
pub(crate) fn link_rotations(model: &Model, data: &mut Data, q: &[f64]) {
    for (i, l) in model.k().iter().enumerate() {
        let (st, ct) = (q[i] + l.offset).sin_cos();
        data.rot[i] = dh_rotation(st, ct, l.sa, l.ca);
    }
}

/// Fills `data.mm` with M(q) (armature included). Inputs assumed validated.
#[inline]
pub(crate) fn crba_unchecked(model: &Model, data: &mut Data, q: &[f64]) {
    link_rotations(model, data, q);
    crba_from_rotations(model, data);
}

/// As [`crba_unchecked`] with `data.rot` already set for the same q (e.g. by RNEA).
#[inline]
pub(crate) fn crba_from_rotations(model: &Model, data: &mut Data) {
    let n = model.dof();
    kinematics(model, data);
    let mut mc = 0.0;
    let mut hc = Vector3::<f64>::zeros();
    let mut jc = Matrix3::<f64>::zeros();
    for i in (0..n).rev() {
        mc += data.mass[i];
        hc += data.h[i];
        jc += data.jo[i];
        // Spatial momentum of composite i..n moving with unit rate of joint i (axis z through p):
        // f = z × (h − m p), n_O = J_O z − h × (z × p); M_ki = z_k · (n_O − p_k × f).
        let z = data.axis[i];
        let p = data.origin[i];
        let f = z.cross(&(hc - p * mc));
        let no = jc * z - hc.cross(&z.cross(&p));
        for k in 0..=i {
            // z_k·(n_O − p_k × f) = z_k·n_O + f·(p_k × z_k); p_k × z_k is cached in data.lin
            let v = data.axis[k].dot(&no) + f.dot(&data.lin[k]);
            data.mm[k][i] = v;
            data.mm[i][k] = v;
        }
        data.mm[i][i] += model.k()[i].armature;
    }
}

/// Joint-space mass matrix M(q) of (1) (link inertia plus motor armature G²J_m on the
/// diagonal), kg·m², row-major n×n into `out`. Composite-rigid-body algorithm;
/// allocation-free.
///
/// # Errors
/// [`Error::WrongLength`] (q: n, out: n², data DOF), [`Error::NonFinite`].
pub fn mass_matrix(
    model: &Model,
    data: &mut Data,
    q: &[f64],
    out: &mut [f64],
) -> Result<(), Error> {
    let n = model.dof();
    check_data(model, data)?;
    check_vec("q", q, n)?;
    check_len("mass matrix", out, n * n)?;
    crba_unchecked(model, data, q);
    for i in 0..n {
        out[i * n..(i + 1) * n].copy_from_slice(&data.mm[i][..n]);
    }
    Ok(())
}

/// Mechanical energy (T, V) in J: kinetic T = ½ q̇ᵀM(q)q̇ (armature included) and potential
/// V = −Σ m_i g·c_i (zero at the base origin). With no friction and no torque, T + V is a
/// conserved quantity of (1).
///
/// # Errors
/// As [`mass_matrix`].
pub fn energy(model: &Model, data: &mut Data, q: &[f64], qd: &[f64]) -> Result<(f64, f64), Error> {
    let n = model.dof();
    check_data(model, data)?;
    check_vec("q", q, n)?;
    check_vec("qd", qd, n)?;
    crba_unchecked(model, data, q);
    let mut t = 0.0;
    for i in 0..n {
        for j in 0..n {
            t += qd[i] * data.mm[i][j] * qd[j];
        }
    }
    let g = model.gravity_vec();
    let v: f64 = (0..n).map(|i| -g.dot(&data.h[i])).sum();
    Ok((0.5 * t, v))
}
