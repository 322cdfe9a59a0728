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
