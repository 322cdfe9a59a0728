//! The λ-Bernstein basis (Ye–Long–Zeng; Cai–Lian–Zhou 2018; SPEC §2.2 item 5), n ≥ 2:
//! b̃_{n,0} = b_{n,0} − λ/(n+1)·b_{n+1,1}; b̃_{n,n} = b_{n,n} − λ/(n+1)·b_{n+1,n};
//! b̃_{n,k} = b_{n,k} + λ[(n−2k+1)/(n²−1)·b_{n+1,k} − (n−2k−1)/(n²−1)·b_{n+1,k+1}], 1 ≤ k ≤ n−1.
//! Nonnegative exactly for λ ∈ [−n, 1] (SPEC); the literature uses [−1, 1].

use super::bernstein::value_direct as b;
use super::Banded;
use crate::error::{Interval, Result};

/// Allowed λ for a positive λ-BK of degree n: [−n, 1] (SPEC §2.2 item 5).
pub fn lambda_range(n: usize) -> Interval {
    Interval::closed(-(n as f64), 1.0)
}

/// Validates n ≥ 2 and λ ∈ [−n, 1] (any finite λ when `allow_nonpositive`).
pub fn validate(n: usize, lambda: f64, allow_nonpositive: bool) -> Result<()> {
    Interval::at_least(2.0).check("n", n as f64)?;
    if allow_nonpositive {
        Interval::closed(f64::MIN, f64::MAX).check("shape_lambda", lambda)?;
    } else {
        lambda_range(n).check("shape_lambda", lambda)?;
    }
    Ok(())
}

/// b̃_{n,k}(x) literally (oracle).
pub fn value_direct(n: usize, lambda: f64, k: usize, x: f64) -> f64 {
    let nf = n as f64;
    if k == 0 {
        return b(n, 0, x) - lambda / (nf + 1.0) * b(n + 1, 1, x);
    }
    if k == n {
        return b(n, n, x) - lambda / (nf + 1.0) * b(n + 1, n, x);
    }
    let kf = k as f64;
    let d = nf * nf - 1.0;
    b(n, k, x)
        + lambda
            * ((nf - 2.0 * kf + 1.0) / d * b(n + 1, k, x)
                - (nf - 2.0 * kf - 1.0) / d * b(n + 1, k + 1, x))
}

/// Bernstein coefficients of λ-BK at degree n+1 (SPEC §2.2 item 6: "λ-BK at degree n+1"):
/// degree elevation b_{n,k} = (n+1−k)/(n+1) b_{n+1,k} + (k+1)/(n+1) b_{n+1,k+1} plus the λ terms.
pub fn transform(n: usize, lambda: f64) -> Banded {
    let mut t = Banded::zeros(n + 2, n + 1);
    let nf = n as f64;
    let d = nf * nf - 1.0;
    for k in 0..=n {
        let kf = k as f64;
        t.add(k, k, (nf + 1.0 - kf) / (nf + 1.0));
        t.add(k + 1, k, (kf + 1.0) / (nf + 1.0));
        if k == 0 {
            t.add(1, 0, -lambda / (nf + 1.0));
        } else if k == n {
            t.add(n, n, -lambda / (nf + 1.0));
        } else {
            t.add(k, k, lambda * (nf - 2.0 * kf + 1.0) / d);
            t.add(k + 1, k, -lambda * (nf - 2.0 * kf - 1.0) / d);
        }
    }
    t
}
