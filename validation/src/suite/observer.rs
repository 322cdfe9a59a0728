//! Claim C6 from `bks-observer-tuning` (SPEC §3): "s ∈ (0,1) ⇔ stable; G_θ(1) = 1".
//!
//! Measured, not assumed: for s on a grid over [−0.9, 2.5] (s = −1 excluded: the leading
//! coefficient 1 + s vanishes) the poles are computed three independent ways — the closed form,
//! the eigenvalues of (I − KH)F with K from (52), the roots of the corrected (54) — and Jury's
//! test is run on det(zI − (I−KH)F). A grid point is *stable* if the spectral radius (max over
//! the three methods) is < 1 − 1e-9, *unstable* if > 1 + 1e-9, *marginal* otherwise. The
//! equivalence holds if every point with s ∈ (0,1) is stable and every other point is
//! unstable or marginal (points within 1e-6 of s = 0 or 1 are not classified), Jury agrees everywhere, and the three
//! methods agree to 10·(ε·max|cᵢ|)^(1/3) relative to the pole size (the O(ε^(1/3)) sensitivity
//! of a triple root, reached at s = 1; cᵢ the characteristic-polynomial coefficients). G_θ(1) = 1 is checked on the position transfer function (55) for
//! s ∈ [0.01, 0.99] to 1e-9, and independently by running the runtime `AbgObserver` on a
//! constant-acceleration trajectory: the steady position error must vanish (< 1e-9 rad).

use super::Part;
use crate::error::{Result, ValidationError};
use crate::report::svg::{Figure, LineChart, Series};
use crate::report::{NamedFigure, Section, Table};
use crate::verdict::{claim_text, ClaimResult, Verdict};
use bks_observer_tuning as ot;
use serde_json::json;

const DT: f64 = 1e-3;
const TOL_RADIUS: f64 = 1e-9;
const TOL_DC: f64 = 1e-9;

fn oe(what: &str, e: impl std::fmt::Display) -> ValidationError {
    ValidationError::component(&format!("observer-tuning {what}"), e)
}

fn gains_of(s: f64) -> (f64, f64, f64) {
    let u = 1.0 - s;
    (u * (1.0 + s), 2.0 * u * u, u * u * u / (1.0 + s))
}

fn radius(p: &[ot::C64; 3]) -> f64 {
    p.iter().map(|z| z.norm()).fold(0.0, f64::max)
}

fn max_dist(a: &[ot::C64; 3], b: &[ot::C64; 3]) -> f64 {
    // Each pole of a to its nearest pole of b (the sets are small).
    a.iter()
        .map(|x| {
            b.iter()
                .map(|y| (x - y).norm())
                .fold(f64::INFINITY, f64::min)
        })
        .fold(0.0, f64::max)
}

