//! The open design of L_n(f; x) = Σ_k φ_k(x) F_k (SPEC §2, "basis × functional"; issue 18):
//! a basis is anything implementing [`BasisDef`], a functional anything implementing
//! [`FunctionalDef`], and [`crate::Operator::from_parts`] builds an operator from one of each.
//! The seven operators of SPEC §2.2 are instances of the same design: [`crate::Basis`] and
//! [`crate::Functional`] implement these traits, and [`crate::Operator::new`] only validates
//! the [`crate::OperatorSpec`] and then takes the same construction path as a user operator.
//!
//! * [`BasisDef`]: the values φ_k(x) into a caller buffer (the literal definition), and
//!   optionally a [`CoefficientForm`] — a banded transform T with φ = Tᵀ β, β the Bernstein
//!   (q-, Pólya) basis of some degree — for the fast O(n) evaluation of SPEC §2.2 item 6.
//!   Without one, [`crate::projection`] projects the basis onto Bernstein polynomials.
//! * [`FunctionalDef`]: F_k of a [`Target`], with the support of each F_k (for the domain
//!   check of targets defined only on part of the line). Built in: point nodes and cells
//!   ([`crate::Functional`]); here: [`MeasureFunctional`], F_k = ∫ w_k(t) f(t) dt + atoms by
//!   Gauss–Legendre quadrature (the Durrmeyer family).

use crate::basis::Banded;
use crate::error::{Error, Interval, Result};
use crate::functional::Target;
use crate::quadrature;
use crate::samples::Samples;
use std::fmt;
use std::sync::Arc;

/// The polynomial basis β of a coefficient form: L f = Σ_j G_j β_j (SPEC §2.2 item 6).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum PolyBasis {
    /// Bernstein b_{d,j} (fast evaluation of [`crate::Prepared`]).
    Bernstein,
    /// Phillips' q-Bernstein p_{d,j}(q; ·), q ∈ (0, 1).
    Q(f64),
    /// Pólya basis with increment a > 0.
    Polya(f64),
}

impl PolyBasis {
    /// β_j(x), j = 0..=d, into `out` (length d + 1).
    pub fn values_into(&self, d: usize, x: f64, out: &mut [f64]) {
        match *self {
            PolyBasis::Bernstein => crate::basis::bernstein::values_into(d, x, out),
            PolyBasis::Q(q) => crate::basis::q::values_into(d, q, x, out),
            PolyBasis::Polya(a) => crate::basis::polya::values_into(d, a, x, out),
        }
    }
}

/// A coefficient form of a basis: φ_k = Σ_j T_{j,k} β_j with β a [`PolyBasis`] of degree
/// `transform.rows() − 1`, so that G = T F (SPEC §2.2 item 6).
#[derive(Debug, Clone, PartialEq)]
pub struct CoefficientForm {
    /// T (rows = d + 1 coefficients, cols = number of basis functions).
    pub transform: Banded,
    /// β.
    pub poly: PolyBasis,
}

/// A basis φ_0..φ_{len−1} on [0, 1] (SPEC §2: the φ_{n,k} of L_n).
pub trait BasisDef: fmt::Debug + Send + Sync {
    /// Number of basis functions (≥ 1).
    fn len(&self) -> usize;
    /// Always false for a valid basis.
    fn is_empty(&self) -> bool {
        self.len() == 0
    }
    /// φ_k(x), k = 0..len−1, into `out` (length [`BasisDef::len`]) from the definition; x ∈ [0, 1].
    fn values_into(&self, x: f64, out: &mut [f64]);
    /// The banded transform to Bernstein (q-, Pólya) coefficients, if the basis has one
    /// (fast path; positivity is then certified from the coefficients).
    fn coefficient_form(&self) -> Option<CoefficientForm> {
        None
    }
    /// Whether positivity is known from the parameters (the built-in shape ranges); `None`
    /// lets [`crate::checks::positivity`] decide from the coefficients or a sampled grid.
    fn known_positive(&self) -> Option<bool> {
        None
    }
    /// φ_k(x) (allocating; oracle).
    fn value_direct(&self, k: usize, x: f64) -> f64 {
        self.values_direct(x)[k]
    }
    /// All φ_k(x) (allocating; oracle).
    fn values_direct(&self, x: f64) -> Vec<f64> {
        let mut v = vec![0.0; self.len()];
        self.values_into(x, &mut v);
        v
    }
}

