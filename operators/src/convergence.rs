//! Convergence checks (SPEC §2.3): sup-norm errors on a grid, error sequences with a fitted
//! rate and a verdict, the Shisha–Mond bound with an estimated modulus of continuity, and the
//! Voronovskaja limit for KS.

use crate::error::{check_x, Error, Interval, Result};
use crate::moments;
use crate::operator::{Operator, Prepared};

/// The uniform grid x_i = i/(m−1), i = 0..m−1 (m ≥ 2).
pub fn uniform_grid(m: usize) -> Result<Vec<f64>> {
    Interval::at_least(2.0).check("grid", m as f64)?;
    Ok((0..m).map(|i| i as f64 / (m - 1) as f64).collect())
}

/// max_g |L f(x_g) − f(x_g)| over `grid`.
pub fn sup_error(p: &Prepared, f: impl Fn(f64) -> f64, grid: &[f64]) -> Result<f64> {
    let mut e: f64 = 0.0;
    for &x in grid {
        let d = (p.eval(x)? - f(x)).abs();
        if !d.is_finite() {
            return Err(Error::NonFiniteFunction { t: x, value: d });
        }
        e = e.max(d);
    }
    Ok(e)
}

/// Estimated modulus of continuity ω(f; δ) = sup_{|s−t|≤δ} |f(s) − f(t)| on [0, 1], from the
/// `m`-point uniform grid (a lower estimate, exact for piecewise-linear f with nodes on the
/// grid; O(m·δ·m) work).
pub fn modulus_of_continuity(f: impl Fn(f64) -> f64, delta: f64, m: usize) -> Result<f64> {
    Interval::closed(0.0, f64::MAX).check("delta", delta)?;
    let g = uniform_grid(m)?;
    let v: Vec<f64> = g.iter().map(|&t| f(t)).collect();
    let h = 1.0 / (m - 1) as f64;
    let w = ((delta / h).floor() as usize).min(m - 1);
    let mut om: f64 = 0.0;
    for i in 0..m {
        for j in i + 1..=(i + w).min(m - 1) {
            om = om.max((v[j] - v[i]).abs());
        }
    }
    Ok(om)
}

/// Shisha–Mond bound 2 ω(f; √μ2(x)) for a positive operator with L(e0) = 1 (SPEC §2.3),
/// μ2 applied (exact cell means), ω estimated on a 4001-point grid.
pub fn shisha_mond_bound(op: &Operator, f: impl Fn(f64) -> f64, x: f64) -> Result<f64> {
    check_x(x)?;
    let mu2 = moments::central_applied(op, 2, x)?.max(0.0);
    Ok(2.0 * modulus_of_continuity(f, mu2.sqrt(), 4001)?)
}

/// Voronovskaja limit for KS (SPEC §2.3): (a + ½ − (b+1)x) f′(x) + x(1−x)/2 · f″(x).
pub fn voronovskaja_limit(stancu_a: f64, stancu_b: f64, x: f64, d1: f64, d2: f64) -> f64 {
    (stancu_a + 0.5 - (stancu_b + 1.0) * x) * d1 + x * (1.0 - x) / 2.0 * d2
}

/// The verdict of an error sequence.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Verdict {
    /// Fitted rate ≥ [`CONVERGES_RATE`] and the error at least halved over the sequence.
    Converges,
    /// Fitted rate < [`STALLS_RATE`]: the error stalls (e.g. q-BK with fixed q < 1).
    DoesNotConverge,
    /// Neither.
    Inconclusive,
}

/// Minimum fitted rate p (error ~ C n^{−p}) for [`Verdict::Converges`]; ¼ is half the slowest
/// rate (½, Lipschitz f via Shisha–Mond) of a convergent positive operator.
pub const CONVERGES_RATE: f64 = 0.25;
/// Fitted rate below which the sequence is declared non-convergent.
pub const STALLS_RATE: f64 = 0.1;

/// An error sequence with its fitted rate and verdict.
#[derive(Debug, Clone, PartialEq)]
pub struct Study {
    /// Degrees.
    pub ns: Vec<usize>,
    /// Sup-norm errors on the grid.
    pub errors: Vec<f64>,
    /// Least-squares slope p of −ln e against ln n over the second half of the sequence.
    pub rate: f64,
    /// Verdict from `rate`.
    pub verdict: Verdict,
}

/// Least-squares slope of −ln e_i against ln n_i (errors must be > 0; zeros are floored at
/// 1e-300).
pub fn fitted_rate(ns: &[usize], errors: &[f64]) -> f64 {
    let pts: Vec<(f64, f64)> = ns
        .iter()
        .zip(errors)
        .map(|(&n, &e)| ((n as f64).ln(), -e.max(1e-300).ln()))
        .collect();
    let k = pts.len() as f64;
    let mx = pts.iter().map(|p| p.0).sum::<f64>() / k;
    let my = pts.iter().map(|p| p.1).sum::<f64>() / k;
    let sxy: f64 = pts.iter().map(|p| (p.0 - mx) * (p.1 - my)).sum();
    let sxx: f64 = pts.iter().map(|p| (p.0 - mx) * (p.0 - mx)).sum();
    sxy / sxx
}

/// Sup-norm errors of `make(n)` applied to `f` on `grid` for each n of `ns` (≥ 2 degrees),
/// with the fitted rate (second half of the sequence, at least 2 points) and the verdict.
/// `make` may follow a schedule, e.g. q_n = 1 − 1/n² for q-BK.
pub fn study(
    make: impl Fn(usize) -> Result<Operator>,
    f: impl Fn(f64) -> f64 + Copy,
    ns: &[usize],
    grid: &[f64],
) -> Result<Study> {
    if ns.len() < 2 {
        return Err(Error::WrongCount {
            name: "ns",
            expected: 2,
            got: ns.len(),
        });
    }
    let mut errors = Vec::with_capacity(ns.len());
    for &n in ns {
        let p = make(n)?.prepare_fn(f)?;
        errors.push(sup_error(&p, f, grid)?);
    }
    let h = (ns.len() / 2).min(ns.len() - 2);
    let rate = fitted_rate(&ns[h..], &errors[h..]);
    let halved = errors[errors.len() - 1] <= 0.5 * errors[0];
    let verdict = if rate >= CONVERGES_RATE && halved {
        Verdict::Converges
    } else if rate < STALLS_RATE {
        Verdict::DoesNotConverge
    } else {
        Verdict::Inconclusive
    };
    Ok(Study {
        ns: ns.to_vec(),
        errors,
        rate,
        verdict,
    })
}
