//! The allocation-free 3×3 eigenvalue kernel (the route `verify_poles` uses) against nalgebra's
//! general real Schur decomposition, the independent oracle (DESIGN §4: every fast path has an
//! oracle).
#![allow(clippy::needless_range_loop)] // index loops over fixed 3×3 arrays read clearer

use bks_observer_tuning::eigen3::{eigenvalues_3x3, eigenvalues_3x3_with_steps};
use bks_observer_tuning::poles::{
    eigenvalues_3x3_nalgebra, eigenvalues_balanced, eigenvalues_balanced_nalgebra,
    max_pole_distance, SCHUR_MAX_ITERATIONS,
};
use bks_observer_tuning::{
    balanced_transition_matrix, closed_form_poles, eigenvalue_poles, eigenvalue_poles_nalgebra,
    Error, Gains, C64,
};
use nalgebra::Matrix3;
use proptest::prelude::*;

/// Backward error of either route, ‖E‖_F ≤ BACKWARD·‖A‖_F: both compute the eigenvalues of A + E
/// through orthogonal similarities of a 3×3 — one Givens rotation and ≤ 2 reflections per Francis
/// step, each ≲ 6·3·ε‖H‖ (Wilkinson's bound for a Householder of size 3, applied from both sides),
/// ≲ 5 steps on average — and a stable 2×2 standardisation: 256ε covers it with room (the same
/// constant the pole tests use).
const BACKWARD: f64 = 256.0 * f64::EPSILON;

/// Frobenius norm of a real 3×3.
fn frob(a: &Matrix3<f64>) -> f64 {
    a.iter().map(|v| v * v).sum::<f64>().sqrt()
}

/// ‖adj(zI − A)‖_F: the 2×2 minors of zI − A (the cofactors up to sign and transposition).
fn adjugate_norm(a: &Matrix3<f64>, z: C64) -> f64 {
    let m = |i: usize, j: usize| {
        if i == j {
            z - a[(i, j)]
        } else {
            C64::new(-a[(i, j)], 0.0)
        }
    };
    let mut sum = 0.0;
    for i in 0..3 {
        for j in 0..3 {
            let (r0, r1) = ((i + 1) % 3, (i + 2) % 3);
            let (c0, c1) = ((j + 1) % 3, (j + 2) % 3);
            let minor = m(r0, c0) * m(r1, c1) - m(r0, c1) * m(r1, c0);
            sum += minor.norm_sqr();
        }
    }
    sum.sqrt()
}

/// Optimal matching distance between two sets of three (over all 6 pairings).
fn matching_distance(a: &[C64; 3], b: &[C64; 3]) -> f64 {
    const PERMS: [[usize; 3]; 6] = [
        [0, 1, 2],
        [0, 2, 1],
        [1, 0, 2],
        [1, 2, 0],
        [2, 0, 1],
        [2, 1, 0],
    ];
    PERMS
        .iter()
        .map(|p| (0..3).map(|i| (a[i] - b[p[i]]).norm()).fold(0.0, f64::max))
        .fold(f64::INFINITY, f64::min)
}

/// Forward error bound for the eigenvalues of A + E, ‖E‖_F ≤ η = BACKWARD·‖A‖_F, against those of
/// A (z, the oracle's, first-order accurate):
/// - first order, per eigenvalue: κᵢη with the exact condition number
///   κᵢ = ‖xᵢ‖‖yᵢ‖/|yᵢᴴxᵢ| = ‖adj(zᵢI − A)‖_F / |Πⱼ≠ᵢ(zᵢ − zⱼ)| (for a simple zᵢ,
///   adj(zᵢI − A) = p′(zᵢ)·xᵢyᵢᴴ/(yᵢᴴxᵢ)), doubled for the second-order terms; valid while 4κᵢη is
///   below half the distance to the nearest other eigenvalue;
/// - otherwise (clusters, near-defective A) Bhatia–Elsner–Krause for n = 3:
///   matching distance ≤ 4·2^(−1/3)·(‖A‖ + ‖A + E‖)^(2/3)·η^(1/3).
///
/// Two backward-stable routes then differ by at most twice this.
fn forward_bound(a: &Matrix3<f64>, z: &[C64; 3]) -> f64 {
    // The bound is homogeneous in A: evaluate it for A/‖A‖ (no under- or overflow in the minors).
    let na = frob(a);
    if na == 0.0 {
        return 0.0;
    }
    let (a, z) = (a / na, z.map(|v| v / na));
    na * unit_forward_bound(&a, &z)
}

