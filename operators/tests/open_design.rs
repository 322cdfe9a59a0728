//! The open design of issue 18: user operators from `BasisDef` × `FunctionalDef` agree with
//! literal definitions, built-ins take the same path, non-positive bases are reported with
//! the offending x and k, and functionals reading a target outside its domain are typed errors.

use bks_operators::basis::{alpha, bernstein, lambda};
use bks_operators::checks::{self, Positivity};
use bks_operators::open::FnBasis;
use bks_operators::{
    quadrature, Basis, Error, Func, Functional, MeasureFunctional, OnInterval, Operator,
    OperatorSpec,
};
use proptest::prelude::*;

/// Literal Durrmeyer: Σ_k b_{n,k}(x) (n+1) ∫_0^1 b_{n,k}(t) f(t) dt, the integral by the crate's
/// adaptive Gauss–Legendre cell mean (independent of MeasureFunctional's fixed rule).
fn durrmeyer_literal(n: usize, f: impl Fn(f64) -> f64, x: f64) -> f64 {
    (0..=n)
        .map(|k| {
            let fk =
                quadrature::cell_mean(|t| Ok(bernstein::value_direct(n, k, t) * f(t)), 0.0, 1.0)
                    .unwrap();
            bernstein::value_direct(n, k, x) * (n + 1) as f64 * fk
        })
        .sum()
}

fn durrmeyer_open(n: usize) -> Operator {
    let w = MeasureFunctional::new(n + 1, (0.0, 1.0), n, move |t, out| {
        bernstein::values_into(n, t, out);
        out.iter_mut().for_each(|v| *v *= (n + 1) as f64);
    })
    .unwrap();
    Operator::from_parts("durrmeyer", n, Basis::Bernstein { n }, w).unwrap()
}

/// The α-Bernstein basis written from its literal definition, without a coefficient form
/// (so the operator is built by the faer least-squares projection).
fn alpha_literal_basis(n: usize, a: f64) -> FnBasis {
    FnBasis::new(n + 1, move |x, out| {
        for (k, o) in out.iter_mut().enumerate() {
            *o = alpha::value_direct(n, a, k, x);
        }
    })
    .unwrap()
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 64, ..ProptestConfig::default() })]

    /// Durrmeyer through the open design = the literal double sum, for random n, x and a
    /// random smooth f = sin(c t + d). Tolerance: both integrals are accurate to ≈ 1e-15
    /// relative, the sums have n + 1 ≤ 31 terms of size ≤ 1: 1e-12.
    #[test]
    fn durrmeyer_open_equals_literal(n in 1usize..30, x in 0.0f64..=1.0, c in -8.0f64..8.0, d in -3.0f64..3.0) {
        let f = move |t: f64| (c * t + d).sin();
        let op = durrmeyer_open(n);
        let got = op.prepare_fn(f).unwrap().eval(x).unwrap();
        let want = durrmeyer_literal(n, f, x);
        prop_assert!((got - want).abs() <= 1e-12, "n={n} x={x}: {got} vs {want}");
    }

    /// α-BK from a literal user basis (projected with faer) = the built-in α-BK, for random
    /// n, α and Stancu shifts. Tolerance: the projection is accepted at residual ≤ 1e-10·max|φ|
    /// per basis function; Σ_k |F_k| ≤ (n+1) max|f| with |f| ≤ 1: 1e-10·(n+1).
    #[test]
    fn alpha_bk_open_equals_builtin(n in 2usize..16, a in 0.0f64..=1.0, sa in 0.0f64..2.0, sb in 0.0f64..2.0, x in 0.0f64..=1.0) {
        let (sa, sb) = (sa.min(sb), sa.max(sb));
        let spec = OperatorSpec::AlphaBk { n, shape_alpha: a, stancu_a: sa, stancu_b: sb };
        let builtin = Operator::new(spec).unwrap();
        let user = Operator::from_parts("alpha-literal", n, alpha_literal_basis(n, a),
            Functional::kantorovich_stancu(n, sa, sb)).unwrap();
        let rep = user.projection().copied().unwrap();
        prop_assert!(rep.residual <= rep.tolerance && rep.condition.is_finite());
        let f = |t: f64| (5.0 * t).cos();
        let u = user.prepare_fn(f).unwrap().eval(x).unwrap();
        let b = builtin.prepare_fn(f).unwrap().eval(x).unwrap();
        prop_assert!((u - b).abs() <= 1e-10 * (n + 1) as f64, "{u} vs {b}");
        // positivity of the literal basis: certified (α ∈ [0,1]) up to the projection slack
        prop_assert!(user.is_positive(), "{:?}", user.positivity());
    }
}

/// Built-ins and `from_parts` with the same parts are the same operator, bit for bit.
#[test]
fn builtin_is_from_parts() {
    let n = 9;
    let spec = OperatorSpec::LambdaBk {
        n,
        shape_lambda: -0.4,
        stancu_a: 0.2,
        stancu_b: 0.7,
    };
    let builtin = Operator::new(spec).unwrap();
    let parts = Operator::from_parts(
        "lambda-parts",
        n,
        Basis::Lambda { n, lambda: -0.4 },
        Functional::kantorovich_stancu(n, 0.2, 0.7),
    )
    .unwrap();
    let f = |t: f64| (3.0 * t).exp() - t;
    let (a, b) = (builtin.prepare_fn(f).unwrap(), parts.prepare_fn(f).unwrap());
    assert_eq!(a.coefficients(), b.coefficients());
    for i in 0..=50 {
        let x = i as f64 / 50.0;
        assert_eq!(a.eval(x).unwrap().to_bits(), b.eval(x).unwrap().to_bits());
    }
}

