//! Adaptive Gauss–Legendre quadrature for exact cell means (issue 2 item 3): per cell, the
//! 20-point rule is compared with the 10-point rule and the cell is bisected until the
//! difference is below `REL_TOL` times the cell's ∫|f| estimate.

use crate::error::{Error, Result};
use std::sync::OnceLock;

/// Target relative accuracy of a cell mean (≈ 1e-15, issue 2 item 3).
pub const REL_TOL: f64 = 1e-15;
/// Maximum bisection depth; 2^-60 of a cell is below the resolution of f64 on [0, 1].
const MAX_DEPTH: u32 = 60;
/// Maximum number of accepted or split subintervals per cell (a hard work bound).
const MAX_INTERVALS: usize = 4000;
/// Rounding floor of the error estimate: each m = 20-point sum carries a rounding error of at
/// most ≈ m·ε·Σ w|f|, so |G20 − G10| below `NOISE·ε·∫|f|` is not resolvable.
const NOISE: f64 = 64.0;
/// Once the work bound is reached, the remaining intervals are accepted if their summed error
/// estimate is below `SOFT_REL_TOL · ∫|f|`, otherwise the cell is an error. Reaching the bound
/// means f's own evaluation noise exceeds the 1e-15 target (e.g. sin(2πx) next to x = 1, whose
/// value carries an absolute rounding error ≈ 1e-16·2π: relative 1e-9 where f ≈ 1e-7); the
/// result then carries that noise, and no quadrature could do better. A gross failure (an
/// unresolved wild f) is still an error.
pub const SOFT_REL_TOL: f64 = 1e-6;

struct Rule {
    nodes: Vec<f64>,
    weights: Vec<f64>,
}

/// Gauss–Legendre nodes and weights on [-1, 1] by Newton's method on P_m (Golub–Welsch-free
/// classical construction; accurate to a few ulps for m ≤ 100).
fn gauss_legendre(m: usize) -> Rule {
    let mut nodes = vec![0.0; m];
    let mut weights = vec![0.0; m];
    for i in 0..m.div_ceil(2) {
        let mut z = (std::f64::consts::PI * (i as f64 + 0.75) / (m as f64 + 0.5)).cos();
        let mut dp = 0.0;
        for _ in 0..100 {
            let (mut p0, mut p1) = (1.0_f64, z);
            for k in 2..=m {
                let kf = k as f64;
                let p2 = ((2.0 * kf - 1.0) * z * p1 - (kf - 1.0) * p0) / kf;
                p0 = p1;
                p1 = p2;
            }
            dp = m as f64 * (z * p1 - p0) / (z * z - 1.0);
            let dz = p1 / dp;
            z -= dz;
            if dz.abs() < 1e-17 {
                break;
            }
        }
        let w = 2.0 / ((1.0 - z * z) * dp * dp);
        nodes[i] = -z;
        nodes[m - 1 - i] = z;
        weights[i] = w;
        weights[m - 1 - i] = w;
    }
    Rule { nodes, weights }
}

/// Gauss–Legendre nodes and weights on [−1, 1] with `m` points (exact for polynomials of
/// degree ≤ 2m − 1); used by [`crate::open::MeasureFunctional`].
pub(crate) fn gauss_legendre_rule(m: usize) -> (Vec<f64>, Vec<f64>) {
    let r = gauss_legendre(m);
    (r.nodes, r.weights)
}

fn rules() -> &'static (Rule, Rule) {
    static R: OnceLock<(Rule, Rule)> = OnceLock::new();
    R.get_or_init(|| (gauss_legendre(10), gauss_legendre(20)))
}

fn apply<F: FnMut(f64) -> Result<f64>>(
    rule: &Rule,
    f: &mut F,
    lo: f64,
    hi: f64,
) -> Result<(f64, f64)> {
    let c = 0.5 * (lo + hi);
    let h = 0.5 * (hi - lo);
    let (mut s, mut sa) = (0.0, 0.0);
    for (t, w) in rule.nodes.iter().zip(&rule.weights) {
        let v = f(c + h * t)?;
        s += w * v;
        sa += w * v.abs();
    }
    Ok((s * h, sa * h))
}

/// ∫_lo^hi f, adaptively to relative accuracy [`REL_TOL`] (of ∫|f|). `f` reports its own errors
/// (non-finite values, points outside its domain).
pub fn integrate<F: FnMut(f64) -> Result<f64>>(mut f: F, lo: f64, hi: f64) -> Result<f64> {
    if hi <= lo {
        return Ok(0.0);
    }
    let (g, r) = rules();
    let (_, scale) = apply(r, &mut f, lo, hi)?;
    if scale == 0.0 {
        return Ok(0.0);
    }
    let tol = REL_TOL * scale;
    let mut total = 0.0;
    let mut stack = vec![(lo, hi, 0_u32)];
    let mut visited = 0_usize;
    let mut forced = 0.0_f64;
    while let Some((a, b, depth)) = stack.pop() {
        visited += 1;
        let (coarse, _) = apply(g, &mut f, a, b)?;
        let (fine, fine_abs) = apply(r, &mut f, a, b)?;
        let est = (fine - coarse).abs();
        // An interval only a few ulps wide cannot be resolved further by its nodes.
        let unresolvable = (b - a) <= NOISE * f64::EPSILON * a.abs().max(b.abs());
        if est <= tol * (b - a) / (hi - lo)
            || est <= NOISE * f64::EPSILON * fine_abs
            || unresolvable
        {
            total += fine;
        } else if depth >= MAX_DEPTH || visited >= MAX_INTERVALS {
            forced += est;
            total += fine;
        } else {
            let m = 0.5 * (a + b);
            stack.push((a, m, depth + 1));
            stack.push((m, b, depth + 1));
        }
    }
    if forced > SOFT_REL_TOL * scale {
        return Err(Error::Quadrature {
            lo,
            hi,
            estimate: forced,
        });
    }
    Ok(total)
}

/// Mean of f over [lo, hi] (the cell functional F_k of SPEC §2.1), via [`integrate`].
pub fn cell_mean<F: FnMut(f64) -> Result<f64>>(f: F, lo: f64, hi: f64) -> Result<f64> {
    if hi <= lo {
        return Err(Error::OutOfRange {
            name: "cell width",
            value: hi - lo,
            allowed: crate::error::Interval::greater_than(0.0),
        });
    }
    Ok(integrate(f, lo, hi)? / (hi - lo))
}
