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

/// 2^−600 (exact).
const TWO_M600: f64 = f64::from_bits(((1023 - 600) as u64) << 52);

/// The binomials C(n, k), k = 0, 1, 2, …, by the multiplicative recursion
/// C(n, k+1) = C(n, k)·(n − k)/(k + 1), held as w·2^e with the exact power 2^e split off
/// (2^600 at a time) so that nothing overflows for any n (issue 16 item 1). Rescaling by a
/// power of two is exact and IEEE rounding is scale-invariant, so w·2^e carries the same
/// mantissa as the plain recursion wherever that one is finite (bit-identical there), and
/// ≤ k·2u relative error after k steps (u = 2⁻⁵³). Used for λ/C(n, j) in BKS, reading each
/// half of 0..n from its own end (C(n, j) = C(n, n − j)), so that the error is
/// ≤ 2u·min(j, n − j).
#[derive(Debug, Clone, Copy)]
pub struct BinomRun {
    n: f64,
    k: usize,
    w: f64,
    e: u32,
}

impl BinomRun {
    /// C(n, 0) = 1.
    pub fn new(n: usize) -> Self {
        Self {
            n: n as f64,
            k: 0,
            w: 1.0,
            e: 0,
        }
    }

    /// The current index k.
    pub fn k(&self) -> usize {
        self.k
    }

    /// Steps k → k + 1 (for k + 1 ≤ n).
    pub fn advance(&mut self) {
        let k = self.k as f64;
        self.w = self.w * (self.n - k) / (k + 1.0);
        self.k += 1;
        if self.w > 1.0 / TWO_M600 {
            self.w *= TWO_M600;
            self.e += 600;
        }
    }

    /// l / C(n, k) (0 when it is below the smallest subnormal). w ≥ 1 after any rescaling
    /// (C(n, k) ≥ 1), so l/w is finite for finite l.
    pub fn divide(&self, l: f64) -> f64 {
        let mut r = l / self.w;
        let mut e = self.e;
        while e > 0 && r != 0.0 {
            r *= TWO_M600;
            e -= 600;
        }
        r
    }

    /// C(n, k) as f64 (+inf beyond the f64 range).
    pub fn value(&self) -> f64 {
        let mut v = self.w;
        for _ in 0..self.e / 600 {
            v /= TWO_M600;
        }
        v
    }
}

/// C(n, k) as f64 (0 outside 0 ≤ k ≤ n); multiplicative formula, exact below 2^53, saturating
/// to +inf beyond the f64 range. The partial products C(n−k+i, i) increase in i, so once one
/// is +inf the result is +inf: the loop stops there (the same value, and O(min(k, k∞)) work
/// with k∞ ≈ 60 for n = 10⁶, so checking all n−1 BKS boxes is O(n), not O(n²); issue 16).
pub fn binom(n: i64, k: i64) -> f64 {
    if k < 0 || k > n || n < 0 {
        return 0.0;
    }
    let k = k.min(n - k);
    let mut c = 1.0_f64;
    for i in 1..=k {
        c = c * (n - k + i) as f64 / i as f64;
        if c == f64::INFINITY {
            break;
        }
    }
    c
}
