//! Poles three ways (SPEC §3), the golden row, the stability region, the erratum in (54).
#![allow(clippy::needless_range_loop)] // index loops over fixed 3- and 4-vectors read clearer

use bks_observer_tuning::poles::{characteristic_polynomial_54_as_printed, max_pole_distance};
use bks_observer_tuning::{
    characteristic_polynomial, characteristic_polynomial_54, closed_form_poles, cubic_roots,
    eigenvalue_poles, jury_stable, jury_stable_s, polynomial_poles, verify_poles, Gains, C64,
};
use proptest::prelude::*;

/// The golden poles are printed to 12 decimals (±5e-13); the computation adds ≲ 1e-15.
const GOLDEN_POLE_TOL: f64 = 1e-12;

/// First-order root perturbation: a coefficient error of c·ε relative moves a simple root z by
/// ~ c·ε·Σ|cᵢ||z|ⁱ / |p′(z)|, with p′(z) = c₀·Π(z − zⱼ). For s ∈ (0,1), Σ|cᵢ| ≤ 32 on |z| ≤ 1,
/// |c₀| ≥ 1; the Schur eigenvalue error of the balanced (‖A‖ ≲ 8) matrix is of the same form. Near
/// the double root at s = 7−4√3 the first-order bound is replaced by the second-order √(c·ε·32).
fn pole_tolerance(poles: &[C64; 3]) -> f64 {
    let c = 256.0 * f64::EPSILON * 32.0;
    let mut tol = GOLDEN_POLE_TOL;
    for i in 0..3 {
        let mut prod = 1.0;
        for j in 0..3 {
            if i != j {
                prod *= (poles[i] - poles[j]).norm();
            }
        }
        tol = tol.max((c / prod).min(c.sqrt()));
    }
    tol
}

#[test]
fn golden_poles_s_055() {
    let g = Gains::from_s(0.55, 1e-3).unwrap();
    let want = [
        C64::new(0.55, 0.0),
        C64::new(0.644_354_838_710, 0.367_160_512_353),
        C64::new(0.644_354_838_710, -0.367_160_512_353),
    ];
    let v = verify_poles(&g);
    for (name, set) in [
        ("closed form", v.closed_form),
        ("eigenvalues", v.eigenvalues),
        ("roots of (54)", v.polynomial_roots),
    ] {
        let d = max_pole_distance(&set, &want);
        assert!(d <= GOLDEN_POLE_TOL, "{name}: {set:?} off by {d:e}");
    }
    assert!((v.closed_form[1].norm() - 0.741_619_848_710).abs() <= GOLDEN_POLE_TOL);
    assert!(
        v.max_discrepancy <= GOLDEN_POLE_TOL,
        "{}",
        v.max_discrepancy
    );
    assert!(v.jury_stable);
    assert!((v.spectral_radius - 0.741_619_848_710).abs() <= GOLDEN_POLE_TOL);
}

#[test]
fn corrected_54_is_minus_one_plus_s_times_the_characteristic_polynomial() {
    for i in 1..200 {
        let s = i as f64 / 200.0;
        let g = Gains::from_s(s, 1e-3).unwrap();
        let p = characteristic_polynomial(g.alpha(), g.beta(), g.gamma()).unwrap();
        let r = characteristic_polynomial_54(s).unwrap();
        // (z − s)[(1+s)z² + (s²−6s+1)z + s(1+s)], expanded independently of both.
        let (a, b, c) = (1.0 + s, s * s - 6.0 * s + 1.0, s * (1.0 + s));
        let f = [a, b - s * a, c - s * b, -s * c];
        for k in 0..4 {
            let tol = 32.0 * f64::EPSILON * 8.0;
            assert!((r[k] + (1.0 + s) * p[k]).abs() <= tol, "s = {s}, k = {k}");
            assert!(
                (r[k] + f[k]).abs() <= tol,
                "s = {s}, k = {k}: factorisation"
            );
        }
    }
}

#[test]
fn printed_54_has_the_wrong_constant() {
    let s = 0.55;
    let printed = characteristic_polynomial_54_as_printed(s).unwrap();
    let corrected = characteristic_polynomial_54(s).unwrap();
    assert_eq!(printed[..3], corrected[..3]);
    // s³ + s³ vs s³ + s²: differ by s²(1 − s).
    assert!((corrected[3] - printed[3] - s * s * (1.0 - s)).abs() <= 4.0 * f64::EPSILON);
}

#[test]
fn cubic_roots_of_known_polynomials() {
    // (z − 2)(z + 3)(z − 0.5) = z³ + 0.5z² − 6.5z + 3
    let r = cubic_roots(&[1.0, 0.5, -6.5, 3.0]).unwrap();
    let want = [C64::new(2.0, 0.0), C64::new(-3.0, 0.0), C64::new(0.5, 0.0)];
    assert!(max_pole_distance(&r, &want) <= 1e-14);
    // 2(z − 1)(z² + 1) = 2z³ − 2z² + 2z − 2
    let r = cubic_roots(&[2.0, -2.0, 2.0, -2.0]).unwrap();
    let want = [C64::new(1.0, 0.0), C64::new(0.0, 1.0), C64::new(0.0, -1.0)];
    assert!(max_pole_distance(&r, &want) <= 1e-14);
    assert!(cubic_roots(&[0.0, 1.0, 2.0, 3.0]).is_err());
    assert!(cubic_roots(&[1.0, f64::NAN, 2.0, 3.0]).is_err());
}

