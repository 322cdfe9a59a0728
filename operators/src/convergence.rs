//! Convergence checks (SPEC §2.3): sup-norm errors on a grid, error sequences with a fitted
//! rate and a verdict, the Shisha–Mond bound, and Voronovskaja limits.
//!
//! **Estimate or bound** (issue 16 item 8). The Shisha–Mond inequality
//! |L f(x) − f(x)| ≤ 2 ω(f; √μ2(x)) needs the modulus of continuity ω, a supremum over all
//! pairs of points. From samples of f alone it can only be *estimated* (from below):
//! [`modulus_of_continuity`] and [`shisha_mond_estimate`] (and `table1`'s curves) are
//! estimates, not bounds — a spike between grid nodes is invisible to them. A *guaranteed*
//! bound needs a property of f: with a Lipschitz constant L of f (|f(s) − f(t)| ≤ L|s − t|),
//! [`modulus_of_continuity_upper`] over-estimates ω rigorously and [`shisha_mond_bound`] is
//! a true bound.

use crate::error::{check_x, Error, Interval, Result};
use crate::moments;
use crate::operator::{Operator, OperatorSpec, Prepared};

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
/// `m`-point uniform grid: a **lower estimate** (only node pairs are compared; exact for
/// piecewise-linear f with nodes on the grid; O(m·δ·m) work). For a guaranteed upper bound see
/// [`modulus_of_continuity_upper`].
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

/// A guaranteed upper bound of ω(f; δ) on [0, 1] for an f with Lipschitz constant
/// `lipschitz` = L: for |s − t| ≤ δ take the nearest nodes s′, t′ of the `m`-point grid
/// (spacing h, |s − s′|, |t − t′| ≤ h/2), so |s′ − t′| ≤ δ + h and
/// |f(s) − f(t)| ≤ |f(s′) − f(t′)| + L h, i.e. ω(f; δ) ≤ ω_grid(δ + h) + L h, with ω_grid the
/// maximum over node pairs at most δ + h apart (O(m·(δ+h)·m) work). The computed nodes
/// i/(m−1) are within ε of the exact ones, which adds 2Lε (included); the rounding of f's own
/// values is not (it is the caller's f). Also ω(f; δ) ≤ L δ; the smaller of the two is
/// returned. Errors: δ < 0 or not finite, L < 0 or not finite, m < 2.
pub fn modulus_of_continuity_upper(
    f: impl Fn(f64) -> f64,
    delta: f64,
    m: usize,
    lipschitz: f64,
) -> Result<f64> {
    Interval::closed(0.0, f64::MAX).check("delta", delta)?;
    Interval::closed(0.0, f64::MAX).check("lipschitz", lipschitz)?;
    let g = uniform_grid(m)?;
    let v: Vec<f64> = g.iter().map(|&t| f(t)).collect();
    let h = 1.0 / (m - 1) as f64;
    // Node pairs i < j with (j − i) h ≤ δ + h: j − i ≤ ⌊δ/h⌋ + 1 (rounded up once more
    // against the rounding of δ/h: more pairs only raise the maximum).
    let w = (((delta / h).floor() as usize).saturating_add(2)).min(m - 1);
    let mut om: f64 = 0.0;
    for i in 0..m {
        for j in i + 1..=(i + w).min(m - 1) {
            om = om.max((v[j] - v[i]).abs());
        }
    }
    Ok((om + lipschitz * (h + 2.0 * f64::EPSILON)).min(lipschitz * delta))
}

/// The Shisha–Mond *estimate* 2 ω̂(f; √μ2(x)) for a positive operator with L(e0) = 1
/// (SPEC §2.3), μ2 applied (exact cell means), ω̂ [`modulus_of_continuity`] on a 4001-point
/// grid: a lower estimate of the right-hand side, not a bound (see the module docs; use
/// [`shisha_mond_bound`] when a Lipschitz constant of f is known).
pub fn shisha_mond_estimate(op: &Operator, f: impl Fn(f64) -> f64, x: f64) -> Result<f64> {
    check_x(x)?;
    let mu2 = moments::central_applied(op, 2, x)?.max(0.0);
    Ok(2.0 * modulus_of_continuity(f, mu2.sqrt(), 4001)?)
}

