//! The one-knob gains are the steady-state Kalman gains (SPEC §3 optimality cross-check).
#![allow(clippy::needless_range_loop)] // index loops over fixed 3-vectors read clearer

use bks_observer_tuning::{
    kalman_gain_for_tracking_index, steady_state_kalman_gain, tracking_index_from_s, Error, Gains,
};

/// Agreement of the Riccati (doubling) gain and the closed form: the DARE solution is computed to
/// the SDA stopping tolerance 1e-15 and its sensitivity to rounding in this 3×3, well-scaled
/// (dimensionless) problem grows like 1/(1−ρ) ≈ 2/λ^{1/3} as λ → 0; 1e-12·(1 + 1/λ^{1/3})
/// bounds it on the tested range.
fn riccati_tol(lambda: f64) -> f64 {
    1e-12 * (1.0 + lambda.powf(-1.0 / 3.0))
}

#[test]
fn kalman_gain_equals_one_knob_gain() {
    let mut worst = (0.0f64, 0.0f64);
    for i in 1..100 {
        let s = i as f64 / 100.0;
        let lambda = tracking_index_from_s(s).unwrap();
        let g = Gains::from_s(s, 1e-3).unwrap();
        let kf = kalman_gain_for_tracking_index(lambda, 1e-3).unwrap();
        let want = [g.alpha(), g.beta(), g.gamma()];
        for j in 0..3 {
            let rel = (kf.dimensionless[j] - want[j]).abs() / want[j];
            if rel > worst.0 {
                worst = (rel, s);
            }
            assert!(
                rel <= riccati_tol(lambda),
                "s = {s}, λ = {lambda:e}, j = {j}: rel {rel:e}"
            );
            let relp = (kf.gain[j] - g.gain()[j]).abs() / g.gain()[j];
            assert!(relp <= riccati_tol(lambda) + 4.0 * f64::EPSILON);
        }
    }
    eprintln!(
        "Riccati vs closed form: worst relative difference {:e} at s = {}",
        worst.0, worst.1
    );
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
