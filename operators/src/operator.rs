//! Operators L_n(f; x) = Σ_k φ_{n,k}(x) F_k (SPEC §2): a [`Basis`] times a [`Functional`],
//! validated at construction, reduced once to Bernstein (q-Bernstein, Pólya) coefficients by a
//! [`Banded`] transform (SPEC §2.2 item 6), and evaluated fast by [`Prepared`].

use crate::basis::{alpha, bernstein, extended, lambda, polya, q, Banded, Basis};
use crate::checks::Positivity;
use crate::error::{check_x, Error, Interval, Result};
use crate::eval::BernsteinEval;
use crate::functional::{Func, Functional, Target};
use crate::open::{BasisDef, DynTarget, FunctionalDef, PolyBasis};
use crate::projection::ProjectionReport;
use crate::samples::Samples;
use std::sync::Arc;

/// What an operator is: the seven operators of SPEC §2.2 plus the classical Bernstein operator.
/// Parameter names follow SPEC §1.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub enum OperatorSpec {
    /// Classical Bernstein B_n f = Σ b_{n,k} f(k/n), n ≥ 1.
    Bernstein {
        /// Degree n ≥ 1.
        n: usize,
    },
    /// BK (SPEC §2.2 item 1): Bernstein basis, classical Kantorovich cells, n ≥ 1.
    Bk {
        /// Degree n ≥ 1.
        n: usize,
    },
    /// KS (item 2): Bernstein basis, Kantorovich–Stancu cells, 0 ≤ stancu_a ≤ stancu_b.
    Ks {
        /// Degree n ≥ 1.
        n: usize,
        /// Stancu shift a (paper α in (9)).
        stancu_a: f64,
        /// Stancu shift b (paper β in (9)).
        stancu_b: f64,
    },
    /// q-BK (item 3): q-Bernstein basis, q-cells, q ∈ (0, 1].
    QBk {
        /// Degree n ≥ 1.
        n: usize,
        /// q ∈ (0, 1].
        q: f64,
    },
    /// α-BK (item 4): α-Bernstein basis, KS cells, α ∈ [0, 1], n ≥ 2.
    AlphaBk {
        /// Degree n ≥ 2.
        n: usize,
        /// α ∈ [0, 1].
        shape_alpha: f64,
        /// Stancu shift a.
        stancu_a: f64,
        /// Stancu shift b.
        stancu_b: f64,
    },
    /// λ-BK (item 5): λ-Bernstein basis, KS cells, λ ∈ [−n, 1], n ≥ 2.
    LambdaBk {
        /// n ≥ 2.
        n: usize,
        /// λ ∈ [−n, 1].
        shape_lambda: f64,
        /// Stancu shift a.
        stancu_a: f64,
        /// Stancu shift b.
        stancu_b: f64,
    },
    /// BKS (item 6): extended basis with n−1 shape parameters, KS cells, n ≥ 2.
    Bks {
        /// Degree n ≥ 2.
        n: usize,
        /// λ_0..λ_{n−2}, each inside its positivity box.
        lambdas: Vec<f64>,
        /// Stancu shift a.
        stancu_a: f64,
        /// Stancu shift b.
        stancu_b: f64,
    },
    /// Stancu–Pólya–Schurer (34) (item 7): Pólya basis of degree n + schurer_p, nodes
    /// (k + node_beta)/(n + node_gamma).
    Stancu {
        /// m ≥ 1 (the paper's m).
        n: usize,
        /// Schurer extension p.
        schurer_p: usize,
        /// Pólya increment a ≥ 0.
        polya: f64,
        /// Node shift β.
        node_beta: f64,
        /// Node shift γ (> −n).
        node_gamma: f64,
    },
    /// A user operator built with [`Operator::from_parts`] (issue 18); not accepted by
    /// [`Operator::new`].
    Custom {
        /// Its name (CLI and reports).
        name: &'static str,
        /// Its degree parameter n.
        n: usize,
    },
}

