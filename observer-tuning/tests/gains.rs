//! Gains (49)–(52): the golden row of the issue, relations (51), typed errors.
#![allow(clippy::needless_range_loop)] // index loops over fixed 3- and 4-vectors read clearer

use bks_observer_tuning::{Error, Gains};
use proptest::prelude::*;

/// The golden values are printed with 16 significant digits (≤ ½e-16 relative) and the gains take
/// ≤ 5 correctly rounded operations (plus T = 1e-3 itself, rounded once): 8ε covers both.
const GOLDEN_REL_TOL: f64 = 8.0 * f64::EPSILON;

fn close(a: f64, b: f64, rel: f64) -> bool {
    (a - b).abs() <= rel * b.abs()
}

#[test]
fn golden_row_s_055_t_1ms() {
    let g = Gains::from_s(0.55, 1e-3).unwrap();
    let k = g.gain();
    let want = [0.6975, 405.0, 117_580.645_161_290_3];
    for i in 0..3 {
        assert!(
            close(k[i], want[i], GOLDEN_REL_TOL),
            "K[{i}] = {} vs {}",
            k[i],
            want[i]
        );
    }
    assert!(close(g.alpha(), 0.6975, GOLDEN_REL_TOL));
    assert!(close(g.beta(), 0.405, GOLDEN_REL_TOL));
    assert!(close(g.gamma(), 729.0 / 12400.0, GOLDEN_REL_TOL));
    assert!(close(g.tracking_index(), 729.0 / 3410.0, GOLDEN_REL_TOL));
    assert_eq!(g.s(), 0.55);
    assert_eq!(g.dt(), 1e-3);
}

#[test]
fn from_tracking_index_reaches_the_design_point() {
    let g = Gains::from_tracking_index(729.0 / 3410.0, 1e-3).unwrap();
    assert!(close(g.s(), 0.55, 1e-14));
    assert!(close(g.gain()[2], 117_580.645_161_290_3, 1e-13));
}

#[test]
fn bad_inputs_are_typed_errors() {
    for s in [0.0, 1.0, -0.1, 1.1, f64::NAN, f64::INFINITY] {
        assert!(
            matches!(Gains::from_s(s, 1e-3), Err(Error::S { .. })),
            "s = {s}"
        );
    }
    for dt in [0.0, -1e-3, f64::NAN, f64::INFINITY] {
        assert!(
            matches!(Gains::from_s(0.5, dt), Err(Error::SampleTime { .. })),
            "dt = {dt}"
        );
        assert!(matches!(
            Gains::from_tracking_index(1.0, dt),
            Err(Error::SampleTime { .. })
        ));
    }
    for l in [0.0, -1.0, f64::NAN, f64::INFINITY] {
        assert!(matches!(
            Gains::from_tracking_index(l, 1e-3),
            Err(Error::TrackingIndex { .. })
        ));
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    /// (51): γ = β²/(4α), λ = 2γ/√(1−α), β = 4 − 4√(1−α) − 2α, K = [α, β/T, 2γ/T²] (49).
    #[test]
    fn gains_satisfy_51(s in 1e-6f64..0.999_999, dt in 1e-6f64..1.0) {
        let g = Gains::from_s(s, dt).unwrap();
        let (a, b, c) = (g.alpha(), g.beta(), g.gamma());
        // Each side is a handful of rounded operations on quantities of the same sign; the
        // subtraction in β's form (51) cancels like 4s vs 4 − 2α, so it is checked in absolute
        // terms against the size of its terms (4).
        let tol = 16.0 * f64::EPSILON;
        prop_assert!(close(c, b * b / (4.0 * a), tol));
        // Recovering s as √(1−α) from a rounded α amplifies α's rounding by α/(1−α) = α/s²
        // (halved by the root): the checks through √(1−α) get that much extra room.
        let tol_root = tol + f64::EPSILON / (s * s);
        prop_assert!(close(g.tracking_index(), 2.0 * c / (1.0 - a).sqrt(), tol_root));
        prop_assert!((b - (4.0 - 4.0 * (1.0 - a).sqrt() - 2.0 * a)).abs() <= 4.0 * tol_root * s.max(f64::EPSILON.sqrt()) + 4.0 * tol);
        prop_assert!(close((1.0 - a).sqrt(), s, tol_root));
        let k = g.gain();
        prop_assert!(close(k[0], a, tol) && close(k[1], b / dt, tol) && close(k[2], 2.0 * c / (dt * dt), tol));
    }
}
