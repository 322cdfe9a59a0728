//! Fair comparison tools (issue 20): scoring on what each observer estimates, the tuning sweep
//! on synthetic costs with known optima, and the noise-gain matching.

use bks_controller::servo::{
    match_noise_gain, noise_gain, run, tune_log, KalmanConfig, ObserverSpec, ServoError,
    ServoExperiment, TvgDobConfig, TwoMassParams,
};

#[test]
fn tuning_sweep_finds_a_known_interior_optimum() {
    // cost = (ln x − ln 37)² + 1, minimum at 37, between the grid points of [1, 1000] (13 pts).
    let t = tune_log(1.0, 1000.0, 13, 60, |x| {
        Ok((x.ln() - 37f64.ln()).powi(2) + 1.0)
    })
    .unwrap();
    // Golden section in ln x: the bracket shrinks to 2·(ln 1000/12)·0.618⁶⁰ ≈ 4e-13; the
    // minimiser of a parabola is found to ~√eps in ln x (flat bottom): 1e-7 relative.
    assert!((t.knob / 37.0 - 1.0).abs() < 1e-7, "{t:?}");
    assert!(!t.at_edge);
    assert_eq!(t.evaluations, 13 + 2 + 60);
    // A non-parabolic cost with a kink: |ln x − ln 5.5|.
    let t = tune_log(0.1, 100.0, 25, 80, |x| Ok((x.ln() - 5.5f64.ln()).abs())).unwrap();
    assert!((t.knob / 5.5 - 1.0).abs() < 1e-9, "{t:?}");
}

#[test]
fn tuning_sweep_flags_an_optimum_at_the_edge_and_ignores_nan() {
    let t = tune_log(2.0, 50.0, 9, 30, Ok).unwrap();
    assert!(t.at_edge, "{t:?}");
    // Golden section toward the lower end: bracket ln(25)/8 · 0.618³⁰ ≈ 2.3e-7 in ln x.
    assert!(t.knob >= 2.0 && t.knob / 2.0 - 1.0 < 1e-6, "{t:?}");
    // NaN costs count as +∞: the minimum is the one finite point region.
    let t = tune_log(1.0, 100.0, 11, 30, |x| {
        Ok(if x < 20.0 { f64::NAN } else { x })
    })
    .unwrap();
    assert!(t.knob >= 20.0 && t.knob < 30.0, "{t:?}");
    assert!(tune_log(0.0, 1.0, 5, 1, Ok).is_err());
    assert!(tune_log(1.0, 2.0, 2, 1, Ok).is_err());
    let e = tune_log(1.0, 2.0, 5, 1, |_| Err(ServoError::Diverged { t: 1.0 })).unwrap_err();
    assert_eq!(e, ServoError::Diverged { t: 1.0 });
}

#[test]
fn rigid_baselines_score_their_load_side_through_static_compliance() {
    // At rest under a static load T_L0 (no motion), the load angle sits T_L0/K_s below the motor
    // angle. A rigid reading θ̂_l = θ̂_m would be off by that much (0.1/3.1 = 0.032 rad); through
    // static compliance the ESO and the stand-in are off only by their T̂_L error / K_s.
    let e = ServoExperiment {
        duration: 2.0,
        disturbance_window: [1.5, 1.9],
        load_torque_amplitude: 0.0,
        reference_amplitude: 0.0,
        static_load_torque: 0.1,
        ..ServoExperiment::default()
    };
    let r = run(&e).unwrap();
    let deflection = 0.1 / e.plant.ks;
    for (name, o) in [("eso", r.summary.eso), ("tvg", r.summary.tvg_dob)] {
        let w = o.disturbance_window;
        assert!(
            w.load_position < 1e-3 * deflection,
            "{name}: {} vs deflection {deflection}",
            w.load_position
        );
    }
    for spec in [
        ObserverSpec::Eso { bandwidth: 300.0 },
        ObserverSpec::TvgDob(TvgDobConfig::default()),
    ] {
        assert_eq!(spec.load_side(), "static compliance");
        let w = spec.errors(&r, &e).unwrap().disturbance_window;
        assert!(w.load_position < 1e-3 * deflection, "{spec:?}: {w:?}");
    }
    for spec in [
        ObserverSpec::Chain { s: 0.55 },
        ObserverSpec::Kalman(KalmanConfig::default()),
    ] {
        assert_eq!(spec.load_side(), "two-mass model");
    }
}

#[test]
fn replay_reproduces_the_online_estimates() {
    let e = ServoExperiment {
        duration: 1.0,
        disturbance_window: [0.5, 0.8],
        noise: true,
        ..ServoExperiment::default()
    };
    let r = run(&e).unwrap();
    let chain = ObserverSpec::Chain { s: e.s }
        .replay(&r, &e.plant, e.dt)
        .unwrap();
    assert_eq!(chain, r.proposed);
    let w = e.eso_bandwidth_used().unwrap();
    let eso = ObserverSpec::Eso { bandwidth: w }
        .replay(&r, &e.plant, e.dt)
        .unwrap();
    assert_eq!(eso, r.eso);
    let dob = ObserverSpec::TvgDob(e.tvg_dob)
        .replay(&r, &e.plant, e.dt)
        .unwrap();
    assert_eq!(dob, r.tvg_dob);
}