/// Functionals F_0..F_{len−1} of a target f (SPEC §2.1).
pub trait FunctionalDef: fmt::Debug + Send + Sync {
    /// Number of functionals.
    fn len(&self) -> usize;
    /// Always false for a valid functional.
    fn is_empty(&self) -> bool {
        self.len() == 0
    }
    /// The interval [lo, hi] on which F_k reads f (lo = hi for a point value).
    fn support(&self, k: usize) -> (f64, f64);
    /// F_k of `f` into `out` (length [`FunctionalDef::len`]).
    fn apply(&self, f: &dyn Target, out: &mut [f64]) -> Result<()>;
    /// F_k of the piecewise-linear interpolant of samples on `grid` as Σ_i c_i f_i: calls
    /// `sink(i, c_i)` (for [`crate::SampleWeights`]). Default: not available.
    fn sample_weights(
        &self,
        k: usize,
        grid: &Samples,
        sink: &mut dyn FnMut(usize, f64),
    ) -> Result<()> {
        let _ = (k, grid, sink);
        Err(Error::Unsupported {
            what: "sample weights of this functional",
        })
    }
    /// The built-in node/cell description, if this is one ([`crate::Operator::functional`]).
    fn as_functional(&self) -> Option<&crate::Functional> {
        None
    }
}

/// `&T` as a sized [`Target`] (so that generic `T: ?Sized` targets pass as `&dyn Target`).
pub(crate) struct DynTarget<'a, T: ?Sized>(pub &'a T);

impl<T: Target + ?Sized> Target for DynTarget<'_, T> {
    fn value(&self, t: f64) -> Result<f64> {
        self.0.value(t)
    }
    fn cell_mean(&self, lo: f64, hi: f64) -> Result<f64> {
        self.0.cell_mean(lo, hi)
    }
    fn domain(&self) -> Option<(f64, f64)> {
        self.0.domain()
    }
}

/// A closure defined only on [lo, hi] (e.g. √(t(1−t)) on [0, 1]): a [`Target`] whose
/// [`Target::domain`] makes [`crate::Operator::prepare`] refuse a functional reading f
/// outside it ([`Error::OutsideDomain`]) instead of evaluating f there.
#[derive(Debug, Clone, Copy)]
pub struct OnInterval<F> {
    /// f.
    pub f: F,
    /// Domain start.
    pub lo: f64,
    /// Domain end.
    pub hi: f64,
}

impl<F: Fn(f64) -> f64> OnInterval<F> {
    /// f defined on [0, 1].
    pub fn unit(f: F) -> Self {
        Self {
            f,
            lo: 0.0,
            hi: 1.0,
        }
    }
}

impl<F: Fn(f64) -> f64> Target for OnInterval<F> {
    fn value(&self, t: f64) -> Result<f64> {
        if !(self.lo..=self.hi).contains(&t) {
            return Err(Error::OutsideDomain {
                k: usize::MAX,
                lo: t,
                hi: t,
                domain_lo: self.lo,
                domain_hi: self.hi,
            });
        }
        crate::Func(&self.f).value(t)
    }
    fn cell_mean(&self, lo: f64, hi: f64) -> Result<f64> {
        quadrature::cell_mean(|t| self.value(t), lo, hi)
    }
    fn domain(&self) -> Option<(f64, f64)> {
        Some((self.lo, self.hi))
    }
}