impl OperatorSpec {
    /// CLI name: `bernstein, bk, ks, q-bk, alpha-bk, lambda-bk, bks, stancu` (DESIGN §3).
    pub fn name(&self) -> &'static str {
        match self {
            OperatorSpec::Bernstein { .. } => "bernstein",
            OperatorSpec::Bk { .. } => "bk",
            OperatorSpec::Ks { .. } => "ks",
            OperatorSpec::QBk { .. } => "q-bk",
            OperatorSpec::AlphaBk { .. } => "alpha-bk",
            OperatorSpec::LambdaBk { .. } => "lambda-bk",
            OperatorSpec::Bks { .. } => "bks",
            OperatorSpec::Stancu { .. } => "stancu",
            OperatorSpec::Custom { name, .. } => name,
        }
    }

    /// The degree parameter n (m for Stancu).
    pub fn n(&self) -> usize {
        match self {
            OperatorSpec::Bernstein { n }
            | OperatorSpec::Bk { n }
            | OperatorSpec::Ks { n, .. }
            | OperatorSpec::QBk { n, .. }
            | OperatorSpec::AlphaBk { n, .. }
            | OperatorSpec::LambdaBk { n, .. }
            | OperatorSpec::Bks { n, .. }
            | OperatorSpec::Stancu { n, .. }
            | OperatorSpec::Custom { n, .. } => *n,
        }
    }

    /// Whether this is a user operator ([`OperatorSpec::Custom`]).
    pub fn is_custom(&self) -> bool {
        matches!(self, OperatorSpec::Custom { .. })
    }

    /// BKS with the paper's Table 2 shapes (−2, 4, 5.5, 4, −2), n = 6, a = b = 0.
    pub fn bks_paper() -> Self {
        OperatorSpec::Bks {
            n: 6,
            lambdas: extended::PAPER_LAMBDAS_N6.to_vec(),
            stancu_a: 0.0,
            stancu_b: 0.0,
        }
    }
}

/// Whether shape parameters (α of α-BK, λ of λ-BK, λ_j of BKS) must keep the operator positive.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum ShapePolicy {
    /// Default: shapes must lie in their positivity ranges (α ∈ [0,1], λ ∈ [−n,1], the BKS box).
    #[default]
    PositiveOnly,
    /// Explicit opt-in: any finite shape is accepted; the operator may then be non-positive
    /// (basis values < 0, so Shisha–Mond and monotonicity no longer apply). All other parameters
    /// (n, q, Stancu shifts, ...) are still validated.
    AllowNonpositive,
}

/// The coefficient map G = T F of an operator: banded (SPEC §2.2 item 6) or, for a user basis
/// projected by least squares ([`crate::projection`]), dense.
#[derive(Debug, Clone, PartialEq)]
pub enum CoeffMap {
    /// Tridiagonal T.
    Banded(Banded),
    /// Dense T, row-major, `rows × cols`.
    Dense {
        /// Number of coefficients d + 1.
        rows: usize,
        /// Number of functional values.
        cols: usize,
        /// T_{j,k} at `j * cols + k`.
        t: Vec<f64>,
    },
}

impl CoeffMap {
    /// Number of coefficients d + 1.
    pub fn rows(&self) -> usize {
        match self {
            CoeffMap::Banded(b) => b.rows(),
            CoeffMap::Dense { rows, .. } => *rows,
        }
    }
    /// Number of functional values.
    pub fn cols(&self) -> usize {
        match self {
            CoeffMap::Banded(b) => b.cols,
            CoeffMap::Dense { cols, .. } => *cols,
        }
    }
    /// T_{j,k}.
    pub fn entry(&self, j: usize, k: usize) -> f64 {
        match self {
            CoeffMap::Banded(b) => {
                if k + 1 == j {
                    b.lower[j]
                } else if k == j {
                    b.diag[j]
                } else if k == j + 1 {
                    b.upper[j]
                } else {
                    0.0
                }
            }
            CoeffMap::Dense { cols, t, .. } => t[j * cols + k],
        }
    }
    /// G = T F.
    pub fn apply(&self, f: &[f64], g: &mut [f64]) -> Result<()> {
        match self {
            CoeffMap::Banded(b) => b.apply(f, g),
            CoeffMap::Dense { rows, cols, t } => {
                if f.len() != *cols || g.len() != *rows {
                    return Err(Error::BufferLength {
                        name: "functional values",
                        expected: *cols,
                        got: f.len(),
                    });
                }
                for (gj, row) in g.iter_mut().zip(t.chunks_exact(*cols)) {
                    *gj = row.iter().zip(f).map(|(a, b)| a * b).sum();
                }
                Ok(())
            }
        }
    }
    /// φ = Tᵀ β.
    pub fn apply_transpose(&self, b: &[f64], phi: &mut [f64]) {
        match self {
            CoeffMap::Banded(t) => t.apply_transpose(b, phi),
            CoeffMap::Dense { cols, t, .. } => {
                phi.fill(0.0);
                for (bj, row) in b.iter().zip(t.chunks_exact(*cols)) {
                    for (p, a) in phi.iter_mut().zip(row) {
                        *p += a * bj;
                    }
                }
            }
        }
    }
}

