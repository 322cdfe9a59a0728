//! The joint-space mass matrix M(q) of (1) by the composite-rigid-body algorithm in link-local
//! frames (Featherstone's CRBA; the fast path), the same algorithm in base-frame coordinates
//! (kept as an oracle and for the energy), forward kinematics and the mechanical energy (used by
//! the energy oracle).

use super::rnea::check_data;
use crate::error::{check_len, check_vec};
use crate::robot::dh::{dh_origin, dh_rotation, rot_mul};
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

/// Symmetric 3×3 matrix (six entries).
#[derive(Clone, Copy)]
struct Sym3 {
    xx: f64,
    yy: f64,
    zz: f64,
    xy: f64,
    xz: f64,
    yz: f64,
}

impl Sym3 {
    #[inline(always)]
    fn from_matrix(m: &Matrix3<f64>) -> Self {
        Sym3 {
            xx: m[(0, 0)],
            yy: m[(1, 1)],
            zz: m[(2, 2)],
            xy: m[(0, 1)],
            xz: m[(0, 2)],
            yz: m[(1, 2)],
        }
    }

    #[inline(always)]
    fn add(&mut self, o: &Sym3) {
        self.xx += o.xx;
        self.yy += o.yy;
        self.zz += o.zz;
        self.xy += o.xy;
        self.xz += o.xz;
        self.yz += o.yz;
    }
}

/// Moves a composite inertia (m, h = Σm r, J about the origin) of link i's subtree from frame i
/// to frame i−1: shift of origin by p*_i (r' = r + p*),
/// h' = h + m p*, J' = J + (p*·(h + h'))E − h p*ᵀ − p* h'ᵀ (symmetric: the parallel-axis
/// theorem with first moment), then the rotation R_i = Rz(θ)Rx(α): h'' = R h',
/// J'' = Rz(Rx J' Rxᵀ)Rzᵀ as two plane rotations.
#[inline(always)]
fn inertia_to_parent(l: &LinkK, st: f64, ct: f64, m: f64, h: &mut Vector3<f64>, j: &mut Sym3) {
    let p = l.pstar;
    let hn = *h + p * m;
    let dd = p.dot(&(*h + hn));
    let s = Sym3 {
        xx: j.xx + dd - p.x * (h.x + hn.x),
        yy: j.yy + dd - p.y * (h.y + hn.y),
        zz: j.zz + dd - p.z * (h.z + hn.z),
        xy: j.xy - (h.x * p.y + p.x * hn.y),
        xz: j.xz - (h.x * p.z + p.x * hn.z),
        yz: j.yz - (h.y * p.z + p.y * hn.z),
    };
    // Rx(α): rows y' = ca y − sa z, z' = sa y + ca z
    let (sa, ca) = (l.sa, l.ca);
    let (sa2, ca2, sca) = (sa * sa, ca * ca, sa * ca);
    let r = Sym3 {
        xx: s.xx,
        yy: ca2 * s.yy - 2.0 * sca * s.yz + sa2 * s.zz,
        zz: sa2 * s.yy + 2.0 * sca * s.yz + ca2 * s.zz,
        xy: ca * s.xy - sa * s.xz,
        xz: sa * s.xy + ca * s.xz,
        yz: sca * (s.yy - s.zz) + (ca2 - sa2) * s.yz,
    };
    // Rz(θ): rows x' = ct x − st y, y' = st x + ct y
    let (st2, ct2, sct) = (st * st, ct * ct, st * ct);
    *j = Sym3 {
        xx: ct2 * r.xx - 2.0 * sct * r.xy + st2 * r.yy,
        yy: st2 * r.xx + 2.0 * sct * r.xy + ct2 * r.yy,
        zz: r.zz,
        xy: sct * (r.xx - r.yy) + (ct2 - st2) * r.xy,
        xz: ct * r.xz - st * r.yz,
        yz: st * r.xz + ct * r.yz,
    };
    *h = rot_mul(st, ct, sa, ca, &hn);
}

/// Fills `data.mm` (both triangles) with M(q), armature included, from sin θ_i, cos θ_i in
/// `data.st`, `data.ct` (left there by RNEA at the same q, or by [`crba_unchecked`]).
///
/// Featherstone's CRBA in link frames. Joint i's motion subspace in frame i (about its origin)
/// is S_i = (a_i; l_i), a_i = Rᵢᵀz₀ = [0, sin α, cos α], l_i = a_i × p*_i = [0, a cos α,
/// −a sin α] (constant per link). Backward over i: the composite inertia (m, h, J) of links
/// i..n in frame i gives the spatial force F = I_iᶜS_i = (n, f), n = J a + h × l,
/// f = m l − h × a; M_ii = a·n + l·f; then F is carried to frames j = i−1, …, 1 by
/// n ← R_{j+1}(n + p*_{j+1} × f), f ← R_{j+1} f, M_ji = a_j·n + l_j·f; finally the
/// composite is moved to frame i−1 ([`inertia_to_parent`]) and link i−1's own inertia added.
#[inline]
pub(crate) fn crba_from_trig(model: &Model, data: &mut Data) {
    let links = model.k();
    let n = links.len().min(MAX_DOF);
    let links = &links[..n];
    let mut mc = 0.0;
    let mut hc = Vector3::<f64>::zeros();
    let mut jc = Sym3 {
        xx: 0.0,
        yy: 0.0,
        zz: 0.0,
        xy: 0.0,
        xz: 0.0,
        yz: 0.0,
    };
    for i in (0..n).rev() {
        let l = &links[i];
        mc += l.mass;
        hc += l.h;
        jc.add(&Sym3::from_matrix(&l.jo));
        let (sa, ca) = (l.sa, l.ca);
        let lv = l.lin;
        // J a with a = [0, sa, ca]
        let ja = Vector3::new(
            jc.xy * sa + jc.xz * ca,
            jc.yy * sa + jc.yz * ca,
            jc.yz * sa + jc.zz * ca,
        );
        let a = Vector3::new(0.0, sa, ca);
        let mut nv = ja + hc.cross(&lv);
        let mut fv = lv * mc - hc.cross(&a);
        data.mm[i][i] = sa * nv.y + ca * nv.z + lv.y * fv.y + lv.z * fv.z + l.armature;
        for j in (0..i).rev() {
            let c = &links[j + 1];
            let (st, ct) = (data.st[j + 1], data.ct[j + 1]);
            let nm = nv + c.pstar.cross(&fv);
            nv = rot_mul(st, ct, c.sa, c.ca, &nm);
            fv = rot_mul(st, ct, c.sa, c.ca, &fv);
            let lj = &links[j];
            let v = lj.sa * nv.y + lj.ca * nv.z + lj.lin.y * fv.y + lj.lin.z * fv.z;
            data.mm[j][i] = v;
            data.mm[i][j] = v;
        }
        if i > 0 {
            inertia_to_parent(l, data.st[i], data.ct[i], mc, &mut hc, &mut jc);
        }
    }
}

/// Fills `data.st`, `data.ct` with sin θ_i, cos θ_i at q and `data.mm` with M(q) (armature
/// included) by [`crba_from_trig`]. Inputs assumed validated.
#[inline]
pub(crate) fn crba_unchecked(model: &Model, data: &mut Data, q: &[f64]) {
    let links = model.k();
    let n = links.len().min(MAX_DOF);
    let q = &q[..n];
    for (i, l) in links[..n].iter().enumerate() {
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
