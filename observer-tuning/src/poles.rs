//! Poles of the observer, three independent ways (SPEC §3): the closed form in s, the eigenvalues
//! of (I − KH)F, and the roots of the corrected characteristic polynomial (54).
//!
//! **Which eigenvalue route [`verify_poles`] uses, and why.** The eigenvalues of (I − KH)F come
//! from [`eigenvalue_poles`]: the crate's allocation-free 3×3 real Schur kernel
//! ([`crate::eigen3`]: one Givens Hessenberg reduction, Francis double-shift QR, `dlanv2`'s 2×2
//! formula) on the [`balanced_transition_matrix`]. It has the same normwise backward stability
//! as nalgebra's general `Schur`, but nalgebra's generic, dynamically-sized path alone took
//! ≈ 1.7 µs at the design point and ≈ 4 µs at λ = 10⁻⁶ (22 of its iterations), over the 2 µs
//! budget of issue #3 for the whole design + verification; the kernel takes 4–5 Francis steps
//! there (≈ 0.5 µs on a lightly loaded machine). nalgebra's route stays public as
//! [`eigenvalue_poles_nalgebra`] / [`eigenvalues_balanced_nalgebra`]: it is the kernel's fallback
//! (should the kernel not converge — never observed) and the independent oracle of the tests
//! (`tests/eigen3.rs`, agreement within a derived bound, ≈ 1e-12 for well-separated poles).
//! The roots of (54) ([`cubic_roots`]) use neither eigenvalue routine nor the closed form.

use crate::eigen3::eigenvalues_3x3;
use crate::error::{Error, Result};
use crate::gains::Gains;
use nalgebra::{Complex, Matrix3};

/// A complex number (re, im) in f64.
pub type C64 = Complex<f64>;

fn finite(parameter: &'static str, value: f64) -> Result<f64> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(Error::NonFinite { parameter, value })
    }
}

/// The monic characteristic polynomial det(zI − (I−KH)F) for general dimensionless gains with
/// K = [α, β/T, 2γ/T²] (SPEC §3): z³ + (α+β+γ−3)z² + (3−2α−β+γ)z + (α−1), coefficients in
/// descending powers of z. Independent of T. Errors: [`Error::NonFinite`].
pub fn characteristic_polynomial(alpha: f64, beta: f64, gamma: f64) -> Result<[f64; 4]> {
    let (a, b, c) = (
        finite("alpha", alpha)?,
        finite("beta", beta)?,
        finite("gamma", gamma)?,
    );
    Ok([1.0, a + b + c - 3.0, 3.0 - 2.0 * a - b + c, a - 1.0])
}

/// The paper's (54), corrected (SPEC §3): R(z) = (−s−1)z³ + (7s−1)z² + (s³−7s²)z + (s³+s²),
/// descending powers of z, for any finite s (stability-region analysis needs s ∉ (0,1) too).
/// R = −(1+s)·det(zI − (I−KH)F). Errors: [`Error::NonFinite`].
pub fn characteristic_polynomial_54(s: f64) -> Result<[f64; 4]> {
    let s = finite("s", s)?;
    Ok([
        -s - 1.0,
        7.0 * s - 1.0,
        s * s * s - 7.0 * s * s,
        s * s * s + s * s,
    ])
}

/// (54) **as printed** in the paper, with the erratum "s³ + s³" (= 2s³) as constant term. Kept
/// only to document the typo: with it G_θ(1) ≠ 1 (see tests). Errors: [`Error::NonFinite`].
pub fn characteristic_polynomial_54_as_printed(s: f64) -> Result<[f64; 4]> {
    let s = finite("s", s)?;
    Ok([
        -s - 1.0,
        7.0 * s - 1.0,
        s * s * s - 7.0 * s * s,
        2.0 * s * s * s,
    ])
}

