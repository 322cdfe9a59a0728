//! Projection of a user basis without a banded transform onto Bernstein polynomials (issue 18
//! item 4), so that the fast O(n) evaluation of [`crate::Prepared`] still applies: the
//! coefficients T (φ_k ≈ Σ_j T_{j,k} b_{d,j}) are the least-squares solution of the
//! collocation system B T = Φ on m = 2(d + 1) Chebyshev points of [0, 1]
//! (B_{i,j} = b_{d,j}(x_i), Φ_{i,k} = φ_k(x_i)), by a Householder QR in **faer**. The 2-norm
//! condition number κ(B) = σ_max/σ_min (faer's singular values) is reported; the projection
//! is accepted only if max |φ_k(x) − Σ_j T_{j,k} b_{d,j}(x)| ≤ tol · max(1, max |φ|) on a
//! check grid of 4m + 1 uniform points plus the Chebyshev points, i.e. only if the basis *is*
//! (to the tolerance) a polynomial of degree d — otherwise [`Error::ProjectionNotExact`].

use crate::error::{Error, Interval, Result};
use crate::open::BasisDef;
use crate::operator::CoeffMap;
use faer::prelude::*;
use faer::Mat;

/// Default relative tolerance of the projection residual: 1e-10 · max(1, max|φ|). The
/// Bernstein collocation matrix on Chebyshev points has κ ≈ 2^d/√d-ish growth, so the
/// least-squares coefficients lose ≈ log10 κ digits; 1e-10 leaves 6 digits of headroom at
/// κ ≈ 1e0..1e5 (d ≲ 20) and refuses silently inaccurate projections beyond.
pub const DEFAULT_TOLERANCE: f64 = 1e-10;
/// Largest degree projected (the collocation matrix is dense, (2d+2) × (d+1)).
pub const MAX_DEGREE: usize = 200;

/// What the projection achieved.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ProjectionReport {
    /// Bernstein degree d.
    pub degree: usize,
    /// Number of Chebyshev collocation points.
    pub points: usize,
    /// 2-norm condition number of the collocation matrix.
    pub condition: f64,
    /// Largest |φ_k(x) − projection| on the check grid.
    pub residual: f64,
    /// The accepted tolerance tol · max(1, max|φ|).
    pub tolerance: f64,
}

/// Chebyshev points of the first kind mapped to [0, 1]: x_i = (1 − cos((2i+1)π/(2m)))/2.
pub fn chebyshev_points(m: usize) -> Vec<f64> {
    (0..m)
        .map(|i| {
            let th = (2 * i + 1) as f64 * std::f64::consts::PI / (2 * m) as f64;
            0.5 * (1.0 - th.cos())
        })
        .collect()
}

/// Projects `basis` onto Bernstein polynomials of degree `degree` (module docs). Errors:
/// degree > [`MAX_DEGREE`], a non-finite basis value, a failed SVD, a residual above
/// `tol · max(1, max|φ|)` ([`Error::ProjectionNotExact`], with κ).
pub fn project(
    basis: &dyn BasisDef,
    degree: usize,
    tol: f64,
) -> Result<(CoeffMap, ProjectionReport)> {
    Interval::closed(0.0, MAX_DEGREE as f64).check("projection degree", degree as f64)?;
    Interval::greater_than(0.0).check("projection tolerance", tol)?;
    let kk = basis.len();
    let d1 = degree + 1;
    let m = 2 * d1;
    let xs = chebyshev_points(m);
    let mut bv = vec![0.0; d1];
    let mut phi = vec![0.0; kk];
    let mut b = Mat::<f64>::zeros(m, d1);
    let mut rhs = Mat::<f64>::zeros(m, kk);
    let mut scale: f64 = 1.0;
    for (i, &x) in xs.iter().enumerate() {
        crate::basis::bernstein::values_into(degree, x, &mut bv);
        for (j, v) in bv.iter().enumerate() {
            b[(i, j)] = *v;
        }
        basis.values_into(x, &mut phi);
        for (k, v) in phi.iter().enumerate() {
            if !v.is_finite() {
                return Err(Error::NonFiniteFunction { t: x, value: *v });
            }
            rhs[(i, k)] = *v;
            scale = scale.max(v.abs());
        }
    }
    let sv = b.singular_values().map_err(|_| Error::Unsupported {
        what: "the SVD of the collocation matrix (did not converge)",
    })?;
    let condition = sv[0] / sv[sv.len() - 1];
    let sol = b.qr().solve_lstsq(&rhs);
    let mut t = vec![0.0; d1 * kk];
    for j in 0..d1 {
        for k in 0..kk {
            t[j * kk + k] = sol[(j, k)];
        }
    }
    let map = CoeffMap::Dense {
        rows: d1,
        cols: kk,
        t,
    };
    // Check grid: 4m + 1 uniform points and the collocation points.
    let check: Vec<f64> = (0..=4 * m)
        .map(|i| i as f64 / (4 * m) as f64)
        .chain(xs.iter().copied())
        .collect();
    let mut proj = vec![0.0; kk];
    let mut residual: f64 = 0.0;
    for &x in &check {
        crate::basis::bernstein::values_into(degree, x, &mut bv);
        map.apply_transpose(&bv, &mut proj);
        basis.values_into(x, &mut phi);
        for (p, v) in proj.iter().zip(&phi) {
            if !v.is_finite() {
                return Err(Error::NonFiniteFunction { t: x, value: *v });
            }
            scale = scale.max(v.abs());
            let r = (p - v).abs();
            // NaN residual (non-finite solve) counts as failure.
            residual = if r.is_nan() {
                f64::INFINITY
            } else {
                residual.max(r)
            };
        }
    }
    let tolerance = tol * scale;
    if residual > tolerance || !condition.is_finite() {
        return Err(Error::ProjectionNotExact {
            degree,
            residual,
            tolerance,
            condition,
        });
    }
    Ok((
        map,
        ProjectionReport {
            degree,
            points: m,
            condition,
            residual,
            tolerance,
        },
    ))
}

/// [`project`] at the lowest degree d ∈ {len − 1, len, len + 1} (len = number of basis
/// functions; len + 1 − 1 covers degree-elevated bases such as λ-Bernstein) at which it is
/// exact to `tol`; the error of the last attempt otherwise.
pub fn project_lowest(basis: &dyn BasisDef, tol: f64) -> Result<(CoeffMap, ProjectionReport)> {
    let len = basis.len();
    let mut err = match project(basis, len - 1, tol) {
        Ok(r) => return Ok(r),
        Err(e) => e,
    };
    for d in len..=len + 1 {
        match project(basis, d, tol) {
            Ok(r) => return Ok(r),
            Err(e) => err = e,
        }
    }
    Err(err)
}
