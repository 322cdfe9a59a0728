//! The extended BKS basis b̃_{i,n} with n−1 shape parameters λ_0..λ_{n−2} (the paper's
//! (10)–(12) as corrected in SPEC §2.2 item 6), λ_{−1} = λ_{n−1} = 0, m = ⌊n/2⌋:
//! * i = 0..m−1: b̃_i = (C(n−1,i) + λ_{i−1})/C(n,i)·b_{i,n} + (C(n−1,i) − λ_i)/C(n,i+1)·b_{i+1,n}
//! * n even, i = m: b̃_m = 2λ_{m−1}/C(n,m)·b_{m,n}
//! * n odd, i = m, m+1: b̃_i = (C(n−1,m) + λ_{i−1})/C(n,i)·b_{i,n}
//! * i = (m+1 | m+2)..n: b̃_i = (C(n−1,i−1) − λ_{i−2})/C(n,i−1)·b_{i−1,n}
//!   + (C(n−1,i−1) + λ_{i−1})/C(n,i)·b_{i,n}
//!
//! A partition of unity for every λ; nonnegative exactly inside the positivity box
//! ([`positivity_box`], the corrected (12)).

use super::bernstein::value_direct as b;
use super::{binom, Banded, BinomRun};
use crate::error::{Error, Interval, Result};

/// The paper's Table 2 shape vector for n = 6: (−2, 4, 5.5, 4, −2).
pub const PAPER_LAMBDAS_N6: [f64; 5] = [-2.0, 4.0, 5.5, 4.0, -2.0];

/// The positivity box of λ_j (SPEC §2.2 item 6, corrected (12)), j = 0..n−2:
/// lower half [−C(n−1,j+1), C(n−1,j)]; upper half [−C(n−1,j), C(n−1,j+1)]; for even n the
/// middle λ_{m−1} ∈ [0, C(n−1,m−1)].
pub fn positivity_box(n: usize, j: usize) -> Interval {
    let m = n / 2;
    let (ni, ji) = (n as i64 - 1, j as i64);
    if n % 2 == 0 && j + 1 == m {
        Interval::closed(0.0, binom(ni, ji))
    } else if (n % 2 == 0 && j + 1 < m) || (n % 2 == 1 && j < m) {
        Interval::closed(-binom(ni, ji + 1), binom(ni, ji))
    } else {
        Interval::closed(-binom(ni, ji), binom(ni, ji + 1))
    }
}

/// Whether λ_j = `l` lies in [`positivity_box`]`(n, j)`. Every box contains [−1, 1] (its ends
/// are ±binomials ≥ 1), except the even-n middle one, [0, C(n−1, m−1)] ⊇ [0, 1]: such λ are
/// decided without computing a binomial (the common case, e.g. λ = 0), others by the box.
pub fn in_box(n: usize, j: usize, l: f64) -> bool {
    let middle = n % 2 == 0 && j + 1 == n / 2;
    if l <= 1.0 && (l >= 0.0 || (!middle && l >= -1.0)) {
        return true;
    }
    positivity_box(n, j).contains(l)
}

/// Validates n ≥ 2, the count n−1 and every λ_j (finite always; inside its box unless
/// `allow_nonpositive`).
pub fn validate(n: usize, lambdas: &[f64], allow_nonpositive: bool) -> Result<()> {
    Interval::at_least(2.0).check("n", n as f64)?;
    if lambdas.len() != n - 1 {
        return Err(Error::WrongCount {
            name: "lambdas",
            expected: n - 1,
            got: lambdas.len(),
        });
    }
    for (j, &l) in lambdas.iter().enumerate() {
        let bx = if allow_nonpositive {
            Interval::closed(f64::MIN, f64::MAX)
        } else if in_box(n, j, l) {
            continue;
        } else {
            positivity_box(n, j)
        };
        if !bx.contains(l) {
            return Err(Error::ShapeOutsideBox {
                name: "lambdas",
                index: j,
                value: l,
                allowed: bx,
            });
        }
    }
    Ok(())
}

fn lam(lambdas: &[f64], j: i64) -> f64 {
    if j < 0 || j as usize >= lambdas.len() {
        0.0
    } else {
        lambdas[j as usize]
    }
}

