//! Functionals F_k of f (SPEC §2.1): point values at nodes, or means over cells
//! (Kantorovich–Stancu cells, q-cells). The function itself is a [`Target`]: a closure
//! ([`Func`], cell means by adaptive Gauss–Legendre), user [`Samples`] (exact means of the
//! piecewise-linear interpolant), or a shifted monomial ([`Monomial`], exact means; used for
//! the moments of SPEC §2.3).

use crate::error::{Error, Result};
use crate::quadrature;
use crate::samples::Samples;

/// A function f on (a superset of) [0, 1] that functionals can be applied to.
pub trait Target {
    /// f(t); an error if f is not finite there or not defined there.
    fn value(&self, t: f64) -> Result<f64>;
    /// (1/(hi−lo)) ∫_lo^hi f, lo < hi.
    fn cell_mean(&self, lo: f64, hi: f64) -> Result<f64>;
    /// The interval f is defined on, if restricted (issue 18): [`crate::Operator::prepare`]
    /// refuses a functional whose support leaves it ([`Error::OutsideDomain`]). Default: none.
    fn domain(&self) -> Option<(f64, f64)> {
        None
    }
}

/// A closure `Fn(f64) -> f64` as a [`Target`]; cell means by [`quadrature::cell_mean`]
/// (adaptive Gauss–Legendre, ≈ 1e-15 relative).
#[derive(Debug, Clone, Copy)]
pub struct Func<F>(pub F);

impl<F: Fn(f64) -> f64> Target for Func<F> {
    fn value(&self, t: f64) -> Result<f64> {
        let v = (self.0)(t);
        if v.is_finite() {
            Ok(v)
        } else {
            Err(Error::NonFiniteFunction { t, value: v })
        }
    }
    fn cell_mean(&self, lo: f64, hi: f64) -> Result<f64> {
        quadrature::cell_mean(|t| self.value(t), lo, hi)
    }
}

impl Target for Samples {
    fn value(&self, t: f64) -> Result<f64> {
        Samples::value(self, t)
    }
    fn cell_mean(&self, lo: f64, hi: f64) -> Result<f64> {
        Samples::cell_mean(self, lo, hi)
    }
}

/// The shifted monomial (t − shift)^k, with exact cell means
/// Σ_{i=0}^{k} (hi−shift)^i (lo−shift)^{k−i} / (k+1) (no cancellation for narrow cells).
/// `shift = 0` gives e_k of SPEC §2.3; `shift = x` gives the central moments.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Monomial {
    /// Power k.
    pub k: u32,
    /// Shift.
    pub shift: f64,
}

impl Target for Monomial {
    fn value(&self, t: f64) -> Result<f64> {
        Ok((t - self.shift).powi(self.k as i32))
    }
    fn cell_mean(&self, lo: f64, hi: f64) -> Result<f64> {
        let (u, v) = (hi - self.shift, lo - self.shift);
        let mut s = 0.0;
        for i in 0..=self.k {
            s += u.powi(i as i32) * v.powi((self.k - i) as i32);
        }
        Ok(s / (self.k + 1) as f64)
    }
}

/// A functional: the list of nodes or cells F_k is taken over, k = 0..len−1.
#[derive(Debug, Clone, PartialEq)]
pub enum Functional {
    /// F_k = f(nodes[k]).
    Points(Vec<f64>),
    /// F_k = mean of f over [cells[k].0, cells[k].1].
    Cells(Vec<(f64, f64)>),
}

impl Functional {
    /// Kantorovich–Stancu cells (Bărbosu; SPEC §2.1, corrected (9)): N = n + b + 1,
    /// I_k = [(k+a)/N, (k+a+1)/N], k = 0..n. a = b = 0: classical Kantorovich cells.
    /// Parameters are assumed validated by the operator constructor.
    pub fn kantorovich_stancu(n: usize, a: f64, b: f64) -> Self {
        let big_n = n as f64 + b + 1.0;
        Functional::Cells(
            (0..=n)
                .map(|k| ((k as f64 + a) / big_n, (k as f64 + a + 1.0) / big_n))
                .collect(),
        )
    }