/// Runs the C6 checks.
pub fn run(quick: bool) -> Result<Part> {
    let n = if quick { 681 } else { 3401 };
    let grid: Vec<f64> = (0..n)
        .map(|i| -0.9 + 3.4 * i as f64 / (n - 1) as f64)
        .collect();
    let mut mismatches = Vec::new();
    let mut worst_agree: f64 = 0.0;
    let mut worst_agree_at = (f64::NAN, 0.0);
    let mut jury_disagree = 0usize;
    let mut rho_series = Vec::with_capacity(n);
    for &s in &grid {
        let closed = ot::closed_form_poles(s).map_err(|e| oe("closed_form_poles", e))?;
        let c54 = ot::characteristic_polynomial_54(s).map_err(|e| oe("polynomial (54)", e))?;
        let roots = ot::cubic_roots(&c54).map_err(|e| oe("cubic_roots", e))?;
        let (a, b, g) = gains_of(s);
        let k = [a, b / DT, 2.0 * g / (DT * DT)];
        let eig = ot::poles::eigenvalues_balanced(k, DT);
        let agree = max_dist(&closed, &roots)
            .max(max_dist(&closed, &eig))
            .max(max_dist(&roots, &eig));
        // Relative to the pole size (poles grow without bound as s → −1 or s → ∞), against the
        // derived tolerance of a (near-)triple root — a cubic's worst case, reached at s = 1
        // where all three poles meet at z = 1: 10·(ε·max|c_i|)^(1/3) (a coefficient error of ε
        // moves a root of multiplicity m by O(ε^(1/m))).
        let (a0, b0, g0) = gains_of(s);
        let cmax = ot::characteristic_polynomial(a0, b0, g0)
            .map_err(|e| oe("characteristic_polynomial", e))?
            .iter()
            .fold(1.0_f64, |m, c| m.max(c.abs()));
        let tol = 10.0 * (f64::EPSILON * cmax).cbrt();
        let rel = agree / radius(&closed).max(1.0);
        if rel / tol > worst_agree {
            worst_agree = rel / tol;
            worst_agree_at = (s, rel);
        }
        let rho = radius(&closed).max(radius(&roots)).max(radius(&eig));
        rho_series.push(rho);
        let jury = ot::jury_stable(
            &ot::characteristic_polynomial(a, b, g)
                .map_err(|e| oe("characteristic_polynomial", e))?,
        )
        .map_err(|e| oe("jury_stable", e))?;
        let inside = s > 0.0 && s < 1.0;
        let stable = rho < 1.0 - TOL_RADIUS;
        let marginal = !stable && rho <= 1.0 + TOL_RADIUS;
        if stable != jury && !marginal {
            jury_disagree += 1;
        }
        // Within 1e-6 of the boundary s ∈ {0, 1} a pole is within O(1e-6) of the unit circle:
        // only "not clearly unstable inside / not clearly stable outside" is required there.
        let boundary = s.abs() < 1e-6 || (s - 1.0).abs() < 1e-6;
        let ok = if boundary {
            true
        } else if inside {
            stable
        } else {
            !stable && !marginal
        };
        if !ok {
            mismatches.push((s, rho));
        }
    }
    // G_θ(1) = 1 on (55).
    let mut worst_dc: f64 = 0.0;
    let dc_grid: Vec<f64> = (1..=99).map(|i| i as f64 / 100.0).collect();
    for &s in &dc_grid {
        let gains = ot::Gains::from_s(s, DT).map_err(|e| oe("Gains::from_s", e))?;
        worst_dc = worst_dc.max((ot::TransferFunction::position(&gains).dc_gain() - 1.0).abs());
    }
    let printed_dc = ot::transfer::paper_position_transfer_55_as_printed(0.55, DT).dc_gain();
    // Runtime observer on θ(t) = t² (constant acceleration 2 rad/s²), no known input.
    let mut worst_steady: f64 = 0.0;
    let steps = if quick { 5000 } else { 20000 };
    for s in [0.1, 0.3, 0.55, 0.8, 0.95] {
        let gains = ot::Gains::from_s(s, DT).map_err(|e| oe("Gains::from_s", e))?;
        let mut obs = ot::AbgObserver::new(gains);
        obs.reset(0.01, 0.0, 0.0);
        let mut e_end: f64 = 0.0;
        for k in 1..=steps {
            let t = k as f64 * DT;
            obs.step(t * t, 0.0);
            if k > steps - steps / 10 {
                e_end = e_end.max((obs.position() - t * t).abs());
            }
        }
        worst_steady = worst_steady.max(e_end);
    }
    let equivalence = mismatches.is_empty() && jury_disagree == 0 && worst_agree <= 1.0;
    let dc_ok = worst_dc <= TOL_DC && worst_steady <= 1e-9;
    let verdict = match (equivalence, dc_ok) {
        (true, true) => Verdict::Holds,
        (false, false) => Verdict::DoesNotHold,
        (true, false) => {
            Verdict::HoldsOnlyWhen("the stability part is considered (G_theta(1) = 1 fails)".into())
        }
        (false, true) => Verdict::HoldsOnlyWhen(
            "the G_theta(1) = 1 part is considered (the stability equivalence fails)".into(),
        ),
    };
    let evidence = format!(
        "{n} values of s in [-0.9, 2.5]: {} mismatch(es) between 's in (0,1)' and 'spectral radius < 1'{}; Jury disagreed {jury_disagree} time(s); \
         the three pole computations agree within {:.2} of the derived tolerance 10 (eps max|c_i|)^(1/3) (worst: relative difference {:.1e} at s = {:.4}). max |G_theta(1) - 1| = {worst_dc:.1e} over s in [0.01, 0.99] \
         (the paper's printed (54)/(55) gives G_theta(1) = {printed_dc:.6} at s = 0.55); runtime observer steady position error under constant acceleration <= {worst_steady:.1e} rad.",
        mismatches.len(),
        mismatches.first().map(|(s, r)| format!(" (first: s = {s:.4}, radius {r:.6})")).unwrap_or_default(),
        worst_agree,
        worst_agree_at.1,
        worst_agree_at.0,
    );
    let mut part = Part::default();
    part.claims.push(ClaimResult::with_verdict(
        "C6",
        claim_text("C6"),
        "stable := max spectral radius over three pole computations < 1 - 1e-9; equivalence must hold at every grid point (points within 1e-6 of s = 0, 1 not classified), Jury must agree, methods agree to 10 (eps max|c_i|)^(1/3) relative; |G_theta(1) - 1| <= 1e-9 and runtime steady error <= 1e-9 rad",
        evidence,
        verdict,
        Vec::new(),
    ));
    let golden = ot::Gains::from_s(0.55, DT).map_err(|e| oe("Gains::from_s", e))?;
    let gp = ot::closed_form_poles(0.55).map_err(|e| oe("closed_form_poles", e))?;
    let mut t = Table::new(
        "Design point s = 0.55, T = 1 ms (SPEC §3 golden row)",
        &["quantity", "value"],
    );
    t.row(vec!["K".into(), format!("{:?}", golden.gain())]);
    t.row(vec![
        "poles".into(),
        gp.iter()
            .map(|z| format!("{:.12}{:+.12}j", z.re, z.im))
            .collect::<Vec<_>>()
            .join(", "),
    ]);
    t.row(vec![
        "tracking index".into(),
        format!("{:.12}", golden.tracking_index()),
    ]);
    let chart = LineChart::new("spectral radius of (I - KH)F against s", "s", "max |pole|")
        .with(Series::new(
            "spectral radius",
            grid.clone(),
            rho_series.iter().map(|r| r.min(3.0)).collect(),
        ))
        .with(Series::new("unit circle", vec![grid[0], grid[n - 1]], vec![1.0, 1.0]).dashed())
        .band(0.0, 1.0, "s in (0,1)");
    let name = "fig_c6_spectral_radius";
    part.figures.push(NamedFigure {
        name: name.into(),
        caption: "C6: spectral radius of the observer error dynamics against s (clipped at 3)"
            .into(),
        svg: Figure::new(
            "Observer stability against s",
            vec![chart.size(760.0, 320.0)],
            1,
        )
        .render(name)?,
    });
    part.sections.push(Section {
        title: "Observer tuning (C6)".into(),
        paragraphs: vec![
            "Poles of the one-knob alpha-beta-gamma design from bks-observer-tuning, computed three ways, with Jury's test; DC gain of the position transfer function (55) and a run of the runtime observer.".into(),
        ],
        tables: vec![t],
        figures: vec![name.into()],
    });
    part.metrics.insert(
        "c6".into(),
        json!({"grid_points": n, "mismatches": mismatches.len(), "jury_disagreements": jury_disagree, "pole_agreement": worst_agree, "max_dc_gain_error": worst_dc, "printed_55_dc_gain_s055": printed_dc, "runtime_steady_error_rad": worst_steady}),
    );
    part.components
        .insert("observer-tuning".into(), "available".into());
    Ok(part)
}

#[cfg(test)]
mod tests {
    #[test]
    fn c6_is_measured() {
        let p = super::run(true).unwrap();
        assert_eq!(p.claims.len(), 1);
        assert_ne!(p.claims[0].verdict_kind, "not_measured");
        assert!(p.claims[0].evidence.contains("mismatch"));
    }
}
