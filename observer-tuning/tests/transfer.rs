//! Transfer functions (55): DC gains, the (z−1)³ factor, the erratum in (54), agreement with
//! H·z(zI−A)⁻¹K evaluated by nalgebra, and iterating the observer = filtering with the
//! coefficients.
#![allow(clippy::needless_range_loop)] // index loops over fixed 3- and 4-vectors read clearer

use bks_observer_tuning::transfer::{
    paper_position_transfer_55, paper_position_transfer_55_as_printed,
};
use bks_observer_tuning::{transition_matrix, AbgObserver, Gains, TransferFunction, C64};
use nalgebra::{Matrix3, Vector3};
use proptest::prelude::*;
use rand::{rngs::StdRng, Rng, SeedableRng};

/// Coefficients are sums of ≤ 4 rounded terms of size ≤ 8 (dimensionless): 64ε covers them.
const COEFF_TOL: f64 = 64.0 * f64::EPSILON;

fn design(s: f64) -> Gains {
    Gains::from_s(s, 1e-3).unwrap()
}

/// DC gains (SPEC §3: G_θ(1) = 1; the differentiating outputs 0) to 1e-14 for s on a grid in
/// (0, 1) up to 1 − 1e-9 and for λ over SPEC's whole range [1e-12, 1e12]. The old test allowed
/// 64ε/γ (3e-3 at λ = 1e-12) and stopped at s = 0.99: it absorbed the cancellation of ΣN/ΣD
/// over z-coefficients (2e-4 at λ = 1e-12); in w = z − 1 the ratio is 2γ/2γ.
#[test]
fn dc_gains() {
    const DC_TOL: f64 = 1e-14;
    let mut designs: Vec<Gains> = (1..1000).map(|i| design(i as f64 / 1000.0)).collect();
    designs.extend((1..=9).map(|k| design(1.0 - 10f64.powi(-k))));
    designs
        .extend((0..=240).map(|i| {
            Gains::from_tracking_index(10f64.powf(-12.0 + 0.1 * i as f64), 1e-3).unwrap()
        }));
    for g in &designs {
        let dt = g.dt();
        for (name, err) in [
            ("θ̂", TransferFunction::position(g).dc_gain() - 1.0),
            ("θ̃", TransferFunction::predicted_position(g).dc_gain() - 1.0),
            ("ω̂", dt * TransferFunction::velocity(g).dc_gain()),
            ("â", dt * dt * TransferFunction::acceleration(g).dc_gain()),
            ("ω̃", dt * TransferFunction::predicted_velocity(g).dc_gain()),
            (
                "ã",
                dt * dt * TransferFunction::predicted_acceleration(g).dc_gain(),
            ),
            ("1 − θ̂", TransferFunction::tracking_error(g).dc_gain()),
        ] {
            assert!(err.abs() <= DC_TOL, "{name}: s = {}, error {err:e}", g.s());
        }
    }
}

#[test]
fn one_minus_g_theta_has_a_triple_zero_at_one() {
    for i in 1..100 {
        let s = i as f64 / 100.0;
        let g = design(s);
        let p = TransferFunction::position(&g);
        let (n, d) = (p.num(), p.den());
        // 1 − N/D = (D − N)/D; D − N must be s²(z³ − 3z² + 3z − 1).
        let want = [1.0, -3.0, 3.0, -1.0].map(|c| c * s * s);
        for k in 0..4 {
            assert!(
                (d[k] - n[k] - want[k]).abs() <= COEFF_TOL,
                "s = {s}, k = {k}"
            );
        }
        let e = TransferFunction::tracking_error(&g);
        for k in 0..4 {
            assert!((e.num()[k] - want[k]).abs() <= COEFF_TOL);
        }
    }
}

#[test]
fn paper_55_over_corrected_54_is_g_theta_and_has_unit_dc_gain() {
    for i in 1..100 {
        let s = i as f64 / 100.0;
        let g = design(s);
        let ours = TransferFunction::position(&g);
        let paper = paper_position_transfer_55(s, 1e-3);
        let lead = paper.den()[0];
        for k in 0..4 {
            assert!(
                (paper.num()[k] / lead - ours.num()[k]).abs() <= COEFF_TOL,
                "s = {s}"
            );
            assert!(
                (paper.den()[k] / lead - ours.den()[k]).abs() <= COEFF_TOL,
                "s = {s}"
            );
        }
        // ΣR = −2(1−s)³: relative rounding of the ratio ~ COEFF_TOL / (1−s)³.
        let tol = COEFF_TOL / (1.0 - s).powi(3);
        assert!(
            (paper.dc_gain() - 1.0).abs() <= tol,
            "s = {s}: {}",
            paper.dc_gain()
        );
    }
}

