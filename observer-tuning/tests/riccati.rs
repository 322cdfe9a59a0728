//! The one-knob gains are the steady-state Kalman gains (SPEC §3 optimality cross-check).
#![allow(clippy::needless_range_loop)] // index loops over fixed 3-vectors read clearer

mod common;

use bks_observer_tuning::{kalman_gain_for_tracking_index, steady_state_kalman_gain, Error, Gains};
use common::{ref_rows, rel_err};

/// Agreement of the Riccati gain with the exact one-knob gain, relative. The doubling's
/// iterate is finished by Newton steps with P and the DARE residual in double-double (module
/// docs of `riccati`), so what is left is (i) the rounding of the double-double gain to f64,
/// ≤ u = ε/2, and (ii) the refined P's own error, ≲ 2⁻¹⁰⁰·cond with cond ≲ λ^{-2/3} for small λ
/// (1/(1−ρ)² with ρ → 1) and ≲ λ for large λ, i.e. ≤ 1e-18 relative on [1e-12, 1e12] — far
/// below u. So 1 ε (2u) over the whole range. (The f64-only doubling it replaces needed
/// 16ε(1 + λ^{-1/3}) + 4ελ, i.e. 4e-4 at λ = 1e12, and refused λ ≳ 2.5e8.)
fn riccati_tol(_lambda: f64) -> f64 {
    f64::EPSILON
}

/// The Kalman gain equals the one-knob gain over SPEC's whole λ range [1e-12, 1e12] (every row
/// of the mpmath table in that range), against the 60-digit reference values of α, β, γ — not
/// against the code's own gains — and the physical gains against `Gains`. It must converge at
/// every λ: the first issue-16 version refused λ > 1e8 (typed `RiccatiNotConverged`), and the
/// code before issue 16 returned the deadbeat gain, wrong by 8/λ, there. The old test covered
/// s ∈ [0.01, 0.99] only (λ ≳ 1e-6 … 2e4).
#[test]
fn kalman_gain_equals_one_knob_gain() {
    let mut worst = (0.0f64, 0.0f64);
    let mut rows = 0;
    let mut max_steps = 0;
    for r in ref_rows()
        .iter()
        .filter(|r| (1e-12..=1e12).contains(&r.lambda))
    {
        let lambda = r.lambda;
        let g = Gains::from_tracking_index(lambda, 1e-3).unwrap();
        let kf = kalman_gain_for_tracking_index(lambda, 1e-3)
            .unwrap_or_else(|e| panic!("λ = {lambda:e}: {e}"));
        rows += 1;
        max_steps = max_steps.max(kf.refinement_steps);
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
            // Physical gains: the Riccati's scaling by 1/T, 2/T² adds ≤ 2 roundings on each side.
            let relp = (kf.gain[j] - g.gain()[j]).abs() / g.gain()[j];
            assert!(relp <= riccati_tol(lambda) + 4.0 * f64::EPSILON);
        }
    }
    assert!(rows >= 40, "{rows} reference rows in [1e-12, 1e12]");
    eprintln!(
        "Riccati vs exact gains on {rows} λ: worst error / tolerance {:e} at λ = {:e}; ≤ {max_steps} refinement steps",
        worst.0, worst.1
    );
}

/// At λ = 1.585e8 the f64 doubling alone goes through a transient (its stopping rule is
/// unit-tested in `riccati.rs`); the finished gain must be the stabilising one, right to ε.
#[test]
fn gain_in_the_doubling_transient_range_is_exact() {
    let kf = kalman_gain_for_tracking_index(1.585e8, 1e-3).unwrap();
    assert!(kf.refinement_steps >= 1);
    let g = Gains::from_tracking_index(1.585e8, 1e-3).unwrap();
    let rel = (kf.dimensionless[1] - g.beta()).abs() / g.beta();
    assert!(rel <= 4.0 * f64::EPSILON, "{rel:e}");
    assert!(kf.dimensionless[1] < 2.0);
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