/// A validated operator: basis, functional (the open traits of [`crate::open`]), and the map
/// F ↦ coefficients in a polynomial basis.
#[derive(Debug, Clone)]
pub struct Operator {
    spec: OperatorSpec,
    basis: Arc<dyn BasisDef>,
    functional: Arc<dyn FunctionalDef>,
    transform: CoeffMap,
    family: PolyBasis,
    positivity: Positivity,
    projection: Option<ProjectionReport>,
}

impl PartialEq for Operator {
    /// Same specification, coefficient map, polynomial basis and positivity, and the same
    /// basis and functional objects (for built-ins: equal parts; for user parts: the same
    /// shared instances).
    fn eq(&self, other: &Self) -> bool {
        let parts = match (self.spec.is_custom(), other.spec.is_custom()) {
            (false, false) => true,
            _ => {
                Arc::ptr_eq(&self.basis, &other.basis)
                    && Arc::ptr_eq(&self.functional, &other.functional)
            }
        };
        parts
            && self.spec == other.spec
            && self.transform == other.transform
            && self.family == other.family
            && self.positivity == other.positivity
    }
}

fn check_stancu(a: f64, b: f64) -> Result<()> {
    Interval::closed(0.0, f64::MAX).check("stancu_a", a)?;
    Interval::closed(0.0, f64::MAX).check("stancu_b", b)?;
    if a > b {
        return Err(Error::StancuOrder { a, b });
    }
    Ok(())
}

/// The empty node list returned by [`Operator::functional`] for a user functional that is not
/// a node/cell list.
static NO_NODES: Functional = Functional::Points(Vec::new());

impl Operator {
    /// Validates `spec` with [`ShapePolicy::PositiveOnly`] and builds the operator.
    /// Errors: n below what the basis needs (1, or 2 for α/λ/BKS), 0 ≤ a ≤ b violated,
    /// q ∉ (0,1], α ∉ [0,1], λ ∉ [−n,1], wrong λ count or λ_j outside its box, polya < 0,
    /// node_gamma ≤ −n, any non-finite parameter.
    pub fn new(spec: OperatorSpec) -> Result<Self> {
        Self::with_policy(spec, ShapePolicy::PositiveOnly)
    }

