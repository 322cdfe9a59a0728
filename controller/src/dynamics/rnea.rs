//! Recursive Newton–Euler inverse dynamics for standard-DH chains (Luh–Walker–Paul, in the form
//! of the Robotics Toolbox `rne_dh`, so that SPEC §4's golden values apply), and the terms of the
//! plant (1) derived from it: G(q), C(q,q̇)q̇, the Christoffel C(q,q̇) matrix, F(q̇).

use crate::error::{check_len, check_vec};
use crate::robot::dh::{rot_mul, rot_tr_mul};
use crate::robot::{Data, Model, MAX_DOF};
use crate::Error;
use nalgebra::Vector3;

const ZEROS: [f64; MAX_DOF] = [0.0; MAX_DOF];

#[inline]
pub(crate) fn check_data(model: &Model, data: &Data) -> Result<(), Error> {
    if data.n != model.dof() {
        return Err(Error::WrongLength {
            what: "data (DOF of workspace)",
            expected: model.dof(),
            got: data.n,
        });
    }
    Ok(())
}

/// Rigid-body part only: τ = M_rb(q)q̈ + C q̇ + [G(q) if `gravity`]; no armature, no friction.
/// Inputs are assumed validated. Leaves sin θ_i, cos θ_i in `data.st`, `data.ct` (for the CRBA
/// of the same q).
#[inline]
pub(crate) fn rnea_rigid(
    model: &Model,
    data: &mut Data,
    q: &[f64],
    qd: &[f64],
    qdd: &[f64],
    gravity: bool,
    tau: &mut [f64],
) {
    rnea_core::<true>(model, data, q, qd, qdd, gravity, tau);
}

/// As [`rnea_rigid`] with `data.st`, `data.ct` already holding sin θ_i, cos θ_i for this q
/// (e.g. copied from another model's workspace at the same q, same DH offsets).
#[inline]
pub(crate) fn rnea_rigid_with_trig(
    model: &Model,
    data: &mut Data,
    qd: &[f64],
    qdd: &[f64],
    gravity: bool,
    tau: &mut [f64],
) {
    rnea_core::<false>(model, data, &[], qd, qdd, gravity, tau);
}

/// Luh–Walker–Paul recursion in link frames. With R_i = Rz(θ_i)Rx(α_i), p*_i the origin of
/// frame i seen from origin i−1 in frame i, c_i the COM and I_i the COM inertia in frame i:
///
/// forward, i = 1..n:  ω_i = R_iᵀ(ω_{i−1} + z₀q̇_i),
/// ω̇_i = R_iᵀ(ω̇_{i−1} + z₀q̈_i + ω_{i−1} × z₀q̇_i),
/// v̇_i = ω̇_i × p*_i + ω_i × (ω_i × p*_i) + R_iᵀv̇_{i−1} (v̇₀ = −g),
/// F_i = m_i(ω̇_i × c_i + ω_i × (ω_i × c_i) + v̇_i), N_i = I_iω̇_i + ω_i × I_iω_i;
///
/// backward, i = n..1:  f_i = R_{i+1}f_{i+1} + F_i,
/// n_i = R_{i+1}n_{i+1} + p*_i × R_{i+1}f_{i+1} + (p*_i + c_i) × F_i + N_i,
/// τ_i = n_i · R_iᵀz₀ = n_i · [0, sin α_i, cos α_i].
///
/// The DH rotations are applied as two plane rotations ([`rot_mul`], [`rot_tr_mul`]), never
/// as 3×3 matrices. `TRIG`: compute sin θ_i, cos θ_i from q into `data`; otherwise read them.
///
/// Dispatches on n to a copy compiled for that size (constant loop bounds; the same
/// operations in the same order).
#[inline(always)]
fn rnea_core<const TRIG: bool>(
    model: &Model,
    data: &mut Data,
    q: &[f64],
    qd: &[f64],
    qdd: &[f64],
    gravity: bool,
    tau: &mut [f64],
) {
    match model.k().len() {
        0 => {}
        1 => rnea_core_n::<TRIG, 1>(model, data, q, qd, qdd, gravity, tau),
        2 => rnea_core_n::<TRIG, 2>(model, data, q, qd, qdd, gravity, tau),
        3 => rnea_core_n::<TRIG, 3>(model, data, q, qd, qdd, gravity, tau),
        4 => rnea_core_n::<TRIG, 4>(model, data, q, qd, qdd, gravity, tau),
        5 => rnea_core_n::<TRIG, 5>(model, data, q, qd, qdd, gravity, tau),
        6 => rnea_core_n::<TRIG, 6>(model, data, q, qd, qdd, gravity, tau),
        7 => rnea_core_n::<TRIG, 7>(model, data, q, qd, qdd, gravity, tau),
        _ => rnea_core_n::<TRIG, MAX_DOF>(model, data, q, qd, qdd, gravity, tau),
    }
}

