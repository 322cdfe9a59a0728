//! Test oracles independent of the code under test.
#![allow(dead_code)]

use num_bigint::BigInt;
use num_traits::{One, Signed, ToPrimitive, Zero};

/// Splits a finite positive f64 into (mantissa, exponent) with x = m·2^e exactly.
pub fn decompose(x: f64) -> (BigInt, i64) {
    assert!(x.is_finite() && x > 0.0);
    let bits = x.to_bits();
    let exp = ((bits >> 52) & 0x7ff) as i64;
    let frac = bits & ((1u64 << 52) - 1);
    if exp == 0 {
        (BigInt::from(frac), -1074)
    } else {
        (BigInt::from(frac | (1u64 << 52)), exp - 1075)
    }
}

fn shl(x: &BigInt, k: i64) -> BigInt {
    assert!(k >= 0);
    x << (k as usize)
}

/// Sign of p_λ(s) = λ s(1+s) − 2(1−s)³ at s = n/2^p, computed exactly (λ = m·2^e).
fn sign_p(m: &BigInt, e: i64, n: &BigInt, p: i64) -> i32 {
    let one = shl(&BigInt::one(), p); // 2^p
                                      // 2^{3p} p(s) = λ n (2^p + n) 2^p − 2 (2^p − n)^3
    let a = n * (&one + n) * &one * m; // times 2^e
    let u = &one - n;
    let b = (&u * &u * &u) * 2; // times 2^0
    let v = if e >= 0 {
        shl(&a, e) - b
    } else {
        a - shl(&b, -e)
    };
    if v.is_zero() {
        0
    } else if v.is_positive() {
        1
    } else {
        -1
    }
}

/// Bisection bits of the exact oracle: the bracket has width 2^-BITS, so for s ≥ 1e-13 ≈ 2^-43
/// the oracle's relative error is below 2^-(BITS-43) ≈ 1e-22.
pub const ORACLE_BITS: i64 = 115;

/// The root of p_λ in (0,1) by exact dyadic bisection: returns n with root ∈ [n, n+1]/2^ORACLE_BITS.
pub fn exact_s_numerator(lambda: f64) -> BigInt {
    let (m, e) = decompose(lambda);
    let mut lo = BigInt::zero(); // at precision p
    for p in 1..=ORACLE_BITS {
        let mid = &lo * 2 + 1; // midpoint at precision p
        lo *= 2;
        match sign_p(&m, e, &mid, p) {
            0 => return shl(&mid, ORACLE_BITS - p),
            1 => {}
            _ => lo = mid,
        }
    }
    lo
}

/// Relative error of `s` (an f64) against the exact root of p_λ.
pub fn relative_error_of_s(lambda: f64, s: f64) -> f64 {
    let n = exact_s_numerator(lambda);
    let (ms, es) = decompose(s);
    let k = es + ORACLE_BITS;
    let diff = if k >= 0 {
        shl(&ms, k) - &n
    } else {
        panic!("s too small for the oracle")
    };
    (diff.abs().to_f64().unwrap()) / n.to_f64().unwrap()
}

/// Exact relative error of an f64 λ against 2(1−s)³/(s(1+s)) for an f64 s in (0,1).
pub fn relative_error_of_lambda(s: f64, lambda: f64) -> f64 {
    let (ms, es) = decompose(s);
    let p = -es; // s = ms / 2^p, p > 0 for s < 1
    assert!(p > 0);
    let one = shl(&BigInt::one(), p);
    let (ml, el) = decompose(lambda);
    // λ s (1+s) 2^{3p} vs 2 (2^p − ms)^3 ; λ = ml 2^el
    let a = &ms * (&one + &ms) * &one * &ml;
    let u = &one - &ms;
    let b = (&u * &u * &u) * 2;
    let (a, b) = if el >= 0 {
        (shl(&a, el), b)
    } else {
        (a, shl(&b, -el))
    };
    ((a - &b).abs().to_f64().unwrap()) / b.to_f64().unwrap()
}

/// A value carried as an unevaluated sum hi + lo (hi the f64 nearest to it), as written by
/// `tests/ref/make_refs.py`: enough to measure an f64 result's error below one ulp.
pub type Ref = (f64, f64);

/// One line of `tests/ref/s_lambda_gains.txt` (mpmath, 60 digits; see `tests/ref/make_refs.py`).
#[derive(Debug, Clone, Copy)]
pub struct RefRow {
    /// The tracking index λ (an exact f64).
    pub lambda: f64,
    /// The root s ∈ (0, 1) of 2s³ + (λ−6)s² + (λ+6)s − 2.
    pub s: Ref,
    /// u = 1 − s.
    pub u: Ref,
    /// α = 1 − s².
    pub alpha: Ref,
    /// β = 2(1 − s)².
    pub beta: Ref,
    /// γ = (1 − s)³/(1 + s).
    pub gamma: Ref,
    /// The f64 nearest to s is 1.0.
    pub s_rounds_to_one: bool,
}

/// Every row of `tests/ref/s_lambda_gains.txt`, sorted by λ.
pub fn ref_rows() -> Vec<RefRow> {
    let text = include_str!("../ref/s_lambda_gains.txt");
    let mut rows = Vec::new();
    for line in text
        .lines()
        .filter(|l| !l.starts_with('#') && !l.trim().is_empty())
    {
        let v: Vec<&str> = line.split_whitespace().collect();
        assert_eq!(v.len(), 12, "{line}");
        let f = |i: usize| -> f64 { v[i].parse().unwrap() };
        rows.push(RefRow {
            lambda: f(0),
            s: (f(1), f(2)),
            u: (f(3), f(4)),
            alpha: (f(5), f(6)),
            beta: (f(7), f(8)),
            gamma: (f(9), f(10)),
            s_rounds_to_one: v[11] == "1",
        });
    }
    assert!(rows.len() > 600);
    rows
}

/// Relative error of an f64 `x` against the reference hi + lo. `x − hi` is exact whenever x is
/// within a factor 2 of hi (Sterbenz), so this resolves errors far below one ulp.
pub fn rel_err(x: f64, r: Ref) -> f64 {
    ((x - r.0) - r.1).abs() / r.0.abs()
}

/// One line of `tests/ref/jury_s.txt`: a design parameter s and whether every root of the
/// corrected (54) lies strictly inside the unit circle (mpmath polyroots, 60 digits).
pub fn jury_rows() -> Vec<(f64, bool)> {
    let text = include_str!("../ref/jury_s.txt");
    text.lines()
        .filter(|l| !l.starts_with('#') && !l.trim().is_empty())
        .map(|l| {
            let v: Vec<&str> = l.split_whitespace().collect();
            (v[0].parse().unwrap(), v[1] == "1")
        })
        .collect()
}