/// Documents the erratum: with the printed constant s³+s³ in (54), G_θ(1) =
/// 2(1−s)²/(2(1−s)² + s²) ≠ 1 (derived by hand: ΣN = ΣR = −2(1−s)³, and the printed ΣR adds
/// −s²(1−s)).
#[test]
fn typo_in_54_breaks_unit_dc_gain() {
    for i in 1..100 {
        let s = i as f64 / 100.0;
        let printed = paper_position_transfer_55_as_printed(s, 1e-3).dc_gain();
        let u = 1.0 - s;
        let want = 2.0 * u * u / (2.0 * u * u + s * s);
        assert!(
            (printed - want).abs() <= 1e-10,
            "s = {s}: {printed} vs {want}"
        );
        assert!((printed - 1.0).abs() >= 0.5 * (1.0 - want), "s = {s}");
        assert!((printed - 1.0).abs() > 1e-5);
    }
}

/// G(z) = z·(zI − A)⁻¹K (filtered) and F·(zI − A)⁻¹K (predicted), A = (I−KH)F, solved by nalgebra
/// in complex arithmetic. Tolerance 64ε·cond(zI − A) in the balanced state [θ, Tω, T²a/2].
#[test]
fn coefficients_match_the_state_space_resolvent() {
    let mut rng = StdRng::seed_from_u64(7);
    for _ in 0..200 {
        let s = rng.random_range(0.01..0.99);
        let dt = 10f64.powf(rng.random_range(-5.0..-1.0));
        let g = Gains::from_s(s, dt).unwrap();
        let z = C64::from_polar(
            rng.random_range(0.3..2.0),
            rng.random_range(0.0..std::f64::consts::PI),
        );
        let a = transition_matrix(g.gain(), dt);
        let dsc = [1.0, dt, 0.5 * dt * dt]; // x' = diag(dsc)·x
        let ab = Matrix3::from_fn(|i, j| C64::new(a[(i, j)] * dsc[i] / dsc[j], 0.0));
        let k = g.gain();
        let kb = Vector3::from_fn(|i, _| C64::new(k[i] * dsc[i], 0.0));
        let m = Matrix3::from_diagonal_element(z) - ab;
        let inv = m.try_inverse().expect("z is not a pole");
        let cond = m.norm() * inv.norm();
        let x = inv * kb; // (zI − A)⁻¹K in balanced units
        let fb =
            Matrix3::new(1.0, 1.0, 1.0, 0.0, 1.0, 2.0, 0.0, 0.0, 1.0).map(|v| C64::new(v, 0.0));
        let xp = fb * x;
        let tol = 64.0 * f64::EPSILON * cond;
        let cases: [(TransferFunction, C64); 6] = [
            (TransferFunction::position(&g), x[0] * z),
            (TransferFunction::velocity(&g), x[1] * z / dt),
            (
                TransferFunction::acceleration(&g),
                x[2] * z * 2.0 / (dt * dt),
            ),
            (TransferFunction::predicted_position(&g), xp[0]),
            (TransferFunction::predicted_velocity(&g), xp[1] / dt),
            (
                TransferFunction::predicted_acceleration(&g),
                xp[2] * 2.0 / (dt * dt),
            ),
        ];
        for (i, (tf, want)) in cases.iter().enumerate() {
            let got = tf.eval(z);
            assert!(
                (got - want).norm()
                    <= tol
                        * want.norm().max(
                            x.norm() * 2.0 / (dt * dt)
                                * if i % 3 == 0 {
                                    dt * dt
                                } else if i % 3 == 1 {
                                    dt
                                } else {
                                    1.0
                                }
                        ),
                "case {i}, s = {s}, dt = {dt}, z = {z}: {got} vs {want}"
            );
        }
    }
}