    /// As [`Operator::new`], with an explicit [`ShapePolicy`]. The built-in operator is then
    /// assembled from its [`Basis`] and [`Functional`] by the same path as
    /// [`Operator::from_parts`] (issue 18: no second code path).
    pub fn with_policy(spec: OperatorSpec, policy: ShapePolicy) -> Result<Self> {
        let allow = policy == ShapePolicy::AllowNonpositive;
        let at_least_1 = |n: usize| Interval::at_least(1.0).check("n", n as f64).map(|_| ());
        let (basis, functional) = match &spec {
            OperatorSpec::Bernstein { n } => {
                at_least_1(*n)?;
                (
                    Basis::Bernstein { n: *n },
                    Functional::nodes(n + 1, *n, 0.0, 0.0),
                )
            }
            OperatorSpec::Bk { n } => {
                at_least_1(*n)?;
                (
                    Basis::Bernstein { n: *n },
                    Functional::kantorovich_stancu(*n, 0.0, 0.0),
                )
            }
            OperatorSpec::Ks {
                n,
                stancu_a,
                stancu_b,
            } => {
                at_least_1(*n)?;
                check_stancu(*stancu_a, *stancu_b)?;
                (
                    Basis::Bernstein { n: *n },
                    Functional::kantorovich_stancu(*n, *stancu_a, *stancu_b),
                )
            }
            OperatorSpec::QBk { n, q: qq } => {
                q::validate(*n, *qq)?;
                (Basis::Q { n: *n, q: *qq }, Functional::q_cells(*n, *qq))
            }
            OperatorSpec::AlphaBk {
                n,
                shape_alpha,
                stancu_a,
                stancu_b,
            } => {
                alpha::validate(*n, *shape_alpha, allow)?;
                check_stancu(*stancu_a, *stancu_b)?;
                (
                    Basis::Alpha {
                        n: *n,
                        alpha: *shape_alpha,
                    },
                    Functional::kantorovich_stancu(*n, *stancu_a, *stancu_b),
                )
            }
            OperatorSpec::LambdaBk {
                n,
                shape_lambda,
                stancu_a,
                stancu_b,
            } => {
                lambda::validate(*n, *shape_lambda, allow)?;
                check_stancu(*stancu_a, *stancu_b)?;
                (
                    Basis::Lambda {
                        n: *n,
                        lambda: *shape_lambda,
                    },
                    Functional::kantorovich_stancu(*n, *stancu_a, *stancu_b),
                )
            }
            OperatorSpec::Bks {
                n,
                lambdas,
                stancu_a,
                stancu_b,
            } => {
                extended::validate(*n, lambdas, allow)?;
                check_stancu(*stancu_a, *stancu_b)?;
                (
                    Basis::Extended {
                        n: *n,
                        lambdas: lambdas.clone(),
                    },
                    Functional::kantorovich_stancu(*n, *stancu_a, *stancu_b),
                )
            }
            OperatorSpec::Stancu {
                n,
                schurer_p,
                polya: a,
                node_beta,
                node_gamma,
            } => {
                polya::validate(*n, *a, *node_beta, *node_gamma)?;
                let d = n + schurer_p;
                (
                    Basis::Polya { d, a: *a },
                    Functional::nodes(d + 1, *n, *node_beta, *node_gamma),
                )
            }
            OperatorSpec::Custom { .. } => {
                return Err(Error::Unsupported {
                    what: "OperatorSpec::Custom through Operator::new (use Operator::from_parts)",
                })
            }
        };
        Self::assemble(spec, Arc::new(basis), Arc::new(functional))
    }

    /// A user operator L_n(f; x) = Σ_k φ_k(x) F_k from any [`BasisDef`] and [`FunctionalDef`]
    /// (issue 18; SPEC §2 basis × functional). `name` and `n` label it
    /// ([`OperatorSpec::Custom`]). The fast path uses the basis' [`BasisDef::coefficient_form`];
    /// without one the basis is projected onto Bernstein polynomials of degree len − 1 (len, len + 1)
    /// ([`crate::projection::project_lowest`], refused when not exact). Positivity is decided by
    /// [`crate::checks::positivity`] (certified from the coefficients, else sampled).
    /// Errors: different lengths of basis and functional ([`Error::PartsMismatch`]), a
    /// coefficient form of the wrong shape, a failed projection.
    pub fn from_parts(
        name: &'static str,
        n: usize,
        basis: impl BasisDef + 'static,
        functional: impl FunctionalDef + 'static,
    ) -> Result<Self> {
        Self::assemble(
            OperatorSpec::Custom { name, n },
            Arc::new(basis),
            Arc::new(functional),
        )
    }

    fn assemble(
        spec: OperatorSpec,
        basis: Arc<dyn BasisDef>,
        functional: Arc<dyn FunctionalDef>,
    ) -> Result<Self> {
        if basis.len() != functional.len() || basis.is_empty() {
            return Err(Error::PartsMismatch {
                basis: basis.len(),
                functional: functional.len(),
            });
        }
        let (transform, family, projection) = match basis.coefficient_form() {
            Some(form) => {
                if form.transform.cols != basis.len() || form.transform.rows() == 0 {
                    return Err(Error::WrongCount {
                        name: "coefficient form columns",
                        expected: basis.len(),
                        got: form.transform.cols,
                    });
                }
                (CoeffMap::Banded(form.transform), form.poly, None)
            }
            None => {
                let (map, report) = crate::projection::project_lowest(
                    basis.as_ref(),
                    crate::projection::DEFAULT_TOLERANCE,
                )?;
                (map, PolyBasis::Bernstein, Some(report))
            }
        };
        let positivity = crate::checks::decide(
            basis.as_ref(),
            &transform,
            family,
            projection.as_ref(),
            true,
        );
        Ok(Self {
            spec,
            basis,
            functional,
            transform,
            family,
            positivity,
            projection,
        })
    }