/// Closed-form poles (SPEC §3): s and [−(s²−6s+1) ± (1−s)√(s²−14s+1)] / (2(1+s)), the roots of
/// (z − s)·[(1+s)z² + (s²−6s+1)z + s(1+s)]. The pair is complex with modulus √s for
/// 7−4√3 < s < 1. Any finite s ≠ −1. Errors: [`Error::NonFinite`]; [`Error::S`] for s = −1
/// (the leading coefficient 1+s vanishes).
pub fn closed_form_poles(s: f64) -> Result<[C64; 3]> {
    let s = finite("s", s)?;
    if s == -1.0 {
        return Err(Error::S { value: s });
    }
    let b = s * s - 6.0 * s + 1.0;
    let disc = s * s - 14.0 * s + 1.0;
    let den = 2.0 * (1.0 + s);
    let u = 1.0 - s;
    let pair = if disc >= 0.0 {
        // Real pair: the larger-magnitude root first, the other from the product s (Vieta),
        // avoiding cancellation.
        let q = -(b + b.signum() * u.abs() * disc.sqrt()) / den;
        let other = if q != 0.0 { s / q } else { -b / (1.0 + s) };
        [C64::new(q, 0.0), C64::new(other, 0.0)]
    } else {
        let re = -b / den;
        let im = u * (-disc).sqrt() / den;
        [C64::new(re, im), C64::new(re, -im)]
    };
    Ok([C64::new(s, 0.0), pair[0], pair[1]])
}

/// The closed-loop observer matrix (I − KH)F of the constant-acceleration model, in physical
/// units: F = [[1, T, T²/2], [0, 1, T], [0, 0, 1]], H = [1, 0, 0], K = [k₁, k₂, k₃] (49).
/// x̂(k) = (I−KH)F x̂(k−1) + K y(k).
pub fn transition_matrix(k: [f64; 3], dt: f64) -> Matrix3<f64> {
    let t = dt;
    let f = Matrix3::new(1.0, t, 0.5 * t * t, 0.0, 1.0, t, 0.0, 0.0, 1.0);
    let kh = Matrix3::new(k[0], 0.0, 0.0, k[1], 0.0, 0.0, k[2], 0.0, 0.0);
    (Matrix3::identity() - kh) * f
}

/// The balanced observer matrix B = D⁻¹·(I − KH)F·D, D = diag(1, 1/T, 2/T²): the matrix of
/// (I − KH)F in the dimensionless state [θ, Tω, T²a/2] (SPEC §3, crate docs), built from the
/// physical [`transition_matrix`] by the diagonal similarity. It has the same eigenvalues, and
/// ‖B‖ ~ 1 whatever T, so an eigenvalue backward error ε‖B‖ does not scale with 1/T².
pub fn balanced_transition_matrix(k: [f64; 3], dt: f64) -> Matrix3<f64> {
    let a = transition_matrix(k, dt);
    let d = [1.0, 1.0 / dt, 2.0 / (dt * dt)];
    Matrix3::from_fn(|i, j| a[(i, j)] * d[j] / d[i])
}

/// Poles as the eigenvalues of (I − KH)F (SPEC §3), the route [`verify_poles`] uses: the
/// dedicated 3×3 real Schur kernel [`crate::eigen3::eigenvalues_3x3`] on the
/// [`balanced_transition_matrix`]. nalgebra's `Schur` ([`eigenvalue_poles_nalgebra`], bounded)
/// is the fallback should the kernel not converge (never observed) and the oracle in the tests;
/// should that fail too, the roots of the characteristic polynomial ([`cubic_roots`]). It always
/// returns (NaN poles only for non-finite input).
pub fn eigenvalue_poles(gains: &Gains) -> [C64; 3] {
    eigenvalues_balanced(gains.gain(), gains.dt())
}

/// [`eigenvalue_poles`] for an arbitrary gain vector K = [k₁, k₂, k₃] (49) in physical units
/// and period T > 0 (SPEC §3: Jury's test for general (α, β, γ) is checked against it).
pub fn eigenvalues_balanced(k: [f64; 3], dt: f64) -> [C64; 3] {
    let b = balanced_transition_matrix(k, dt);
    eigenvalues_3x3(&b)
        .or_else(|| eigenvalues_3x3_nalgebra(&b).ok())
        .unwrap_or_else(|| {
            // det(zI − (I−KH)F) in the dimensionless gains α = k₁, β = k₂T, γ = k₃T²/2 (49)
            characteristic_polynomial(k[0], k[1] * dt, 0.5 * k[2] * dt * dt)
                .and_then(|c| cubic_roots(&c))
                .unwrap_or([C64::new(f64::NAN, f64::NAN); 3])
        })
}