#[test]
fn frequency_response_and_zeros() {
    let g = design(0.55);
    let p = TransferFunction::position(&g);
    assert!((p.frequency_response(0.0) - C64::new(p.dc_gain(), 0.0)).norm() <= 1e-15);
    let nyq = std::f64::consts::PI / g.dt();
    assert!((p.frequency_response(nyq) - p.eval(C64::new(-1.0, 0.0))).norm() <= 1e-12);
    for tf in [
        TransferFunction::position(&g),
        TransferFunction::velocity(&g),
        TransferFunction::acceleration(&g),
        TransferFunction::predicted_velocity(&g),
    ] {
        let n = tf.num();
        for z in tf.zeros() {
            let v = ((z * n[0] + n[1]) * z + n[2]) * z + n[3];
            let scale = n.iter().map(|c| c.abs()).sum::<f64>();
            assert!(v.norm() <= 1e-7 * scale, "zero {z} of {n:?}: residual {v}");
        }
    }
    // â/θ = 2γ z(z−1)²/(T²D): zeros 0, 1, 1 (double: √ε accuracy).
    let mut z = TransferFunction::acceleration(&g).zeros();
    z.sort_by(|a, b| a.re.total_cmp(&b.re));
    assert_eq!(z.len(), 3);
    assert!(z[0].norm() <= 1e-12 && (z[1] - 1.0).norm() <= 1e-7 && (z[2] - 1.0).norm() <= 1e-7);
    // θ̂/θ: z = 0 and the roots of αz² + (β+γ−2α)z + (α−β+γ).
    assert!(TransferFunction::position(&g)
        .zeros()
        .iter()
        .any(|z| z.norm() <= 1e-14));
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(32))]

    /// Iterating the observer (known input 0) from rest equals filtering the measurement with the
    /// transfer-function coefficients: both are exact arithmetic on the same linear system, so the
    /// difference is accumulated rounding. Each step's rounding (~ε·scale) is carried forward by
    /// the impulse response, whose poles have modulus ≤ ρ = √s, so the sum is bounded by
    /// ~ c·ε·scale·Σ k ρᵏ ~ c·ε·scale/(1−ρ)²: ≤ 1e-12 of the signal for s ≲ 0.9, growing as s → 1.
    #[test]
    fn iterating_the_observer_equals_filtering(s in 0.05f64..0.95, seed in 0u64..1000) {
        let dt = 1e-3;
        let g = Gains::from_s(s, dt).unwrap();
        let mut rng = StdRng::seed_from_u64(seed);
        let y: Vec<f64> = (0..2000).map(|k| (k as f64 * 0.01).sin() + rng.random_range(-0.1..0.1)).collect();
        let mut obs = AbgObserver::new(g);
        let mut est = [vec![], vec![], vec![], vec![], vec![], vec![]];
        for &m in &y {
            // predicted x̃(k) = F x̂(k−1)
            let (p, v, a) = (obs.position(), obs.velocity(), obs.residual_acceleration());
            est[3].push(p + dt * v + 0.5 * dt * dt * a);
            est[4].push(v + dt * a);
            est[5].push(a);
            obs.step(m, 0.0);
            est[0].push(obs.position());
            est[1].push(obs.velocity());
            est[2].push(obs.residual_acceleration());
        }
        let tfs = [
            TransferFunction::position(&g), TransferFunction::velocity(&g),
            TransferFunction::acceleration(&g), TransferFunction::predicted_position(&g),
            TransferFunction::predicted_velocity(&g), TransferFunction::predicted_acceleration(&g),
        ];
        for (i, tf) in tfs.iter().enumerate() {
            let mut out = vec![0.0; y.len()];
            tf.filter(&y, &mut out);
            let scale = est[i].iter().fold(0.0f64, |m, v| m.max(v.abs()));
            let diff = est[i].iter().zip(&out).fold(0.0f64, |m, (a, b)| m.max((a - b).abs()));
            let rho = s.sqrt();
            let tol = 1e-12f64.max(64.0 * f64::EPSILON / ((1.0 - rho) * (1.0 - rho)));
            prop_assert!(diff <= tol * scale, "output {i}: diff {diff:e}, scale {scale:e}");
        }
    }
}
