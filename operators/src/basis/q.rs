//! Phillips' q-Bernstein basis (SPEC §2.2 item 3):
//! p_{n,k}(q; x) = [n k]_q x^k Π_{s=0}^{n−k−1} (1 − q^s x), q ∈ (0, 1]; q = 1 is Bernstein.
//! A partition of unity, nonnegative on [0, 1]. Fast values via the normalised ratio chain with
//! p_{k+1}/p_k = [n−k]_q/[k+1]_q · x/(1 − q^{n−k−1} x).

use super::ratio;
use crate::error::{Interval, Result};
use crate::functional::q_int;

/// Allowed q: (0, 1].
pub const Q_RANGE: Interval = Interval::left_open(0.0, 1.0);

/// Validates n ≥ 1 and q ∈ (0, 1].
pub fn validate(n: usize, q: f64) -> Result<()> {
    Interval::at_least(1.0).check("n", n as f64)?;
    Q_RANGE.check("q", q)?;
    Ok(())
}

/// The Gaussian binomial [n k]_q = Π_{i=1}^{k} [n−k+i]_q/[i]_q.
pub fn q_binom(n: usize, k: usize, q: f64) -> f64 {
    if k > n {
        return 0.0;
    }
    (1..=k).fold(1.0, |c, i| c * q_int(n - k + i, q) / q_int(i, q))
}

/// p_{n,k}(q; x) literally (oracle).
pub fn value_direct(n: usize, q: f64, k: usize, x: f64) -> f64 {
    let prod: f64 = (0..n - k).map(|s| 1.0 - q.powi(s as i32) * x).product();
    q_binom(n, k, q) * x.powi(k as i32) * prod
}

fn ratio_fn(n: usize, q: f64, x: f64) -> impl Fn(usize) -> f64 {
    move |k| q_int(n - k, q) / q_int(k + 1, q) * x / (1.0 - q.powi((n - k - 1) as i32) * x)
}

/// p_{n,k}(q; x), k = 0..n, into `out` (any n; no overflow).
pub fn values_into(n: usize, q: f64, x: f64, out: &mut [f64]) {
    if x == 0.0 || x == 1.0 {
        out.fill(0.0);
        out[if x == 0.0 { 0 } else { n }] = 1.0;
        return;
    }
    ratio::values_into(out, ratio_fn(n, q, x));
}

/// Σ_k G_k p_{n,k}(q; x) (any n; no overflow).
pub fn eval(g: &[f64], q: f64, x: f64) -> f64 {
    let n = g.len() - 1;
    if x <= 0.0 {
        return g[0];
    }
    if x >= 1.0 {
        return g[n];
    }
    ratio::weighted_mean(n + 1, ratio_fn(n, q, x), |k| g[k])
}
