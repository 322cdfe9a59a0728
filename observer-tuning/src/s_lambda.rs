//! The relation between the tracking index λ (50) and the design parameter s = √(1−α) (52), (53).
//!
//! From (51)–(52), λ = 2γ/s = 2(1−s)³/(s(1+s)). Clearing denominators gives the cubic of SPEC §3,
//!
//! ```text
//! p_λ(s) = 2s³ + (λ−6)s² + (λ+6)s − 2 = λ·s(1+s) − 2(1−s)³,
//! ```
//!
//! which is strictly increasing on [0, 1] (p′ = λ(1+2s) + 6(1−s)² > 0) with p(0) = −2 < 0 and
//! p(1) = 2λ > 0, so for every λ > 0 it has exactly one root in (0, 1); by the implicit-function
//! theorem ds/dλ = −s(1+s)/p′(s) < 0, so s decreases strictly in λ.
//!
//! In u = 1 − s the same cubic reads q(u) = 2u³ − λ(1−u)(2−u), increasing on [0, 1].
//! [`s_from_tracking_index`] and [`one_minus_s_from_tracking_index`] solve whichever of the two
//! is small (s for λ ≥ 1/3, u below) by Halley's iteration on these cancellation-free forms, from
//! a starting guess exact in both asymptotic regimes, finish with one Newton step whose residual
//! is evaluated in double-double arithmetic, and get the other variable by one subtraction, so
//! both s and u are right to ≤ 2ε for every λ > 0 (see `solve_su`); a bracketed Newton/bisection
//! fallback guards the iteration. Below [`MIN_TRACKING_INDEX`] ≈ 1.71e-49, s rounds to 1.0 in
//! f64: s is then refused with a typed error, and u (≈ λ^{1/3}) is still returned by
//! [`one_minus_s_from_tracking_index`]. [`s_from_tracking_index_paper`] is the paper's Cardano
//! formula (53), kept as a reference implementation.

use crate::dd::{fast_two_sum, two_prod, two_sum};
use crate::error::{Error, Result};

/// 12√3 ≈ 20.78: the largest λ for which the paper's formula (53) is real (432 − λ² ≥ 0).
pub const PAPER_FORMULA_MAX_LAMBDA: f64 = 20.784_609_690_826_528;

/// Validates a tracking index: finite and strictly positive.
pub(crate) fn check_lambda(lambda: f64) -> Result<f64> {
    if lambda.is_finite() && lambda > 0.0 {
        Ok(lambda)
    } else {
        Err(Error::TrackingIndex { value: lambda })
    }
}

/// Validates a design parameter: 0 < s < 1.
pub(crate) fn check_s(s: f64) -> Result<f64> {
    if s > 0.0 && s < 1.0 {
        Ok(s)
    } else {
        Err(Error::S { value: s })
    }
}

/// Tracking index λ from s (SPEC §3; (51) with (52)): λ = 2γ/s = 2(1−s)³ / (s(1+s)).
///
/// Dimensionless. Rounding error ≤ 5 ulp (five correctly rounded operations; 1−s is exact for
/// s ≥ ½ by Sterbenz' lemma). Errors: [`Error::S`] unless 0 < s < 1.
pub fn tracking_index_from_s(s: f64) -> Result<f64> {
    let s = check_s(s)?;
    let u = 1.0 - s;
    Ok(2.0 * u * u * u / (s * (1.0 + s)))
}

/// The smallest tracking index [`s_from_tracking_index`] and [`crate::Gains::from_tracking_index`]
/// accept, ≈ 1.71e-49: below it 1 − s < 2^-54 (half an ulp of 1), so the f64 nearest to s is 1.0
/// and "s ∈ (0, 1)" cannot be returned; [`one_minus_s_from_tracking_index`] still gives u = 1 − s.
///
/// It is λ(u) = 2u³/((1−u)(2−u)) at u = 2^-54·(1 + 2^-48), rounded (mpmath, 60 digits:
/// 1.710569414459023587…e-49); the exact threshold u = 2^-54 is at λ = 1.7105694144590053…e-49.
/// The margin 2^-48 exceeds the solver's error in u (≤ 2ε), so every λ ≥ this constant gives an
/// s < 1 (test `smallest_tracking_index_is_the_edge_of_s_below_one`), and λ in the sliver
/// [1.7105694144590053e-49, this) — relative width 3·2^-48 ≈ 1e-14 — is refused although its s
/// would round to 1 − 2^-53: a conservative, documented edge rather than a verdict that depends
/// on the last bit of u.
pub const MIN_TRACKING_INDEX: f64 = 1.710_569_414_459_023_4e-49;

