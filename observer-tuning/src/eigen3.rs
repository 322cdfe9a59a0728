//! Eigenvalues of a real 3×3 matrix without allocation: the kernel behind
//! [`crate::eigenvalue_poles`] (SPEC §3, "eigenvalues of (I − KH)F").
//!
//! The algorithm is the textbook real Schur reduction (Golub & Van Loan, *Matrix Computations*,
//! §7.5), specialised to n = 3 and kept in registers:
//!
//! 1. reduce to upper Hessenberg form with one Givens rotation (zeroing a₃₁);
//! 2. Francis implicit double-shift QR steps — a 3-element Householder reflector built from the
//!    first column of (H − σ₁I)(H − σ₂I), σ₁,₂ the eigenvalues of the trailing 2×2 (`dlahqr`'s
//!    choice; the first step uses the Rayleigh quotient h₃₃ twice), followed by
//!    one Givens rotation chasing the bulge — until a subdiagonal entry is negligible by LAPACK
//!    `dlahqr`'s normwise test |hₖ,ₖ₋₁| ≤ ε(|hₖ₋₁,ₖ₋₁| + |hₖₖ|);
//!    `dlahqr`'s exceptional shifts every 10 steps without deflation break cycles;
//! 3. the eigenvalues of the remaining 1×1 and 2×2 diagonal blocks, the 2×2 by the stable
//!    formula of LAPACK `dlanv2` (cancellation-free real pair, or equalised diagonal for a complex
//!    pair).
//!
//! Every step is an orthogonal similarity, so the computed eigenvalues are the exact eigenvalues
//! of A + E with ‖E‖ ≲ c·ε·‖A‖ (c of order 10 per step): the same backward error as nalgebra's
//! general `Schur`, at a fraction of the cost (nalgebra's generic path works on dynamically sized
//! views and needs ≈ 1.7 µs at the design point). nalgebra's routine stays available as
//! [`crate::poles::eigenvalue_poles_nalgebra`] and is the independent oracle in the tests.

#![allow(clippy::needless_range_loop)] // column loops over the fixed 3×3 read clearer indexed

use crate::poles::C64;
use nalgebra::Matrix3;

/// Francis steps allowed before [`eigenvalues_3x3`] gives up (LAPACK `dlahqr` allows 30 per
/// eigenvalue; typical inputs deflate in 2–10).
pub const MAX_FRANCIS_STEPS: usize = 90;

const ULP: f64 = f64::EPSILON;
/// 2⁻²⁵⁶ and 2²⁵⁶: inputs with max|aᵢⱼ| outside this range are first scaled by a power of two.
const SCALED_MIN: f64 = f64::from_bits((1023 - 256) << 52);
const SCALED_MAX: f64 = f64::from_bits((1023 + 256) << 52);
/// LAPACK's SMLNUM = safe minimum · (n / ulp) for n = 3.
const SMLNUM: f64 = f64::MIN_POSITIVE * (3.0 / f64::EPSILON);

/// The three eigenvalues of a real 3×3 matrix (any order; a complex pair as conjugates), computed
/// by Hessenberg reduction and Francis double-shift QR in registers (module docs). No allocation.
/// SPEC §3's eigenvalue route applies it to the balanced (I − KH)F
/// ([`crate::poles::balanced_transition_matrix`]).
///
/// Returns `None` if an entry is not finite or if the iteration has not deflated within
/// [`MAX_FRANCIS_STEPS`] steps (not observed; callers fall back to nalgebra's `Schur`).
pub fn eigenvalues_3x3(a: &Matrix3<f64>) -> Option<[C64; 3]> {
    eigenvalues_3x3_with_steps(a).map(|(e, _)| e)
}

