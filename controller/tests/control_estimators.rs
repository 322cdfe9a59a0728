//! Estimators against known signals (SPEC §3–4). The plant is the exact double integrator
//! q̈ = u + D(t) with a known ZOH input u, integrated in closed form per period (exact for
//! constant D; for D linear in time within a period the T³/6 term is included), measured
//! exactly. Expected values come from first principles (the α-β-γ error recursion
//! e(k) = (I − KH)(F e(k−1) + w), solved here with a 3×3 linear solve) and from the operators
//! crate's closed-form moments — never from the code under test.

use bks_controller::estimator::{
    BksSmooth, BksSmoothConfig, DisturbanceEstimator, EstimatorInput, RestartRule, WindowWeights,
};
use bks_controller::observer::AbgBank;
use bks_operators::{moments, Operator, OperatorSpec, SampleWeights};

const T: f64 = 1e-3;

/// Runs the α-β-γ bank (1 joint) on q̈ = u + D(t), returns (t_k, d̂_k, D(t_k)) for k = 0..steps.
fn run_abg(s: f64, steps: usize, d: impl Fn(f64) -> f64) -> Vec<(f64, f64, f64)> {
    let mut bank = AbgBank::new(1, s, T).unwrap();
    let (mut q, mut v) = (0.3, -0.2);
    let u = |t: f64| 2.0 * (3.0 * t).sin();
    bank.start(&[q], &[v]);
    let mut out = vec![(0.0, bank.residual(0), d(0.0))];
    for k in 1..=steps {
        let t0 = (k - 1) as f64 * T;
        let (uk, d0, d1) = (u(t0), d(t0), d(t0 + T));
        let c = (d1 - d0) / T; // D linear over the period (exact for constant and ramp D)
        q += T * v + 0.5 * T * T * (uk + d0) + c * T * T * T / 6.0;
        v += T * (uk + d0) + 0.5 * c * T * T;
        bank.step(&[q], &[uk]);
        out.push((k as f64 * T, bank.residual(0), d(k as f64 * T)));
    }
    out
}