/// s from the tracking index λ (SPEC §3, "s from λ"; the paper's (53) solved stably): the unique
/// root in (0, 1) of 2s³ + (λ−6)s² + (λ+6)s − 2 = 0.
///
/// Accurate to ≤ 1e-15 relative error (≤ 2ε by construction, see the module docs) for every λ from
/// [`MIN_TRACKING_INDEX`] to `f64::MAX` — SPEC asks 1e-14 on [1e-12, 1e12] — tested against
/// 60-digit mpmath references (`tests/ref/`) and an exact big-integer bisection, and strictly
/// decreasing in λ. For λ ≥ 9e307 the root is below `f64::MIN_POSITIVE` and is returned as a
/// subnormal (within one subnormal ulp). Allocation-free.
///
/// Errors: [`Error::TrackingIndex`] if λ ≤ 0, NaN or ±∞; [`Error::TrackingIndexBelowResolution`]
/// if 0 < λ < [`MIN_TRACKING_INDEX`] (s would round to 1.0; the error carries u = 1 − s).
pub fn s_from_tracking_index(lambda: f64) -> Result<f64> {
    let lambda = check_lambda(lambda)?;
    let (s, u) = solve_su(lambda);
    check_resolution(lambda, u)?;
    Ok(s)
}

/// u = 1 − s from the tracking index λ (SPEC §3, the root of the cubic written in u:
/// 2u³ = λ(1−u)(2−u)), for **every** finite λ > 0 down to the smallest subnormal, to ≤ 2ε
/// relative error (u ≈ λ^{1/3} as λ → 0, u ≈ 1 − 2/λ as λ → ∞). This is the variable that stays
/// representable where s itself rounds to 1 (λ < [`MIN_TRACKING_INDEX`]).
///
/// Errors: [`Error::TrackingIndex`] if λ ≤ 0, NaN or ±∞.
pub fn one_minus_s_from_tracking_index(lambda: f64) -> Result<f64> {
    let lambda = check_lambda(lambda)?;
    Ok(solve_su(lambda).1)
}

/// Refuses λ below [`MIN_TRACKING_INDEX`] (s would round to 1.0).
pub(crate) fn check_resolution(lambda: f64, one_minus_s: f64) -> Result<()> {
    if lambda < MIN_TRACKING_INDEX {
        Err(Error::TrackingIndexBelowResolution {
            value: lambda,
            min: MIN_TRACKING_INDEX,
            one_minus_s,
        })
    } else {
        Ok(())
    }
}

/// λ from which s ≤ ½ (λ(½) = 1/3 exactly): above it s is the small, primary unknown, below it
/// u = 1 − s is.
const LAMBDA_S_HALF: f64 = 1.0 / 3.0;
/// Above 2^60 the asymptotic form s = 2/(λ + 8) is exact to O(s²) ≤ 2^-118 relative (from
/// λs = 2(1−s)³/(1+s) = 2(1 − 4s + O(s²))): two roundings, ≤ ε.
const LAMBDA_ASYMPTOTIC: f64 = 1_152_921_504_606_846_976.0; // 2^60
/// Below 2^-600, u < 2^-200 and (1−u)(2−u) = 2(1 − 3u/2 + …) is 2 to far below an ulp, so
/// u = ∛λ; it is computed on λ·2^900 (exact scaling) so that subnormal λ lose nothing.
const LAMBDA_TINY: f64 = 2.409_919_865_102_884e-181; // 2^-600

