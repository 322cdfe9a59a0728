//! # bks-operators
//!
//! Bernstein-family positive linear operators (SPEC §2) as a **basis × functional** product:
//! L_n(f; x) = Σ_k φ_{n,k}(x) F_k.
//!
//! * Bases ([`basis`]): Bernstein, α-Bernstein, λ-Bernstein, the extended BKS basis with n−1
//!   shape parameters, Phillips' q-Bernstein, Pólya(–Schurer).
//! * Functionals ([`functional`]): point nodes, Kantorovich–Stancu cells, q-cells; the function
//!   is a [`Target`]: a closure ([`Func`]), user [`Samples`] or a [`Monomial`].
//! * Operators ([`Operator`] from an [`OperatorSpec`]): BK, KS, q-BK, α-BK, λ-BK, BKS,
//!   Stancu–Pólya–Schurer (34) and classical Bernstein, validated at construction.
//! * Evaluation: [`Operator::prepare`] reduces L_n f once to Bernstein coefficients
//!   ([`Prepared`]), evaluated in O(n) (Horner in x/(1−x)) or, for large n, over the
//!   O(√n) significant terms around the mode — finite for n up to 10⁶ and beyond.
//! * Moments and convergence ([`moments`], [`convergence`]): SPEC §2.3.
//!
//! ## Example
//! ```
//! use bks_operators::{Operator, OperatorSpec};
//! let op = Operator::new(OperatorSpec::bks_paper())?; // n = 6, λ = (−2, 4, 5.5, 4, −2)
//! let p = op.prepare_fn(f64::exp)?;
//! assert!((p.eval(0.5)? - 1.68758552767209).abs() < 1e-12);
//! // Out-of-box shapes are an error unless explicitly allowed:
//! let bad = OperatorSpec::Bks { n: 6, lambdas: vec![-2.0, 4.0, 11.0, 4.0, -2.0], stancu_a: 0.0, stancu_b: 0.0 };
//! assert!(Operator::new(bad.clone()).is_err());
//! let op2 = Operator::with_policy(bad, bks_operators::ShapePolicy::AllowNonpositive)?;
//! assert!(!op2.is_positive());
//! # Ok::<(), bks_operators::Error>(())
//! ```
//!
//! ## Define your own operator (issue 18)
//! A basis ([`BasisDef`]) and a functional ([`FunctionalDef`]) make an [`Operator`] with
//! [`Operator::from_parts`]; every check of [`checks`] then works unchanged. Here the
//! Bernstein–Durrmeyer operator M_n f = (n+1) Σ_k b_{n,k}(x) ∫_0^1 b_{n,k} f, with a basis
//! written from scratch (no coefficient form: it is projected onto Bernstein polynomials
//! with faer, and positivity is certified from the projected coefficients):
//! ```
//! use bks_operators::basis::bernstein;
//! use bks_operators::checks::{self, Positivity};
//! use bks_operators::{moments, BasisDef, MeasureFunctional, Operator, Result};
//!
//! #[derive(Debug)]
//! struct MyBernstein(usize); // φ_k(x) = C(n,k) x^k (1−x)^(n−k)
//! impl BasisDef for MyBernstein {
//!     fn len(&self) -> usize { self.0 + 1 }
//!     fn values_into(&self, x: f64, out: &mut [f64]) {
//!         for (k, o) in out.iter_mut().enumerate() {
//!             *o = bernstein::value_direct(self.0, k, x);
//!         }
//!     }
//! }
//!
//! fn durrmeyer(n: usize) -> Result<Operator> {
//!     let weights = MeasureFunctional::new(n + 1, (0.0, 1.0), n, move |t, w| {
//!         bernstein::values_into(n, t, w); // w_k(t) = (n+1) b_{n,k}(t)
//!         w.iter_mut().for_each(|v| *v *= (n + 1) as f64);
//!     })?;
//!     Operator::from_parts("my-durrmeyer", n, MyBernstein(n), weights)
//! }
//!
//! let op = durrmeyer(8)?;
//! assert!(matches!(op.positivity(), Positivity::Certified { .. }));
//! let e1 = moments::applied(&op, 1, 0.25)?; // M_n e_1 = (nx + 1)/(n + 2)
//! assert!((e1 - 3.0 / 10.0).abs() < 1e-12);
//! let grid: Vec<f64> = (0..=20).map(|i| i as f64 / 20.0).collect();
//! let k = checks::korovkin(durrmeyer, &[4, 8, 16, 32], &grid)?;
//! assert!(k.passes && k.rates[1].unwrap() > 0.8); // e_1: O(1/n)
//! # Ok::<(), bks_operators::Error>(())
//! ```
//!
//! ## For the controller (SPEC §4)
//! * [`SampleWeights`]: the linear weights w(x) on M uniform window samples with
//!   L(f_pl; x) = Σ w_i f_i (FIR smoother), allocation-free `weights_into`.
//! * [`BasisEvaluator`]: basis values φ_k(x) into a caller buffer (D̂ = Ŵᵀ Z(τ)).

pub mod basis;
pub mod checks;
pub mod convergence;
pub mod error;
mod eval;
pub mod functional;
pub mod moments;
pub mod open;
pub mod operator;
pub mod optimize;
pub mod projection;
pub mod quadrature;
pub mod samples;
pub mod table1;

pub use basis::Basis;
pub use error::{Error, Interval, Result};
pub use functional::{Func, Functional, Monomial, Target};
pub use open::{BasisDef, FunctionalDef, MeasureFunctional, OnInterval};
pub use operator::{
    BasisEvaluator, CoeffMap, Operator, OperatorSpec, Prepared, SampleWeights, ShapePolicy,
};
pub use samples::Samples;