/// Weights w_k(t), k = 0..count−1, at one t into a buffer.
pub type WeightFn = Arc<dyn Fn(f64, &mut [f64]) + Send + Sync>;

/// Largest Gauss–Legendre rule of [`MeasureFunctional`] (its polynomial exactness 2·G − 1
/// must cover the weight degree + [`crate::moments::MAX_K`]).
pub const MAX_GAUSS_POINTS: usize = 1024;
/// Panels of the composite rule of [`MeasureFunctional`] (for f with kinks or steep parts).
pub const PANELS: usize = 8;

/// F_k = ∫_lo^hi w_k(t) f(t) dt + Σ (atoms of k) c f(t_a): a measure per functional, the
/// Durrmeyer family (SPEC §2.1 generalised; issue 18). The integrals use a composite
/// Gauss–Legendre rule, [`PANELS`] panels of G points, G = max(⌈(degree + MAX_K + 1)/2⌉, 20):
/// exact (to rounding) for f a polynomial of degree ≤ 2G − 1 − degree ≥ 4 when the w_k are
/// polynomials of degree ≤ `degree`, so the moments e_0..e_4 are applied exactly; for other f
/// the error is that of a 2G-point rule per panel.
#[derive(Clone)]
pub struct MeasureFunctional {
    count: usize,
    lo: f64,
    hi: f64,
    degree: usize,
    weights: WeightFn,
    atoms: Vec<(usize, f64, f64)>,
    nodes: Vec<f64>,
    qw: Vec<f64>,
}

impl fmt::Debug for MeasureFunctional {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("MeasureFunctional")
            .field("count", &self.count)
            .field("interval", &(self.lo, self.hi))
            .field("degree", &self.degree)
            .field("atoms", &self.atoms)
            .field("gauss_points", &self.nodes.len())
            .finish()
    }
}

impl MeasureFunctional {
    /// `count` weighted integrals over [lo, hi] with polynomial weights of degree ≤ `degree`
    /// given by `weights(t, out)` (out[k] = w_k(t)). Errors: count = 0, lo ≥ hi or not
    /// finite, degree too large for [`MAX_GAUSS_POINTS`].
    pub fn new(
        count: usize,
        (lo, hi): (f64, f64),
        degree: usize,
        weights: impl Fn(f64, &mut [f64]) + Send + Sync + 'static,
    ) -> Result<Self> {
        Interval::at_least(1.0).check("count", count as f64)?;
        Interval::closed(f64::MIN, f64::MAX).check("lo", lo)?;
        Interval::closed(lo, f64::MAX).check("hi", hi)?;
        if hi <= lo {
            return Err(Error::OutOfRange {
                name: "hi",
                value: hi,
                allowed: Interval::greater_than(lo),
            });
        }
        let g = (degree + crate::moments::MAX_K as usize + 1)
            .div_ceil(2)
            .max(20);
        if g > MAX_GAUSS_POINTS {
            return Err(Error::OutOfRange {
                name: "degree",
                value: degree as f64,
                allowed: Interval::closed(0.0, (2 * MAX_GAUSS_POINTS - 5) as f64),
            });
        }
        let (gn, gw) = quadrature::gauss_legendre_rule(g);
        let h = (hi - lo) / PANELS as f64;
        let mut nodes = Vec::with_capacity(PANELS * g);
        let mut qw = Vec::with_capacity(PANELS * g);
        for p in 0..PANELS {
            let a = lo + h * p as f64;
            for (t, w) in gn.iter().zip(&gw) {
                nodes.push(a + 0.5 * h * (1.0 + t));
                qw.push(0.5 * h * w);
            }
        }
        Ok(Self {
            count,
            lo,
            hi,
            degree,
            weights: Arc::new(weights),
            atoms: Vec::new(),
            nodes,
            qw,
        })
    }