/// [`eigenvalues_3x3`] together with the number of Francis steps it took (0 if the Hessenberg
/// form already deflates); for diagnostics and the benchmarks' cost breakdown.
pub fn eigenvalues_3x3_with_steps(a: &Matrix3<f64>) -> Option<([C64; 3], usize)> {
    let mut h = [[0.0f64; 3]; 3];
    let mut amax = 0.0f64;
    let mut finite = true;
    for (i, row) in h.iter_mut().enumerate() {
        for (j, v) in row.iter_mut().enumerate() {
            *v = a[(i, j)];
            finite &= v.is_finite();
            amax = amax.max(v.abs());
        }
    }
    if !finite {
        return None;
    }
    if amax == 0.0 {
        return Some(([C64::new(0.0, 0.0); 3], 0));
    }
    // Scale by a power of two (exact) only when squares could over- or underflow.
    let scale = if !(SCALED_MIN..=SCALED_MAX).contains(&amax) {
        let e = amax.log2().round() as i32;
        let sc = 2f64.powi(-e);
        for row in h.iter_mut() {
            for v in row.iter_mut() {
                *v *= sc;
            }
        }
        2f64.powi(e)
    } else {
        1.0
    };
    let amax = amax / scale;

    chase(&mut h, amax * ULP * ULP);
    let mut since_deflation = 0usize;
    let mut eig = None;
    for step in 0..MAX_FRANCIS_STEPS {
        if negligible(&h, 2) {
            h[2][1] = 0.0;
            let (p, q) = eig2(h[0][0], h[0][1], h[1][0], h[1][1]);
            eig = Some(([p, q, C64::new(h[2][2], 0.0)], step));
            break;
        }
        if negligible(&h, 1) {
            h[1][0] = 0.0;
            let (p, q) = eig2(h[1][1], h[1][2], h[2][1], h[2][2]);
            eig = Some(([C64::new(h[0][0], 0.0), p, q], step));
            break;
        }
        since_deflation += 1;
        let shifts = if step == 0 {
            // First step: the Rayleigh-quotient shift h₃₃, twice. With the trailing-2×2 shifts
            // from the start, the nearly defective observer matrices take 8.4 steps on average
            // over s ∈ (0, 1) (22 at worst; 14 at λ = 10⁻⁶, where they cycle until the
            // exceptional shift); with this first step 4.5 (5 at worst). On general matrices it
            // is neutral (random entries: 4.0 → 3.9 steps on average).
            [h[2][2], 0.0, h[2][2], 0.0]
        } else if since_deflation % 10 == 0 {
            // dlahqr's exceptional shift: the eigenvalues of [[m, −0.4375·d], [d, m]].
            let d = h[2][1].abs() + h[1][0].abs();
            shifts2(0.75 * d + h[2][2], -0.4375 * d, d, 0.75 * d + h[2][2])
        } else {
            shifts2(h[1][1], h[1][2], h[2][1], h[2][2])
        };
        francis_step(&mut h, shifts);
        chase(&mut h, amax * ULP * ULP);
    }
    let (e, steps) = eig?;
    Some((e.map(|z| z * scale), steps))
}

/// The deflation test for the subdiagonal entry h[k][k−1] (k = 1, 2): negligible if
/// |hₖ,ₖ₋₁| ≤ ε(|hₖ₋₁,ₖ₋₁| + |hₖₖ|) (with `dlahqr`'s neighbours added when both vanish) or below
/// SMLNUM. Setting it to zero is a normwise backward error ≤ 2ε‖H‖, the accuracy the route
/// promises. (`dlahqr`'s extra Ahues–Tisseur condition is not used: it protects tiny eigenvalues
/// of graded matrices, and on the nearly defective observer matrices near s = 1 it refuses to
/// deflate for ever — the eigenvalues there are only determined to ~(ε‖A‖)^(1/3) anyway.)
fn negligible(h: &[[f64; 3]; 3], k: usize) -> bool {
    let sub = h[k][k - 1].abs();
    if sub <= SMLNUM {
        return true;
    }
    let mut tst = h[k - 1][k - 1].abs() + h[k][k].abs();
    if tst == 0.0 {
        if k == 2 {
            tst += h[1][0].abs();
        } else {
            tst += h[2][1].abs();
        }
    }
    sub <= ULP * tst
}

/// Restores Hessenberg form: one Givens rotation on rows/columns 1, 2 zeroing h[2][0]
/// (the initial reduction, and the end of each Francis step's bulge chase). Entries at or
/// below `tiny` = ε²·max|aᵢⱼ| are set to zero (a backward error far below ε‖A‖).
fn chase(h: &mut [[f64; 3]; 3], tiny: f64) {
    let (x, y) = (h[1][0], h[2][0]);
    if y.abs() <= tiny {
        h[2][0] = 0.0;
        return;
    }
    let r = (x * x + y * y).sqrt();
    let inv = 1.0 / r;
    let (c, s) = (x * inv, y * inv);
    for j in 0..3 {
        let (u, v) = (h[1][j], h[2][j]);
        h[1][j] = c * u + s * v;
        h[2][j] = c * v - s * u;
    }
    for row in h.iter_mut() {
        let (u, v) = (row[1], row[2]);
        row[1] = c * u + s * v;
        row[2] = c * v - s * u;
    }
    h[1][0] = r;
    h[2][0] = 0.0;
}

/// The two shifts (re₁, im₁, re₂, im₂) from the trailing 2×2 [[a, b], [c, d]] as `dlahqr`
/// chooses them: its complex-conjugate eigenvalue pair, or — if they are real — the one closer
/// to d used twice.
fn shifts2(a: f64, b: f64, c: f64, d: f64) -> [f64; 4] {
    // No rescaling by |a| + |b| + |c| + |d| as in dlahqr: the matrix was scaled so that
    // max|hᵢⱼ| ∈ [2⁻²⁵⁶, 2²⁵⁶] (orthogonal steps keep it within a factor 3), so the products
    // below neither overflow nor underflow.
    let tr = 0.5 * (a + d);
    let det = (a - tr) * (d - tr) - b * c;
    let rtdisc = det.abs().sqrt();
    if det >= 0.0 {
        [tr, rtdisc, tr, -rtdisc]
    } else {
        let (r1, r2) = (tr + rtdisc, tr - rtdisc);
        let r = if (r1 - d).abs() <= (r2 - d).abs() {
            r1
        } else {
            r2
        };
        [r, 0.0, r, 0.0]
    }
}