fn unit_forward_bound(a: &Matrix3<f64>, z: &[C64; 3]) -> f64 {
    let na = frob(a);
    let eta = BACKWARD * na;
    let elsner = 4.0 * 2f64.powf(-1.0 / 3.0) * ((2.0 + BACKWARD) * na).powf(2.0 / 3.0) * eta.cbrt();
    let mut first_order = 0.0f64;
    for i in 0..3 {
        let (mut prod, mut sep) = (1.0, f64::INFINITY);
        for j in 0..3 {
            if i != j {
                let d = (z[i] - z[j]).norm();
                prod *= d;
                sep = sep.min(d);
            }
        }
        let k = adjugate_norm(a, z[i]) / prod;
        // Simple eigenvalue only if the oracle's eigenvalues are separated beyond their own
        // uncertainty (the Elsner radius); else a multiple one (adj may even vanish).
        if !(sep > 2.0 * elsner && 4.0 * k * eta < 0.5 * sep) {
            return elsner;
        }
        first_order = first_order.max(2.0 * k * eta);
    }
    first_order.min(elsner)
}

/// The oracle: nalgebra's Schur decomposition by the crate's bounded route
/// (`eigenvalues_3x3_nalgebra`: nalgebra's unbounded `complex_eigenvalues` loops forever on
/// some matrices — a stress run of this file hung 7 times in 15 000 runs of 1024 cases,
/// `nalgebra_hangs_unbounded_on_this_matrix_and_the_bounded_oracle_returns` — so it is bounded
/// and retried on the transpose).
fn nalgebra_eigenvalues(a: &Matrix3<f64>) -> Option<[C64; 3]> {
    eigenvalues_3x3_nalgebra(a).ok()
}

/// Kernel and oracle on one matrix: the kernel converges, and the two agree within 2·bound.
fn check(a: &Matrix3<f64>) -> std::result::Result<f64, TestCaseError> {
    let (kernel, steps) = eigenvalues_3x3_with_steps(a)
        .ok_or_else(|| TestCaseError::fail(format!("kernel did not converge on {a}")))?;
    // The oracle failing on both A and Aᵀ is a failure of the oracle, not of the kernel: the
    // case is skipped (never seen in 15.4 M cases).
    let Some(oracle) = nalgebra_eigenvalues(a) else {
        return Err(TestCaseError::reject(
            "nalgebra did not converge on A or its transpose",
        ));
    };
    let tol = 2.0 * forward_bound(a, &oracle);
    let d = matching_distance(&kernel, &oracle);
    prop_assert!(
        d <= tol,
        "A = {a}: kernel {kernel:?} ({steps} steps) vs nalgebra {oracle:?}: {d:e} > {tol:e}"
    );
    Ok(tol)
}