/// The solver behind [`s_from_tracking_index`] and [`crate::Gains::from_tracking_index`] for a
/// validated λ > 0: returns (s, u = 1 − s), **each** to ≤ 2ε relative error, with the smaller of
/// the two as the primary unknown so that neither is obtained by a cancelling subtraction.
///
/// - 1/3 ≤ λ < 2^60 (s ≤ ½): Halley's iteration on p(s) = λ·s(1+s) − 2(1−s)³ from the guess
///   s₀ = 2/(λ + 8 − 28/(λ + 6.5)) (≤ 6 % off, exact as λ → ∞), then one Newton step whose residual is evaluated
///   in double-double arithmetic, so the result is the root rounded once (≤ ½ ulp plus the
///   quadratic remainder of a step from ≤ 1e-18 relative error); u = 1 − s rounds once more.
/// - 2^-600 ≤ λ < 1/3 (s > ½): the same on q(u) = 2u³ − λ(1−u)(2−u) from
///   u₀ = t/(1+t), t = c + c²/2 + c³/2, c ≈ λ^{1/3} (= 1 − 1/(1 + t) without cancellation; exact
///   as λ → 0); s = 1 − u.
/// - λ ≥ 2^60: s = 2/(λ + 8); λ < 2^-600: u = ∛λ (see the constants).
///
/// c comes from the exponent-division bit trick (a few % accurate, no `cbrt` call: libm's `cbrt`
/// alone costs more than the whole solve). Should a Halley iterate leave (0, 1), the bracketed
/// Newton/bisection solver [`solve_bracketed`] takes over. Why the primary variable matters: the
/// old solver iterated on s only and formed u = 1 − s afterwards, which loses −log₂(u) bits
/// (u = 1e-4 at λ = 1e-12), and its fallback stopped as if in a quadratic regime at λ < 1e-24.
#[inline]
pub(crate) fn solve_su(lambda: f64) -> (f64, f64) {
    if lambda >= LAMBDA_ASYMPTOTIC {
        let s = 2.0 / (lambda + 8.0);
        return (s, 1.0 - s);
    }
    if lambda < LAMBDA_TINY {
        let u = tiny_u(lambda);
        return (1.0 - u, u);
    }
    // Two calls with a literal flag: each is inlined and specialised, so the branch on the
    // primary variable is taken once, not in every step.
    if lambda >= LAMBDA_S_HALF {
        halley_solve(lambda, true)
    } else {
        halley_solve(lambda, false)
    }
}

/// Halley's iteration in the primary unknown (s if `small_s`, else u) from the asymptotic guess,
/// the double-double Newton finish, and the bracketed fallback: the body of [`solve_su`] for
/// 2^-600 ≤ λ < 2^60.
#[inline(always)]
fn halley_solve(lambda: f64, small_s: bool) -> (f64, f64) {
    let mut x = if small_s {
        // 2/s = λ(1+s)/(1−s)³ = λ + 8 − 28/λ + O(λ⁻²) (expand (1+s)/(1−s)³ = 1 + 4s + 9s² + …
        // with λs = 2 − 8s + O(s²)); the shift 6.5 in the last term is fitted so that this
        // guess is within 6 % of s on [⅓, ∞) (1.3 % at λ = 10, 1e-10 at 1e4), where the
        // ∛λ guess below is 10–20 % off for λ in [10, 1e4]: one or two Halley steps fewer.
        2.0 / (lambda + 8.0 - 28.0 / (lambda + 6.5))
    } else {
        let c = approx_cbrt(lambda);
        let t = c * (1.0 + c * (0.5 + 0.5 * c));
        t / (1.0 + t)
    };
    for _ in 0..MAX_HALLEY_ITERATIONS {
        let next = halley_step(lambda, x, small_s);
        if !(next > 0.0 && next < 1.0) {
            break;
        }
        if (next - x).abs() <= HALLEY_STOP * next {
            let last = newton_step_dd(lambda, next, small_s);
            let x = if last > 0.0 && last < 1.0 { last } else { next };
            return pair(x, small_s);
        }
        x = next;
    }
    pair(solve_bracketed(lambda, small_s), small_s)
}

/// (s, u) from the primary unknown x (s if `small_s`, else u).
#[inline(always)]
fn pair(x: f64, small_s: bool) -> (f64, f64) {
    if small_s {
        (x, 1.0 - x)
    } else {
        (1.0 - x, x)
    }
}

/// u = ∛λ for λ < 2^-600, from μ = λ·2^900 ∈ [2^-174, 2^300) (exact) with one double-double
/// Newton polish of v³ = μ after libm's `cbrt`, then u = v·2^-300 (exact).
fn tiny_u(lambda: f64) -> f64 {
    const UP: f64 = 8.452_712_498_170_644e270; // 2^900
    const DOWN: f64 = 4.909_093_465_297_727e-91; // 2^-300
    let mu = lambda * UP;
    let v = mu.cbrt();
    let (v2, v2l) = two_prod(v, v);
    let (v3, e) = two_prod(v2, v);
    let r = (v3 - mu) + (e + v2l * v);
    (v - r / (3.0 * v2)) * DOWN
}

/// ∛x to a few per cent for positive normal x, by dividing the biased exponent by three
/// (Kahan's constant); exact arithmetic on the bit pattern, no libm call.
#[inline(always)]
fn approx_cbrt(x: f64) -> f64 {
    f64::from_bits(x.to_bits() / 3 + 0x2a9f_7893_782d_a1ce)
}

