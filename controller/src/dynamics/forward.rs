//! Forward dynamics of (1) by Cholesky: q̈ = M(q)⁻¹ (τ − C(q,q̇)q̇ − G(q) − F(q̇)).

use super::crba::{crba_from_trig, crba_unchecked};
use super::rnea::{check_data, rnea_unchecked};
use crate::error::{check_len, check_vec};
use crate::robot::{Data, Model, MAX_DOF};
use crate::Error;

/// In-place Cholesky M = L Lᵀ of the leading n×n block (lower triangle overwritten with L).
#[inline]
pub(crate) fn cholesky(
    a: &mut [[f64; MAX_DOF]; MAX_DOF],
    n: usize,
    what: &'static str,
) -> Result<(), Error> {
    for j in 0..n {
        let mut d = a[j][j];
        for k in 0..j {
            d -= a[j][k] * a[j][k];
        }
        if d <= 0.0 || !d.is_finite() {
            return Err(Error::NotPositiveDefinite {
                what,
                index: j,
                pivot: d,
            });
        }
        let d = d.sqrt();
        a[j][j] = d;
        let inv = 1.0 / d;
        for i in (j + 1)..n {
            let mut s = a[i][j];
            for k in 0..j {
                s -= a[i][k] * a[j][k];
            }
            a[i][j] = s * inv;
        }
    }
    Ok(())
}

/// Solves L Lᵀ x = b in place (b overwritten with x).
#[inline]
pub(crate) fn cholesky_solve(l: &[[f64; MAX_DOF]; MAX_DOF], n: usize, b: &mut [f64]) {
    for i in 0..n {
        let mut s = b[i];
        for k in 0..i {
            s -= l[i][k] * b[k];
        }
        b[i] = s / l[i][i];
    }
    for i in (0..n).rev() {
        let mut s = b[i];
        for k in (i + 1)..n {
            s -= l[k][i] * b[k];
        }
        b[i] = s / l[i][i];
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
    let n = model.dof();
    let zero = [0.0; MAX_DOF];
    let mut b = [0.0; MAX_DOF];
    rnea_unchecked(model, data, q, qd, &zero[..n], &mut b[..n]);
    crba_from_trig(model, data); // RNEA left sin θ, cos θ at this q in data.st, data.ct
    cholesky(&mut data.mm, n, "mass matrix")?;
    for i in 0..n {
        qdd[i] = tau[i] - b[i];
    }
    cholesky_solve(&data.mm, n, qdd);
    Ok(())
}

/// Forward dynamics of the plant (1): q̈ = M(q)⁻¹(τ − C(q,q̇)q̇ − G(q) − F(q̇)), rad/s², for the
/// total joint torque `tau` (N·m; the simulator passes τ + τ_d). RNEA bias + CRBA + Cholesky;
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
    cholesky(&mut data.mm, n, "mass matrix")?;
    cholesky_solve(&data.mm, n, b);
    Ok(())
}