/// s ∈ (0, 1) spread over the middle and both ends: 10^u and 1 − 10^u for u ∈ [−12, −1].
fn s_strategy() -> impl Strategy<Value = f64> {
    prop_oneof![
        1e-3f64..0.999,
        (-12.0f64..-1.0).prop_map(|u| 10f64.powf(u)),
        (-12.0f64..-1.0).prop_map(|u| 1.0 - 10f64.powf(u)),
    ]
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(1024))]

    #[test]
    fn kernel_agrees_with_nalgebra_on_observer_matrices(s in s_strategy(), dt in 1e-5f64..0.1) {
        prop_assume!(s > 0.0 && s < 1.0);
        let g = Gains::from_s(s, dt).unwrap();
        check(&balanced_transition_matrix(g.gain(), g.dt()))?;
    }

    #[test]
    fn kernel_agrees_with_nalgebra_for_arbitrary_gains(
        a in -1.0f64..3.0, b in -1.0f64..5.0, c in -1.0f64..4.0, dt in 1e-5f64..0.1,
    ) {
        // Stable and unstable (α, β, γ) alike, K = [α, β/T, 2γ/T²] (49).
        check(&balanced_transition_matrix([a, b / dt, 2.0 * c / (dt * dt)], dt))?;
    }

    #[test]
    fn kernel_agrees_with_nalgebra_on_general_matrices(
        e in proptest::array::uniform9(-10.0f64..10.0), k in -300i32..300,
    ) {
        let a = Matrix3::from_row_slice(&e) * 2f64.powi(k);
        check(&a)?;
    }
}

#[test]
fn agreement_bound_is_about_1e_12_where_the_poles_are_separated() {
    // For s ∈ [0.15, 0.6] (pole separation ≳ 0.3) the derived tolerance itself is ≤ 3e-12
    // (≈ 0.7–2.6e-12; it grows as the poles cluster towards s = 1: ≈ 1e-11 at s = 0.74), and the
    // kernel also matches the closed form (SPEC §3) within it. (Measured kernel–nalgebra
    // differences on this range are ≲ 3e-15.)
    for i in 0..=90 {
        let s = 0.15 + 0.45 * i as f64 / 90.0;
        let g = Gains::from_s(s, 1e-3).unwrap();
        let a = balanced_transition_matrix(g.gain(), g.dt());
        let tol = check(&a).unwrap();
        assert!(tol <= 3e-12, "s = {s}: derived tolerance {tol:e}");
        let k = eigenvalues_3x3(&a).unwrap();
        let d = matching_distance(&k, &closed_form_poles(s).unwrap());
        assert!(d <= tol, "s = {s}: kernel vs closed form {d:e} > {tol:e}");
    }
}

#[test]
fn kernel_never_needs_the_fallback_on_the_design_range() {
    for i in 1..20_000 {
        let s = i as f64 / 20_000.0;
        let g = Gains::from_s(s, 1e-3).unwrap();
        let a = balanced_transition_matrix(g.gain(), g.dt());
        assert!(eigenvalues_3x3(&a).is_some(), "s = {s}");
    }
}

#[test]
fn special_matrices() {
    let z = |re: f64, im: f64| C64::new(re, im);
    let cases: [(Matrix3<f64>, [C64; 3]); 5] = [
        (Matrix3::zeros(), [z(0.0, 0.0); 3]),
        (
            Matrix3::from_diagonal(&nalgebra::Vector3::new(3.0, -1.0, 0.5)),
            [z(3.0, 0.0), z(-1.0, 0.0), z(0.5, 0.0)],
        ),
        // The cyclic permutation: plain QR does not converge on it without exceptional shifts.
        (
            Matrix3::new(0.0, 0.0, 1.0, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0),
            [
                z(1.0, 0.0),
                z(-0.5, 0.75f64.sqrt()),
                z(-0.5, -(0.75f64.sqrt())),
            ],
        ),
        // Upper triangular.
        (
            Matrix3::new(2.0, 5.0, -7.0, 0.0, -3.0, 4.0, 0.0, 0.0, 1.0),
            [z(2.0, 0.0), z(-3.0, 0.0), z(1.0, 0.0)],
        ),
        // Rotation by 90° about the z axis.
        (
            Matrix3::new(0.0, -1.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0),
            [z(0.0, 1.0), z(0.0, -1.0), z(1.0, 0.0)],
        ),
    ];
    for (a, want) in cases {
        let got = eigenvalues_3x3(&a).unwrap();
        let d = matching_distance(&got, &want);
        assert!(d <= 16.0 * f64::EPSILON * frob(&a).max(1.0), "{a}: {got:?}");
    }
    // The Jordan block F′ = [[1,1,1],[0,1,2],[0,0,1]] (the observer at s = 1): a triple 1.
    let f = Matrix3::new(1.0, 1.0, 1.0, 0.0, 1.0, 2.0, 0.0, 0.0, 1.0);
    let got = eigenvalues_3x3(&f).unwrap();
    assert!(matching_distance(&got, &[z(1.0, 0.0); 3]) <= forward_bound(&f, &[z(1.0, 0.0); 3]));
    let mut bad = f;
    bad[(1, 2)] = f64::NAN;
    assert!(eigenvalues_3x3(&bad).is_none());
    bad[(1, 2)] = f64::INFINITY;
    assert!(eigenvalues_3x3(&bad).is_none());
}

