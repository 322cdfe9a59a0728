//! Every check for any operator, built-in or user-defined (issue 18 item 2), through the open
//! design of [`crate::open`]: nothing here knows which operator it is looking at.
//!
//! * [`positivity`]: certified from the Bernstein coefficients where the basis has a
//!   coefficient form (all T_{j,k} ≥ 0 in a nonnegative polynomial basis ⇒ φ_k ≥ 0), else
//!   sampled on a fine grid with the minimum reported with its x and k.
//! * [`moment_report`]: K(e_k; x), k = 0..=4, applied with exact quadrature, and the central
//!   moments μ_1, μ_2 (SPEC §2.3).
//! * [`korovkin`]: sup_x |L_n e_k − e_k| for k = 0, 1, 2 along a sequence of n, with the
//!   fitted rate (Korovkin's theorem: these three → 0 iff L_n f → f for every continuous f,
//!   for positive L_n).
//! * [`error_table`]: sup-norm errors of several functions × several n, like Table 1, each
//!   row with its fitted rate ([`crate::convergence::study`]).
//! * [`crate::optimize::optimize_affine`]: optimal shapes by the clarabel LP/QP for any
//!   operator family affine in its shapes.

use crate::basis::bernstein;
use crate::convergence::{self, fitted_rate, Study};
use crate::error::{check_x, Error, Result};
use crate::functional::Monomial;
use crate::open::{BasisDef, PolyBasis};
use crate::operator::{CoeffMap, Operator};

/// Grid of [`positivity`] sampling: uniform points i/(SAMPLE_POINTS − 1).
pub const SAMPLE_POINTS: usize = 2001;
/// A sampled basis value counts as negative below −NEGATIVE_TOL · max_k |φ_k(x)|: 64 ε, the
/// rounding of a value computed with a few dozen operations (a nonnegative basis evaluated in
/// floating point may return −(few ulps) at its zeros; a genuinely negative basis, e.g. the
/// α-basis at α = 2, is negative by O(1)).
pub const NEGATIVE_TOL: f64 = 64.0 * f64::EPSILON;

/// How positivity of the basis (φ_k ≥ 0 on [0, 1] for every k) was decided.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Positivity {
    /// From the parameters: the built-in shape ranges of SPEC §2.2 ([`BasisDef::known_positive`]).
    Known(bool),
    /// Proven: every coefficient of the coefficient form is ≥ 0 in a nonnegative polynomial
    /// basis. `slack` = 0 for an exact (banded) transform; for a least-squares projection the
    /// proof is φ_k ≥ −slack (projection residual plus coefficient noise, both ≤ the
    /// projection tolerance).
    Certified {
        /// Smallest coefficient (≥ 0; ≥ −projection tolerance for a projected map).
        min_coefficient: f64,
        /// See above.
        slack: f64,
    },
    /// No certificate (some coefficient < 0, or no coefficient form), but no negative value on
    /// the [`SAMPLE_POINTS`] grid: evidence, not proof. The minimum with its x and k.
    Sampled {
        /// min_{x, k} φ_k(x) on the grid (≥ −tolerance).
        min: f64,
        /// Where.
        x: f64,
        /// Which basis function.
        k: usize,
    },
    /// Not positive: φ_k(x) = value < 0.
    Negative {
        /// φ_k(x).
        value: f64,
        /// Offending x.
        x: f64,
        /// Offending k.
        k: usize,
    },
}

impl Positivity {
    /// Known(true), Certified or Sampled.
    pub fn is_positive(&self) -> bool {
        !matches!(self, Positivity::Known(false) | Positivity::Negative { .. })
    }
    /// `known`, `certified`, `sampled` or `negative`.
    pub fn name(&self) -> &'static str {
        match self {
            Positivity::Known(_) => "known",
            Positivity::Certified { .. } => "certified",
            Positivity::Sampled { .. } => "sampled",
            Positivity::Negative { .. } => "negative",
        }
    }
}