    /// The specification it was built from ([`OperatorSpec::Custom`] for a user operator).
    pub fn spec(&self) -> &OperatorSpec {
        &self.spec
    }
    /// The basis.
    pub fn basis(&self) -> &dyn BasisDef {
        self.basis.as_ref()
    }
    /// The functional as an open [`FunctionalDef`].
    pub fn functional_def(&self) -> &dyn FunctionalDef {
        self.functional.as_ref()
    }
    /// The functional as nodes or cells (every built-in operator). For a user functional that
    /// is not a node/cell list (e.g. [`crate::open::MeasureFunctional`]) this is an empty
    /// node list: use [`Operator::functional_def`].
    pub fn functional(&self) -> &Functional {
        self.functional.as_functional().unwrap_or(&NO_NODES)
    }
    /// The banded coefficient transform G = T F (`None` for a dense projected map).
    pub fn transform(&self) -> Option<&Banded> {
        match &self.transform {
            CoeffMap::Banded(b) => Some(b),
            CoeffMap::Dense { .. } => None,
        }
    }
    /// The coefficient map G = T F.
    pub fn coeff_map(&self) -> &CoeffMap {
        &self.transform
    }
    /// The polynomial basis of the coefficient form.
    pub fn poly_basis(&self) -> PolyBasis {
        self.family
    }
    /// The least-squares projection report, for a user basis without a coefficient form.
    pub fn projection(&self) -> Option<&ProjectionReport> {
        self.projection.as_ref()
    }
    /// Number of functionals (= number of basis functions).
    pub fn len(&self) -> usize {
        self.functional.len()
    }
    /// Always false.
    pub fn is_empty(&self) -> bool {
        false
    }
    /// Polynomial degree of the coefficient form (n, n+1 for λ-BK, m+p for Stancu).
    pub fn degree(&self) -> usize {
        self.transform.rows() - 1
    }
    /// Whether the basis is ≥ 0 on [0,1]: built-ins from their shape ranges, user bases
    /// certified from their Bernstein coefficients or, failing that, sampled
    /// ([`Operator::positivity`]).
    pub fn is_positive(&self) -> bool {
        self.positivity.is_positive()
    }
    /// How positivity was decided (issue 18 item 2).
    pub fn positivity(&self) -> &Positivity {
        &self.positivity
    }

    /// F_k of `f` (SPEC §2.1), k = 0..len−1. Error [`Error::OutsideDomain`] if `f` declares a
    /// domain ([`Target::domain`]) and some F_k reads f outside it.
    pub fn functional_values<T: Target + ?Sized>(&self, f: &T) -> Result<Vec<f64>> {
        if let Some((dlo, dhi)) = f.domain() {
            for k in 0..self.len() {
                let (lo, hi) = self.functional.support(k);
                if !(lo >= dlo && hi <= dhi) {
                    return Err(Error::OutsideDomain {
                        k,
                        lo,
                        hi,
                        domain_lo: dlo,
                        domain_hi: dhi,
                    });
                }
            }
        }
        let mut v = vec![0.0; self.len()];
        self.functional.apply(&DynTarget(f), &mut v)?;
        Ok(v)
    }

    /// Reduces the operator applied to `f` to its coefficient form (SPEC §2.2 item 6).
    pub fn prepare<T: Target + ?Sized>(&self, f: &T) -> Result<Prepared> {
        let v = self.functional_values(f)?;
        self.prepare_values(&v)
    }

    /// [`Operator::prepare`] for a closure.
    pub fn prepare_fn(&self, f: impl Fn(f64) -> f64) -> Result<Prepared> {
        self.prepare(&Func(f))
    }

    /// [`Operator::prepare`] for samples (exact cell means of the piecewise-linear interpolant).
    pub fn prepare_samples(&self, s: &Samples) -> Result<Prepared> {
        self.prepare(s)
    }

    /// Coefficient form from given functional values F_k (length [`Operator::len`]). The map is
    /// linear; the optimisation of shape parameters can compute F once and vary the shapes.
    pub fn prepare_values(&self, values: &[f64]) -> Result<Prepared> {
        if let Some((k, &v)) = values.iter().enumerate().find(|(_, v)| !v.is_finite()) {
            return Err(Error::NonFiniteFunction {
                t: k as f64,
                value: v,
            });
        }
        let mut g = vec![0.0; self.transform.rows()];
        self.transform.apply(values, &mut g)?;
        let poly = match self.family {
            PolyBasis::Bernstein => Poly::Bernstein(BernsteinEval::new(g)),
            PolyBasis::Q(qq) => Poly::Q(qq, g),
            PolyBasis::Polya(a) => Poly::Polya(a, g),
        };
        Ok(Prepared { poly })
    }