/// Iteration bound of the nalgebra route ([`eigenvalue_poles_nalgebra`]) per attempt: nalgebra's
/// unbounded `complex_eigenvalues` loops forever on some 3×3 matrices (seen in a stress run of
/// `tests/eigen3.rs`: 7 hangs in 15.4 M random matrices); a converging 3×3 takes a few dozen.
pub const SCHUR_MAX_ITERATIONS: usize = 1000;

/// Poles as the eigenvalues of (I − KH)F (SPEC §3) by nalgebra's general real Schur
/// decomposition (`Schur::try_new`, at most [`SCHUR_MAX_ITERATIONS`], retried on the transpose
/// — same eigenvalues, another QR path — if it does not converge) of the
/// [`balanced_transition_matrix`]: the reference route, independent of [`crate::eigen3`];
/// ≈ 1.4–4 µs per call against the kernel's ≈ 0.1–0.2 µs (benches/benches/tuning.rs).
///
/// Errors: [`Error::SchurNotConverged`] if neither attempt converges.
pub fn eigenvalue_poles_nalgebra(gains: &Gains) -> Result<[C64; 3]> {
    eigenvalues_balanced_nalgebra(gains.gain(), gains.dt())
}

/// [`eigenvalue_poles_nalgebra`] for an arbitrary gain vector K (49), physical units, period T.
///
/// Errors: [`Error::SchurNotConverged`].
pub fn eigenvalues_balanced_nalgebra(k: [f64; 3], dt: f64) -> Result<[C64; 3]> {
    eigenvalues_3x3_nalgebra(&balanced_transition_matrix(k, dt))
}

/// The eigenvalues of any real 3×3 by nalgebra's bounded Schur route (the engine of
/// [`eigenvalue_poles_nalgebra`]; the oracle of `tests/eigen3.rs`): `Schur::try_new` with at
/// most [`SCHUR_MAX_ITERATIONS`], retried on the transpose if it does not converge.
///
/// Errors: [`Error::SchurNotConverged`] if neither attempt converges.
pub fn eigenvalues_3x3_nalgebra(m: &Matrix3<f64>) -> Result<[C64; 3]> {
    let run = |m: Matrix3<f64>| {
        nalgebra::Schur::try_new(m, f64::EPSILON, SCHUR_MAX_ITERATIONS).map(|s| {
            let e = s.complex_eigenvalues();
            [e[0], e[1], e[2]]
        })
    };
    run(*m)
        .or_else(|| run(m.transpose()))
        .ok_or(Error::SchurNotConverged {
            iterations: SCHUR_MAX_ITERATIONS,
        })
}

/// Roots of a real cubic c₀z³ + c₁z² + c₂z + c₃ (descending powers, c₀ ≠ 0), the "roots of
/// (54)" route of SPEC §3, independent of any eigenvalue routine and of the closed-form poles:
///
/// 1. one real root of the monic cubic: a start from the general cubic formula on the depressed
///    cubic w³ + Pw + Q (z = w − c₁/(3c₀); Cardano for one real root, Viète's cosine for three),
///    then Newton on the original coefficients until the step stops contracting; accepted if its
///    residual is within 16ε·Σ|cᵢ||z|ⁱ (Horner's rounding level), else — or if the start is not
///    finite — the safeguarded Newton–bisection inside the Cauchy bound is used instead;
/// 2. synthetic deflation and the quadratic by the cancellation-free formula;
/// 3. one complex Newton polish of each deflated root on the original cubic (kept only if it
///    lowers the residual).
///
/// Errors: [`Error::DegeneratePolynomial`] (c₀ = 0), [`Error::NonFinite`].
pub fn cubic_roots(c: &[f64; 4]) -> Result<[C64; 3]> {
    for &v in c {
        finite("polynomial coefficient", v)?;
    }
    if c[0] == 0.0 {
        return Err(Error::DegeneratePolynomial {
            len: 4,
            leading: c[0],
        });
    }
    let (a, b, d) = (c[1] / c[0], c[2] / c[0], c[3] / c[0]);
    let r = real_root_polished(a, b, d).unwrap_or_else(|| real_root_bracketed(a, b, d));
    // z³ + a z² + b z + d = (z − r)(z² + q1 z + q2)
    let q1 = a + r;
    let q2 = b + r * q1;
    let disc = q1 * q1 - 4.0 * q2;
    let mut pair = if disc >= 0.0 {
        let big = -(q1 + q1.signum() * disc.sqrt()) / 2.0;
        let small = if big != 0.0 { q2 / big } else { 0.0 };
        [C64::new(big, 0.0), C64::new(small, 0.0)]
    } else {
        let im = (-disc).sqrt() / 2.0;
        [C64::new(-q1 / 2.0, im), C64::new(-q1 / 2.0, -im)]
    };
    for z in pair.iter_mut() {
        let pz = ((*z + a) * *z + b) * *z + d;
        let dpz = (*z * 3.0 + 2.0 * a) * *z + b;
        if dpz.norm_sqr() > 0.0 {
            let step = pz / dpz;
            // Accept the polish only if it reduces the residual (it can not near a double root).
            let w = *z - step;
            let pw = ((w + a) * w + b) * w + d;
            if pw.norm_sqr() < pz.norm_sqr() {
                *z = w;
            }
        }
    }
    Ok([C64::new(r, 0.0), pair[0], pair[1]])
}