/// The Shisha–Mond bound 2 ω(f; √μ2(x)) (SPEC §2.3), guaranteed for a positive operator with
/// L(e0) = 1 and an f with Lipschitz constant `lipschitz` on [0, 1]: ω from
/// [`modulus_of_continuity_upper`] on a 4001-point grid, μ2 applied (exact cell means; its
/// rounding, ≲ 1e-15 relative, is far below the grid term L h). Error if the operator is not
/// positive (the inequality does not hold then), or as `modulus_of_continuity_upper`.
pub fn shisha_mond_bound(
    op: &Operator,
    f: impl Fn(f64) -> f64,
    lipschitz: f64,
    x: f64,
) -> Result<f64> {
    check_x(x)?;
    if !op.is_positive() {
        return Err(Error::NotPositive {
            what: "the Shisha–Mond bound",
        });
    }
    let mu2 = moments::central_applied(op, 2, x)?.max(0.0);
    Ok(2.0 * modulus_of_continuity_upper(f, mu2.sqrt(), 4001, lipschitz)?)
}

/// Voronovskaja limit for KS (SPEC §2.3): (a + ½ − (b+1)x) f′(x) + x(1−x)/2 · f″(x).
pub fn voronovskaja_limit(stancu_a: f64, stancu_b: f64, x: f64, d1: f64, d2: f64) -> f64 {
    (stancu_a + 0.5 - (stancu_b + 1.0) * x) * d1 + x * (1.0 - x) / 2.0 * d2
}

/// lim_{n→∞} n [L_n f(x) − f(x)] for the operator family of `spec` with its shape and Stancu
/// parameters held fixed (f ∈ C²; x ∈ (0, 1)), from the moments:
/// n(L e1 − x) → A(x) and n L((t − x)²) → x(1 − x), so the limit is A f′ + x(1−x)/2 · f″.
/// * Bernstein: A = 0.
/// * BK, KS, α-BK, λ-BK: A = a + ½ − (b+1)x. (α-BK: e1 is KS's, and the α term of e2 is
///   2(1−α)x(1−x)/N², O(1/n²); λ-BK: the λ term of e1 is O(λ/n²) — SPEC §2.3.)
/// * BKS with λ fixed (independent of n): a shape term λ_{j−1}/C(n, j) is O(1/n) only for j
///   within O(1) of 0 or n, where b_{j,n}(x) is exponentially small, so at interior x BKS
///   equals BKS with λ = 0 up to O(e^{−cn}). That is the degree-(n−1) Bernstein operator with
///   F_p for p < m and F_{p+1} for p ≥ m (m = ⌊n/2⌋; SPEC §2.2 item 6): the node shifts by 1/N
///   on the upper half, so A = a + ½ − (b+2)x + H, H = lim P(p ≥ m), p ~ Bin(n−1, x):
///   H = 0 for x < ½, 1 for x > ½, and ½ at x = ½ (exactly ½ for every even n). The limit
///   jumps by f′(½) at x = ½; near ½ the convergence is not uniform.
/// * q-BK (fixed q < 1 does not converge) and Stancu–Pólya (converges only if polya → 0):
///   `None`.
pub fn voronovskaja_limit_of(spec: &OperatorSpec, x: f64, d1: f64, d2: f64) -> Option<f64> {
    let quad = x * (1.0 - x) / 2.0 * d2;
    let ks = |a: f64, b: f64| voronovskaja_limit(a, b, x, d1, d2);
    match spec {
        OperatorSpec::Bernstein { .. } => Some(quad),
        OperatorSpec::Bk { .. } => Some(ks(0.0, 0.0)),
        OperatorSpec::Ks {
            stancu_a, stancu_b, ..
        }
        | OperatorSpec::AlphaBk {
            stancu_a, stancu_b, ..
        }
        | OperatorSpec::LambdaBk {
            stancu_a, stancu_b, ..
        } => Some(ks(*stancu_a, *stancu_b)),
        OperatorSpec::Bks {
            stancu_a, stancu_b, ..
        } => {
            let h = if x < 0.5 {
                0.0
            } else if x > 0.5 {
                1.0
            } else {
                0.5
            };
            Some((stancu_a + 0.5 - (stancu_b + 2.0) * x + h) * d1 + quad)
        }
        _ => None,
    }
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