/// The cubic in the primary unknown x and its first two derivatives, in f64:
/// p(s) = λ·s(1+s) − 2(1−s)³ (`small_s`) or q(u) = 2u³ − λ(1−u)(2−u); both increase on [0, 1].
#[inline(always)]
fn residual(lambda: f64, x: f64, small_s: bool) -> (f64, f64, f64) {
    let y = 1.0 - x;
    if small_s {
        (
            lambda * x * (1.0 + x) - 2.0 * y * y * y,
            lambda * (1.0 + 2.0 * x) + 6.0 * y * y,
            2.0 * lambda - 12.0 * y,
        )
    } else {
        (
            2.0 * x * x * x - lambda * y * (1.0 + y),
            6.0 * x * x + lambda * (1.0 + 2.0 * y),
            12.0 * x - 2.0 * lambda,
        )
    }
}

/// One Halley step x − 2ff′/(2f′² − ff″).
#[inline(always)]
fn halley_step(lambda: f64, x: f64, small_s: bool) -> f64 {
    let (f, d1, d2) = residual(lambda, x, small_s);
    x - 2.0 * f * d1 / (2.0 * d1 * d1 - f * d2)
}

/// One Newton step x − f(x)/f′(x) with f evaluated in double-double arithmetic (relative error
/// ~2^-100 of its terms): at the root the terms of f cancel, and in plain f64 their rounding
/// (~4ε of a term) would move x by up to ~2ε; here the step leaves only its own rounding.
/// The cubics are taken in nested form, so that f is one product minus a constant that it
/// cancels exactly (Sterbenz) near the root, with two error-free products and three error-free
/// sums in all:
/// p(s) = s·M − 2, M = (λ + 6) + s·((λ − 6) + 2s) (`small_s`; = λs(1+s) − 2(1−s)³ expanded);
/// q(u) = u·K − 2λ, K = (2λ + λ) + u·(2u − λ) (= 2u³ − λ(1−u)(2−u) expanded).
/// 2s, 2u and 2λ are exact; M ≥ 4 and K ≥ 2λ/u > 0 at the root, and the one cancellation
/// inside them (λ + 6 against s·(λ − 6 + 2s) ≥ −2.4 near λ = ⅓) loses < 2 bits of the ~2^-100.
/// The derivative comes from the same nested form: p′ = M + s·(N + 2s) with N = λ − 6 + 2s,
/// q′ = K + u·(A + 2u) with A = 2u − λ (plain f64: its rounding only perturbs a quadratically
/// convergent step).
#[inline(always)]
fn newton_step_dd(lambda: f64, x: f64, small_s: bool) -> f64 {
    let x2 = 2.0 * x;
    let (f, d1) = if small_s {
        // N = (λ − 6) + 2s, M = (λ + 6) + s·N, p = s·M − 2
        let (n1, n1e) = two_sum(lambda, -6.0);
        let (n, ne) = two_sum(n1, x2);
        let nl = n1e + ne;
        let (xn, xne) = two_prod(x, n);
        let xnl = xne + x * nl;
        let (m1, m1e) = two_sum(lambda, 6.0);
        // |s·N| ≤ max(λ, 6)·s < λ + 6 for s ≤ ⅔: the fast sum is exact
        let (m, me) = fast_two_sum(m1, xn);
        let ml = (m1e + me) + xnl;
        let (xm, xme) = two_prod(x, m);
        ((xm - 2.0) + (xme + x * ml), m + x * (n + x2))
    } else {
        // A = 2u − λ, K = (2λ + λ) + u·A, q = u·K − 2λ
        let (a, ae) = two_sum(x2, -lambda);
        let (xa, xae) = two_prod(x, a);
        let xal = xae + x * ae;
        let (k1, k1e) = fast_two_sum(2.0 * lambda, lambda);
        let (k, ke) = two_sum(k1, xa);
        let kl = (k1e + ke) + xal;
        let (xk, xke) = two_prod(x, k);
        ((xk - 2.0 * lambda) + (xke + x * kl), k + x * (a + x2))
    };
    x - f / d1
}

/// Once a Halley step δ is below this fraction of x, the iterate it produced has relative error
/// ≲ K·δ³ ≤ 5e-12 (K ≲ 1/(1−x)² + 1 ≤ 5 with x ≤ ⅔), and the double-double Newton step, whose
/// error is quadratic (≲ C·e², C ≤ 5), takes that to ≲ 1e-22 ≪ ε/2: the loop ends there. (The
/// earlier 1e-6 spent one more Halley step, ~50 instructions, on an iterate already right to
/// ~1e-13; `tests/edges.rs` and `tests/s_lambda.rs` check the result to 2ε against mpmath.)
const HALLEY_STOP: f64 = 1e-4;
/// Halley needs ≤ 4 steps from the guess on [2^-600, 2^60] (measured); beyond this cap the
/// bracketed solver decides.
const MAX_HALLEY_ITERATIONS: usize = 12;