/// Whether the polynomial basis β is ≥ 0 on [0, 1] (Bernstein; q-Bernstein for q ∈ (0, 1];
/// Pólya for a ≥ 0).
fn nonnegative_poly(p: PolyBasis) -> bool {
    match p {
        PolyBasis::Bernstein => true,
        PolyBasis::Q(q) => q > 0.0 && q <= 1.0,
        PolyBasis::Polya(a) => a >= 0.0,
    }
}

/// The minimum of φ_k(x) over the [`SAMPLE_POINTS`] grid: (value, x, k, scale at x).
fn sampled_min(basis: &dyn BasisDef) -> (f64, f64, usize, f64) {
    let mut phi = vec![0.0; basis.len()];
    let mut best = (f64::INFINITY, 0.0, 0, 1.0);
    for i in 0..SAMPLE_POINTS {
        let x = i as f64 / (SAMPLE_POINTS - 1) as f64;
        basis.values_into(x, &mut phi);
        let scale = phi.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
        for (k, &v) in phi.iter().enumerate() {
            // NaN is reported as the minimum (not positive).
            if v < best.0 || v.is_nan() && !best.0.is_nan() {
                best = (v, x, k, scale);
            }
        }
    }
    best
}

/// Positivity of a basis with its coefficient map (see [`Positivity`]). For a projected map
/// (`projection` given) the least-squares coefficients carry rounding noise, so a coefficient
/// ≥ −tolerance is accepted and the certificate states φ_k ≥ −slack with
/// slack = residual + max(0, −min coefficient) (Σ_j β_j = 1). `use_known` takes
/// [`BasisDef::known_positive`] when the basis offers it.
pub(crate) fn decide(
    basis: &dyn BasisDef,
    map: &CoeffMap,
    poly: PolyBasis,
    projection: Option<&crate::projection::ProjectionReport>,
    use_known: bool,
) -> Positivity {
    if use_known {
        if let Some(b) = basis.known_positive() {
            return Positivity::Known(b);
        }
    }
    if nonnegative_poly(poly) {
        let mut min = f64::INFINITY;
        for j in 0..map.rows() {
            for k in 0..map.cols() {
                min = min.min(map.entry(j, k));
            }
        }
        let (allow, residual) = projection.map_or((0.0, 0.0), |p| (p.tolerance, p.residual));
        if min >= -allow {
            return Positivity::Certified {
                min_coefficient: min,
                slack: residual + (-min).max(0.0),
            };
        }
    }
    let (v, x, k, scale) = sampled_min(basis);
    if v < -NEGATIVE_TOL * scale || v.is_nan() {
        Positivity::Negative { value: v, x, k }
    } else {
        Positivity::Sampled { min: v, x, k }
    }
}

/// Positivity of an operator's basis decided afresh, without the parameter shortcut
/// ([`BasisDef::known_positive`] ignored): certificate from the coefficients, else sampled.
/// For a projected basis the certificate carries the projection residual as slack.
pub fn positivity(op: &Operator) -> Positivity {
    decide(
        op.basis(),
        op.coeff_map(),
        op.poly_basis(),
        op.projection(),
        false,
    )
}

/// Moments of an operator at one x (SPEC §2.3), applied with exact quadrature.
#[derive(Debug, Clone, PartialEq)]
pub struct MomentReport {
    /// x.
    pub x: f64,
    /// K(e_k; x), k = 0..=[`crate::moments::MAX_K`].
    pub applied: Vec<f64>,
    /// Closed forms where the crate has one (built-ins), else `None`.
    pub closed_form: Vec<Option<f64>>,
    /// μ_1(x) = K(t − x; x).
    pub central1: f64,
    /// μ_2(x) = K((t − x)²; x).
    pub central2: f64,
}

/// [`MomentReport`] at x for any operator: the operator applied to e_k through the whole
/// functional → coefficients → evaluation path ([`Monomial`] targets: exact cell means, and
/// Gauss rules exact for e_0..e_4 in [`crate::open::MeasureFunctional`]).
pub fn moment_report(op: &Operator, x: f64) -> Result<MomentReport> {
    check_x(x)?;
    let mut applied = Vec::new();
    let mut closed = Vec::new();
    for k in 0..=crate::moments::MAX_K {
        applied.push(crate::moments::applied(op, k, x)?);
        closed.push(crate::moments::closed_form(op, k, x)?);
    }
    Ok(MomentReport {
        x,
        applied,
        closed_form: closed,
        central1: crate::moments::central_applied(op, 1, x)?,
        central2: crate::moments::central_applied(op, 2, x)?,
    })
}

