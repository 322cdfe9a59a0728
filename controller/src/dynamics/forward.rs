//! Forward dynamics of (1) by Cholesky (square-root-free, M = L D Lᵀ): q̈ = M(q)⁻¹ (τ − C(q,q̇)q̇ − G(q) − F(q̇)).

use super::crba::{crba_from_trig, crba_unchecked};
use super::rnea::{check_data, rnea_unchecked_with_trig};
use crate::error::{check_len, check_vec};
use crate::robot::{Data, Model, MAX_DOF};
use crate::Error;

/// In-place square-root-free Cholesky M = L D Lᵀ of the leading n×n block: the strict lower
/// triangle is overwritten with the unit-lower L, the diagonal with D; returns 1/D (so that the
/// solves multiply instead of divide). Only the lower triangle of `a` is read.
///
/// Pivot j: D_j = M_jj − Σ_{k<j} L_jk² D_k (the square of LLᵀ's pivot); L_ij =
/// (M_ij − Σ_{k<j} L_ik L_jk D_k)/D_j.
///
/// Dispatches on n to a copy compiled for that size (every loop bound a constant, so the
/// loops unroll): the same operations in the same order as a run-time n.
#[inline]
pub(crate) fn ldlt(
    a: &mut [[f64; MAX_DOF]; MAX_DOF],
    n: usize,
    what: &'static str,
) -> Result<[f64; MAX_DOF], Error> {
    match n {
        0 => Ok([0.0; MAX_DOF]),
        1 => ldlt_n::<1>(a, what),
        2 => ldlt_n::<2>(a, what),
        3 => ldlt_n::<3>(a, what),
        4 => ldlt_n::<4>(a, what),
        5 => ldlt_n::<5>(a, what),
        6 => ldlt_n::<6>(a, what),
        7 => ldlt_n::<7>(a, what),
        _ => ldlt_n::<MAX_DOF>(a, what),
    }
}

/// [`ldlt`] for n = N (N ≤ [`MAX_DOF`]).
#[inline]
fn ldlt_n<const N: usize>(
    a: &mut [[f64; MAX_DOF]; MAX_DOF],
    what: &'static str,
) -> Result<[f64; MAX_DOF], Error> {
    let n = N.min(MAX_DOF);
    let mut inv = [0.0; MAX_DOF];
    let mut c = [0.0; MAX_DOF];
    // Constant trip counts with the triangular bounds as conditions: the loops unroll fully
    // (same operations, same order as the triangular loops).
    for j in 0..n {
        let mut d = a[j][j];
        for k in 0..n {
            if k < j {
                c[k] = a[j][k] * a[k][k]; // L_jk D_k
                d -= a[j][k] * c[k];
            }
        }
        if d <= 0.0 || !d.is_finite() {
            return Err(Error::NotPositiveDefinite {
                what,
                index: j,
                pivot: d,
            });
        }
        a[j][j] = d;
        let r = 1.0 / d;
        inv[j] = r;
        for i in 0..n {
            if i > j {
                let mut s = a[i][j];
                for k in 0..n {
                    if k < j {
                        s -= a[i][k] * c[k];
                    }
                }
                a[i][j] = s * r;
            }
        }
    }
    Ok(inv)
}

/// Solves L D Lᵀ x = b in place (b overwritten with x), L and `inv` = 1/D from [`ldlt`].
/// Dispatches on n like [`ldlt`].
#[inline]
pub(crate) fn ldlt_solve(
    l: &[[f64; MAX_DOF]; MAX_DOF],
    inv: &[f64; MAX_DOF],
    n: usize,
    b: &mut [f64],
) {
    match n {
        0 => {}
        1 => ldlt_solve_n::<1>(l, inv, b),
        2 => ldlt_solve_n::<2>(l, inv, b),
        3 => ldlt_solve_n::<3>(l, inv, b),
        4 => ldlt_solve_n::<4>(l, inv, b),
        5 => ldlt_solve_n::<5>(l, inv, b),
        6 => ldlt_solve_n::<6>(l, inv, b),
        7 => ldlt_solve_n::<7>(l, inv, b),
        _ => ldlt_solve_n::<MAX_DOF>(l, inv, b),
    }
}

