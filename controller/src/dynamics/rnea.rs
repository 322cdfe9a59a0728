//! Recursive Newton–Euler inverse dynamics for standard-DH chains (Luh–Walker–Paul, in the form
//! of the Robotics Toolbox `rne_dh`, so that SPEC §4's golden values apply), and the terms of the
//! plant (1) derived from it: G(q), C(q,q̇)q̇, the Christoffel C(q,q̇) matrix, F(q̇).

use crate::error::{check_len, check_vec};
use crate::robot::dh::dh_rotation;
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
/// Inputs are assumed validated.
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
    let links = model.k();
    let n = links.len();
    let mut w = Vector3::<f64>::zeros();
    let mut wd = Vector3::<f64>::zeros();
    let mut vd = if gravity {
        -model.gravity_vec()
    } else {
        Vector3::zeros()
    };
    for i in 0..n {
        let l = &links[i];
        let (st, ct) = (q[i] + l.offset).sin_cos();
        let r = dh_rotation(st, ct, l.sa, l.ca);
        data.rot[i] = r;
        let rt = r.transpose();
        let qdi = qd[i];
        // wd_i = Rᵀ(wd + z0 q̈ + w × z0 q̇), w × z0 = [w_y, −w_x, 0]
        wd = rt * (wd + Vector3::new(w.y * qdi, -w.x * qdi, qdd[i]));
        w = rt * Vector3::new(w.x, w.y, w.z + qdi);
        vd = wd.cross(&l.pstar) + w.cross(&w.cross(&l.pstar)) + rt * vd;
        data.fm[i] = if l.mass == 0.0 {
            Vector3::zeros()
        } else {
            (wd.cross(&l.com) + w.cross(&w.cross(&l.com)) + vd) * l.mass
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
            let r = &data.rot[i + 1];
            (r * f, r * nn)
        } else {
            (Vector3::zeros(), Vector3::zeros())
        };
        nn = nr + l.pstar.cross(&fr) + (l.pstar + l.com).cross(&data.fm[i]) + data.nm[i];
        f = fr + data.fm[i];
        // joint axis z_{i−1} in frame i is Rᵢᵀ z0 = [0, sin α, cos α]
        tau[i] = nn.y * l.sa + nn.z * l.ca;
    }
}

/// Friction torque F(q̇) of the plant (1), SPEC §4 convention: F_i = B_i G_i² q̇_i + |G_i| Tc_i^±
/// (Tc⁺ for q̇ > 0, Tc⁻ for q̇ < 0, none at q̇ = 0), each term only if switched on in the model.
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
            if v > 0.0 {
                t += l.coul_pos;
            } else if v < 0.0 {
                t += l.coul_neg;
            }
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
    let fr = model.friction();
    for (i, l) in model.k().iter().enumerate() {
        let v = qd[i];
        let mut t = l.armature * qdd[i];
        if fr.viscous {
            t += l.visc * v;
        }
        if fr.coulomb {
            if v > 0.0 {
                t += l.coul_pos;
            } else if v < 0.0 {
                t += l.coul_neg;
            }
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
