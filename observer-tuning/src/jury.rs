//! Jury's stability test (the Schur–Cohn–Jury table) for real polynomials, and the stability
//! region of the one-knob design (SPEC §3: all poles inside the unit circle ⇔ 0 < s < 1).

use crate::error::{Error, Result};
use crate::poles::characteristic_polynomial;

/// Largest degree [`jury_stable`] accepts (it works on a fixed stack buffer: no allocation).
pub const JURY_MAX_DEGREE: usize = 15;

/// Jury's test: `true` iff every root of c₀zⁿ + … + cₙ (descending powers, c₀ ≠ 0) lies strictly
/// inside the unit circle. Each row of Jury's table is the Schur–Cohn reduction
/// q(z) = [c₀·p(z) − cₙ·p*(z)]/z of degree n−1 (p* the reversed polynomial); p is stable iff
/// |cₙ| < |c₀| and q is stable. Roots on the circle count as unstable.
///
/// The necessary conditions p(1) > 0 and (−1)ⁿp(−1) > 0 are checked first, and each table
/// entry c₀c_k − cₙc_{n−k} is formed by Kahan's fused-multiply-add difference of products
/// (accurate relative to the entry, not to the products). Still, in f64 the verdict is only as
/// good as the coefficients: on the one-knob design's expanded (54), whose value at z = 1,
/// −2(1−s)³, sinks below the rounding of its O(1) coefficients as s → 1, it answers `false`
/// for most 0 < s < 1 with 1 − s ≤ 9.1e-6 (measured on 367 350 log-spaced s; 1.3e-4 before
/// the difference of products) and for s < 7.9e-18. For that design use [`jury_stable_s`],
/// exact for every f64 s.
///
/// Errors: [`Error::DegeneratePolynomial`] (c₀ = 0, fewer than 2 coefficients or degree above
/// [`JURY_MAX_DEGREE`]); [`Error::NonFinite`].
pub fn jury_stable(coeffs: &[f64]) -> Result<bool> {
    let n = coeffs.len();
    if !(2..=JURY_MAX_DEGREE + 1).contains(&n) || coeffs[0] == 0.0 {
        return Err(Error::DegeneratePolynomial {
            len: n,
            leading: coeffs.first().copied().unwrap_or(0.0),
        });
    }
    for &v in coeffs {
        if !v.is_finite() {
            return Err(Error::NonFinite {
                parameter: "polynomial coefficient",
                value: v,
            });
        }
    }
    // Jury's necessary conditions first (sign normalised to c₀ > 0): p(1) > 0 and
    // (−1)ⁿ·p(−1) > 0. The table implies them in exact arithmetic, but near a root at z = ±1
    // its decisive entries are differences of O(1) numbers, while p(±1) is a plain sum that
    // keeps its sign: without them (and with plain products) the table answered `true` for
    // (α, β, γ) = (1.3725, 5.0e-9, −7.9e-9), where p(1) = 2γ < 0 and ρ = 1.0001076
    // (tests/jury.rs).
    // Scaled by the largest |cᵢ| so that the sums cannot overflow.
    let scale = coeffs.iter().fold(0.0f64, |m, c| m.max(c.abs()));
    let sign = coeffs[0].signum();
    let (mut at_1, mut at_m1) = (0.0f64, 0.0f64);
    for (i, &c) in coeffs.iter().enumerate() {
        let c = c / scale;
        at_1 += c;
        // (−1)ⁿ·p(−1) = Σ cᵢ·(−1)^(n−i)·(−1)ⁿ = Σ cᵢ·(−1)ⁱ
        at_m1 += if i % 2 == 0 { c } else { -c };
    }
    if !(sign * at_1 > 0.0 && sign * at_m1 > 0.0) {
        return Ok(false);
    }
    let mut buf = [0.0f64; JURY_MAX_DEGREE + 1];
    let mut next = [0.0f64; JURY_MAX_DEGREE + 1];
    buf[..n].copy_from_slice(coeffs);
    let mut len = n;
    while len > 1 {
        let (lead, last) = (buf[0], buf[len - 1]);
        if last.abs() >= lead.abs() {
            return Ok(false);
        }
        // q_k = c₀·c_k − c_n·c_{n−k}, k = 0..n−1 (the z⁻¹ drops the vanishing last term).
        let mut scale = 0.0f64;
        for k in 0..len - 1 {
            next[k] = diff_of_products(lead, buf[k], last, buf[len - 1 - k]);
            scale = scale.max(next[k].abs());
        }
        // Normalise to avoid overflow/underflow through the recursion (does not change roots).
        if scale == 0.0 || !scale.is_finite() {
            return Ok(false);
        }
        let inv = 1.0 / scale;
        for k in 0..len - 1 {
            buf[k] = next[k] * inv;
        }
        len -= 1;
    }
    Ok(true)
}