#[test]
fn noise_gain_is_monotone_and_matching_reproduces_the_target() {
    let p = TwoMassParams::harmonic_drive();
    let dt = 1e-3;
    let g = |spec: ObserverSpec| noise_gain(&spec, &p, dt).unwrap();
    let chain = g(ObserverSpec::Chain { s: 0.55 });
    // A larger s is a slower chain: less noise.
    assert!(g(ObserverSpec::Chain { s: 0.7 }) < chain);
    assert!(g(ObserverSpec::Eso { bandwidth: 200.0 }) < g(ObserverSpec::Eso { bandwidth: 400.0 }));
    // The stand-in's gain saturates (its alpha-beta-gamma at s = 0.55 bounds it at ~202 N m/rad
    // as L_inf -> infinity), below the chain's 285: it is matched to 100 instead.
    for (spec, target) in [
        (ObserverSpec::Eso { bandwidth: 1.0 }, chain),
        (ObserverSpec::TvgDob(TvgDobConfig::default()), 100.0),
        (ObserverSpec::Kalman(KalmanConfig::default()), chain),
    ] {
        let (lo, hi) = match spec {
            ObserverSpec::Kalman(_) => (1e-6, 1e8),
            _ => (1.0, 1e4),
        };
        let v = match_noise_gain(&spec, &p, dt, target, lo, hi).unwrap();
        let got = g(spec.with_knob(v));
        let chain = target;
        // 40 bisections in ln knob over ≤ 32 nepers: knob to 3e-11 relative; the gain is
        // smooth in the knob, so the residual is rounding of the impulse sums: 1e-9.
        assert!(
            (got / chain - 1.0).abs() < 1e-9,
            "{spec:?}: {got} vs {chain}"
        );
    }
    // A target outside the range is refused, naming the target.
    let e = match_noise_gain(
        &ObserverSpec::Eso { bandwidth: 1.0 },
        &p,
        dt,
        chain,
        1.0,
        2.0,
    )
    .unwrap_err();
    assert!(matches!(
        e,
        ServoError::InvalidParameter {
            what: "noise-gain target",
            ..
        }
    ));
    let tvg = ObserverSpec::TvgDob(TvgDobConfig::default());
    let e = match_noise_gain(&tvg, &p, dt, chain, 1.0, 1e6).unwrap_err();
    assert!(matches!(
        e,
        ServoError::InvalidParameter {
            what: "noise-gain target",
            ..
        }
    ));
}

#[test]
#[ignore]
fn print_noise_gains() {
    let p = TwoMassParams::harmonic_drive();
    for spec in [
        ObserverSpec::Chain { s: 0.55 },
        ObserverSpec::Eso { bandwidth: 1.0 },
        ObserverSpec::TvgDob(TvgDobConfig::default()),
        ObserverSpec::Kalman(KalmanConfig::default()),
    ] {
        for v in [
            1e-6, 1e-3, 0.05, 0.5, 0.98, 1.0, 10.0, 100.0, 1e3, 1e4, 1e6, 1e8,
        ] {
            if let Ok(g) = noise_gain(&spec.with_knob(v), &p, 1e-3) {
                println!("{} {v:e} {g:e}", spec.name());
            }
        }
    }
}

#[test]
#[ignore]
fn print_kalman_sweep() {
    let e = ServoExperiment {
        duration: 4.0,
        disturbance_window: [2.0, 3.0],
        static_load_torque: 0.1,
        ..ServoExperiment::default()
    };
    let r = run(&e).unwrap();
    for q in [1e-2, 1e0, 1e2, 1e4, 1e6, 1e8] {
        let o = ObserverSpec::Kalman(KalmanConfig {
            load_torque_intensity: q,
            measurement_variance: 1e-8,
        })
        .errors(&r, &e)
        .unwrap();
        println!(
            "kalman q={q:e} start {:.3e} window {:.3e} whole {:.3e} wl {:.3e}",
            o.startup.load_torque,
            o.disturbance_window.load_torque,
            o.whole.load_torque,
            o.disturbance_window.load_velocity
        );
    }
    for w in [300.0, 600.0, 1500.0, 5000.0, 2e4, 1e5] {
        let o = ObserverSpec::Eso { bandwidth: w }.errors(&r, &e).unwrap();
        println!(
            "eso w={w:e} start {:.3e} window {:.3e} whole {:.3e} wl {:.3e}",
            o.startup.load_torque,
            o.disturbance_window.load_torque,
            o.whole.load_torque,
            o.disturbance_window.load_velocity
        );
    }
}