/// [`rnea_core`] for n = N links (N ≤ [`MAX_DOF`], N ≤ the model's DOF).
#[inline]
fn rnea_core_n<const TRIG: bool, const N: usize>(
    model: &Model,
    data: &mut Data,
    q: &[f64],
    qd: &[f64],
    qdd: &[f64],
    gravity: bool,
    tau: &mut [f64],
) {
    let Some(links) = model.k().first_chunk::<N>() else {
        return; // unreachable: the dispatch passes N = the model's DOF
    };
    let n = N;
    let (qd, qdd, tau) = (&qd[..n], &qdd[..n], &mut tau[..n]);
    if TRIG {
        let q = &q[..n];
        for (i, l) in links.iter().enumerate() {
            let (st, ct) = (q[i] + l.offset).sin_cos();
            data.st[i] = st;
            data.ct[i] = ct;
        }
    }
    let mut w = Vector3::<f64>::zeros();
    let mut wd = Vector3::<f64>::zeros();
    let mut vd = if gravity {
        -model.gravity_vec()
    } else {
        Vector3::zeros()
    };
    for (i, l) in links.iter().enumerate() {
        let (st, ct) = (data.st[i], data.ct[i]);
        let qdi = qd[i];
        // w × z0 q̇ = [w_y, −w_x, 0] q̇
        let wd_in = wd + Vector3::new(w.y * qdi, -w.x * qdi, qdd[i]);
        wd = rot_tr_mul(l.kind, st, ct, l.sa, l.ca, &wd_in);
        w = rot_tr_mul(
            l.kind,
            st,
            ct,
            l.sa,
            l.ca,
            &Vector3::new(w.x, w.y, w.z + qdi),
        );
        vd = wd.cross(&l.pstar)
            + w.cross(&w.cross(&l.pstar))
            + rot_tr_mul(l.kind, st, ct, l.sa, l.ca, &vd);
        // F = m(ω̇ × c + ω × (ω × c) + v̇) with h = m c
        data.fm[i] = if l.mass == 0.0 {
            Vector3::zeros()
        } else {
            wd.cross(&l.h) + w.cross(&w.cross(&l.h)) + vd * l.mass
        };
        data.nm[i] = if l.inertia_zero {
            Vector3::zeros()
        } else {
            l.inertia * wd + w.cross(&(l.inertia * w))
        };
    }
    let mut f = Vector3::<f64>::zeros();
    let mut nn = Vector3::<f64>::zeros();
    for i in (0..n).rev() {
        let l = &links[i];
        let (fr, nr) = if i + 1 < n {
            let c = &links[i + 1];
            let (st, ct) = (data.st[i + 1], data.ct[i + 1]);
            (
                rot_mul(c.kind, st, ct, c.sa, c.ca, &f),
                rot_mul(c.kind, st, ct, c.sa, c.ca, &nn),
            )
        } else {
            (Vector3::zeros(), Vector3::zeros())
        };
        // p* × R f_{i+1} + (p* + c) × F_i = p* × f_i + c × F_i
        f = fr + data.fm[i];
        nn = nr + l.pstar.cross(&f) + l.com.cross(&data.fm[i]) + data.nm[i];
        // joint axis z_{i−1} in frame i is Rᵢᵀ z0 = [0, sin α, cos α]
        tau[i] = nn.y * l.sa + nn.z * l.ca;
    }
}

