//! The estimators of issue 13 against known signals: `bks-predict` and `lsq-predict` (zero
//! steady-state lag on a linear-in-time D), `boxcar` (lag = its closed form), `bks-composite`
//! (converges on a constant D). The plant is the exact double integrator q̈ = u + D(t) with a known
//! ZOH input, integrated in closed form per period (exact for D linear in time), measured exactly;
//! expected values come from first principles (the α-β-γ fixed point for a ramp, solved here by
//! Cramer's rule, independently of the library's `residual_lag_samples`).

use bks_controller::estimator::{
    residual_lag_samples, BksAdaptive, BksAdaptiveConfig, DisturbanceEstimator, EstimatorInput,
    FirConfig, FirEstimator, FirKind, FirTable, RestartRule, WeightLaw,
};
use bks_controller::observer::AbgBank;

const T: f64 = 1e-3;

/// (t_k, d̂_k, D(t_k)) for k = 0..=steps of the α-β-γ bank (1 joint, design s) on q̈ = u + D.
fn run_abg(s: f64, steps: usize, d: impl Fn(f64) -> f64) -> Vec<(f64, f64, f64)> {
    let mut bank = AbgBank::new(1, s, T).unwrap();
    let (mut q, mut v) = (0.3, -0.2);
    let u = |t: f64| 2.0 * (3.0 * t).sin();
    bank.start(&[q], &[v]);
    let mut out = vec![(0.0, bank.residual(0), d(0.0))];
    for k in 1..=steps {
        let t0 = (k - 1) as f64 * T;
        let (uk, d0, d1) = (u(t0), d(t0), d(t0 + T));
        let c = (d1 - d0) / T;
        q += T * v + 0.5 * T * T * (uk + d0) + c * T * T * T / 6.0;
        v += T * (uk + d0) + 0.5 * c * T * T;
        bank.step(&[q], &[uk]);
        out.push((k as f64 * T, bank.residual(0), d(k as f64 * T)));
    }
    out
}

/// The α-β-γ ramp lag in samples by Cramer's rule on (I − (I−KH)F) ε = (I−KH) g, T = 1.
fn abg_lag_cramer(s: f64) -> f64 {
    let (a, b, g) = (
        1.0 - s * s,
        2.0 * (1.0 - s).powi(2),
        (1.0 - s).powi(3) / (1.0 + s),
    );
    let k = [a, b, 2.0 * g];
    let f = [[1.0, 1.0, 0.5], [0.0, 1.0, 1.0], [0.0, 0.0, 1.0]];
    let ikh = |x: [f64; 3]| [x[0] - k[0] * x[0], x[1] - k[1] * x[0], x[2] - k[2] * x[0]];
    let w = ikh([1.0 / 6.0, 0.5, 1.0]);
    let mut m = [[0.0; 3]; 3];
    for j in 0..3 {
        let c = ikh([f[0][j], f[1][j], f[2][j]]);
        for i in 0..3 {
            m[i][j] = if i == j { 1.0 } else { 0.0 } - c[i];
        }
    }
    let det = |m: [[f64; 3]; 3]| {
        m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1])
            - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0])
            + m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0])
    };
    let mut m3 = m;
    for i in 0..3 {
        m3[i][2] = w[i];
    }
    det(m3) / det(m)
}

fn fir(kind: FirKind, window: usize, s: f64) -> FirEstimator {
    FirEstimator::new(
        &FirConfig {
            window,
            rule: RestartRule::Never,
            s,
            ..FirConfig::new(kind)
        },
        1,
    )
    .unwrap()
}

/// Runs `est` on the raw estimates of `r`; returns D̂_k − D(t_k) for k ≥ k0.
fn errors(est: &mut dyn DisturbanceEstimator, r: &[(f64, f64, f64)], k0: usize) -> Vec<f64> {
    let mut out = [0.0];
    let mut e = Vec::new();
    for (k, (_, dh, d)) in r.iter().enumerate() {
        est.update(
            &EstimatorInput {
                raw: &[*dh],
                s1: &[1.0],
            },
            &mut out,
        );
        if k >= k0 {
            e.push(out[0] - d);
        }
    }
    e
}

#[test]
fn residual_lag_matches_the_cramer_fixed_point_and_is_2_9_samples_at_the_design_point() {
    for s in [0.1, 0.3, 0.55, 0.8, 0.95] {
        let (lib, cramer) = (residual_lag_samples(s).unwrap(), abg_lag_cramer(s));
        // Two 3×3 solves of O(1) entries: agreement to a few ulps of the result.
        assert!(
            (lib - cramer).abs() < 1e-13 * cramer.abs().max(1.0),
            "s {s}: {lib} vs {cramer}"
        );
    }
    let l = residual_lag_samples(0.55).unwrap();
    println!("ℓ_res(0.55) = {l}");
    assert!((l - 2.9).abs() < 0.05, "{l}");
    for bad in [0.0, 1.0, -0.1, f64::NAN, f64::INFINITY] {
        assert!(residual_lag_samples(bad).is_err(), "{bad}");
    }
}

