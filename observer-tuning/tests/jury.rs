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

/// Near the double root at z = 1 (β → 0⁺, γ → 0): a stress run (2026-12-24) found the table
/// answering `true` where p(1) = 2γ < 0 proves a root outside (ρ = 1.0001076, confirmed at 50
/// digits with mpmath) and `false` for ρ = 0.9999988. On a grid of this corner, the plain table
/// disagreed with the eigenvalue radius (outside the boundary margin) in 27 107 of 632 161
/// cases, worst |ρ − 1| = 1.1e-4; with p(±1) checked first and fused differences of products,
/// in none. This is that grid, coarser.
#[test]
fn jury_agrees_with_eigenvalues_near_the_double_root_at_1() {
    assert!(!jury_stable_gains(1.3725, 5.011872336272715e-9, -7.943282347242789e-9).unwrap());
    assert!(jury_stable_gains(0.5623, 1e-5, 5.6e-12).unwrap());
    let dt = 1e-3;
    let (mut decided, mut stable, mut bad) = (0, 0, Vec::new());
    for ia in 0..=30 {
        let a = -0.5 + 3.0 * ia as f64 / 30.0;
        for ib in 0..=60 {
            let b = 10f64.powf(-12.0 + 7.0 * ib as f64 / 60.0);
            for ic in 0..=80 {
                let e = -16.0 + 8.0 * (ic % 40) as f64 / 40.0;
                let c = if ic < 40 {
                    -(10f64.powf(e))
                } else {
                    10f64.powf(e)
                };
                let k = [a, b / dt, 2.0 * c / (dt * dt)];
                let rho = eigenvalues_balanced(k, dt)
                    .iter()
                    .map(|z| z.norm())
                    .fold(0.0, f64::max);
                if (rho - 1.0).abs() <= BOUNDARY_MARGIN {
                    continue;
                }
                decided += 1;
                stable += usize::from(rho < 1.0);
                if jury_stable_gains(a, b, c).unwrap() != (rho < 1.0) {
                    bad.push((a, b, c, rho));
                }
            }
        }
    }
    assert!(decided > 50_000 && stable > 1_000 && decided - stable > 1_000);
    assert!(
        bad.is_empty(),
        "{} disagreements, e.g. {:?}",
        bad.len(),
        &bad[..bad.len().min(3)]
    );
}
