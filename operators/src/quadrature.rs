//! Adaptive Gauss–Legendre quadrature for exact cell means (issue 2 item 3): per cell, the
//! 20-point rule is compared with the 10-point rule and the cell is bisected until the
//! difference is below `REL_TOL` times the cell's ∫|f| estimate.

use crate::error::{Error, Result};
use std::sync::OnceLock;

/// Target relative accuracy of a cell mean (≈ 1e-15, issue 2 item 3).
pub const REL_TOL: f64 = 1e-15;
/// Maximum bisection depth; 2^-60 of a cell is below the resolution of f64 on [0, 1].
const MAX_DEPTH: u32 = 60;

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
    while let Some((a, b, depth)) = stack.pop() {
        let (coarse, _) = apply(g, &mut f, a, b)?;
        let (fine, _) = apply(r, &mut f, a, b)?;
        let est = (fine - coarse).abs();
        if est <= tol * (b - a) / (hi - lo) || est <= 4.0 * f64::EPSILON * fine.abs() {
            total += fine;
        } else if depth >= MAX_DEPTH {
            return Err(Error::Quadrature {
                lo: a,
                hi: b,
                estimate: est,
            });
        } else {
            let m = 0.5 * (a + b);
            stack.push((a, m, depth + 1));
            stack.push((m, b, depth + 1));
        }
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