/// One implicit double-shift step: the Householder reflector P with P·v ∥ e₁ for
/// v = (H − σ₁I)(H − σ₂I)e₁ (formed in `dlahqr`'s scaled, cancellation-free way), applied as
/// H ← PHP; the bulge h[2][0] is then removed by [`chase`].
fn francis_step(h: &mut [[f64; 3]; 3], [r1, i1, r2, i2]: [f64; 4]) {
    // dlahqr's cancellation-free form of the first column, without its rescaling by
    // |h₁₁ − σ₂| + |σ₂ᵢ| + |h₂₁| (unneeded within the scaled range, see `shifts2`).
    let x = h[1][0] * h[0][1] + (h[0][0] - r1) * (h[0][0] - r2) - i1 * i2;
    let y = h[1][0] * (h[0][0] + h[1][1] - r1 - r2);
    let z = h[1][0] * h[2][1];
    // The column's entries are quadratic in H (≲ 2⁵²⁰ within the scaled range), so its squared
    // norm may leave the exponent range: normalise by the largest entry only then.
    let mut norm = (x * x + y * y + z * z).sqrt();
    let (mut x, mut y, mut z) = (x, y, z);
    if !(norm > 1e-150 && norm < 1e150) {
        let m = x.abs().max(y.abs()).max(z.abs());
        if m == 0.0 || !m.is_finite() {
            return;
        }
        let inv = 1.0 / m;
        if !inv.is_finite() {
            return;
        }
        (x, y, z) = (x * inv, y * inv, z * inv);
        norm = (x * x + y * y + z * z).sqrt();
    }
    let alpha = if x >= 0.0 { -norm } else { norm };
    let v = [x - alpha, y, z];
    // vᵀv = 2·norm·(norm + |x|) in exact arithmetic, so 2/vᵀv = 1/(norm·(norm + |x|)).
    let beta = 1.0 / (norm * (norm + x.abs()));
    for j in 0..3 {
        let w = beta * (v[0] * h[0][j] + v[1] * h[1][j] + v[2] * h[2][j]);
        h[0][j] -= w * v[0];
        h[1][j] -= w * v[1];
        h[2][j] -= w * v[2];
    }
    for row in h.iter_mut() {
        let w = beta * (row[0] * v[0] + row[1] * v[1] + row[2] * v[2]);
        row[0] -= w * v[0];
        row[1] -= w * v[1];
        row[2] -= w * v[2];
    }
}

/// Eigenvalues of the real 2×2 [[a, b], [c, d]] as LAPACK `dlanv2` computes them: a real pair
/// by d + z and d − (bc)/z with z = p ± √(p² + bc), p = (a − d)/2 (no cancellation); otherwise a
/// rotation equalises the diagonal, giving (a+d)/2 ± √(|b||c|)·i, or a real pair if b, c then
/// have equal signs.
pub(crate) fn eig2(a: f64, b: f64, c: f64, d: f64) -> (C64, C64) {
    let real = |x: f64, y: f64| (C64::new(x, 0.0), C64::new(y, 0.0));
    if c == 0.0 || b == 0.0 {
        return real(a, d);
    }
    let temp = a - d;
    if temp == 0.0 && b.signum() != c.signum() {
        let im = b.abs().sqrt() * c.abs().sqrt();
        return (C64::new(a, im), C64::new(a, -im));
    }
    let p = 0.5 * temp;
    let bcmax = b.abs().max(c.abs());
    let bcmis = b.abs().min(c.abs()) * b.signum() * c.signum();
    let scale = p.abs().max(bcmax);
    let zz = (p / scale) * p + (bcmax / scale) * bcmis;
    if zz >= 4.0 * ULP {
        // Real eigenvalues, the larger-magnitude shift first, the other by the product.
        let z = p + (scale.sqrt() * zz.sqrt()).copysign(p);
        return real(d + z, d - (bcmax / z) * bcmis);
    }
    // Complex or (almost) equal real eigenvalues: rotate to equal diagonal entries.
    let sigma = b + c;
    // Within the scaled range (see `shifts2`) the plain root neither over- nor underflows.
    let tau = (sigma * sigma + temp * temp).sqrt();
    let cs = (0.5 * (1.0 + sigma.abs() / tau)).sqrt();
    let sn = -(p / (tau * cs)) * if sigma >= 0.0 { 1.0 } else { -1.0 };
    let (aa, bb) = (a * cs + b * sn, -a * sn + b * cs);
    let (cc, dd) = (c * cs + d * sn, -c * sn + d * cs);
    let a2 = aa * cs + cc * sn;
    let b2 = bb * cs + dd * sn;
    let c2 = -aa * sn + cc * cs;
    let d2 = -bb * sn + dd * cs;
    let mid = 0.5 * (a2 + d2);
    if c2 == 0.0 || b2 == 0.0 {
        return real(mid, mid);
    }
    if b2.signum() == c2.signum() {
        let p = (b2.abs().sqrt() * c2.abs().sqrt()).copysign(c2);
        return real(mid + p, mid - p);
    }
    let im = b2.abs().sqrt() * c2.abs().sqrt();
    (C64::new(mid, im), C64::new(mid, -im))
}
