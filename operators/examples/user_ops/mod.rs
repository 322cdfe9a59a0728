//! User-side operator definitions (issue 18 item 3): each is a few lines on top of the open
//! design of `bks_operators::open` — a basis, a functional, `Operator::from_parts` — and gets
//! every check of `bks_operators::checks` with no code of its own. Shared by the example
//! `durrmeyer`, the test `tests/examples.rs` and the `bks` CLI (`--operator durrmeyer`,
//! `genuine-durrmeyer`).

#![allow(dead_code)]

use bks_operators::basis::bernstein;
use bks_operators::{Basis, MeasureFunctional, Operator, Result};

/// The Bernstein–Durrmeyer operator (Durrmeyer 1967; Derriennic, J. Approx. Theory 31 (1981)
/// 325–343): M_n f(x) = (n+1) Σ_{k=0}^{n} b_{n,k}(x) ∫_0^1 b_{n,k}(t) f(t) dt, n ≥ 1.
/// Moments (derived in `tests/examples.rs` from ∫ b_{n,k} t^r = C(n,k) B(k+r+1, n−k+1)):
/// M_n e_1 = (nx+1)/(n+2), M_n e_2 = (n(n−1)x² + 4nx + 2)/((n+2)(n+3)).
pub fn durrmeyer(n: usize) -> Result<Operator> {
    let w = MeasureFunctional::new(n + 1, (0.0, 1.0), n, move |t, out| {
        bernstein::values_into(n, t, out);
        out.iter_mut().for_each(|v| *v *= (n + 1) as f64);
    })?;
    Operator::from_parts("durrmeyer", n, Basis::Bernstein { n }, w)
}

/// The genuine Bernstein–Durrmeyer operator (Chen 1987; Goodman & Sharma 1991):
/// U_n f(x) = f(0)(1−x)^n + f(1)x^n + (n−1) Σ_{k=1}^{n−1} b_{n,k}(x) ∫_0^1 b_{n−2,k−1}(t) f(t) dt,
/// n ≥ 1. It reproduces linear functions: U_n e_1 = x; U_n e_2 = x² + 2x(1−x)/(n+1).
pub fn genuine_durrmeyer(n: usize) -> Result<Operator> {
    let d = n.saturating_sub(2);
    let w = MeasureFunctional::new(n + 1, (0.0, 1.0), d, move |t, out| {
        out.fill(0.0);
        if n >= 2 {
            let mut b = vec![0.0; n - 1];
            bernstein::values_into(n - 2, t, &mut b);
            for (o, v) in out[1..n].iter_mut().zip(&b) {
                *o = (n - 1) as f64 * v;
            }
        }
    })?
    .with_atom(0, 0.0, 1.0)?
    .with_atom(n, 1.0, 1.0)?;
    Operator::from_parts("genuine-durrmeyer", n, Basis::Bernstein { n }, w)
}

/// The α-Bernstein–Durrmeyer operator (Kajla & Acar, "Blending type approximation by
/// generalized Bernstein–Durrmeyer type operators", Miskolc Math. Notes 19 (2018) 319–336):
/// the α-Bernstein basis of Chen, Tan, Liu & Xie (2017) with the Durrmeyer functional,
/// D_{n,α} f(x) = (n+1) Σ_k p^{(α)}_{n,k}(x) ∫_0^1 b_{n,k}(t) f(t) dt, n ≥ 2, α ∈ [0, 1].
/// Not in SPEC §2 (whose α-BK has Kantorovich cells). Affine in α. Moments (derived in
/// `tests/examples.rs`): D e_1 = (nx+1)/(n+2), D e_2 = M_n e_2 + 2(1−α)x(1−x)/((n+2)(n+3)).
pub fn alpha_durrmeyer(n: usize, alpha: f64) -> Result<Operator> {
    bks_operators::basis::alpha::validate(n, alpha, true)?;
    let w = MeasureFunctional::new(n + 1, (0.0, 1.0), n, move |t, out| {
        bernstein::values_into(n, t, out);
        out.iter_mut().for_each(|v| *v *= (n + 1) as f64);
    })?;
    // The α-basis is a built-in basis type; any finite α is accepted here, and positivity is
    // decided by the checks (certified for α ∈ [0, 1], negative outside).
    Operator::from_parts("alpha-durrmeyer", n, AlphaBasis { n, alpha }, w)
}

/// The α-Bernstein basis as a user basis (values from the literal definition, coefficient form
/// from the crate's banded α-transform), so that its positivity is decided by the generic
/// certificate rather than the built-in range.
#[derive(Debug, Clone, Copy)]
pub struct AlphaBasis {
    /// n ≥ 2.
    pub n: usize,
    /// α.
    pub alpha: f64,
}

impl bks_operators::BasisDef for AlphaBasis {
    fn len(&self) -> usize {
        self.n + 1
    }
    fn values_into(&self, x: f64, out: &mut [f64]) {
        for (k, o) in out.iter_mut().enumerate() {
            *o = bks_operators::basis::alpha::value_direct(self.n, self.alpha, k, x);
        }
    }
    fn coefficient_form(&self) -> Option<bks_operators::open::CoefficientForm> {
        Some(bks_operators::open::CoefficientForm {
            transform: bks_operators::basis::alpha::transform(self.n, self.alpha),
            poly: bks_operators::open::PolyBasis::Bernstein,
        })
    }
}

/// The example's report: every generic check on the three user operators (used by the
/// example binary and run by `tests/examples.rs`).
pub fn run() -> Result<String> {
    use bks_operators::checks;
    use std::fmt::Write as _;
    let mut s = String::new();
    let grid: Vec<f64> = (0..=100).map(|i| i as f64 / 100.0).collect();
    let ns = [8, 16, 32, 64];
    type Make = fn(usize) -> Result<Operator>;
    let fams: [(&str, Make); 3] = [
        ("durrmeyer", durrmeyer),
        ("genuine-durrmeyer", genuine_durrmeyer),
        ("alpha-durrmeyer(0.5)", |n| alpha_durrmeyer(n, 0.5)),
    ];
    for (name, make) in fams {
        let op = make(10)?;
        let m = checks::moment_report(&op, 0.3)?;
        let _ = writeln!(
            s,
            "{name}: positivity {:?}; e0..e4 at x = 0.3: {:?}; mu1 = {:.3e}, mu2 = {:.3e}",
            checks::positivity(&op),
            m.applied,
            m.central1,
            m.central2
        );
        let k = checks::korovkin(make, &ns, &grid)?;
        let _ = writeln!(
            s,
            "  Korovkin rates (e0, e1, e2): {:?}, passes: {}",
            k.rates, k.passes
        );
        let sin = |x: f64| (10.0 * x).sin();
        let abs = |x: f64| (x - 0.5).abs();
        for row in checks::error_table(make, &[("sin(10x)", &sin), ("|x-0.5|", &abs)], &ns, &grid)?
        {
            let _ = writeln!(
                s,
                "  {}: errors {:?}, rate {:.3}, {:?}",
                row.function, row.study.errors, row.study.rate, row.study.verdict
            );
        }
    }
    Ok(s)
}