#[test]
fn predictors_track_a_linear_in_time_disturbance_with_zero_steady_state_lag() {
    // D(t) = 3 + c t with c = 40 rad/s³. Without the lag correction the error would be
    // c·T·ℓ_res ≈ 0.117 rad/s² (the raw residual's lag) plus the FIR's own lag; with it the
    // steady-state error is rounding only: the residual's deviation from its ramp fixed point
    // has decayed like √s^k (e^{−150} after 500 steps), and what remains is the α-β-γ rounding
    // floor K₃ε|q| ≈ 1.2e5·2.2e-16·|q|, with |q| ≤ q_max = 0.3 + 0.2t + 1.5t² + t² + ct³/6 at
    // t = 2 s (initial state, D's constant and ramp parts, |u| ≤ 2), with the 1/(1 − √s) ≈ 4
    // accumulation, times the FIR's Σ|w_i| (printed).
    let c = 40.0;
    let r = run_abg(0.55, 2000, |t| 3.0 + c * t);
    for kind in [FirKind::BksPredict, FirKind::LsqPredict] {
        for m in [7usize, 42, 100] {
            let mut est = fir(kind, m, 0.55);
            let l1: f64 = est.table().weights(m).iter().map(|w| w.abs()).sum();
            let e = errors(&mut est, &r, 500);
            let worst = e.iter().fold(0.0_f64, |a, v| a.max(v.abs()));
            let tt: f64 = 2.0;
            let q_max = 0.3 + 0.2 * tt + 2.5 * tt * tt + c * tt.powi(3) / 6.0;
            let tol = 4.0 * 1.2e5 * f64::EPSILON * q_max * l1;
            println!("{kind:?} m {m}: max |D̂ − D| = {worst:.3e} (Σ|w| = {l1:.2}, tol {tol:.1e})");
            assert!(worst < tol, "{kind:?} m {m}: {worst}");
        }
    }
    // The same predictor built for the wrong s (its ℓ_res for s = 0.3) keeps a lag: the test
    // can tell a correct lag correction from a wrong one.
    let mut wrong = fir(FirKind::BksPredict, 42, 0.3);
    let e = errors(&mut wrong, &r, 500);
    let expect = c * T * (residual_lag_samples(0.55).unwrap() - residual_lag_samples(0.3).unwrap());
    assert!(
        (e[e.len() - 1] + expect).abs() < 1e-6,
        "{} vs {}",
        e[e.len() - 1],
        -expect
    );
}

#[test]
fn boxcar_lag_equals_its_closed_form() {
    // Weights: Σ w = 1 and lag (m − 1)/2 exactly. On a ramp the total steady lag is
    // ℓ_res + (m − 1)/2 samples, i.e. D̂ − D = −c T (ℓ_res + (m − 1)/2).
    let c = 40.0;
    let r = run_abg(0.55, 2000, |t| 3.0 + c * t);
    for m in [2usize, 7, 42, 101] {
        let t = FirTable::new(&FirConfig {
            window: m,
            min_window: 2,
            ..FirConfig::new(FirKind::Boxcar)
        })
        .unwrap();
        assert!(
            (t.lag_samples(m) - (m - 1) as f64 / 2.0).abs() < 1e-12 * m as f64,
            "m {m}"
        );
        if m >= 7 {
            let mut est = fir(FirKind::Boxcar, m, 0.55);
            let e = errors(&mut est, &r, 500);
            let expect = -c * T * (abg_lag_cramer(0.55) + (m - 1) as f64 / 2.0);
            for v in &e {
                assert!((v - expect).abs() < 1e-8, "m {m}: {v} vs {expect}");
            }
        }
    }
}

#[test]
fn bks_predict_weights_have_unit_dc_gain_and_lead_by_the_residual_lag() {
    let l = residual_lag_samples(0.55).unwrap();
    for kind in [FirKind::BksPredict, FirKind::LsqPredict] {
        let t = FirTable::new(&FirConfig::new(kind)).unwrap();
        for m in [7usize, 20, 42] {
            let w = t.weights(m);
            let dc: f64 = w.iter().sum();
            assert!((dc - 1.0).abs() < 1e-12, "{kind:?} {m}: {dc}");
            assert!(
                (t.lag_samples(m) + l).abs() < 1e-10 * m as f64,
                "{kind:?} {m}"
            );
        }
    }
    // Parameter errors name the key.
    for cfg in [
        FirConfig {
            eval_x: Some(0.0),
            ..FirConfig::new(FirKind::BksPredict)
        },
        FirConfig {
            eval_x: Some(f64::NAN),
            ..FirConfig::new(FirKind::BksPredict)
        },
        FirConfig {
            window: 3,
            ..FirConfig::new(FirKind::LsqPredict)
        },
        FirConfig {
            s: 1.0,
            ..FirConfig::new(FirKind::LsqPredict)
        },
    ] {
        assert!(FirTable::new(&cfg).is_err(), "{cfg:?}");
    }
}