/// [`ldlt_solve`] for n = N (N ≤ [`MAX_DOF`]).
#[inline]
fn ldlt_solve_n<const N: usize>(
    l: &[[f64; MAX_DOF]; MAX_DOF],
    inv: &[f64; MAX_DOF],
    b: &mut [f64],
) {
    let n = N.min(MAX_DOF);
    let b = &mut b[..n];
    for i in 0..n {
        let mut s = b[i];
        for k in 0..i {
            s -= l[i][k] * b[k];
        }
        b[i] = s;
    }
    for i in (0..n).rev() {
        let mut s = b[i] * inv[i];
        for k in (i + 1)..n {
            s -= l[k][i] * b[k];
        }
        b[i] = s;
    }
}

/// Forward dynamics, unchecked inputs.
#[inline]
pub(crate) fn forward_unchecked(
    model: &Model,
    data: &mut Data,
    q: &[f64],
    qd: &[f64],
    tau: &[f64],
    qdd: &mut [f64],
) -> Result<(), Error> {
    let n = model.dof().min(MAX_DOF);
    let q = &q[..n];
    for (i, l) in model.k()[..n].iter().enumerate() {
        let (st, ct) = (q[i] + l.offset).sin_cos();
        data.st[i] = st;
        data.ct[i] = ct;
    }
    forward_unchecked_with_trig(model, data, qd, tau, qdd)
}

/// As [`forward_unchecked`] with sin θ_i, cos θ_i of this q already in `data.st`, `data.ct`.
#[inline]
pub(crate) fn forward_unchecked_with_trig(
    model: &Model,
    data: &mut Data,
    qd: &[f64],
    tau: &[f64],
    qdd: &mut [f64],
) -> Result<(), Error> {
    let n = model.dof();
    let zero = [0.0; MAX_DOF];
    let mut b = [0.0; MAX_DOF];
    rnea_unchecked_with_trig(model, data, qd, &zero[..n], &mut b[..n]);
    crba_from_trig(model, data);
    let inv = ldlt(&mut data.mm, n, "mass matrix")?;
    for i in 0..n {
        qdd[i] = tau[i] - b[i];
    }
    ldlt_solve(&data.mm, &inv, n, qdd);
    Ok(())
}

/// Forward dynamics of the plant (1): q̈ = M(q)⁻¹(τ − C(q,q̇)q̇ − G(q) − F(q̇)), rad/s², for the
/// total joint torque `tau` (N·m; the simulator passes τ + τ_d). RNEA bias + CRBA + LDLᵀ Cholesky;
/// allocation-free.
///
/// # Errors
/// [`Error::WrongLength`], [`Error::NonFinite`]; [`Error::NotPositiveDefinite`] if M(q) is
/// singular (e.g. a chain with massless, inertia-free links and no armature).
pub fn forward_dynamics(
    model: &Model,
    data: &mut Data,
    q: &[f64],
    qd: &[f64],
    tau: &[f64],
    qdd: &mut [f64],
) -> Result<(), Error> {
    let n = model.dof();
    check_data(model, data)?;
    check_vec("q", q, n)?;
    check_vec("qd", qd, n)?;
    check_vec("tau", tau, n)?;
    check_len("qdd", qdd, n)?;
    forward_unchecked(model, data, q, qd, tau, qdd)
}

/// Solves M(q) x = b for x (M of [`super::mass_matrix`]), used for M0⁻¹ in the lumped
/// disturbance (5). `b` is overwritten with x. Allocation-free.
///
/// # Errors
/// As [`forward_dynamics`].
pub fn solve_mass(model: &Model, data: &mut Data, q: &[f64], b: &mut [f64]) -> Result<(), Error> {
    let n = model.dof();
    check_data(model, data)?;
    check_vec("q", q, n)?;
    check_vec("b", b, n)?;
    crba_unchecked(model, data, q);
    let inv = ldlt(&mut data.mm, n, "mass matrix")?;
    ldlt_solve(&data.mm, &inv, n, b);
    Ok(())
}
