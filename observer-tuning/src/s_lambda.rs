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
//! [`s_from_tracking_index`] solves it by Halley's iteration on the second form
//! λ·s(1+s) − 2(1−s)³, whose two terms are evaluated without cancellation, from a starting guess
//! exact in both asymptotic regimes, with a bracketed Newton/bisection fallback. [`s_from_tracking_index_paper`] is the paper's Cardano formula (53), kept as a
//! reference implementation.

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

/// s from the tracking index λ (SPEC §3, "s from λ"; the paper's (53) solved stably): the unique
/// root in (0, 1) of 2s³ + (λ−6)s² + (λ+6)s − 2 = 0.
///
/// Accurate to ≤ 1e-14 relative error for every λ in [1e-12, 1e12] (tested against exact
/// big-integer bisection), and strictly decreasing in λ. Outside that range it stays finite and
/// in (0, 1] up to `f64::MAX` and down to the smallest subnormal; below λ ≈ 1e-47 the root lies
/// within half an ulp of 1 and may round to 1.0 (then [`crate::Gains::from_tracking_index`]
/// reports [`Error::S`]). Allocation-free,
/// ≤ 5 Halley steps on the tested range.
///
/// Errors: [`Error::TrackingIndex`] if λ ≤ 0, NaN or ±∞.
pub fn s_from_tracking_index(lambda: f64) -> Result<f64> {
    let lambda = check_lambda(lambda)?;
    Ok(solve_s(lambda))
}

/// The solver behind [`s_from_tracking_index`], for a validated λ > 0: Halley's iteration
/// (cubically convergent, one division per step) from the guess
/// s₀ = 1/(1 + c + c²/2 + c³/2), c ≈ λ^{1/3}, which matches s = 1 − c + c²/2 + O(c³) as λ → 0
/// and s ≈ 2/λ as λ → ∞. c comes from the exponent-division bit trick (a few % accurate, no
/// `cbrt` call: libm's `cbrt` alone costs more than the whole solve). Should an iterate leave
/// (0, 1), the bracketed Newton/bisection solver takes over.
#[inline]
pub(crate) fn solve_s(lambda: f64) -> f64 {
    let c = approx_cbrt(lambda);
    let mut s = 1.0 / (1.0 + c * (1.0 + c * (0.5 + 0.5 * c)));
    for _ in 0..MAX_HALLEY_ITERATIONS {
        let next = halley_step(lambda, s);
        if !(next > 0.0 && next < 1.0) {
            break;
        }
        if (next - s).abs() <= HALLEY_STOP * next {
            let last = halley_step(lambda, next);
            return if last > 0.0 && last < 1.0 { last } else { next };
        }
        s = next;
    }
    solve_s_bracketed(lambda)
}

/// ∛x to a few per cent for positive normal x, by dividing the biased exponent by three
/// (Kahan's constant); exact arithmetic on the bit pattern, no libm call.
#[inline(always)]
fn approx_cbrt(x: f64) -> f64 {
    f64::from_bits(x.to_bits() / 3 + 0x2a9f_7893_782d_a1ce)
}

/// One Halley step s − 2pp′/(2p′² − pp″) on p_λ(s) = λ·s(1+s) − 2(1−s)³.
#[inline(always)]
fn halley_step(lambda: f64, s: f64) -> f64 {
    let u = 1.0 - s;
    let f = lambda * s * (1.0 + s) - 2.0 * u * u * u;
    let d1 = lambda * (1.0 + 2.0 * s) + 6.0 * u * u;
    let d2 = 2.0 * lambda - 12.0 * u;
    s - 2.0 * f * d1 / (2.0 * d1 * d1 - f * d2)
}

/// Once a Halley step δ is below this fraction of s the next one leaves an error ~ C·δ³
/// (C ≲ 1/(1−s)² + 1), far below an ulp for every λ served: it is taken and the loop ends.
const HALLEY_STOP: f64 = 1e-6;
/// Halley needs ≤ 4 steps from the guess on [1e-12, 1e12] (measured); beyond this cap the
/// bracketed solver decides.
const MAX_HALLEY_ITERATIONS: usize = 12;

/// Safeguarded Newton/bisection on a shrinking sign bracket: slow but cannot fail. The fallback
/// of [`solve_s`].
fn solve_s_bracketed(lambda: f64) -> f64 {
    let mut s = 0.5;
    let (mut lo, mut hi) = (0.0_f64, 1.0_f64);
    for _ in 0..MAX_NEWTON_ITERATIONS {
        let (f, df) = residual(lambda, s);
        if f == 0.0 {
            return s;
        }
        if f > 0.0 {
            hi = s;
        } else {
            lo = s;
        }
        let mut next = s - f / df;
        if next == s {
            return s;
        }
        if next <= lo || next >= hi {
            // Newton left the bracket: bisect instead.
            next = 0.5 * (lo + hi);
        } else if (next - s).abs() <= NEWTON_STOP * next {
            // In the quadratic regime: one last polishing step reaches rounding level.
            let (f, df) = residual(lambda, next);
            return next - f / df;
        }
        s = next;
    }
    s
}

/// p_λ(s) = λ·s(1+s) − 2(1−s)³ and its derivative λ(1+2s) + 6(1−s)².
#[inline(always)]
fn residual(lambda: f64, s: f64) -> (f64, f64) {
    let u = 1.0 - s;
    (
        lambda * s * (1.0 + s) - 2.0 * u * u * u,
        lambda * (1.0 + 2.0 * s) + 6.0 * u * u,
    )
}

/// Once a Newton step δ is below this fraction of s the iteration is in its quadratic regime: the
/// new iterate's error is ~ C·δ² with C = |p″/2p′| ≲ 1/(1−s) + 1, and one more (polishing) step
/// squares that again, ~ C³δ⁴ ≪ one ulp for every λ served.
const NEWTON_STOP: f64 = 1e-8;
/// Hard cap on Newton/bisection iterations (bisection alone halves the bracket: 64 suffices for
/// any f64 in (0, 1) far beyond what the asymptotic guess needs, typically 3–5 iterations).
const MAX_NEWTON_ITERATIONS: usize = 80;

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
        for i in 0..=96 {
            let l = 10f64.powf(-12.0 + 0.25 * i as f64);
            let (a, b) = (solve_s(l), solve_s_bracketed(l));
            assert!(
                (a - b).abs() <= 4.0 * f64::EPSILON * a,
                "λ = {l:e}: {a} vs {b}"
            );
        }
    }
}
