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
        let t0 = op0.transform().clone();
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
            let dt = difference(op.transform(), &t0);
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