#[test]
fn cubic_roots_clustered_and_extreme() {
    // Triple root: (z − 1)³. A coefficient perturbation of ~16ε·Σ|cᵢ| (Σ|cᵢ| = 8, Horner's
    // rounding level) moves a triple root by its cube root.
    let r = cubic_roots(&[1.0, -3.0, 3.0, -1.0]).unwrap();
    let tol = 2.0 * (16.0 * f64::EPSILON * 8.0).cbrt();
    assert!(
        max_pole_distance(&r, &[C64::new(1.0, 0.0); 3]) <= tol,
        "{r:?}"
    );
    // Three real roots through Viète's start: (z − 1)(z − 2)(z − 3) = z³ − 6z² + 11z − 6.
    let r = cubic_roots(&[1.0, -6.0, 11.0, -6.0]).unwrap();
    let want = [C64::new(1.0, 0.0), C64::new(2.0, 0.0), C64::new(3.0, 0.0)];
    assert!(max_pole_distance(&r, &want) <= 1e-14, "{r:?}");
    // Coefficients whose depressed form overflows: the bracketed fallback finds the real root
    // z ≈ −1e200. (The deflated pair of such an ill-scaled cubic is not reliable: not tested.)
    let r = cubic_roots(&[1.0, 1e200, 1.0, 1.0]).unwrap();
    assert!(
        (r[0].re + 1e200).abs() <= 4.0 * f64::EPSILON * 1e200,
        "{r:?}"
    );
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    #[test]
    fn poles_agree_three_ways(s in 1e-4f64..0.9999, dt in 1e-5f64..0.1) {
        let g = Gains::from_s(s, dt).unwrap();
        let closed = closed_form_poles(s).unwrap();
        let eig = eigenvalue_poles(&g);
        let roots = polynomial_poles(&g);
        let tol = pole_tolerance(&closed);
        prop_assert!(max_pole_distance(&closed, &eig) <= tol, "eig {eig:?} vs {closed:?}, tol {tol:e}");
        prop_assert!(max_pole_distance(&closed, &roots) <= tol, "roots {roots:?} vs {closed:?}");
    }

    #[test]
    fn every_pole_inside_the_unit_circle_for_s_in_0_1(s in 1e-9f64..1.0) {
        prop_assume!(s < 1.0);
        let p = closed_form_poles(s).unwrap();
        for z in p {
            // Strictly inside wherever f64 can say so: the pair's computed modulus is √s within
            // 8ε (below), so within 16ε of s = 1 it may round to 1.0 (it does at
            // s = 1 − 3·2⁻⁵³: `poles_in_the_last_ulps_below_s_1`).
            if 1.0 - s > 16.0 * f64::EPSILON {
                prop_assert!(z.norm() < 1.0, "s = {s}: |{z}| ≥ 1");
            }
        }
        if s > 7.0 - 4.0 * 3f64.sqrt() + 1e-6 {
            // The complex pair has modulus √s.
            prop_assert!((p[1].norm() - s.sqrt()).abs() <= 8.0 * f64::EPSILON);
        }
        // Jury's test decided exactly (the factored (54)) holds for every s in (0, 1) ...
        prop_assert!(jury_stable_s(s).unwrap(), "s = {s}");
        // ... the table on the expanded (54) only away from s = 1: there its value at z = 1,
        // −2(1 − s)³, sinks below the rounding of the O(1) coefficients and the table loses
        // its sign. Measured (2026-12-24, 367 350 log-spaced s with 1.1e-16 ≤ 1 − s < 0.5):
        // the table answers `false` for 251 049 of them, the largest such 1 − s being 9.1e-6
        // (1.30e-4 before its entries used a fused difference of products; this property
        // found s = 0.99989694586, kept in `poles.proptest-regressions`); near s = 0 it fails
        // only below s = 7.9e-18, outside this range. Hence the margin 1e-4.
        if 1.0 - s >= 1e-4 {
            let r = characteristic_polynomial_54(s).unwrap();
            prop_assert!(jury_stable(&r).unwrap(), "s = {s}");
        }
    }

    #[test]
    fn some_pole_on_or_outside_the_circle_for_s_outside_0_1(s in -5.0f64..5.0) {
        prop_assume!(!(s > 0.0 && s < 1.0) && (s + 1.0).abs() > 1e-6);
        let p = closed_form_poles(s).unwrap();
        prop_assert!(p.iter().any(|z| z.norm() >= 1.0), "s = {s}: {p:?}");
        let r = characteristic_polynomial_54(s).unwrap();
        prop_assert!(!jury_stable(&r).unwrap());
    }
}

#[test]
fn stability_boundary_points() {
    // s = 0: poles 0, 0, −1 (on the circle); s = 1: triple pole at 1.
    for s in [0.0, 1.0] {
        let p = closed_form_poles(s).unwrap();
        assert!(
            p.iter().any(|z| (z.norm() - 1.0).abs() <= 1e-15),
            "s = {s}: {p:?}"
        );
        assert!(!jury_stable(&characteristic_polynomial_54(s).unwrap()).unwrap());
    }
}

#[test]
fn poles_in_the_last_ulps_below_s_1() {
    // s = 1 − k·2⁻⁵³: the real pole is s itself (< 1), and the pair's computed modulus is √s
    // to within 8ε, which may round to 1.0 (k = 3 does: found by a stress run, 2026-12-24) but
    // never exceeds it; the exact factored Jury test says stable for each.
    for k in 1..=32u32 {
        let s = 1.0 - k as f64 * 2f64.powi(-53);
        let p = closed_form_poles(s).unwrap();
        assert!(p[0].norm() < 1.0, "k = {k}: {p:?}");
        for z in &p[1..] {
            assert!(
                (z.norm() - s.sqrt()).abs() <= 8.0 * f64::EPSILON,
                "k = {k}: {z}"
            );
            assert!(z.norm() <= 1.0, "k = {k}: {z}");
        }
        assert!(jury_stable_s(s).unwrap(), "k = {k}");
    }
}