/// Friction torque F(q̇) of the plant (1), SPEC §4 convention: F_i = B_i G_i² q̇_i + |G_i| Tc_i^±
/// (Tc⁺ for q̇ > 0, Tc⁻ for q̇ < 0, none at q̇ = 0; or the tanh(q̇/v_s) smoothing of
/// [`crate::Friction::smoothing`]), each term only if switched on in the model.
/// N·m. This is −τ_f of the Robotics Toolbox; inverse dynamics adds it.
#[inline]
pub(crate) fn friction_into(model: &Model, qd: &[f64], out: &mut [f64]) {
    let fr = model.friction();
    for (i, l) in model.k().iter().enumerate() {
        let v = qd[i];
        let mut t = 0.0;
        if fr.viscous {
            t += l.visc * v;
        }
        if fr.coulomb {
            t += fr.coulomb_torque(l.coul_pos, l.coul_neg, v);
        }
        out[i] = t;
    }
}

/// Full inverse dynamics, unchecked: τ = M q̈ + C q̇ + G + F with armature.
#[inline]
pub(crate) fn rnea_unchecked(
    model: &Model,
    data: &mut Data,
    q: &[f64],
    qd: &[f64],
    qdd: &[f64],
    tau: &mut [f64],
) {
    rnea_rigid(model, data, q, qd, qdd, true, tau);
    add_armature_friction(model, qd, qdd, tau);
}

/// As [`rnea_unchecked`] with sin θ_i, cos θ_i for this q already in `data` (see
/// [`rnea_rigid_with_trig`]).
#[inline]
pub(crate) fn rnea_unchecked_with_trig(
    model: &Model,
    data: &mut Data,
    qd: &[f64],
    qdd: &[f64],
    tau: &mut [f64],
) {
    rnea_rigid_with_trig(model, data, qd, qdd, true, tau);
    add_armature_friction(model, qd, qdd, tau);
}

/// τ += G²J_m q̈ + F(q̇) (armature and the model's friction terms).
#[inline(always)]
fn add_armature_friction(model: &Model, qd: &[f64], qdd: &[f64], tau: &mut [f64]) {
    let fr = model.friction();
    let links = model.k();
    let n = links.len();
    let (qd, qdd, tau) = (&qd[..n], &qdd[..n], &mut tau[..n]);
    for (i, l) in links.iter().enumerate() {
        let v = qd[i];
        let mut t = l.armature * qdd[i];
        if fr.viscous {
            t += l.visc * v;
        }
        if fr.coulomb {
            t += fr.coulomb_torque(l.coul_pos, l.coul_neg, v);
        }
        tau[i] += t;
    }
}

/// Inverse dynamics by RNEA, the plant (1) solved for τ:
/// τ = M(q)q̈ + C(q,q̇)q̇ + G(q) + F(q̇), with M including the armature G²J_m and F per the
/// model's friction switch (SPEC §4). q in rad, q̇ in rad/s, q̈ in rad/s², τ in N·m.
/// Allocation-free.
///
/// # Errors
/// [`Error::WrongLength`] if a slice or `data` does not match the DOF; [`Error::NonFinite`] for
/// non-finite input.
pub fn rnea(
    model: &Model,
    data: &mut Data,
    q: &[f64],
    qd: &[f64],
    qdd: &[f64],
    tau: &mut [f64],
) -> Result<(), Error> {
    let n = model.dof();
    check_data(model, data)?;
    check_vec("q", q, n)?;
    check_vec("qd", qd, n)?;
    check_vec("qdd", qdd, n)?;
    check_len("tau", tau, n)?;
    rnea_unchecked(model, data, q, qd, qdd, tau);
    Ok(())
}

/// Gravity load G(q) of (1), N·m (RNEA with q̇ = q̈ = 0, no friction). Allocation-free.
///
/// # Errors
/// As [`rnea`].
pub fn gravity(model: &Model, data: &mut Data, q: &[f64], g: &mut [f64]) -> Result<(), Error> {
    let n = model.dof();
    check_data(model, data)?;
    check_vec("q", q, n)?;
    check_len("gravity", g, n)?;
    rnea_rigid(model, data, q, &ZEROS[..n], &ZEROS[..n], true, g);
    Ok(())
}

