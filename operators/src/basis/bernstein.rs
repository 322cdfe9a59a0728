//! The Bernstein basis b_{n,k}(x) = C(n,k) x^k (1−x)^{n−k} (SPEC §2) and fast, stable
//! evaluation of polynomials in Bernstein form (issue 2 item 4).
//!
//! * n ≤ [`HORNER_MAX`]: the Schumaker–Volk scheme — Horner in s = x/(1−x) (or (1−x)/x for
//!   x > ½, so s ≤ 1) on the pre-scaled coefficients C(n,k)G_k, split into even and odd chains;
//!   O(n), one multiply-add per term (no `mul_add`: without FMA hardware in the baseline target it is a libm call). With s ≤ 1 every term is bounded by C(n,k)|G_k|, and
//!   C(n,k) ≤ 2^n does not overflow for n ≤ 1000; the error is O(n ε) Σ b_{n,k}|G_k|.
//! * n > [`HORNER_MAX`]: the mode-centred ratio scheme — start at the mode k* = ⌊(n+1)x⌋ with
//!   weight 1, walk outwards with w_{k±1} = w_k r_k (the ratios are ≤ 1 there, the binomial
//!   distribution being unimodal), stop when a weight drops below [`TAIL_CUT`], and divide by
//!   Σ w (partition of unity makes the normaliser free). Only the ≈ ±10√(n x(1−x)) significant
//!   terms are touched; no overflow, underflow or NaN for any n. The error is
//!   O(ε √(n x(1−x))) max|G|.

use super::binom;
use super::ratio;
use crate::error::{check_x, Result};

/// Largest degree evaluated by the Horner (Schumaker–Volk) scheme.
pub const HORNER_MAX: usize = 160;
/// Weights (relative to the mode's weight 1) below this are dropped by the mode scheme; the
/// dropped mass is < 1e-20·σ ≪ ε·Σw.
pub const TAIL_CUT: f64 = 1e-20;

/// b_{n,k}(x) literally (oracle; exact binomial below 2^53, saturates for n ≳ 1030).
pub fn value_direct(n: usize, k: usize, x: f64) -> f64 {
    if k > n {
        return 0.0;
    }
    binom(n as i64, k as i64) * x.powi(k as i32) * (1.0 - x).powi((n - k) as i32)
}

/// b_{n,k}(x), k = 0..n, into `out` (length n+1), for any n (normalised ratio chain).
pub fn values_into(n: usize, x: f64, out: &mut [f64]) {
    debug_assert_eq!(out.len(), n + 1);
    if x == 0.0 || x == 1.0 {
        out.fill(0.0);
        out[if x == 0.0 { 0 } else { n }] = 1.0;
        return;
    }
    let s = x / (1.0 - x);
    ratio::values_into(out, |k| (n - k) as f64 / (k + 1) as f64 * s);
}

/// A polynomial in Bernstein form Σ_k G_k b_{n,k}(x), prepared for fast evaluation.
#[derive(Debug, Clone, PartialEq)]
pub struct BernsteinPoly {
    g: Vec<f64>,
    scaled: Vec<f64>,
}

impl BernsteinPoly {
    /// From the coefficients G_0..G_n (n = len − 1 ≥ 0).
    pub fn new(g: Vec<f64>) -> Self {
        let n = g.len().saturating_sub(1);
        let scaled = if n <= HORNER_MAX {
            let mut c = 1.0;
            let mut out = Vec::with_capacity(n + 1);
            for (k, gk) in g.iter().enumerate() {
                out.push(c * gk);
                c = c * (n - k) as f64 / (k + 1) as f64;
            }
            out
        } else {
            Vec::new()
        };
        Self { g, scaled }
    }

    /// Degree n.
    pub fn degree(&self) -> usize {
        self.g.len() - 1
    }

    /// Coefficients G_k.
    pub fn coefficients(&self) -> &[f64] {
        &self.g
    }

    /// Value at x ∈ [0, 1] (error otherwise).
    pub fn eval(&self, x: f64) -> Result<f64> {
        check_x(x)?;
        Ok(self.eval_unchecked(x))
    }

    /// Value at x, assuming x ∈ [0, 1] (no check; garbage in, garbage out).
    #[inline]
    pub fn eval_unchecked(&self, x: f64) -> f64 {
        if self.scaled.is_empty() {
            self.eval_mode(x)
        } else {
            self.eval_horner(x)
        }
    }

    /// Schumaker–Volk Horner scheme (n ≤ [`HORNER_MAX`]).
    #[inline]
    pub fn eval_horner(&self, x: f64) -> f64 {
        let b = &self.scaled;
        let n = b.len() - 1;
        if x <= 0.5 {
            let s = x / (1.0 - x);
            horner2(n, s, |k| b[k]) * (1.0 - x).powi(n as i32)
        } else {
            let s = (1.0 - x) / x;
            horner2(n, s, |k| b[n - k]) * x.powi(n as i32)
        }
    }

    /// Mode-centred ratio scheme (any n).
    pub fn eval_mode(&self, x: f64) -> f64 {
        let g = &self.g;
        let n = g.len() - 1;
        if x <= 0.0 {
            return g[0];
        }
        if x >= 1.0 {
            return g[n];
        }
        let s = x / (1.0 - x);
        let si = (1.0 - x) / x;
        let ks = (((n + 1) as f64 * x).floor() as usize).min(n);
        let (mut num, mut den) = (g[ks], 1.0);
        let (mut wu, mut ku, mut wd, mut kd) = (1.0_f64, ks, 1.0_f64, ks);
        loop {
            let mut active = false;
            if ku < n && wu > TAIL_CUT {
                wu *= (n - ku) as f64 / (ku + 1) as f64 * s;
                ku += 1;
                num += wu * g[ku];
                den += wu;
                active = true;
            }
            if kd > 0 && wd > TAIL_CUT {
                wd *= kd as f64 / (n - kd + 1) as f64 * si;
                kd -= 1;
                num += wd * g[kd];
                den += wd;
                active = true;
            }
            if !active {
                break;
            }
        }
        num / den
    }

    /// The direct basis sum Σ G_k b_{n,k}(x) with literal basis values (test oracle; n ≲ 1000).
    pub fn eval_direct(&self, x: f64) -> f64 {
        let n = self.degree();
        self.g
            .iter()
            .enumerate()
            .map(|(k, gk)| gk * value_direct(n, k, x))
            .sum()
    }
}

/// Σ_{k=0}^{n} c(k) s^k by two interleaved Horner chains in s² (even and odd k).
#[inline(always)]
fn horner2(n: usize, s: f64, c: impl Fn(usize) -> f64) -> f64 {
    let t = s * s;
    let top_even = n - n % 2;
    let mut e = c(top_even);
    let (mut o, mut k_odd) = if n >= 1 {
        let top_odd = if n % 2 == 1 { n } else { n - 1 };
        (c(top_odd), top_odd)
    } else {
        (0.0, 0)
    };
    let mut k_even = top_even;
    while k_even >= 2 {
        k_even -= 2;
        e = e * t + c(k_even);
        if k_odd >= 3 {
            k_odd -= 2;
            o = o * t + c(k_odd);
        }
    }
    while k_odd >= 3 {
        k_odd -= 2;
        o = o * t + c(k_odd);
    }
    o * s + e
}