/// Steady-state lag τ (s) of the residual-acceleration estimate for a ramp D = c t:
/// e* = (I − (I−KH)F)⁻¹ (I−KH) w with w = c[T³/6, T²/2, T], τ = e*_3 / c.
fn abg_lag(s: f64) -> f64 {
    let (a, b, g) = (
        1.0 - s * s,
        2.0 * (1.0 - s).powi(2),
        (1.0 - s).powi(3) / (1.0 + s),
    );
    let k = [a, b / T, 2.0 * g / (T * T)];
    let f = [[1.0, T, 0.5 * T * T], [0.0, 1.0, T], [0.0, 0.0, 1.0]];
    // (I − KH): rows i: e_i − k_i e_0
    let ikh = |x: [f64; 3]| [x[0] - k[0] * x[0], x[1] - k[1] * x[0], x[2] - k[2] * x[0]];
    let w = ikh([T * T * T / 6.0, T * T / 2.0, T]);
    // M = I − (I−KH)F, columns by applying to unit vectors
    let mut m = [[0.0; 3]; 3];
    for j in 0..3 {
        let col_f = [f[0][j], f[1][j], f[2][j]];
        let c = ikh(col_f);
        for i in 0..3 {
            m[i][j] = if i == j { 1.0 } else { 0.0 } - c[i];
        }
    }
    // Cramer's rule for the third component.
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

#[test]
fn constant_disturbance_error_decays_at_the_pole_radius_sqrt_s() {
    // Expected rate: the error obeys e(k) = (I−KH)F e(k−1), poles s and a complex pair of
    // modulus √s (s > 7 − 4√3), so ln|err| falls by ln √s per step. The envelope
    // E(k) = max_{i≥k}|err_i| deviates from a straight line by at most one oscillation period
    // P = 2π/θ (θ the pair's argument) of decay, so the least-squares slope over a range of R
    // steps is within a relative 2P/R of ln √s.
    for s in [0.3, 0.55, 0.8] {
        let dconst = 7.5;
        let r = run_abg(s, 3000, |_| dconst);
        let err: Vec<f64> = r.iter().map(|(_, dh, d)| (dh - d).abs() / dconst).collect();
        let mut env = err.clone();
        for k in (0..env.len() - 1).rev() {
            env[k] = env[k].max(env[k + 1]);
        }
        let k1 = env.iter().position(|&e| e < 1e-2).unwrap();
        // Floor: rounding of q (|q| ≲ 1) amplified by K₃ = 2γ/T² gives ≈ K₃·ε ≈ 1e-11 absolute.
        let k2 = env.iter().position(|&e| e < 1e-9).unwrap();
        let pts: Vec<(f64, f64)> = (k1..k2).map(|k| (k as f64, env[k].ln())).collect();
        let nn = pts.len() as f64;
        let (mx, my) = (
            pts.iter().map(|p| p.0).sum::<f64>() / nn,
            pts.iter().map(|p| p.1).sum::<f64>() / nn,
        );
        let slope = pts.iter().map(|p| (p.0 - mx) * (p.1 - my)).sum::<f64>()
            / pts.iter().map(|p| (p.0 - mx).powi(2)).sum::<f64>();
        let expected = s.sqrt().ln();
        let re = -(s * s - 6.0 * s + 1.0) / (2.0 * (1.0 + s));
        let im = (1.0 - s) * (14.0 * s - s * s - 1.0).sqrt() / (2.0 * (1.0 + s));
        let period = 2.0 * std::f64::consts::PI / im.atan2(re);
        let tol = 2.0 * period / (k2 - k1) as f64;
        println!("s {s}: slope {slope:.5} expected ln√s {expected:.5} (tol {tol:.3}), 1e-9 after {k2} steps");
        assert!(((slope - expected) / expected).abs() < tol, "s {s}");
    }
}

#[test]
fn slow_sinusoid_error_is_the_lag_amplitude_a_omega_tau() {
    // Expected: for D = A sin ωt with ωτ ≪ 1, d̂(t) ≈ D(t − τ), τ the ramp lag of abg_lag(s),
    // so the steady error amplitude is Aωτ(1 + O(ωτ)); tolerance 2ωτ + ωT (second-order term and
    // the sampling of the maximum). τ grows with s: the error shrinks as s decreases.
    let (a, w) = (10.0, 2.0 * std::f64::consts::PI * 0.5);
    let mut prev = 0.0;
    for s in [0.3, 0.55, 0.8] {
        let r = run_abg(s, 6000, |t| a * (w * t).sin());
        let amp = r[2000..]
            .iter()
            .map(|(_, dh, d)| (dh - d).abs())
            .fold(0.0, f64::max);
        let tau = abg_lag(s);
        let expected = a * w * tau;
        let tol = 2.0 * w * tau + w * T;
        println!(
            "s {s}: lag {:.3} ms, amplitude {amp:.5e} expected {expected:.5e}",
            tau * 1e3
        );
        assert!(
            ((amp - expected) / expected).abs() < tol,
            "s {s}: {amp} vs {expected}"
        );
        assert!(amp > prev);
        prev = amp;
    }
}

fn smooth_cfg(window: usize) -> BksSmoothConfig {
    BksSmoothConfig {
        window,
        min_window: 7,
        rule: RestartRule::Never,
        ..BksSmoothConfig::default()
    }
}

#[test]
fn window_weights_equal_sample_weights_of_the_operators_crate() {
    let op = Operator::new(OperatorSpec::bks_paper()).unwrap();
    let x = 13.0 / 14.0;
    let ww = WindowWeights::new(&op, 7, 50, x).unwrap();
    for m in [7, 20, 42, 50] {
        let mut sw = SampleWeights::new(&op, m).unwrap();
        let mut w = vec![0.0; m];
        sw.weights_into(x, &mut w).unwrap();
        for (a, b) in ww.weights(m).iter().zip(&w) {
            // Both are sums of ≤ 2(n+1)·m products of O(1) terms.
            assert!((a - b).abs() < 64.0 * f64::EPSILON * m as f64, "m {m}");
        }
        assert!(ww.weights(m).iter().all(|&v| v >= 0.0));
        assert!((ww.dc_gain(m) - 1.0).abs() < 16.0 * f64::EPSILON * m as f64);
    }
}

#[test]
fn bks_smooth_on_a_slow_sinusoid_adds_the_first_moment_lag() {
    // Expected: the smoother's lag is (m − 1)(1 − K(e₁; x))·T with K(e₁; x) the BKS first moment
    // in closed form (operators crate, SPEC §2.3); total amplitude Aω(τ_abg + τ_bks), same
    // tolerance rule as above with τ = τ_abg + τ_bks plus the FIR's second moment
    // ω·μ₂/(2τ) where μ₂ ≤ ((m − 1)T)²/4.
    let (a, w, s) = (10.0, 2.0 * std::f64::consts::PI * 0.5, 0.55);
    let op = Operator::new(OperatorSpec::bks_paper()).unwrap();
    let x = 13.0 / 14.0;
    let k1 = moments::closed_form(&op, 1, x).unwrap().unwrap();
    let r = run_abg(s, 6000, |t| a * (w * t).sin());
    let mut prev = 0.0;
    for m in [21usize, 42, 84] {
        let mut est = BksSmooth::new(&smooth_cfg(m), 1).unwrap();
        let mut out = [0.0];
        let mut amp: f64 = 0.0;
        for (k, (_, dh, d)) in r.iter().enumerate() {
            est.update(
                &EstimatorInput {
                    raw: &[*dh],
                    s1: &[1.0],
                },
                &mut out,
            );
            if k >= 2000 {
                amp = amp.max((out[0] - d).abs());
            }
        }
        let tau = abg_lag(s) + (m - 1) as f64 * (1.0 - k1) * T;
        let expected = a * w * tau;
        let span = (m - 1) as f64 * T;
        let tol = 2.0 * w * tau + w * T + w * span * span / (8.0 * tau);
        println!(
            "m {m}: lag {:.3} ms amplitude {amp:.4e} expected {expected:.4e} tol {tol:.3}",
            tau * 1e3
        );
        assert!(((amp - expected) / expected).abs() < tol, "m {m}");
        assert!(amp > prev);
        prev = amp;
    }
}

#[test]
fn bks_smooth_of_a_constant_is_exact_after_the_transient() {
    // Unit DC gain: once the α-β-γ transient (≤ 1e-9 after ~150 steps at s = 0.55, test above)
    // has left the window, D̂ = D up to rounding (m additions of O(D) terms).
    let r = run_abg(0.55, 600, |_| -4.0);
    let mut est = BksSmooth::new(&smooth_cfg(42), 1).unwrap();
    let mut out = [0.0];
    for (k, (_, dh, d)) in r.iter().enumerate() {
        est.update(
            &EstimatorInput {
                raw: &[*dh],
                s1: &[1.0],
            },
            &mut out,
        );
        if k > 300 {
            assert!(
                (out[0] - d).abs() < 1e-9 * d.abs(),
                "k {k}: {} vs {d}",
                out[0]
            );
        }
    }
}

#[test]
fn stancu_paper_operator_works_as_a_window_smoother() {
    // Stancu (34) nodes (k + 0.7)/6.1 leave [0, 1]; the window spans [0, 6.7/6.1] instead.
    let cfg = BksSmoothConfig {
        operator: bks_controller::estimator::stancu_paper(),
        ..smooth_cfg(42)
    };
    let est = BksSmooth::new(&cfg, 1).unwrap();
    let w = est.weights();
    assert!((w.domain().1 - 6.7 / 6.1).abs() < 1e-15);
    assert!(w.weights(42).iter().all(|&v| v >= 0.0));
    assert!((w.dc_gain(42) - 1.0).abs() < 1e-13);
}

#[test]
fn restart_rules_fire_on_crossings_and_boundary_exits() {
    let s1 = [0.5, 0.2, -0.1, -0.3, 0.05, 0.4, 0.3];
    for (rule, expected) in [
        (RestartRule::Never, 0usize),
        (RestartRule::SurfaceCrossing, 2),
        (RestartRule::BoundaryLayer { phi: 0.25 }, 2),
    ] {
        let cfg = BksSmoothConfig {
            rule,
            window: 10,
            min_window: 2,
            ..BksSmoothConfig::default()
        };
        let mut est = BksSmooth::new(&cfg, 1).unwrap();
        let mut out = [0.0];
        for v in s1 {
            est.update(
                &EstimatorInput {
                    raw: &[1.0],
                    s1: &[v],
                },
                &mut out,
            );
        }
        assert_eq!(est.restarts(0), expected, "{rule:?}");
    }
    assert!(BksSmooth::new(
        &BksSmoothConfig {
            rule: RestartRule::BoundaryLayer { phi: -1.0 },
            ..BksSmoothConfig::default()
        },
        1
    )
    .is_err());
    assert!(BksSmooth::new(
        &BksSmoothConfig {
            min_window: 1,
            ..BksSmoothConfig::default()
        },
        1
    )
    .is_err());
    assert!(BksSmooth::new(
        &BksSmoothConfig {
            eval_x: Some(1.5),
            ..BksSmoothConfig::default()
        },
        1
    )
    .is_err());
}

#[test]
fn bks_adaptive_converges_to_a_constant_in_the_ideal_loop() {
    // Scalar ideal loop ë = −K_d ė − K_p e + D − D̂ (Table 2 gains, exact state, Euler at T),
    // s₁ = ė + μ_d e, projection law, no restarts, window T_w = 1000 s. The linearised loop
    // s³ + K_d s² + (K_p + g)s + g μ_d, g = γ|Z|², is Hurwitz for every g > 0 (Routh:
    // K_d(K_p + g) > g μ_d since K_d > μ_d), so the start-up transient dies out (slowest rate
    // ≥ 2 s⁻¹: e^{−24} after 12 s). What remains is the tracking of the slow basis drift:
    // d(ŴᵀZ)/dt ⊃ ŴᵀŻ with |Ż| ≤ n/T_w per component and |Ŵ_i − D| ≤ 2D, which the integral
    // action follows with the ramp error δ = K_p·ḋ/(g μ_d), g ≥ γ/2 on the visited τ ≤ 0.012:
    // |D − D̂| ≤ K_p (n/T_w)(2D)(n+1)/(γ/2 · μ_d) ≈ 7e-4 (asserted).
    use bks_controller::estimator::{BksAdaptive, BksAdaptiveConfig, WeightLaw};
    let cfg = BksAdaptiveConfig {
        gamma: 2000.0,
        law: WeightLaw::Projection { bound: 100.0 },
        window: 1_000_000,
        rule: RestartRule::Never,
        ..BksAdaptiveConfig::default()
    };
    let mut est = BksAdaptive::new(&cfg, 1).unwrap();
    let (kp, kd, mu, d) = (14.0, 10.0, 5.0, 3.0);
    let (mut e, mut ed, mut dh) = (0.05, 0.0, [0.0]);
    for _ in 0..12_000 {
        let s1 = ed + mu * e;
        est.update(
            &EstimatorInput {
                raw: &[0.0],
                s1: &[s1],
            },
            &mut dh,
        );
        let a = -kd * ed - kp * e + d - dh[0];
        e += T * ed;
        ed += T * a;
    }
    println!("D̂ = {} (D = {d}), e = {e:e}", dh[0]);
    let bound = kp * (6.0 / 1000.0) * (2.0 * d) * 7.0 / (0.5 * 2000.0 * mu);
    assert!((dh[0] - d).abs() < bound, "{} vs bound {bound}", dh[0]);
    assert!(BksAdaptive::new(
        &BksAdaptiveConfig {
            gamma: -1.0,
            ..cfg.clone()
        },
        1
    )
    .is_err());
    assert!(BksAdaptive::new(
        &BksAdaptiveConfig {
            law: WeightLaw::Leakage { sigma: f64::NAN },
            ..cfg
        },
        1
    )
    .is_err());
}