/// a·b − c·d with one rounding error's worth of accuracy relative to the result (Kahan's
/// algorithm with fused multiply-adds), not relative to a·b: the table's entries near a root on
/// the circle are such cancelling differences.
#[inline]
fn diff_of_products(a: f64, b: f64, c: f64, d: f64) -> f64 {
    let w = c * d;
    let e = (-c).mul_add(d, w);
    let f = a.mul_add(b, -w);
    f + e
}

/// Jury's test for arbitrary dimensionless gains (α, β, γ) with K = [α, β/T, 2γ/T²] (49) on
/// det(zI − (I−KH)F) (SPEC §3). Errors: [`Error::NonFinite`].
pub fn jury_stable_gains(alpha: f64, beta: f64, gamma: f64) -> Result<bool> {
    jury_stable(&characteristic_polynomial(alpha, beta, gamma)?)
}

/// Jury's test for the one-knob design with parameter s (SPEC §3), **decided on the factored
/// form** of the corrected (54): R(z) = −(z − s)·Q(z), Q(z) = (1+s)z² + (s²−6s+1)z + s(1+s).
/// Any finite s (the stability region is found, not assumed).
///
/// The conditions are Jury's for each factor: |s| < 1 for z − s, and for the quadratic with
/// a₂ = 1+s > 0 (degree-2 table) Q(1) > 0, Q(−1) > 0, |a₀| < a₂, with Q(1) = 2(1−s)²,
/// Q(−1) = 8s and a₂ − |a₀| = (1+s)(1−|s|) written as products. For 1+s < 0 the table on −Q
/// fails at −Q(1) = −2(1−s)² < 0; s = −1 puts a root at infinity (R's degree drops): unstable.
///
/// **Why the factored form.** On the expanded det(zI − (I−KH)F) the table's decisive entries are
/// differences of O(1) coefficients that must come out as small as Q(1) = 2(1−s)² ≈ 2λ^{2/3} —
/// the three poles crowd toward z = 1 as λ → 0 — so the expanded test answered `false` at 5 of
/// 121 λ in [1.26e-12, 2e-12] and at every λ ≤ 1e-13 although 0 < s < 1. Here every condition
/// is the sign of a product of f64 factors whose own signs are exact (1 − s is exact for
/// s ∈ [½, 2] and nonzero for s ≠ 1; (1−s)² ≥ 2^-106 cannot underflow), so the verdict is exact
/// for every f64 s. Rooting instead (poles with error bounds) would be a second copy of the
/// closed-form/eigenvalue checks, and undecidable exactly where a pole is within its bound of
/// the circle. Tested against 60-digit mpmath root moduli around every boundary point
/// (`tests/ref/jury_s.txt`). Errors: [`Error::NonFinite`].
pub fn jury_stable_s(s: f64) -> Result<bool> {
    if !s.is_finite() {
        return Err(Error::NonFinite {
            parameter: "s",
            value: s,
        });
    }
    let a2 = 1.0 + s;
    if a2 == 0.0 {
        return Ok(false);
    }
    let u = 1.0 - s;
    // Signs of Q(1), Q(−1), a₂ − |a₀| after normalising to a₂ > 0 (σ = sign a₂).
    let sigma = a2.signum();
    let q_at_1 = sigma * 2.0 * u * u;
    let q_at_m1 = sigma * 8.0 * s;
    let a2_minus_a0 = a2.abs() * (1.0 - s.abs());
    let real_factor = s.abs() < 1.0;
    Ok(real_factor && q_at_1 > 0.0 && q_at_m1 > 0.0 && a2_minus_a0 > 0.0)
}

/// The stability region of the one-knob design: the open interval (0, 1) of s (SPEC §3, claim
/// C6). A design is stable iff `STABLE_S_INTERVAL.0 < s < STABLE_S_INTERVAL.1`.
pub const STABLE_S_INTERVAL: (f64, f64) = (0.0, 1.0);

/// `true` iff the one-knob design with this s has all poles strictly inside the unit circle,
/// i.e. 0 < s < 1 (SPEC §3, claim C6: the verdict of [`jury_stable_s`], derived there). Any f64
/// accepted (NaN → false).
pub fn s_is_stable(s: f64) -> bool {
    s > STABLE_S_INTERVAL.0 && s < STABLE_S_INTERVAL.1
}