/// Newton steps [`cubic_roots`] allows after its closed-formula start.
const CUBIC_POLISH_STEPS: usize = 8;

/// A real root of z³ + az² + bz + d: the general cubic formula as a start, Newton polish on the
/// original coefficients, accepted only at Horner's rounding level (see [`cubic_roots`]).
fn real_root_polished(a: f64, b: f64, d: f64) -> Option<f64> {
    let p = |x: f64| ((x + a) * x + b) * x + d;
    let dp = |x: f64| (3.0 * x + 2.0 * a) * x + b;
    // Depressed cubic w³ + P w + Q = 0, z = w − a/3.
    let sh = a / 3.0;
    let pp = b - a * sh;
    let qq = (2.0 * sh * sh - b) * sh + d;
    let (hq, tp) = (0.5 * qq, pp / 3.0);
    let disc = hq * hq + tp * tp * tp;
    let w = if disc > 0.0 {
        // One real root: Cardano with the larger-magnitude cube root first (no cancellation).
        let u = (hq.abs() + disc.sqrt()).cbrt();
        let w = if u != 0.0 { u - tp / u } else { 0.0 };
        if qq > 0.0 {
            -w
        } else {
            w
        }
    } else {
        // Three real roots (P ≤ 0): Viète, the largest one.
        let m = (-tp).sqrt();
        let cos3 = if m > 0.0 {
            (-hq / (m * m * m)).clamp(-1.0, 1.0)
        } else {
            0.0
        };
        2.0 * m * (cos3.acos() / 3.0).cos()
    };
    let mut x = w - sh;
    if !x.is_finite() {
        return None;
    }
    let mut last = f64::INFINITY;
    for _ in 0..CUBIC_POLISH_STEPS {
        let fx = p(x);
        let d1 = dp(x);
        if fx == 0.0 || d1 == 0.0 {
            break;
        }
        let step = fx / d1;
        if step.abs().partial_cmp(&last) != Some(std::cmp::Ordering::Less) {
            break; // no longer contracting: the rounding level is reached
        }
        x -= step;
        last = step.abs();
        if last <= f64::EPSILON * x.abs() {
            break;
        }
    }
    let scale = ((x.abs() + a.abs()) * x.abs() + b.abs()) * x.abs() + d.abs();
    (p(x).abs() <= 16.0 * f64::EPSILON * scale).then_some(x)
}

/// A real root of z³ + az² + bz + d by Newton safeguarded with bisection inside the Cauchy bound
/// 1 + max(|a|, |b|, |d|): always converges, linearly at worst (the fallback of [`cubic_roots`]).
fn real_root_bracketed(a: f64, b: f64, d: f64) -> f64 {
    let p = |x: f64| ((x + a) * x + b) * x + d;
    let dp = |x: f64| (3.0 * x + 2.0 * a) * x + b;
    let bound = 1.0 + a.abs().max(b.abs()).max(d.abs());
    let (mut lo, mut hi) = (-bound, bound); // p(lo) < 0 < p(hi)
    let mut x = 0.0f64;
    for _ in 0..200 {
        let fx = p(x);
        if fx == 0.0 {
            break;
        }
        if fx > 0.0 {
            hi = x;
        } else {
            lo = x;
        }
        let d1 = dp(x);
        let newton = if d1 != 0.0 { x - fx / d1 } else { f64::NAN };
        if newton > lo && newton < hi {
            if (newton - x).abs() <= 1e-8 * x.abs() {
                // Quadratic regime: one polishing step and done.
                let d2 = dp(newton);
                x = if d2 != 0.0 {
                    newton - p(newton) / d2
                } else {
                    newton
                };
                break;
            }
            x = newton;
        } else {
            let mid = 0.5 * (lo + hi);
            if mid == lo || mid == hi {
                break;
            }
            x = mid;
        }
    }
    x
}