/// A user basis that is not positive (the literal λ-Bernstein basis at λ = 3, outside [−n, 1],
/// no coefficient form): reported as Negative with the offending x and k, and the value is
/// φ_k(x) itself.
#[test]
fn nonpositive_user_basis_is_reported_with_x_and_k() {
    let n = 6;
    let l = 3.0;
    let basis = FnBasis::new(n + 1, move |x, out| {
        for (k, o) in out.iter_mut().enumerate() {
            *o = lambda::value_direct(n, l, k, x);
        }
    })
    .unwrap();
    let op = Operator::from_parts(
        "lambda-3",
        n,
        basis,
        Functional::kantorovich_stancu(n, 0.0, 0.0),
    )
    .unwrap();
    assert!(op.projection().is_some(), "built by projection");
    assert!(!op.is_positive());
    match *op.positivity() {
        Positivity::Negative { value, x, k } => {
            assert!(value < -1e-3, "clearly negative: {value}");
            assert_eq!(value, lambda::value_direct(n, l, k, x));
        }
        ref p => panic!("expected Negative, got {p:?}"),
    }
    // The Shisha–Mond bound refuses it.
    assert!(matches!(
        bks_operators::convergence::shisha_mond_bound(&op, |t| t, 1.0, 0.5),
        Err(Error::NotPositive { .. })
    ));
    // The same basis at λ = 0.5 (inside the range): positive, certified from the projected
    // coefficients.
    let basis = FnBasis::new(n + 1, move |x, out| {
        for (k, o) in out.iter_mut().enumerate() {
            *o = lambda::value_direct(n, 0.5, k, x);
        }
    })
    .unwrap();
    let op = Operator::from_parts(
        "lambda-half",
        n,
        basis,
        Functional::kantorovich_stancu(n, 0.0, 0.0),
    )
    .unwrap();
    assert!(
        matches!(op.positivity(), Positivity::Certified { .. }),
        "{:?}",
        op.positivity()
    );
    assert_eq!(checks::positivity(&op), *op.positivity());
}

/// A functional with a cell outside [0, 1] applied to a target defined only on [0, 1] is a
/// typed error naming the functional, before f is evaluated there.
#[test]
fn cell_outside_the_target_domain_is_a_typed_error() {
    let cells = Functional::Cells(vec![(0.0, 0.4), (0.4, 0.8), (0.8, 1.2)]);
    let op = Operator::from_parts("overhang", 2, Basis::Bernstein { n: 2 }, cells).unwrap();
    let f = OnInterval::unit(|t: f64| (t * (1.0 - t)).sqrt());
    match op.prepare(&f) {
        Err(Error::OutsideDomain {
            k,
            lo,
            hi,
            domain_lo,
            domain_hi,
        }) => {
            assert_eq!((k, lo, hi, domain_lo, domain_hi), (2, 0.8, 1.2, 0.0, 1.0));
        }
        other => panic!("expected OutsideDomain, got {other:?}"),
    }
    // The same closure without a declared domain is evaluated (here NaN → NonFinite).
    assert!(matches!(
        op.prepare_fn(|t: f64| (t * (1.0 - t)).sqrt()),
        Err(Error::NonFiniteFunction { .. })
    ));
    // Built-in Stancu nodes past 1 with a domain-restricted target: typed error too.
    let st = Operator::new(OperatorSpec::Stancu {
        n: 4,
        schurer_p: 2,
        polya: 0.0,
        node_beta: 0.0,
        node_gamma: 0.0,
    })
    .unwrap();
    assert!(matches!(
        st.prepare(&f),
        Err(Error::OutsideDomain { k: 5, .. })
    ));
    // Inside the domain it works.
    let ok = Operator::new(OperatorSpec::Bk { n: 4 }).unwrap();
    assert!(ok.prepare(&f).is_ok());
    // A measure functional reaching past 1.
    let w = MeasureFunctional::new(2, (0.0, 1.5), 1, |t, out| {
        out[0] = 1.0 - t / 1.5;
        out[1] = t / 1.5;
    })
    .unwrap();
    let op = Operator::from_parts("wide", 1, Basis::Bernstein { n: 1 }, w).unwrap();
    assert!(matches!(
        op.prepare(&f),
        Err(Error::OutsideDomain { k: 0, .. })
    ));
}

/// A basis that is not a polynomial (no coefficient form) is refused with the residual and
/// the condition number; so is a basis and functional of different lengths.
#[test]
fn projection_refuses_non_polynomial_bases() {
    let basis = FnBasis::new(3, |x, out| {
        out[0] = (-x).exp();
        out[1] = 1.0 / (1.0 + x);
        out[2] = x.sqrt();
    })
    .unwrap();
    match Operator::from_parts(
        "not-poly",
        2,
        basis,
        Functional::kantorovich_stancu(2, 0.0, 0.0),
    ) {
        Err(Error::ProjectionNotExact {
            degree,
            residual,
            tolerance,
            condition,
        }) => {
            assert_eq!(degree, 4, "the last degree tried: len + 1");
            assert!(residual > tolerance && condition.is_finite() && condition >= 1.0);
        }
        other => panic!("expected ProjectionNotExact, got {other:?}"),
    }
    let r = Operator::from_parts(
        "mismatch",
        3,
        Basis::Bernstein { n: 3 },
        Functional::kantorovich_stancu(2, 0.0, 0.0),
    );
    assert!(matches!(
        r,
        Err(Error::PartsMismatch {
            basis: 4,
            functional: 3
        })
    ));
    assert!(matches!(
        Operator::new(OperatorSpec::Custom { name: "x", n: 3 }),
        Err(Error::Unsupported { .. })
    ));
    // Func is still used for plain closures.
    let _ = Func(|t: f64| t);
}