/// b̃_{i,n}(x) literally from the definition (oracle).
pub fn value_direct(n: usize, lambdas: &[f64], i: usize, x: f64) -> f64 {
    let m = n / 2;
    let (ni, ii) = (n as i64, i as i64);
    let c = |a: i64, k: i64| binom(a, k);
    if i < m {
        (c(ni - 1, ii) + lam(lambdas, ii - 1)) / c(ni, ii) * b(n, i, x)
            + (c(ni - 1, ii) - lam(lambdas, ii)) / c(ni, ii + 1) * b(n, i + 1, x)
    } else if n % 2 == 0 && i == m {
        2.0 * lam(lambdas, ii - 1) / c(ni, ii) * b(n, i, x)
    } else if n % 2 == 1 && (i == m || i == m + 1) {
        (c(ni - 1, m as i64) + lam(lambdas, ii - 1)) / c(ni, ii) * b(n, i, x)
    } else {
        (c(ni - 1, ii - 1) - lam(lambdas, ii - 2)) / c(ni, ii - 1) * b(n, i - 1, x)
            + (c(ni - 1, ii - 1) + lam(lambdas, ii - 1)) / c(ni, ii) * b(n, i, x)
    }
}

/// The shape terms r_j = λ_{j−1}/C(n, j), j = 0..=n (r_0 = r_n = 0), for any n: C(n, j) by
/// [`BinomRun`] from the nearer end (C(n, j) = C(n, n − j)), never overflowing (issue 16
/// item 1: the plain recursion reached +inf near j = n/2 for n ≳ 1030 and stayed there, so the
/// upper-half terms were dropped). `each(j, r_j)` is called for j = 1..=m in increasing order,
/// then for j = n−1 down to m+1 (m = ⌊n/2⌋), O(n) in all.
pub fn shape_terms(n: usize, lambdas: &[f64], mut each: impl FnMut(usize, f64)) {
    let m = n / 2;
    let mut run = BinomRun::new(n);
    for j in 1..=m.min(n.saturating_sub(1)) {
        run.advance();
        each(j, run.divide(lam(lambdas, j as i64 - 1)));
    }
    let mut run = BinomRun::new(n);
    for j in (m + 1..n).rev() {
        run.advance();
        each(j, run.divide(lam(lambdas, j as i64 - 1)));
    }
}

/// Bernstein coefficients of BKS (the corrected (14), SPEC §2.2 item 6):
/// G_j = F_j + c_j (F_{j−1} − F_j) for 1 ≤ j ≤ m, c_j = (C(n−1,j−1) − λ_{j−1})/C(n,j);
/// G_j += c'_j (F_{j+1} − F_j) for j = (m | m+1)..n−1, c'_j = (C(n−1,j) − λ_{j−1})/C(n,j);
/// G_0 = F_0, G_n = F_n. The binomial ratios are j/n and (n−j)/n, the shape terms
/// λ_{j−1}/C(n,j) come from [`shape_terms`] (finite and accurate for every n).
pub fn transform(n: usize, lambdas: &[f64]) -> Banded {
    let m = n / 2;
    let mut t = Banded::identity(n + 1);
    let nf = n as f64;
    let start = if n % 2 == 0 { m } else { m + 1 };
    // Lower half first, then the upper half: for even n, j = m gets its lower term first
    // (the same order of operations as the single forward loop this replaces).
    let mut upper_m = None;
    shape_terms(n, lambdas, |j, r| {
        if j <= m {
            let cj = j as f64 / nf - r;
            t.add(j, j - 1, cj);
            t.add(j, j, -cj);
            if j == m && j >= start {
                upper_m = Some(r);
            }
        }
        if j > m && j >= start {
            let cpj = (nf - j as f64) / nf - r;
            t.add(j, j + 1, cpj);
            t.add(j, j, -cpj);
        }
    });
    // Even n: the middle j = m also gets its upper term (same λ_{m−1}/C(n,m)).
    if let Some(r) = upper_m {
        let cpj = (nf - m as f64) / nf - r;
        t.add(m, m + 1, cpj);
        t.add(m, m, -cpj);
    }
    t
}