/// Poles as roots of the corrected (54), R(z) for the gains' s.
pub fn polynomial_poles(gains: &Gains) -> [C64; 3] {
    // s ∈ (0,1) so R's leading coefficient −(1+s) ≠ 0 and all coefficients are finite.
    let r = characteristic_polynomial_54(gains.s()).unwrap_or([1.0, 0.0, 0.0, 0.0]);
    cubic_roots(&r).unwrap_or([C64::new(f64::NAN, f64::NAN); 3])
}

/// Largest distance between two sets of three poles, matched greedily (each pole of `a` to the
/// nearest unused pole of `b`): the discrepancy measure of SPEC §3's three-way check.
pub fn max_pole_distance(a: &[C64; 3], b: &[C64; 3]) -> f64 {
    // Squared distances (no hypot); if a square overflows or underflows, redo with hypot.
    let worst2 = matched_worst(a, b, |z| z.norm_sqr());
    if worst2.is_finite() && (worst2 > 1e-290 || worst2 == 0.0) {
        worst2.sqrt()
    } else {
        matched_worst(a, b, |z| z.norm())
    }
}

fn matched_worst(a: &[C64; 3], b: &[C64; 3], dist: impl Fn(C64) -> f64) -> f64 {
    let mut used = [false; 3];
    let mut worst = 0.0f64;
    for za in a {
        let mut best = (f64::INFINITY, 0usize);
        for (j, zb) in b.iter().enumerate() {
            let d = dist(za - zb);
            if !used[j] && d < best.0 {
                best = (d, j);
            }
        }
        used[best.1] = true;
        worst = worst.max(best.0);
    }
    worst
}

/// The full three-way pole verification of SPEC §3 for a design.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PoleVerification {
    /// Closed-form poles ([`closed_form_poles`]).
    pub closed_form: [C64; 3],
    /// Eigenvalues of (I − KH)F ([`eigenvalue_poles`]: the 3×3 Francis-QR kernel).
    pub eigenvalues: [C64; 3],
    /// Roots of the corrected (54) ([`polynomial_poles`]).
    pub polynomial_roots: [C64; 3],
    /// Largest pairwise disagreement between the three sets.
    pub max_discrepancy: f64,
    /// max |z| over the closed-form poles.
    pub spectral_radius: f64,
    /// Jury's test on the factored (54) ([`crate::jury_stable_s`]; exact for every s, where the
    /// expanded det(zI − (I−KH)F) loses the verdict near z = 1 as λ → 0).
    pub jury_stable: bool,
}

/// Verifies the poles of a design three ways and runs Jury's test (SPEC §3): closed form
/// ([`closed_form_poles`]), eigenvalues of (I − KH)F ([`eigenvalue_poles`], the 3×3 kernel),
/// roots of the corrected (54) ([`polynomial_poles`]), Jury on the factored (54)
/// ([`crate::jury_stable_s`]). No allocation.
pub fn verify_poles(gains: &Gains) -> PoleVerification {
    let closed = closed_form_poles(gains.s()).unwrap_or([C64::new(f64::NAN, f64::NAN); 3]);
    let eig = eigenvalue_poles(gains);
    let roots = polynomial_poles(gains);
    let disc = max_pole_distance(&closed, &eig)
        .max(max_pole_distance(&closed, &roots))
        .max(max_pole_distance(&eig, &roots));
    // |z| ≤ 1 here (s ∈ (0,1)), so squaring cannot overflow.
    let radius = closed
        .iter()
        .map(|z| z.norm_sqr())
        .fold(0.0, f64::max)
        .sqrt();
    PoleVerification {
        closed_form: closed,
        eigenvalues: eig,
        polynomial_roots: roots,
        max_discrepancy: disc,
        spectral_radius: radius,
        jury_stable: crate::jury::jury_stable_s(gains.s()).unwrap_or(false),
    }
}
