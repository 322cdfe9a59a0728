//! Bases φ_{n,k} of SPEC §2.2: Bernstein, α-Bernstein, λ-Bernstein, the extended BKS basis,
//! Phillips' q-Bernstein basis and the Pólya(–Schurer) basis of (34).
//!
//! Each basis module has a literal *direct* implementation of its definition (the test oracle,
//! meant for moderate n) and, where one exists, a [`Banded`] transform to Bernstein
//! coefficients (SPEC §2.2 item 6). Fast evaluation of the resulting polynomials lives in
//! [`bernstein::BernsteinPoly`] (and [`ratio`] for the q and Pólya families).

pub mod alpha;
pub mod bernstein;
pub mod extended;
pub mod family;
pub mod lambda;
pub mod polya;
pub mod q;
pub mod ratio;
pub mod transform;

pub use family::Basis;
pub use transform::Banded;

/// C(n, k) as f64 (0 outside 0 ≤ k ≤ n); multiplicative formula, exact below 2^53, saturating
/// to +inf beyond the f64 range.
pub fn binom(n: i64, k: i64) -> f64 {
    if k < 0 || k > n || n < 0 {
        return 0.0;
    }
    let k = k.min(n - k);
    let mut c = 1.0_f64;
    for i in 1..=k {
        c = c * (n - k + i) as f64 / i as f64;
    }
    c
}