/// Korovkin test (issue 18 item 2): sup_grid |L_n e_k − e_k| for k = 0, 1, 2 and each n.
#[derive(Debug, Clone, PartialEq)]
pub struct Korovkin {
    /// Degrees.
    pub ns: Vec<usize>,
    /// errors[k][i] = sup_grid |L_{ns[i]} e_k − e_k|.
    pub errors: [Vec<f64>; 3],
    /// Fitted rate p (error ~ C n^−p) per k, over the whole sequence; `None` when the
    /// errors are at rounding level (≤ [`KOROVKIN_EXACT`]) throughout — the operator
    /// reproduces e_k.
    pub rates: [Option<f64>; 3],
    /// Whether all three sequences decrease to below half their first value or are exact: the
    /// Korovkin conditions hold numerically along `ns`.
    pub passes: bool,
}

/// Errors at or below this (≈ 2¹⁰ ε) count as "e_k reproduced" in [`korovkin`].
pub const KOROVKIN_EXACT: f64 = 1024.0 * f64::EPSILON;

/// Sup-norm deviation of a prepared operator from e_k on `grid`.
fn sup_dev(op: &Operator, k: u32, grid: &[f64]) -> Result<f64> {
    let p = op.prepare(&Monomial { k, shift: 0.0 })?;
    let mut e: f64 = 0.0;
    for &x in grid {
        e = e.max((p.eval(x)? - x.powi(k as i32)).abs());
    }
    Ok(e)
}

/// [`Korovkin`] for the family `make(n)` along `ns` (≥ 2 degrees) on `grid`.
pub fn korovkin(
    make: impl Fn(usize) -> Result<Operator>,
    ns: &[usize],
    grid: &[f64],
) -> Result<Korovkin> {
    if ns.len() < 2 {
        return Err(Error::WrongCount {
            name: "ns",
            expected: 2,
            got: ns.len(),
        });
    }
    let mut errors: [Vec<f64>; 3] = Default::default();
    for &n in ns {
        let op = make(n)?;
        for (k, e) in errors.iter_mut().enumerate() {
            e.push(sup_dev(&op, k as u32, grid)?);
        }
    }
    let mut rates = [None; 3];
    let mut passes = true;
    for k in 0..3 {
        let e = &errors[k];
        if e.iter().all(|&v| v <= KOROVKIN_EXACT) {
            continue;
        }
        rates[k] = Some(fitted_rate(ns, e));
        passes &= e[e.len() - 1] <= 0.5 * e[0] || e[e.len() - 1] <= KOROVKIN_EXACT;
    }
    Ok(Korovkin {
        ns: ns.to_vec(),
        errors,
        rates,
        passes,
    })
}

/// One row of an error table: a function's sup-norm errors along n with the fitted rate.
#[derive(Debug, Clone, PartialEq)]
pub struct ErrorRow {
    /// Function name.
    pub function: String,
    /// The study (errors, rate, verdict).
    pub study: Study,
}

/// Sup-norm error table (like Table 1, issue 18 item 2): for each named function, the errors
/// of `make(n)` along `ns` on `grid`, with the fitted rate and verdict of
/// [`convergence::study`] (error-vs-n curves).
pub fn error_table(
    make: impl Fn(usize) -> Result<Operator> + Copy,
    functions: &[(&str, &dyn Fn(f64) -> f64)],
    ns: &[usize],
    grid: &[f64],
) -> Result<Vec<ErrorRow>> {
    functions
        .iter()
        .map(|(name, f)| {
            Ok(ErrorRow {
                function: name.to_string(),
                study: convergence::study(make, f, ns, grid)?,
            })
        })
        .collect()
}

/// The degree-d Bernstein values at x (re-exported helper for user bases).
pub fn bernstein_values(d: usize, x: f64, out: &mut [f64]) {
    bernstein::values_into(d, x, out)
}