    /// q-cells (SPEC §2.1): I_k = [[k]_q/[n+1]_q, [k+1]_q/[n+1]_q], k = 0..n, with
    /// [k]_q/[n+1]_q = (1−q^k)/(1−q^{n+1}) computed through `expm1` (no cancellation near q = 1).
    pub fn q_cells(n: usize, q: f64) -> Self {
        let ends: Vec<f64> = (0..=n + 1).map(|k| q_ratio(k, n + 1, q)).collect();
        Functional::Cells((0..=n).map(|k| (ends[k], ends[k + 1])).collect())
    }

    /// Point nodes (k + beta)/(m + gamma), k = 0..count−1 (SPEC §2.1, used by (34)).
    pub fn nodes(count: usize, m: usize, beta: f64, gamma: f64) -> Self {
        let den = m as f64 + gamma;
        Functional::Points((0..count).map(|k| (k as f64 + beta) / den).collect())
    }

    /// Number of functionals.
    pub fn len(&self) -> usize {
        match self {
            Functional::Points(p) => p.len(),
            Functional::Cells(c) => c.len(),
        }
    }

    /// Whether there are no functionals (never for a constructed operator).
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// F_k of `f` into `out` (length [`Self::len`]). A cell that has collapsed to a point in
    /// f64 (width below the spacing of floats, e.g. q-cells near 1 for q ≪ 1) uses f there.
    pub fn apply<T: Target + ?Sized>(&self, f: &T, out: &mut [f64]) -> Result<()> {
        if out.len() != self.len() {
            return Err(Error::BufferLength {
                name: "functional values",
                expected: self.len(),
                got: out.len(),
            });
        }
        match self {
            Functional::Points(p) => {
                for (o, &t) in out.iter_mut().zip(p) {
                    *o = f.value(t)?;
                }
            }
            Functional::Cells(c) => {
                for (o, &(lo, hi)) in out.iter_mut().zip(c) {
                    // A cell narrower than the f64 spacing (q-cells near 1 for small q) has
                    // collapsed to a point; its mean is then f there (the limit of the mean).
                    *o = if hi > lo {
                        f.cell_mean(lo, hi)?
                    } else {
                        f.value(lo)?
                    };
                }
            }
        }
        Ok(())
    }
}

impl crate::open::FunctionalDef for Functional {
    fn len(&self) -> usize {
        Functional::len(self)
    }
    fn support(&self, k: usize) -> (f64, f64) {
        match self {
            Functional::Points(p) => (p[k], p[k]),
            Functional::Cells(c) => c[k],
        }
    }
    fn apply(&self, f: &dyn Target, out: &mut [f64]) -> Result<()> {
        Functional::apply(self, f, out)
    }
    fn sample_weights(
        &self,
        k: usize,
        grid: &Samples,
        sink: &mut dyn FnMut(usize, f64),
    ) -> Result<()> {
        match self {
            Functional::Points(p) => grid.point_weights(p[k], sink),
            Functional::Cells(c) => grid.cell_weights(c[k].0, c[k].1, sink),
        }
    }
    fn as_functional(&self) -> Option<&Functional> {
        Some(self)
    }
}

/// [k]_q / [m]_q = (1 − q^k)/(1 − q^m) (k/m at q = 1).
pub(crate) fn q_ratio(k: usize, m: usize, q: f64) -> f64 {
    if q == 1.0 {
        k as f64 / m as f64
    } else {
        let l = q.ln();
        (k as f64 * l).exp_m1() / (m as f64 * l).exp_m1()
    }
}

/// The q-integer [k]_q = (1 − q^k)/(1 − q) (= k at q = 1).
pub(crate) fn q_int(k: usize, q: f64) -> f64 {
    if q == 1.0 {
        k as f64
    } else {
        (k as f64 * q.ln()).exp_m1() / (q - 1.0)
    }
}