/// Coriolis and centrifugal torque C(q,q̇)q̇ of (1), N·m (RNEA without gravity, q̈ = 0, no
/// friction). Allocation-free.
///
/// # Errors
/// As [`rnea`].
pub fn coriolis_vector(
    model: &Model,
    data: &mut Data,
    q: &[f64],
    qd: &[f64],
    out: &mut [f64],
) -> Result<(), Error> {
    let n = model.dof();
    check_data(model, data)?;
    check_vec("q", q, n)?;
    check_vec("qd", qd, n)?;
    check_len("coriolis", out, n)?;
    rnea_rigid(model, data, q, qd, &ZEROS[..n], false, out);
    Ok(())
}

/// Bias torque b(q,q̇) = C(q,q̇)q̇ + G(q) + F(q̇) = RNEA(q, q̇, 0), N·m. Allocation-free.
///
/// # Errors
/// As [`rnea`].
pub fn bias(
    model: &Model,
    data: &mut Data,
    q: &[f64],
    qd: &[f64],
    out: &mut [f64],
) -> Result<(), Error> {
    let n = model.dof();
    rnea(model, data, q, qd, &ZEROS[..n], out)
}

/// Friction torque F(q̇) of (1) per the model's switch (SPEC §4 convention), N·m.
///
/// # Errors
/// [`Error::WrongLength`], [`Error::NonFinite`].
pub fn friction(model: &Model, qd: &[f64], out: &mut [f64]) -> Result<(), Error> {
    let n = model.dof();
    check_vec("qd", qd, n)?;
    check_len("friction", out, n)?;
    friction_into(model, qd, out);
    Ok(())
}

/// The Coriolis matrix C(q,q̇) built from the Christoffel symbols of the first kind, so that
/// Ṁ − 2C is skew-symmetric. Row-major n×n into `out` (N·m·s/rad).
///
/// Method (Robotics Toolbox `coriolis`): with h(q̇) = RNEA without gravity/friction at q̈ = 0, a
/// quadratic form Σ_jk c_ijk q̇_j q̇_k with symmetric c, one has c_·jj = h(e_j) and
/// 2c_·jk = h(e_j + e_k) − h(e_j) − h(e_k); then C_ik = Σ_j c_ijk q̇_j. n(n+1)/2 RNEA calls;
/// allocation-free but not a hot-loop kernel.
///
/// # Errors
/// As [`rnea`]; `out` must have n² entries.
pub fn coriolis_matrix(
    model: &Model,
    data: &mut Data,
    q: &[f64],
    qd: &[f64],
    out: &mut [f64],
) -> Result<(), Error> {
    let n = model.dof();
    check_data(model, data)?;
    check_vec("q", q, n)?;
    check_vec("qd", qd, n)?;
    check_len("coriolis matrix", out, n * n)?;
    out.iter_mut().for_each(|v| *v = 0.0);
    let zero = &ZEROS[..n];
    let mut hjj = [[0.0; MAX_DOF]; MAX_DOF];
    let mut e = [0.0; MAX_DOF];
    let mut h = [0.0; MAX_DOF];
    for j in 0..n {
        e[j] = 1.0;
        rnea_rigid(model, data, q, &e[..n], zero, false, &mut hjj[j][..n]);
        e[j] = 0.0;
    }
    // C_ik += c_ijk q̇_j; c_ijj = hjj[j][i].
    for j in 0..n {
        for i in 0..n {
            out[i * n + j] += hjj[j][i] * qd[j];
        }
        for k in (j + 1)..n {
            e[j] = 1.0;
            e[k] = 1.0;
            rnea_rigid(model, data, q, &e[..n], zero, false, &mut h[..n]);
            e[j] = 0.0;
            e[k] = 0.0;
            for i in 0..n {
                let c = 0.5 * (h[i] - hjj[j][i] - hjj[k][i]);
                out[i * n + k] += c * qd[j];
                out[i * n + j] += c * qd[k];
            }
        }
    }
    Ok(())
}
