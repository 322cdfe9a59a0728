//! The affine structure of SPEC §2.4: for each shape family the Bernstein coefficients are
//! G(θ) = T(θ) F with T affine in θ (SPEC §2.2 item 6, the corrected (14) and the α-/λ-BK
//! forms), hence
//!
//! L_θ f(x) = L_0 f(x) + Σ_i θ_i D_i(x),   D_i(x) = Σ_j [(T(e_i) − T(0)) F]_j b_{d,j}(x).
//!
//! [`AffineResidual`] tabulates r_g(θ) = L_θ f(x_g) − f(x_g) on a grid in this form, with the
//! parameters scaled to u_i = θ_i / s_i, s_i = max(|lo_i|, |hi_i|) of the box (BKS boxes reach
//! C(n−1, ⌊n/2⌋) ≈ 7·10¹⁰ at n = 40: unscaled, both the difference T(e_i) − T(0) and the
//! solver would lose digits). The pieces come from the operators crate's own transforms
//! ([`crate::Operator::transform`] under [`ShapePolicy::AllowNonpositive`]), so the model is
//! the operator, not a re-derivation of it.

use super::{OptimizeError, ShapeProblem};
use crate::basis::{bernstein, Banded};
use crate::error::Interval;
use crate::functional::Target;
use crate::operator::{Operator, ShapePolicy};

/// Relative tolerance of the affinity check of [`AffineResidual::from_family`]: 1e-9, far
/// above the rounding of the differences (≈ 1e-15 · the shape scale) and far below any
/// genuine nonlinearity worth optimising.
pub const AFFINE_TOL: f64 = 1e-9;

/// r(θ) = a + Σ_i (θ_i / s_i) c_i on a grid, a the residual at θ = 0 (see module docs).
#[derive(Debug, Clone, PartialEq)]
pub struct AffineResidual {
    grid: Vec<f64>,
    fx: Vec<f64>,
    values: Vec<f64>,
    base: Vec<f64>,
    cols: Vec<Vec<f64>>,
    scale: Vec<f64>,
}

fn check_grid(grid: &[f64]) -> Result<(), OptimizeError> {
    if grid.is_empty() {
        return Err(OptimizeError::EmptyGrid);
    }
    let unit = Interval::closed(0.0, 1.0);
    if let Some(&x) = grid.iter().find(|x| !unit.contains(**x)) {
        return Err(crate::Error::OutOfRange {
            name: "grid",
            value: x,
            allowed: unit,
        }
        .into());
    }
    Ok(())
}

fn difference(a: &Banded, b: &Banded) -> Banded {
    let sub = |x: &[f64], y: &[f64]| x.iter().zip(y).map(|(p, q)| p - q).collect::<Vec<_>>();
    Banded {
        lower: sub(&a.lower, &b.lower),
        diag: sub(&a.diag, &b.diag),
        upper: sub(&a.upper, &b.upper),
        cols: a.cols,
    }
}

impl AffineResidual {
    /// Tabulates the residual of `problem` applied to `f` on `grid` (points of [0, 1]).
    /// Cost: one functional evaluation (n+1 cell means), dim+1 transforms, and
    /// O(|grid|·(d + nnz)) for the columns. Errors: empty grid, a point outside [0, 1], an
    /// invalid operator (n, Stancu shifts), a non-finite f.
    pub fn new<T: Target + ?Sized>(
        problem: &ShapeProblem,
        f: &T,
        grid: &[f64],
    ) -> Result<Self, OptimizeError> {
        check_grid(grid)?;
        let p = problem.dim();
        let zero = vec![0.0; p];
        let op0 = Operator::with_policy(problem.spec(&zero), ShapePolicy::AllowNonpositive)?;
        let values = op0.functional_values(f)?;
        let t0 = op0
            .transform()
            .ok_or(crate::Error::Unsupported {
                what: "a banded transform of a built-in shape family",
            })?
            .clone();
        let d = op0.degree();
        let mut g0 = vec![0.0; d + 1];
        t0.apply(&values, &mut g0)?;

        let scale: Vec<f64> = problem
            .bounds()
            .iter()
            .map(|b| {
                let s = b.lo.abs().max(b.hi.abs());
                if s > 0.0 {
                    s
                } else {
                    1.0
                }
            })
            .collect();
        // ΔG_i = (T(s_i e_i) − T(0)) F, kept sparse: (j, value) with value ≠ 0.
        let mut dg: Vec<Vec<(usize, f64)>> = Vec::with_capacity(p);
        for (i, &s) in scale.iter().enumerate() {
            let mut th = zero.clone();
            th[i] = s;
            let op = Operator::with_policy(problem.spec(&th), ShapePolicy::AllowNonpositive)?;
            let dt = difference(
                op.transform().ok_or(crate::Error::Unsupported {
                    what: "a banded transform of a built-in shape family",
                })?,
                &t0,
            );
            let mut g = vec![0.0; d + 1];
            dt.apply(&values, &mut g)?;
            dg.push(
                g.into_iter()
                    .enumerate()
                    .filter(|(_, v)| *v != 0.0)
                    .collect(),
            );
        }

        let m = grid.len();
        let mut fx = Vec::with_capacity(m);
        let mut base = Vec::with_capacity(m);
        let mut cols = vec![vec![0.0; m]; p];
        let mut b = vec![0.0; d + 1];
        for (g, &x) in grid.iter().enumerate() {
            bernstein::values_into(d, x, &mut b);
            let v = f.value(x)?;
            fx.push(v);
            base.push(g0.iter().zip(&b).map(|(c, bj)| c * bj).sum::<f64>() - v);
            for (col, nz) in cols.iter_mut().zip(&dg) {
                col[g] = nz.iter().map(|&(j, c)| c * b[j]).sum();
            }
        }
        Ok(Self {
            grid: grid.to_vec(),
            fx,
            values,
            base,
            cols,
            scale,
        })
    }

