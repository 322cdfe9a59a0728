//! The Pólya(–Schurer) basis of (34)–(39) (SPEC §2.2 item 7), degree d = m + p, increment
//! a = `polya` ≥ 0: φ_k(t) = C(d,k) t^{(k,−a)} (1−t)^{(d−k,−a)} / 1^{(d,−a)},
//! t^{(k,−a)} = Π_{v=0}^{k−1} (t + v a). a = 0 is Bernstein. It is the beta-binomial law, a
//! partition of unity; ratios φ_{k+1}/φ_k = (d−k)/(k+1) · (t + k a)/((1−t) + (d−k−1) a).

use super::{binom, ratio};
use crate::error::{Interval, Result};

/// Validates the Stancu–Pólya–Schurer parameters: m ≥ 1, polya ≥ 0, node_gamma > −m (positive
/// node denominator), node_beta finite.
pub fn validate(m: usize, polya: f64, node_beta: f64, node_gamma: f64) -> Result<()> {
    Interval::at_least(1.0).check("n", m as f64)?;
    Interval::closed(0.0, f64::MAX).check("polya", polya)?;
    Interval::closed(f64::MIN, f64::MAX).check("node_beta", node_beta)?;
    Interval {
        lo: -(m as f64),
        hi: f64::MAX,
        lo_open: true,
        hi_open: false,
    }
    .check("node_gamma", node_gamma)?;
    Ok(())
}

fn rising(t: f64, k: usize, a: f64) -> f64 {
    (0..k).map(|v| t + v as f64 * a).product()
}

/// φ_k(t) literally (oracle).
pub fn value_direct(d: usize, a: f64, k: usize, t: f64) -> f64 {
    binom(d as i64, k as i64) * rising(t, k, a) * rising(1.0 - t, d - k, a) / rising(1.0, d, a)
}

fn ratio_fn(d: usize, a: f64, t: f64) -> impl Fn(usize) -> f64 {
    move |k| {
        (d - k) as f64 / (k + 1) as f64 * (t + k as f64 * a) / ((1.0 - t) + (d - k - 1) as f64 * a)
    }
}

/// φ_k(t), k = 0..d, into `out` (any d; no overflow).
pub fn values_into(d: usize, a: f64, t: f64, out: &mut [f64]) {
    if t == 0.0 || t == 1.0 {
        out.fill(0.0);
        out[if t == 0.0 { 0 } else { d }] = 1.0;
        return;
    }
    ratio::values_into(out, ratio_fn(d, a, t));
}

/// Σ_k G_k φ_k(t).
pub fn eval(g: &[f64], a: f64, t: f64) -> f64 {
    let d = g.len() - 1;
    if t <= 0.0 {
        return g[0];
    }
    if t >= 1.0 {
        return g[d];
    }
    ratio::weighted_mean(d + 1, ratio_fn(d, a, t), |k| g[k])
}