    /// Adds the atom c·f(t) to F_k. Errors: k ≥ count, t or c not finite.
    pub fn with_atom(mut self, k: usize, t: f64, c: f64) -> Result<Self> {
        Interval::closed(0.0, self.count as f64 - 1.0).check("atom k", k as f64)?;
        Interval::closed(f64::MIN, f64::MAX).check("atom t", t)?;
        Interval::closed(f64::MIN, f64::MAX).check("atom weight", c)?;
        self.atoms.push((k, t, c));
        Ok(self)
    }

    /// Number of quadrature nodes (PANELS · G).
    pub fn gauss_points(&self) -> usize {
        self.nodes.len()
    }
}

impl FunctionalDef for MeasureFunctional {
    fn len(&self) -> usize {
        self.count
    }
    fn support(&self, k: usize) -> (f64, f64) {
        let (mut lo, mut hi) = (self.lo, self.hi);
        for &(j, t, _) in &self.atoms {
            if j == k {
                lo = lo.min(t);
                hi = hi.max(t);
            }
        }
        (lo, hi)
    }
    fn apply(&self, f: &dyn Target, out: &mut [f64]) -> Result<()> {
        if out.len() != self.count {
            return Err(Error::BufferLength {
                name: "functional values",
                expected: self.count,
                got: out.len(),
            });
        }
        out.fill(0.0);
        let mut w = vec![0.0; self.count];
        for (&t, &c) in self.nodes.iter().zip(&self.qw) {
            let v = f.value(t)? * c;
            (self.weights)(t, &mut w);
            for (o, wk) in out.iter_mut().zip(&w) {
                *o += wk * v;
            }
        }
        for &(k, t, c) in &self.atoms {
            out[k] += c * f.value(t)?;
        }
        Ok(())
    }
    fn sample_weights(
        &self,
        k: usize,
        grid: &Samples,
        sink: &mut dyn FnMut(usize, f64),
    ) -> Result<()> {
        let mut w = vec![0.0; self.count];
        for (&t, &c) in self.nodes.iter().zip(&self.qw) {
            (self.weights)(t, &mut w);
            let s = w[k] * c;
            if s != 0.0 {
                grid.point_weights(t, |i, p| sink(i, s * p))?;
            }
        }
        for &(j, t, c) in &self.atoms {
            if j == k {
                grid.point_weights(t, |i, p| sink(i, c * p))?;
            }
        }
        Ok(())
    }
}

/// A basis given by a closure `values(x, out)` (out[k] = φ_k(x)), optionally with a
/// coefficient form: the shortest way to define a user basis.
#[derive(Clone)]
pub struct FnBasis {
    len: usize,
    values: WeightFn,
    form: Option<CoefficientForm>,
}

impl fmt::Debug for FnBasis {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("FnBasis")
            .field("len", &self.len)
            .field("form", &self.form)
            .finish()
    }
}

impl FnBasis {
    /// `len` basis functions with values from `values(x, out)`. Error: len = 0.
    pub fn new(
        len: usize,
        values: impl Fn(f64, &mut [f64]) + Send + Sync + 'static,
    ) -> Result<Self> {
        Interval::at_least(1.0).check("basis length", len as f64)?;
        Ok(Self {
            len,
            values: Arc::new(values),
            form: None,
        })
    }
    /// With a coefficient form (T must have `len` columns).
    pub fn with_form(mut self, form: CoefficientForm) -> Result<Self> {
        if form.transform.cols != self.len {
            return Err(Error::WrongCount {
                name: "coefficient form columns",
                expected: self.len,
                got: form.transform.cols,
            });
        }
        self.form = Some(form);
        Ok(self)
    }
}

impl BasisDef for FnBasis {
    fn len(&self) -> usize {
        self.len
    }
    fn values_into(&self, x: f64, out: &mut [f64]) {
        (self.values)(x, out)
    }
    fn coefficient_form(&self) -> Option<CoefficientForm> {
        self.form.clone()
    }
}
