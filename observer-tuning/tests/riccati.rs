//! The one-knob gains are the steady-state Kalman gains (SPEC §3 optimality cross-check).
#![allow(clippy::needless_range_loop)] // index loops over fixed 3-vectors read clearer

mod common;

use bks_observer_tuning::{kalman_gain_for_tracking_index, steady_state_kalman_gain, Error, Gains};
use common::{ref_rows, rel_err};

/// Agreement of the Riccati (doubling) gain with the exact one-knob gain, relative. Two derived
/// parts: (i) near z = 1 (λ → 0) the DARE's sensitivity to rounding grows like 1/(1−ρ) ≈
/// 2/λ^{1/3}, so 16ε(1 + λ^{-1/3}) (measured: ≤ 5.5e-14 at λ ≈ 2e-12, against 2.8e-11 here);
/// (ii) for large λ, P ≈ λ²·ggᵀ/4 in the dimensionless state and the gains' deviations from the
/// deadbeat limit [1, 2, 1] (≈ 8/λ) live in the parts of P of relative size 1/λ, so the
/// rounding ε‖P‖ costs c·ελ, c = 4 (measured c: 1.8 at λ = 32, 0.2–0.6 for λ ∈ [16, 5e3],
/// 0.17 at 5e8). Part (ii) means this formulation cannot tell the optimum from the deadbeat
/// limit once 8/λ < 4ελ, λ ≳ 1e8: there the cross-check is only as strong as 4ελ (a
/// limitation recorded in issue 16's report; the stopping rule is checked separately).
fn riccati_tol(lambda: f64) -> f64 {
    16.0 * f64::EPSILON * (1.0 + lambda.powf(-1.0 / 3.0)) + 4.0 * f64::EPSILON * lambda
}

/// Where the doubling in this scaling converges: up to λ = 1e8 it must; above, it may instead
/// report [`Error::RiccatiNotConverged`] (at λ = 2.5e8 its changes wander between 1e-9 and 5e-7
/// for 40 iterations after the transient: P ≈ λ²ggᵀ/4 makes I + GP ill-conditioned) — but never
/// return a gain outside `riccati_tol`.
const RICCATI_MUST_CONVERGE_UP_TO: f64 = 1e8;

/// The Kalman gain equals the one-knob gain over SPEC's whole λ range [1e-12, 1e12] (every
/// other row of the mpmath table), against the 60-digit reference values of α, β, γ — not
/// against the code's own gains — and the physical gains against `Gains`; above
/// `RICCATI_MUST_CONVERGE_UP_TO` a typed non-convergence is accepted, a wrong gain is not (the
/// old code returned the deadbeat gain, wrong by 8/λ, there). The old test covered
/// s ∈ [0.01, 0.99] only (λ ≳ 1e-6 … 2e4).
#[test]
fn kalman_gain_equals_one_knob_gain() {
    let mut worst = (0.0f64, 0.0f64);
    let mut refused = 0;
    for r in ref_rows()
        .iter()
        .filter(|r| (1e-12..=1e12).contains(&r.lambda))
        .step_by(2)
    {
        let lambda = r.lambda;
        let g = Gains::from_tracking_index(lambda, 1e-3).unwrap();
        let kf = match kalman_gain_for_tracking_index(lambda, 1e-3) {
            Ok(kf) => kf,
            Err(Error::RiccatiNotConverged { .. }) if lambda > RICCATI_MUST_CONVERGE_UP_TO => {
                refused += 1;
                continue;
            }
            Err(e) => panic!("λ = {lambda:e}: {e}"),
        };
        let want = [r.alpha, r.beta, r.gamma];
        for j in 0..3 {
            let rel = rel_err(kf.dimensionless[j], want[j]);
            if rel / riccati_tol(lambda) > worst.0 {
                worst = (rel / riccati_tol(lambda), lambda);
            }
            assert!(
                rel <= riccati_tol(lambda),
                "λ = {lambda:e}, j = {j}: rel {rel:e} > {:e}",
                riccati_tol(lambda)
            );
            let relp = (kf.gain[j] - g.gain()[j]).abs() / g.gain()[j];
            assert!(relp <= riccati_tol(lambda) + 4.0 * f64::EPSILON);
        }
    }
    eprintln!(
        "Riccati vs exact gains: worst error / tolerance {:e} at λ = {:e}; {refused} λ > 1e8 refused",
        worst.0, worst.1
    );
}

/// The doubling's stopping rule: at λ = 1.6e8 its relative changes start at 8.8e-16 (below
/// the tolerance) and double for ~22 iterations before they decay; the old rule stopped at
/// iteration 1 with gains wrong by 5e-8 (= 8/λ: the deadbeat limit). It must run through the
/// transient and agree with the exact gains to 4ελ.
#[test]
fn doubling_does_not_stop_in_its_transient() {
    let kf = kalman_gain_for_tracking_index(1.585e8, 1e-3).unwrap();
    assert!(kf.iterations > 20, "{}", kf.iterations);
    let g = Gains::from_tracking_index(1.585e8, 1e-3).unwrap();
    let rel = (kf.dimensionless[1] - g.beta()).abs() / g.beta();
    assert!(rel <= riccati_tol(1.585e8), "{rel:e}");
}

#[test]
fn golden_row_from_noise_levels() {
    // λ = T²σ_w/σ_v = 729/3410 with T = 1 ms, σ_v = 1e-4 rad.
    let (t, sv) = (1e-3, 1e-4);
    let sw = 729.0 / 3410.0 * sv / (t * t);
    let kf = steady_state_kalman_gain(sw, sv, t).unwrap();
    let want = [0.6975, 405.0, 117_580.645_161_290_3];
    for j in 0..3 {
        assert!(
            (kf.gain[j] - want[j]).abs() <= 1e-11 * want[j],
            "{:?}",
            kf.gain
        );
    }
    assert!(kf.iterations < 20);
}

/// The cross-check can fail: a 1 % different noise ratio gives a Riccati gain visibly different
/// from the one-knob gain of the original λ (dα/dλ ≠ 0).
#[test]
fn a_different_noise_ratio_gives_a_different_gain() {
    let g = Gains::from_s(0.55, 1e-3).unwrap();
    let kf = kalman_gain_for_tracking_index(1.01 * g.tracking_index(), 1e-3).unwrap();
    assert!((kf.dimensionless[0] - g.alpha()).abs() > 1e-4);
}

#[test]
fn bad_noise_levels_are_typed_errors() {
    assert!(matches!(
        steady_state_kalman_gain(0.0, 1.0, 1e-3),
        Err(Error::NoiseLevel {
            parameter: "sigma_w",
            ..
        })
    ));
    assert!(matches!(
        steady_state_kalman_gain(1.0, f64::NAN, 1e-3),
        Err(Error::NoiseLevel {
            parameter: "sigma_v",
            ..
        })
    ));
    assert!(matches!(
        steady_state_kalman_gain(1.0, 1.0, -1.0),
        Err(Error::SampleTime { .. })
    ));
    assert!(matches!(
        kalman_gain_for_tracking_index(-1.0, 1e-3),
        Err(Error::TrackingIndex { .. })
    ));
}