#[test]
fn bks_composite_converges_on_a_constant() {
    // Scalar ideal loop ë = −K_d ė − K_p e + D − D̂ (Table 2 gains, exact state, Euler at T),
    // s₁ = ė + μ_d e, raw estimate r = D, composite defaults (κ = 0.25, projection, window 250,
    // restarts at window ends). Ŵ = D·1, e = ė = 0 is an exact equilibrium (Z is a partition of
    // unity). The prediction-error term pulls D̂ to r at a rate ≥ γκ min|Z|² ≈ 100 s⁻¹, so D̂
    // follows r up to the bias of the s₁ drive, |D̂ − r| ≈ |s₁|/(κ|Z|²); s₁ itself decays with the
    // PD loop's slow pole (s² + 10s + 14: −1.84 s⁻¹), from |s₁(0)| = 0.25 to ≈ 0.25·e^{−22} after
    // 12 s, so the bound at 12 s is |s₁(0)|e^{−1.84·12}/(κ·0.2) + rounding ≈ 1.3e-9: asserted
    // < 1e-8·D. At 1 s the same argument allows ≈ 0.8 and the printed value must lie below it.
    let (kp, kd, mu, d) = (14.0, 10.0, 5.0, 3.0);
    let run = |cfg: &BksAdaptiveConfig, steps: usize| {
        let mut est = BksAdaptive::new(cfg, 1).unwrap();
        let (mut e, mut ed, mut dh) = (0.05, 0.0, [0.0]);
        for _ in 0..steps {
            let s1 = ed + mu * e;
            est.update(
                &EstimatorInput {
                    raw: &[d],
                    s1: &[s1],
                },
                &mut dh,
            );
            let a = -kd * ed - kp * e + d - dh[0];
            e += T * ed;
            ed += T * a;
        }
        (dh[0], est.name())
    };
    let cfg = BksAdaptiveConfig::composite();
    let (dh1, name) = run(&cfg, 1000);
    assert_eq!(name, "bks-composite");
    let (dh, _) = run(&cfg, 12_000);
    let bound = 0.25 * (-1.84f64 * 12.0).exp() / (0.25 * 0.2);
    println!("bks-composite: D̂ = {dh1} after 1 s, {dh} after 12 s (D = {d}; bound {bound:.1e})");
    assert!((dh - d).abs() < 1e-8 * d, "{dh}");
    assert!(
        (dh1 - d).abs() < 0.25 * (-1.84f64).exp() / (0.25 * 0.2),
        "{dh1}"
    );
    let (plain, name) = run(
        &BksAdaptiveConfig {
            composite: None,
            ..cfg.clone()
        },
        12_000,
    );
    assert_eq!(name, "bks-adaptive");
    println!("plain law (same projection, window, restarts) after 12 s: D̂ = {plain}");
    // Why projection is the composite default (issue 13 asks for the law "with leakage"; both
    // are available, `law = "leakage"`): the same loop with leakage σ = 0.05 s⁻¹ does not reach
    // D̂ = D — the σŴ term has no equilibrium at Ŵ = D·1, and with the restarts (Ŵ ← D̂·1 every
    // 250 samples) the estimate settles on a biased periodic orbit (measured: D̂ = 3.2218 for
    // D = 3 at both 11 s and 12 s, +7.4 %). Asserted: a bias > 1 % of D that is bounded
    // (|D̂ − D| < D, UUB) and settled (11 s vs 12 s within 1e-6), while projection's is < 1e-8.
    let leak = BksAdaptiveConfig {
        law: WeightLaw::Leakage { sigma: 0.05 },
        ..cfg.clone()
    };
    let (dl, _) = run(&leak, 12_000);
    let (dl2, _) = run(&leak, 11_000);
    println!("composite with leakage σ = 0.05: D̂ = {dl} after 12 s, {dl2} after 11 s (D = {d})");
    assert!((dl - d).abs() > 0.01 * d && (dl - d).abs() < d, "{dl}");
    assert!((dl - dl2).abs() < 1e-6 * d, "{dl} vs {dl2}");
    assert!(BksAdaptive::new(
        &BksAdaptiveConfig {
            composite: Some(f64::NAN),
            ..cfg
        },
        1
    )
    .is_err());
}