/// Safeguarded Newton/bisection in the primary unknown x on a shrinking sign bracket: slow but
/// cannot fail. The fallback of [`solve_su`]. It stops only when the bracket is down to a few
/// ulps (or f(x) = 0), never on the size of a step, then polishes once in double-double.
fn solve_bracketed(lambda: f64, small_s: bool) -> f64 {
    let (mut lo, mut hi) = (0.0_f64, 1.0_f64); // f(0) < 0 < f(1) in both variables
    let mut x = 0.5;
    for _ in 0..MAX_BRACKET_ITERATIONS {
        let (f, df, _) = residual(lambda, x, small_s);
        if f == 0.0 {
            break;
        }
        if f > 0.0 {
            hi = x;
        } else {
            lo = x;
        }
        if hi - lo <= BRACKET_ULPS * f64::EPSILON * hi {
            break;
        }
        let next = x - f / df;
        x = if next > lo && next < hi {
            next
        } else {
            0.5 * (lo + hi)
        };
    }
    let polished = newton_step_dd(lambda, x, small_s);
    if polished > 0.0 && polished < 1.0 {
        polished
    } else {
        x
    }
}

/// The bracket is accepted once it is this many ε of its upper end wide (then one double-double
/// Newton step from a point within 4ε of the root lands within rounding of it).
const BRACKET_ULPS: f64 = 4.0;
/// Hard cap on Newton/bisection iterations: bisection alone needs ≤ 53 + 200 halvings to reach
/// 4ε relative width at the smallest root it serves (u ≥ 2^-200 for λ ≥ 2^-600).
const MAX_BRACKET_ITERATIONS: usize = 400;

/// The paper's closed form (53), with its σ read as η (SPEC §3): Cardano's formula
///
/// ```text
/// s = η/6 − λ/6 + λ(λ−18)/(6η) + 1,
/// η = ∛(27λ² − 108λ − λ³ + 3√3·λ·√(432 − λ²)).
/// ```
///
/// **Reference implementation only.** It is real only for 0 < λ ≤ 12√3 (`PAPER_FORMULA_MAX_LAMBDA`)
/// and loses accuracy as λ → 0: the radicand is 27λ² + O(λ³) but is formed from terms of size
/// 108λ, so its relative error grows like 4ε/λ; the error in s is bounded by ~ε/λ^{2/3}. Measured
/// against an exact oracle (test `paper_formula_loses_accuracy_at_small_lambda`): ≈2e-15 for
/// λ ≥ 1e-2, ≈2e-12 at λ = 1e-6, ≈1e-11 at 1e-7, up to ≈5e-10 at λ = 1e-11..1e-12, against
/// ≤ 4e-16 for [`s_from_tracking_index`]. Use the latter.
///
/// Errors: [`Error::TrackingIndex`] if λ ≤ 0 or not finite; [`Error::ReferenceFormulaRange`] if
/// λ > 12√3.
pub fn s_from_tracking_index_paper(lambda: f64) -> Result<f64> {
    let lambda = check_lambda(lambda)?;
    if lambda > PAPER_FORMULA_MAX_LAMBDA {
        return Err(Error::ReferenceFormulaRange {
            value: lambda,
            max: PAPER_FORMULA_MAX_LAMBDA,
        });
    }
    let l = lambda;
    let root = (432.0 - l * l).max(0.0).sqrt();
    let radicand = 27.0 * l * l - 108.0 * l - l * l * l + 3.0 * 3.0_f64.sqrt() * l * root;
    let eta = radicand.cbrt();
    Ok(eta / 6.0 - l / 6.0 + l * (l - 18.0) / (6.0 * eta) + 1.0)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The fallback solver agrees with the fast path (both converge to the rounding level of the
    /// same residual, so within a few ulps: 4ε relative).
    #[test]
    fn bracketed_fallback_agrees_with_halley() {
        // Both end in the same double-double Newton step from within a few ulps of the root, so
        // they agree to rounding: 2ε relative in the primary unknown.
        for i in 0..=(4 * 78) {
            let l = 10f64.powf(-180.0 + 0.25 * i as f64);
            if !(LAMBDA_TINY..LAMBDA_ASYMPTOTIC).contains(&l) {
                continue;
            }
            let small_s = l >= LAMBDA_S_HALF;
            let (s, u) = solve_su(l);
            let a = if small_s { s } else { u };
            let b = solve_bracketed(l, small_s);
            assert!(
                (a - b).abs() <= 2.0 * f64::EPSILON * a,
                "λ = {l:e}: {a} vs {b}"
            );
        }
    }
}
