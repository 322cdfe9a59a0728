//! Jury's test for arbitrary (α, β, γ) against eigenvalues; degenerate inputs.
#![allow(clippy::needless_range_loop)] // index loops over fixed 3- and 4-vectors read clearer

use bks_observer_tuning::poles::eigenvalues_balanced;
use bks_observer_tuning::{jury_stable, jury_stable_gains, s_is_stable, Error};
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

#[test]
fn stability_region_of_s() {
    assert!(s_is_stable(0.5) && !s_is_stable(0.0) && !s_is_stable(1.0) && !s_is_stable(f64::NAN));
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