    /// The direct basis sum Σ_k φ_k(x) F_k with literal basis values (the oracle of the fast
    /// path; allocating, moderate n).
    pub fn eval_direct(&self, values: &[f64], x: f64) -> Result<f64> {
        check_x(x)?;
        if values.len() != self.len() {
            return Err(Error::BufferLength {
                name: "functional values",
                expected: self.len(),
                got: values.len(),
            });
        }
        Ok(values
            .iter()
            .enumerate()
            .map(|(k, v)| v * self.basis.value_direct(k, x))
            .sum())
    }

    /// A reusable evaluator of the basis values φ_k(x) (allocation-free after construction).
    pub fn basis_evaluator(&self) -> BasisEvaluator {
        BasisEvaluator {
            family: self.family,
            transform: self.transform.clone(),
            raw: vec![0.0; self.transform.rows()],
        }
    }
}

/// The terms k ∈ [lo, hi] of the Bernstein sum Σ_k G_k b_{n,k}(x) that the fast path keeps
/// for n > 160: a window around n·min(x, 1−x) (indices mirrored, k ↦ n − k, when x > ½) whose
/// complement carries binomial mass ≤ 2 exp(−L) = 2^−55 by Bernstein's inequality
/// P(|K − nx| ≥ t) ≤ 2 exp(−t²/(2(n x(1−x) + t/3))), with t solving the exponent = L = 56 ln 2,
/// then widened to whole blocks of 8 indices (lo down to a multiple of 8, hi to the end of its
/// block, at most n), which only adds terms. Returns (lo, hi) in mirrored indices for x > ½.
/// (For n ≥ 150 000 the streamed kernel sums whole groups of 32 indices containing this
/// window: up to 31 more terms on each side, again only adding terms.)
pub fn significant_window(n: usize, x: f64) -> (usize, usize) {
    crate::eval::window(n, x.min(1.0 - x))
}

#[derive(Debug, Clone, PartialEq)]
enum Poly {
    Bernstein(BernsteinEval),
    Q(f64, Vec<f64>),
    Polya(f64, Vec<f64>),
}

/// An operator applied to one f, in coefficient form: L_n(f; x) = Σ_j G_j β_j(x) with β the
/// Bernstein (q-Bernstein, Pólya) basis of [`Operator::degree`] (SPEC §2.2 item 6). Bernstein
/// family: interleaved Horner chains for n ≤ 160 and, for larger n, the normalised pmf sum over
/// the Bernstein-inequality window of [`significant_window`] (≈ 17.6 √(n x(1−x)) terms, dropped
/// mass ≤ 2^−55, so the truncation error is ≤ 2^−54 max|G|); see the `eval` module docs.
#[derive(Debug, Clone, PartialEq)]
pub struct Prepared {
    poly: Poly,
}

impl Prepared {
    /// L_n(f; x) for x ∈ [0, 1]; `Error::OutOfRange { name: "x" }` otherwise (NaN included).
    #[inline]
    pub fn eval(&self, x: f64) -> Result<f64> {
        check_x(x)?;
        Ok(self.eval_unchecked(x))
    }

    /// L_n(f; x) without the range check (x must be in [0, 1]).
    #[inline]
    pub fn eval_unchecked(&self, x: f64) -> f64 {
        match &self.poly {
            Poly::Bernstein(p) => p.eval(x),
            Poly::Q(qq, g) => q::eval(g, *qq, x),
            Poly::Polya(a, g) => polya::eval(g, *a, x),
        }
    }

    /// Evaluates at every x of `xs` into `out` (same length), allocation-free.
    pub fn eval_into(&self, xs: &[f64], out: &mut [f64]) -> Result<()> {
        if xs.len() != out.len() {
            return Err(Error::BufferLength {
                name: "out",
                expected: xs.len(),
                got: out.len(),
            });
        }
        for (o, &x) in out.iter_mut().zip(xs) {
            *o = self.eval(x)?;
        }
        Ok(())
    }

    /// The coefficients G_j.
    pub fn coefficients(&self) -> &[f64] {
        match &self.poly {
            Poly::Bernstein(p) => p.coefficients(),
            Poly::Q(_, g) | Poly::Polya(_, g) => g,
        }
    }