#[test]
fn nalgebra_hangs_unbounded_on_this_matrix_and_the_bounded_oracle_returns() {
    // Found by a stress run (2026-12-24): nalgebra 0.34's unbounded Schur iteration never
    // returned on this matrix (times 2^k for k = 0, ±279, 100, 278, 280); the kernel converges.
    let bits: [u64; 9] = [
        0x400468b2b583458d,
        0xc022099dd446b8ad,
        0x400a01419f8fdc11,
        0x3ff4b9a0f91571de,
        0x3ff7e2d6b72d3b2f,
        0xbfe0be0d6a0353a2,
        0x4017bfe20b74b84c,
        0xc020cb6b1e1ed7e8,
        0x40149a68072110b7,
    ];
    let e: Vec<f64> = bits.iter().map(|&b| f64::from_bits(b)).collect();
    for k in [0, 279, -279] {
        let a = Matrix3::from_row_slice(&e) * 2f64.powi(k);
        // bounded: returns (here None on A itself)
        assert!(
            nalgebra::Schur::try_new(a, f64::EPSILON, SCHUR_MAX_ITERATIONS).is_none(),
            "k = {k}: nalgebra converged on A after all"
        );
        // the transposed retry answers, and the kernel agrees with it within the bound
        let e = eigenvalues_3x3_nalgebra(&a).expect("the transpose converges");
        check(&a).unwrap();
        if k == 0 {
            let kernel = eigenvalues_3x3(&a).unwrap();
            assert!(
                max_pole_distance(&e, &kernel) < 1e-12,
                "{e:?} vs {kernel:?}"
            );
        }
    }
}

#[test]
fn every_eigenvalue_route_returns_on_non_finite_gains() {
    for k in [[f64::NAN, 0.1, 0.01], [0.5, f64::INFINITY, 0.0]] {
        let p = eigenvalues_balanced(k, 1e-3);
        assert!(
            p.iter().all(|z| !z.re.is_finite() || !z.im.is_finite()),
            "{p:?}"
        );
        // bounded: it returns, with the typed error or with non-finite poles
        match eigenvalues_balanced_nalgebra(k, 1e-3) {
            Err(Error::SchurNotConverged { iterations }) => {
                assert_eq!(iterations, SCHUR_MAX_ITERATIONS)
            }
            Ok(p) => assert!(p.iter().any(|z| !z.re.is_finite() || !z.im.is_finite())),
            Err(e) => panic!("{e}"),
        }
    }
}

#[test]
fn the_nalgebra_route_agrees_with_the_kernel_on_the_design_range() {
    let mut worst: f64 = 0.0;
    for i in 1..1000 {
        let g = Gains::from_s(i as f64 / 1000.0, 1e-3).unwrap();
        let n = eigenvalue_poles_nalgebra(&g).unwrap();
        let k = eigenvalue_poles(&g);
        worst = worst.max(max_pole_distance(&n, &k));
    }
    eprintln!("worst kernel vs nalgebra distance on s = 0.001 … 0.999: {worst:e}");
    assert!(worst < 1e-11, "{worst:e}"); // measured 1.2e-13 (2026-12-24)
}
