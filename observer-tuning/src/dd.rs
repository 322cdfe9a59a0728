//! Error-free transformations and a minimal double-double number (Dekker 1971; Hida, Li &
//! Bailey, "Library for double-double and quad-double arithmetic", 2007 — the QD library's
//! algorithms), shared by the s–λ solver's Newton finish ([`crate::s_lambda`]) and the
//! extended-precision refinement of the Riccati cross-check ([`crate::riccati`]).
//!
//! A [`Dd`] carries x = hi + lo with |lo| ≤ ulp(hi)/2, ~106 bits; its operations have relative
//! error ≲ 4·2⁻¹⁰⁶ (add) and ≲ 8·2⁻¹⁰⁶ (mul, div) — QD's "accurate" add and the standard
//! mul/div (no FMA, so results are the same on every target).

/// Error-free sum: a + b = s + e exactly (Knuth's TwoSum).
#[inline(always)]
pub(crate) fn two_sum(a: f64, b: f64) -> (f64, f64) {
    let s = a + b;
    let bb = s - a;
    (s, (a - (s - bb)) + (b - bb))
}

/// Error-free sum for |a| ≥ |b| (Dekker's FastTwoSum): a + b = s + e exactly.
#[inline(always)]
pub(crate) fn fast_two_sum(a: f64, b: f64) -> (f64, f64) {
    let s = a + b;
    (s, b - (s - a))
}

/// Veltkamp's split of a (|a| < 2^996) into 26- and 27-bit halves.
#[inline(always)]
fn split(a: f64) -> (f64, f64) {
    let c = 134_217_729.0 * a; // 2^27 + 1
    let hi = c - (c - a);
    (hi, a - hi)
}

/// Error-free product: a·b = p + e exactly (Dekker's TwoProduct; no FMA needed, so the result is
/// the same on every target), barring underflow of e.
#[inline(always)]
pub(crate) fn two_prod(a: f64, b: f64) -> (f64, f64) {
    let p = a * b;
    let (ah, al) = split(a);
    let (bh, bl) = split(b);
    (p, ((ah * bh - p) + ah * bl + al * bh) + al * bl)
}

/// A double-double number hi + lo (module docs).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub(crate) struct Dd {
    /// Leading part (the nearest f64 to the value).
    pub hi: f64,
    /// Trailing part.
    pub lo: f64,
}

impl Dd {
    /// Zero.
    pub const ZERO: Dd = Dd { hi: 0.0, lo: 0.0 };

    /// An exact f64.
    #[inline]
    pub fn from(x: f64) -> Dd {
        Dd { hi: x, lo: 0.0 }
    }

    /// The exact product of two f64.
    #[inline]
    pub fn prod(a: f64, b: f64) -> Dd {
        let (hi, lo) = two_prod(a, b);
        Dd { hi, lo }
    }

    /// Sum (QD's accurate add).
    #[inline]
    pub fn add(self, b: Dd) -> Dd {
        let (s, e) = two_sum(self.hi, b.hi);
        let (t, f) = two_sum(self.lo, b.lo);
        let (s, e) = fast_two_sum(s, e + t);
        let (hi, lo) = fast_two_sum(s, e + f);
        Dd { hi, lo }
    }

    /// Negation.
    #[inline]
    pub fn neg(self) -> Dd {
        Dd {
            hi: -self.hi,
            lo: -self.lo,
        }
    }

    /// Difference.
    #[inline]
    pub fn sub(self, b: Dd) -> Dd {
        self.add(b.neg())
    }

    /// Product.
    #[inline]
    pub fn mul(self, b: Dd) -> Dd {
        let (p, e) = two_prod(self.hi, b.hi);
        let (hi, lo) = fast_two_sum(p, e + (self.hi * b.lo + self.lo * b.hi));
        Dd { hi, lo }
    }

    /// Quotient (long division with three f64 quotient digits).
    #[inline]
    pub fn div(self, b: Dd) -> Dd {
        let q1 = self.hi / b.hi;
        let r = self.sub(b.mul(Dd::from(q1)));
        let q2 = r.hi / b.hi;
        let r = r.sub(b.mul(Dd::from(q2)));
        let q3 = r.hi / b.hi;
        let (hi, lo) = fast_two_sum(q1, q2);
        Dd { hi, lo }.add(Dd::from(q3))
    }

    /// The value rounded to f64.
    #[inline]
    pub fn to_f64(self) -> f64 {
        self.hi + self.lo
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn one_third_and_products_to_106_bits() {
        // 1/3 = 0x3FD5555555555555 + 1/3·2^-54 (exactly 0.333…·2^-54 rounded): check through the
        // identity 3·(1/3) = 1 to ~2^-104, not through the code's own value.
        let third = Dd::from(1.0).div(Dd::from(3.0));
        let back = third.mul(Dd::from(3.0)).sub(Dd::from(1.0));
        assert!(back.to_f64().abs() < 1e-31, "{back:?}");
        // (1 + 2^-60)² = 1 + 2^-59 + 2^-120: the 2^-59 survives in lo.
        let a = Dd::from(1.0).add(Dd::from(2f64.powi(-60)));
        let sq = a.mul(a);
        assert_eq!(sq.hi, 1.0);
        assert!((sq.lo - 2f64.powi(-59)).abs() <= 2f64.powi(-110));
        let p = Dd::prod(1.0 + f64::EPSILON, 1.0 - f64::EPSILON);
        assert_eq!((p.hi, p.lo), (1.0, -f64::EPSILON * f64::EPSILON));
    }
}
