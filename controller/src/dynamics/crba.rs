//! The joint-space mass matrix M(q) of (1) by the composite-rigid-body algorithm in link-local
//! frames (Featherstone's CRBA; the fast path), the same algorithm in base-frame coordinates
//! (kept as an oracle and for the energy), forward kinematics and the mechanical energy (used by
//! the energy oracle).

use super::rnea::check_data;
use crate::error::{check_len, check_vec};
use crate::robot::dh::{dh_origin, dh_rotation, rx_mul, rz_mul, AlphaKind, Sym3};
use crate::robot::model::LinkK;
use crate::robot::{Data, Model, MAX_DOF};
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

/// Fills `data.mm` with M(q) (armature included) by the base-frame CRBA (oracle of
/// [`crba_unchecked`]; also leaves the base-frame h_i used by [`energy`]). Inputs assumed
/// validated.
#[inline]
pub(crate) fn crba_base_unchecked(model: &Model, data: &mut Data, q: &[f64]) {
    link_rotations(model, data, q);
    crba_from_rotations(model, data);
}

/// Base-frame CRBA with `data.rot` already set for the same q.
#[inline]
fn crba_from_rotations(model: &Model, data: &mut Data) {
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

/// Moves a composite inertia (m, h = Σm r, J about the origin) of the links k+1..n from the
/// joint frame (k+1)′ to the joint frame k′ (see [`crba_from_trig`]): the rotation
/// Rx(α_k)Rz(θ_{k+1}) (h ← R h, J ← R J Rᵀ), then the shift of origin by p̃_k = [a_k, 0, d_k]
/// (r ← r + p̃): h′ = h + m p̃, J′ = J + (p̃·(h + h′))E − h p̃ᵀ − p̃ h′ᵀ (the parallel-axis
/// theorem with first moment, symmetric), written out with p̃_y = 0.
#[inline(always)]
fn composite_to_parent(l: &LinkK, st: f64, ct: f64, m: f64, h: &mut Vector3<f64>, j: &mut Sym3) {
    let h2 = rx_mul(l.kind, l.sa, l.ca, &rz_mul(st, ct, h));
    let r = j.rz_congruence(st, ct).rx_congruence(l.kind, l.sa, l.ca);
    let (a, d) = (l.a, l.d);
    let h3 = Vector3::new(h2.x + m * a, h2.y, h2.z + m * d);
    let (sx, sz) = (h2.x + h3.x, h2.z + h3.z);
    let dd = a * sx + d * sz;
    *j = Sym3 {
        xx: r.xx + d * sz,
        yy: r.yy + dd,
        zz: r.zz + a * sx,
        xy: r.xy - a * h3.y,
        xz: r.xz - (h2.x * d + a * h3.z),
        yz: r.yz - d * h2.y,
    };
    *h = h3;
}

/// Fills `data.mm` (both triangles) with M(q), armature included, from sin θ_i, cos θ_i in
/// `data.st`, `data.ct` (left there by RNEA at the same q, or by [`crba_unchecked`]).
///
/// Featherstone's CRBA in **joint frames**: frame i′ is frame i−1 turned by Rz(θ_i), so its
/// z axis is joint i's axis and its origin (origin i−1) lies on it; the joint's motion
/// subspace there is S = (z; 0), and each link's inertia (m_i, h_i, J_i about origin i−1) is a
/// model constant ([`LinkK::hj`], [`LinkK::jj`]). Frame (k+1)′ is reached from frame k′ by
/// the twist Rx(α_k), the translation p̃_k = [a_k, 0, d_k] and Rz(θ_{k+1}). Backward over i:
/// the composite (m, h, J) of links i..n in frame i′ gives the spatial force
/// F = Iᶜ S = (n, f) = (J z, z × h), so M_ii = J_zz; F is carried to frames k′ = (i−1)′, …, 1′
/// by n ← R n + p̃_k × R f, f ← R f with R = Rx(α_k)Rz(θ_{k+1}), and M_ki = n_z; then the
/// composite is moved to frame (i−1)′ ([`composite_to_parent`]) and link i−1 added. θ_1 never
/// enters (M does not depend on q_1), and a snapped twist ([`crate::robot::dh::AlphaKind`]) costs no arithmetic.
///
/// Dispatches on n to a copy compiled for that size (constant loop bounds; the same
/// operations in the same order).
#[inline]
pub(crate) fn crba_from_trig(model: &Model, data: &mut Data) {
    match model.k().len() {
        0 => {}
        1 => crba_from_trig_n::<1>(model, data),
        2 => crba_from_trig_n::<2>(model, data),
        3 => crba_from_trig_n::<3>(model, data),
        4 => crba_from_trig_n::<4>(model, data),
        5 => crba_from_trig_n::<5>(model, data),
        6 => crba_from_trig_n::<6>(model, data),
        7 => crba_from_trig_n::<7>(model, data),
        _ => crba_from_trig_n::<MAX_DOF>(model, data),
    }
}

/// [`crba_from_trig`] for n = N links (N ≤ [`MAX_DOF`], N ≤ the model's DOF).
#[inline]
fn crba_from_trig_n<const N: usize>(model: &Model, data: &mut Data) {
    let Some(links) = model.k().first_chunk::<N>() else {
        return; // unreachable: the dispatch passes N = the model's DOF
    };
    let n = N;
    let (st, ct, mm) = (&data.st, &data.ct, &mut data.mm);
    let mut mc = 0.0;
    let mut hc = Vector3::<f64>::zeros();
    let mut jc = Sym3::ZERO;
    for i in (0..n).rev() {
        let l = &links[i];
        if i + 1 < n {
            composite_to_parent(l, st[i + 1], ct[i + 1], mc, &mut hc, &mut jc);
        }
        mc += l.mass;
        hc += l.hj;
        jc.add(&l.jj);
        mm[i][i] = jc.zz + l.armature;
        let mut nv = Vector3::new(jc.xz, jc.yz, jc.zz);
        let mut fv = Vector3::new(-hc.y, hc.x, 0.0);
        if i == 0 {
            continue;
        }
        for k in (1..i).rev() {
            let c = &links[k];
            let (s, co) = (st[k + 1], ct[k + 1]);
            let f2 = rx_mul(c.kind, c.sa, c.ca, &rz_mul(s, co, &fv));
            let n2 = rx_mul(c.kind, c.sa, c.ca, &rz_mul(s, co, &nv));
            // p̃ × f with p̃ = [a, 0, d]
            nv = Vector3::new(
                n2.x - c.d * f2.y,
                n2.y + c.d * f2.x - c.a * f2.z,
                n2.z + c.a * f2.y,
            );
            fv = f2;
            mm[i][k] = nv.z;
            mm[k][i] = nv.z;
        }
        // Into frame 1′ only n_z is needed: n_z = (Rx Rz n)_z + a (Rx Rz f)_y.
        let c = &links[0];
        let (s, co) = (st[1], ct[1]);
        let (ny, fy) = (s * nv.x + co * nv.y, s * fv.x + co * fv.y); // (Rz ·)_y
        let (nz, fyy) = match c.kind {
            AlphaKind::Zero => (nv.z, fy),
            AlphaKind::PlusHalfPi => (ny, -fv.z),
            AlphaKind::MinusHalfPi => (-ny, fv.z),
            AlphaKind::General => (c.sa * ny + c.ca * nv.z, c.ca * fy - c.sa * fv.z),
        };
        let v = nz + c.a * fyy;
        mm[i][0] = v;
        mm[0][i] = v;
    }
}

/// Fills `data.st`, `data.ct` with sin θ_i, cos θ_i at q for joints 2..n and `data.mm` with
/// M(q) (armature included) by [`crba_from_trig`]. M does not depend on θ_1, so its sine and
/// cosine are not computed: entry 0 is set to NaN, so that no kernel can silently reuse a
/// stale value. Inputs assumed validated.
#[inline]
pub(crate) fn crba_unchecked(model: &Model, data: &mut Data, q: &[f64]) {
    let links = model.k();
    let n = links.len().min(MAX_DOF);
    let q = &q[..n];
    data.st[0] = f64::NAN;
    data.ct[0] = f64::NAN;
    for (i, l) in links[..n].iter().enumerate().skip(1) {
        let (st, ct) = (q[i] + l.offset).sin_cos();
        data.st[i] = st;
        data.ct[i] = ct;
    }
    crba_from_trig(model, data);
}

/// Joint-space mass matrix M(q) of (1) (link inertia plus motor armature G²J_m on the
/// diagonal), kg·m², row-major n×n into `out`. Composite-rigid-body algorithm;
/// allocation-free.
///
/// # Errors
/// [`Error::WrongLength`] (q: n, out: n², data DOF), [`Error::NonFinite`].
#[inline]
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
    for (row, m) in out.chunks_exact_mut(n).zip(&data.mm) {
        row.copy_from_slice(&m[..n]);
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
    crba_base_unchecked(model, data, q);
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::robot::dh::AlphaKind;
    use crate::robot::presets::{puma560, PUMA560_QN};

    /// The snapped twists (signed permutations) give exactly the numbers of the general plane
    /// rotation with the same sin α, cos α — the specialisation is an optimisation, not an
    /// approximation.
    #[test]
    fn snapped_twists_equal_the_general_rotation_exactly() {
        let m = puma560();
        assert!(m.k().iter().all(|l| l.kind != AlphaKind::General));
        let g = m.with_general_twists();
        let (mut d1, mut d2) = (Data::new(&m), Data::new(&g));
        for t in 0..50 {
            let q: Vec<f64> = PUMA560_QN
                .iter()
                .enumerate()
                .map(|(i, v)| v + (0.37 * (t * 6 + i) as f64).sin() * 2.5)
                .collect();
            crba_unchecked(&m, &mut d1, &q);
            crba_unchecked(&g, &mut d2, &q);
            assert_eq!(d1.mm, d2.mm, "q = {q:?}");
        }
    }
}
