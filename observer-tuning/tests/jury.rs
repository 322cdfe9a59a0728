//! Jury's test for arbitrary (α, β, γ) against eigenvalues; degenerate inputs.
#![allow(clippy::needless_range_loop)] // index loops over fixed 3- and 4-vectors read clearer

mod common;

use bks_observer_tuning::poles::eigenvalues_balanced;
use bks_observer_tuning::{jury_stable, jury_stable_gains, jury_stable_s, s_is_stable, Error};
use common::jury_rows;
use proptest::prelude::*;

/// Cases whose spectral radius is within this of 1 are skipped: there the eigenvalue routine's
/// own error (~ε‖A‖/sep, and √ε near multiple roots) can put the answer on either side.
const BOUNDARY_MARGIN: f64 = 1e-6;

#[test]
fn simple_polynomials() {
    assert!(jury_stable(&[1.0, -0.5]).unwrap());
    assert!(!jury_stable(&[1.0, -1.0]).unwrap());
    assert!(jury_stable(&[1.0, 0.0, 0.25]).unwrap());
    assert!(!jury_stable(&[1.0, 0.0, 1.0]).unwrap());
    assert!(!jury_stable(&[1.0, -2.5, 1.0]).unwrap()); // roots 2, 0.5
    assert!(jury_stable(&[-3.0, 0.0, 0.0, 1.0]).unwrap()); // |z|³ = 1/3
    assert!(matches!(
        jury_stable(&[0.0, 1.0]),
        Err(Error::DegeneratePolynomial { .. })
    ));
    assert!(matches!(
        jury_stable(&[1.0]),
        Err(Error::DegeneratePolynomial { .. })
    ));
    assert!(matches!(
        jury_stable(&[1.0, f64::NAN]),
        Err(Error::NonFinite { .. })
    ));
    assert!(jury_stable_gains(f64::INFINITY, 0.0, 0.0).is_err());
}

/// The stability region 0 < s < 1 (SPEC §3, claim C6) is found, not restated: Jury's test on the
/// factored (54) ([`jury_stable_s`]) and [`s_is_stable`] agree with the largest root modulus of
/// (54) from mpmath at 60 digits (`tests/ref/jury_s.txt`) for s on a grid over [−3, 3] and at
/// ±2^-k from every boundary point 0, ±1 (k = 1..59), where one wrong or missing condition of
/// the table (say Q(−1) = 8s > 0, which alone excludes −1 < s < 0) changes the answer.
#[test]
fn stability_region_of_s() {
    let rows = jury_rows();
    assert!(rows.len() > 900);
    let (mut stable, mut unstable) = (0, 0);
    for (s, want) in rows {
        assert_eq!(jury_stable_s(s).unwrap(), want, "s = {s:e}");
        assert_eq!(s_is_stable(s), want, "s = {s:e}");
        if want {
            stable += 1;
        } else {
            unstable += 1;
        }
    }
    assert!(stable > 100 && unstable > 100, "{stable} / {unstable}");
    assert!(!s_is_stable(f64::NAN));
    for s in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
        assert!(matches!(jury_stable_s(s), Err(Error::NonFinite { .. })));
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(512))]

    #[test]
    fn jury_agrees_with_eigenvalues(a in -0.5f64..2.5, b in -0.5f64..4.5, c in -0.5f64..3.0) {
        let dt = 1e-3;
        let k = [a, b / dt, 2.0 * c / (dt * dt)];
        let rho = eigenvalues_balanced(k, dt).iter().map(|z| z.norm()).fold(0.0, f64::max);
        prop_assume!((rho - 1.0).abs() > BOUNDARY_MARGIN);
        prop_assert_eq!(jury_stable_gains(a, b, c).unwrap(), rho < 1.0, "ρ = {}", rho);
    }
}
