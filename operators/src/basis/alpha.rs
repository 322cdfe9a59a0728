//! The α-Bernstein basis (Chen, Tan, Liu, Xie 2017; SPEC §2.2 item 4), n ≥ 2:
//! p_{n,i}(x) = [(1−α)x C(n−2,i) + (1−α)(1−x) C(n−2,i−2) + α x(1−x) C(n,i)] x^{i−1}(1−x)^{n−i−1},
//! i.e. p_{n,i} = (1−α)[(1−x) b_{n−2,i} + x b_{n−2,i−2}] + α b_{n,i}. Nonnegative for α ∈ [0,1];
//! α = 1 gives the Bernstein basis.

use super::{binom, Banded};
use crate::error::{Interval, Result};

/// Allowed α for a positive operator (SPEC §2.2 item 4).
pub const ALPHA_RANGE: Interval = Interval::closed(0.0, 1.0);

/// Validates n ≥ 2 and α (in [0,1], or any finite α when `allow_nonpositive`).
pub fn validate(n: usize, alpha: f64, allow_nonpositive: bool) -> Result<()> {
    Interval::at_least(2.0).check("n", n as f64)?;
    if allow_nonpositive {
        Interval::closed(f64::MIN, f64::MAX).check("shape_alpha", alpha)?;
    } else {
        ALPHA_RANGE.check("shape_alpha", alpha)?;
    }
    Ok(())
}

/// p_{n,i}(x) from the literal definition, with i = 0 and i = n expanded (no x^{−1}):
/// p_{n,0} = (1−x)^{n−1}(1 − αx), p_{n,n} = x^{n−1}(1 − α + αx). Oracle for moderate n.
pub fn value_direct(n: usize, alpha: f64, i: usize, x: f64) -> f64 {
    if i == 0 {
        return (1.0 - x).powi(n as i32 - 1) * (1.0 - alpha * x);
    }
    if i == n {
        return x.powi(n as i32 - 1) * (1.0 - alpha + alpha * x);
    }
    let (ni, ii) = (n as i64, i as i64);
    let bracket = (1.0 - alpha) * x * binom(ni - 2, ii)
        + (1.0 - alpha) * (1.0 - x) * binom(ni - 2, ii - 2)
        + alpha * x * (1.0 - x) * binom(ni, ii);
    bracket * x.powi(i as i32 - 1) * (1.0 - x).powi((n - i) as i32 - 1)
}

/// Bernstein coefficients (degree n) of the α-BK operator (SPEC §2.2 item 6, "same kind of
/// form"): G_j = α F_j + (1−α)[ F_j ((n−j)(n−j−1) + j(j−1))/(n(n−1))
/// + (F_{j−1} + F_{j+1}) j(n−j)/(n(n−1)) ].
pub fn transform(n: usize, alpha: f64) -> Banded {
    let mut t = Banded::zeros(n + 1, n + 1);
    let d = (n * (n - 1)) as f64;
    for j in 0..=n {
        let (jf, nf) = (j as f64, n as f64);
        let mid = ((nf - jf) * (nf - jf - 1.0) + jf * (jf - 1.0)) / d;
        let side = jf * (nf - jf) / d;
        t.add(j, j, alpha + (1.0 - alpha) * mid);
        if j >= 1 {
            t.add(j, j - 1, (1.0 - alpha) * side);
        }
        t.add(j, j + 1, (1.0 - alpha) * side);
    }
    t
}