    /// The residual of any operator family `make(θ)` affine in its shapes θ (issue 18 item 2)
    /// on `grid`, with the box `bounds` (its ends scale the parameters as in
    /// [`AffineResidual::new`]). Built from evaluations: a_g = L_0 f(x_g) − f(x_g),
    /// c_i(x_g) = L_{s_i e_i} f(x_g) − L_0 f(x_g). The functional values must not depend on θ,
    /// and affinity is checked at the test point θ_i = lo_i + 0.618·(hi_i − lo_i):
    /// |L_θ f − (L_0 f + Σ θ_i/s_i c_i)| ≤ [`AFFINE_TOL`] · (1 + max|L_0 f|) on the grid, else
    /// [`OptimizeError::NotAffine`].
    pub fn from_family<T: Target + ?Sized>(
        make: &dyn Fn(&[f64]) -> crate::Result<Operator>,
        bounds: &[Interval],
        f: &T,
        grid: &[f64],
    ) -> Result<Self, OptimizeError> {
        check_grid(grid)?;
        let p = bounds.len();
        let zero = vec![0.0; p];
        let op0 = make(&zero)?;
        let values = op0.functional_values(f)?;
        let prep0 = op0.prepare_values(&values)?;
        let scale: Vec<f64> = bounds
            .iter()
            .map(|b| {
                let s = b.lo.abs().max(b.hi.abs());
                if s > 0.0 && s.is_finite() {
                    s
                } else {
                    1.0
                }
            })
            .collect();
        let m = grid.len();
        let mut fx = Vec::with_capacity(m);
        let mut l0 = Vec::with_capacity(m);
        for &x in grid {
            fx.push(f.value(x)?);
            l0.push(prep0.eval(x)?);
        }
        let base: Vec<f64> = l0.iter().zip(&fx).map(|(l, v)| l - v).collect();
        let mut cols = Vec::with_capacity(p);
        for (i, &s) in scale.iter().enumerate() {
            let mut th = zero.clone();
            th[i] = s;
            let op = make(&th)?;
            if op.functional_values(f)? != values {
                return Err(OptimizeError::NotAffine {
                    residual: f64::INFINITY,
                    tolerance: 0.0,
                });
            }
            let pr = op.prepare_values(&values)?;
            let mut col = Vec::with_capacity(m);
            for (&x, l) in grid.iter().zip(&l0) {
                col.push(pr.eval(x)? - l);
            }
            cols.push(col);
        }
        let model = Self {
            grid: grid.to_vec(),
            fx,
            values,
            base,
            cols,
            scale,
        };
        // Affinity check at an interior test point.
        let th: Vec<f64> = bounds
            .iter()
            .map(|b| {
                let (lo, hi) = (b.lo.max(-1e300), b.hi.min(1e300));
                lo + 0.618 * (hi - lo)
            })
            .collect();
        let pt = make(&th)?.prepare_values(&model.values)?;
        let r = model.residual(&th);
        let big = l0.iter().fold(0.0_f64, |a, v| a.max(v.abs()));
        let tolerance = AFFINE_TOL * (1.0 + big);
        let mut worst: f64 = 0.0;
        for ((&x, rg), fv) in grid.iter().zip(&r).zip(&model.fx) {
            let d = (pt.eval(x)? - fv - rg).abs();
            worst = if d.is_nan() {
                f64::INFINITY
            } else {
                worst.max(d)
            };
        }
        if worst > tolerance {
            return Err(OptimizeError::NotAffine {
                residual: worst,
                tolerance,
            });
        }
        Ok(model)
    }

    /// The grid.
    pub fn grid(&self) -> &[f64] {
        &self.grid
    }
    /// f(x_g).
    pub fn target_values(&self) -> &[f64] {
        &self.fx
    }
    /// The functional values F_k of f (shared by every θ).
    pub fn functional_values(&self) -> &[f64] {
        &self.values
    }
    /// a_g = L_0 f(x_g) − f(x_g).
    pub fn base(&self) -> &[f64] {
        &self.base
    }
    /// c_i(x_g) = s_i D_i(x_g), the residual per unit of the scaled parameter u_i.
    pub fn columns(&self) -> &[Vec<f64>] {
        &self.cols
    }
    /// s_i.
    pub fn scale(&self) -> &[f64] {
        &self.scale
    }

    /// r_g(θ) for every grid point (θ unscaled; length [`ShapeProblem::dim`]).
    pub fn residual(&self, theta: &[f64]) -> Vec<f64> {
        let mut r = self.base.clone();
        for ((col, &t), &s) in self.cols.iter().zip(theta).zip(&self.scale) {
            let u = t / s;
            for (rg, c) in r.iter_mut().zip(col) {
                *rg += u * c;
            }
        }
        r
    }

    /// max_g |r_g(θ)| (the LP objective of SPEC §2.4).
    pub fn max_abs(&self, theta: &[f64]) -> f64 {
        self.residual(theta).iter().fold(0.0, |m, r| m.max(r.abs()))
    }
}