    /// The coefficient form evaluated as a direct sum with literal basis values (oracle).
    pub fn eval_direct(&self, x: f64) -> f64 {
        match &self.poly {
            Poly::Bernstein(p) => {
                let g = p.coefficients();
                let n = g.len() - 1;
                g.iter()
                    .enumerate()
                    .map(|(k, v)| v * bernstein::value_direct(n, k, x))
                    .sum()
            }
            Poly::Q(qq, g) => {
                let n = g.len() - 1;
                g.iter()
                    .enumerate()
                    .map(|(k, v)| v * q::value_direct(n, *qq, k, x))
                    .sum()
            }
            Poly::Polya(a, g) => {
                let d = g.len() - 1;
                g.iter()
                    .enumerate()
                    .map(|(k, v)| v * polya::value_direct(d, *a, k, x))
                    .sum()
            }
        }
    }
}

/// Basis values φ_k(x) of an operator into a caller buffer, allocation-free (for the
/// function-approximation law D̂ = Ŵᵀ Z(τ), SPEC §4 (b)). Computed as φ = Tᵀ β(x) from the
/// Bernstein (q-, Pólya) values β(x) of the coefficient degree, stable for any n.
#[derive(Debug, Clone)]
pub struct BasisEvaluator {
    family: PolyBasis,
    transform: CoeffMap,
    raw: Vec<f64>,
}

impl BasisEvaluator {
    /// Number of basis functions (length of `out`).
    pub fn len(&self) -> usize {
        self.transform.cols()
    }
    /// Always false.
    pub fn is_empty(&self) -> bool {
        false
    }

    /// φ_k(x), k = 0..len−1, into `out`.
    pub fn values_into(&mut self, x: f64, out: &mut [f64]) -> Result<()> {
        check_x(x)?;
        if out.len() != self.len() {
            return Err(Error::BufferLength {
                name: "basis values",
                expected: self.len(),
                got: out.len(),
            });
        }
        let d = self.raw.len() - 1;
        self.family.values_into(d, x, &mut self.raw);
        self.transform.apply_transpose(&self.raw, out);
        Ok(())
    }
}

/// Linear weights of an operator on M uniform samples f_i = f(i/(M−1)) of [0, 1]:
/// L(f_pl; x) = Σ_i w_i(x) f_i, f_pl the piecewise-linear interpolant (SPEC §2.1 samples,
/// SPEC §4 (a) FIR smoother). Cell means of f_pl are linear in the samples, the operator is
/// linear in the cell means; for a positive operator w ≥ 0 and Σ w = 1.
#[derive(Debug, Clone)]
pub struct SampleWeights {
    basis: BasisEvaluator,
    phi: Vec<f64>,
    /// Per functional k: (sample index, weight) of F_k as a combination of samples.
    rows: Vec<Vec<(usize, f64)>>,
    m: usize,
}

impl SampleWeights {
    /// Precomputes the sparse sample → functional map for `m ≥ 2` uniform samples. Error if a
    /// node or cell leaves [0, 1] (Stancu nodes may) or m < 2.
    pub fn new(op: &Operator, m: usize) -> Result<Self> {
        let grid = Samples::uniform(vec![0.0; m])?;
        let mut rows = Vec::with_capacity(op.len());
        for k in 0..op.len() {
            let mut r = Vec::new();
            op.functional_def()
                .sample_weights(k, &grid, &mut |i, w| r.push((i, w)))?;
            rows.push(r);
        }
        Ok(Self {
            basis: op.basis_evaluator(),
            phi: vec![0.0; op.len()],
            rows,
            m,
        })
    }

    /// Number of samples M.
    pub fn samples(&self) -> usize {
        self.m
    }

    /// w_i(x), i = 0..M−1, into `out` (length M), allocation-free.
    pub fn weights_into(&mut self, x: f64, out: &mut [f64]) -> Result<()> {
        if out.len() != self.m {
            return Err(Error::BufferLength {
                name: "weights",
                expected: self.m,
                got: out.len(),
            });
        }
        self.basis.values_into(x, &mut self.phi)?;
        out.fill(0.0);
        for (row, p) in self.rows.iter().zip(&self.phi) {
            for &(i, w) in row {
                out[i] += p * w;
            }
        }
        Ok(())
    }
}
