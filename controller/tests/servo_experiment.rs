//! The C4/C5 servo experiment: determinism, validation, the RMS summaries against an
//! independent recomputation, and (ignored, `--ignored --nocapture`) the full-length numbers.

use bks_controller::servo::{
    pulse, run, ObserverErrors, RmsErrors, ServoError, ServoExperiment, ServoRun, TwoMassParams,
};

/// A short run: the same physics with the pulse moved to [0.6, 1.0] s.
fn short(noise: bool) -> ServoExperiment {
    ServoExperiment {
        duration: 1.2,
        disturbance_window: [0.6, 1.0],
        noise,
        ..ServoExperiment::default()
    }
}

#[test]
fn runs_are_deterministic_and_seeds_matter() {
    let a = run(&short(true)).unwrap();
    let b = run(&short(true)).unwrap();
    assert_eq!(a, b);
    let c = run(&ServoExperiment {
        encoder_noise_seed: 3,
        ..short(true)
    })
    .unwrap();
    assert_ne!(a.measured_position, c.measured_position);
    let d = run(&ServoExperiment {
        torque_noise_seed: 3,
        ..short(true)
    })
    .unwrap();
    assert_ne!(a.truth.load_torque, d.truth.load_torque);
    let quiet = run(&short(false)).unwrap();
    assert_eq!(quiet.measured_position, quiet.truth.motor_position);
}

#[test]
fn load_torque_is_the_raised_cosine_pulse_without_noise() {
    let e = short(false);
    let r = run(&e).unwrap();
    let [t0, t1] = e.disturbance_window;
    for (i, &t) in r.time.iter().enumerate() {
        let want = e.load_torque_amplitude * pulse(t, t0, t1, e.disturbance_edge);
        assert_eq!(r.truth.load_torque[i], want);
    }
    assert_eq!(pulse(0.8, 0.6, 1.0, 0.1), 1.0);
    assert!((pulse(0.65, 0.6, 1.0, 0.1) - 0.5).abs() <= 4.0 * f64::EPSILON);
    assert_eq!(pulse(0.6, 0.6, 1.0, 0.1), 0.0);
}

/// Independent RMS over [a, b] from the traces.
fn rms(r: &ServoRun, est: &[f64], truth: &[f64], a: f64, b: f64) -> (f64, usize) {
    let v: Vec<f64> = r
        .time
        .iter()
        .zip(est.iter().zip(truth))
        .filter(|(t, _)| **t >= a && **t <= b)
        .map(|(_, (e, x))| (e - x) * (e - x))
        .collect();
    ((v.iter().sum::<f64>() / v.len() as f64).sqrt(), v.len())
}

#[test]
fn summary_matches_an_independent_recomputation() {
    let e = short(true);
    let r = run(&e).unwrap();
    let n = r.time.len();
    assert_eq!(n, 1201);
    let check = |errs: &RmsErrors, tr: &bks_controller::servo::EstimateTrace, a: f64, b: f64| {
        let (lp, m) = rms(&r, &tr.load_position, &r.truth.load_position, a, b);
        let (lv, _) = rms(&r, &tr.load_velocity, &r.truth.load_velocity, a, b);
        let (lt, _) = rms(&r, &tr.load_torque, &r.truth.load_torque, a, b);
        let (mp, _) = rms(&r, &tr.motor_position, &r.truth.motor_position, a, b);
        // Summation order is the same; allow a few ulps for the different reduction.
        let close = |x: f64, y: f64| (x - y).abs() <= 8.0 * f64::EPSILON * x.abs().max(y.abs());
        assert_eq!(errs.samples, m);
        assert!(close(errs.load_position, lp) && close(errs.load_velocity, lv));
        assert!(close(errs.load_torque, lt) && close(errs.motor_position, mp));
    };
    for (errs, tr) in [
        (&r.summary.proposed, &r.proposed),
        (&r.summary.eso, &r.eso),
        (&r.summary.tvg_dob, &r.tvg_dob),
    ] {
        check(&errs.whole, tr, 0.0, e.duration);
        check(&errs.startup, tr, 0.0, e.startup_interval);
        check(&errs.disturbance_window, tr, 0.6, 1.0);
    }
    // Sample counts of the intervals: [0, 0.5] s and [0.6, 1.0] s at 1 kHz, both ends included.
    assert_eq!(r.summary.proposed.startup.samples, 501);
    assert_eq!(r.summary.proposed.disturbance_window.samples, 401);
    assert_eq!(r.summary.proposed.whole.samples, n);
}

#[test]
fn noiseless_run_estimates_load_torque_of_the_pulse() {
    // Sanity of the wiring: without noise both observers follow the pulse; the chain's T̂_L error
    // over the window is a small fraction of the 0.3 N·m amplitude.
    let r = run(&short(false)).unwrap();
    let amp = 0.3;
    let w = &r.summary;
    assert!(
        w.proposed.disturbance_window.load_torque < 0.1 * amp,
        "{:?}",
        w.proposed
    );
    assert!(
        w.eso.disturbance_window.load_torque < 0.1 * amp,
        "{:?}",
        w.eso
    );
    // The pole-matched ESO bandwidth at s = 0.55, T = 1 ms: −ln √0.55 / T = 298.9 rad/s.
    assert!(
        (w.eso_bandwidth - 298.9185).abs() < 1e-3,
        "{}",
        w.eso_bandwidth
    );
}

#[test]
fn settings_are_validated() {
    let bad = |e: ServoExperiment, what: &str| match run(&e) {
        Err(ServoError::InvalidParameter { what: w, .. }) => assert_eq!(w, what),
        other => panic!(
            "{what}: expected InvalidParameter, got {:?}",
            other.map(|_| ())
        ),
    };
    let d = ServoExperiment::default();
    bad(
        ServoExperiment {
            dt: 0.0,
            ..d.clone()
        },
        "dt",
    );
    bad(
        ServoExperiment {
            plant_substeps: 0,
            ..d.clone()
        },
        "plant_substeps",
    );
    bad(
        ServoExperiment {
            duration: -1.0,
            ..d.clone()
        },
        "duration",
    );
    bad(
        ServoExperiment {
            s: 1.0,
            ..d.clone()
        },
        "s",
    );
    bad(
        ServoExperiment {
            disturbance_window: [3.0, 2.0],
            ..d.clone()
        },
        "disturbance_window end",
    );
    bad(
        ServoExperiment {
            disturbance_edge: 5.0,
            ..d.clone()
        },
        "disturbance_edge",
    );
    bad(
        ServoExperiment {
            torque_noise_band: [200.0, 80.0],
            ..d.clone()
        },
        "noise band upper edge",
    );
    bad(
        ServoExperiment {
            encoder_noise_sigma: -1.0,
            ..d.clone()
        },
        "encoder_noise_sigma",
    );
    bad(
        ServoExperiment {
            eso_bandwidth: Some(0.0),
            ..d.clone()
        },
        "eso_bandwidth",
    );
    bad(
        ServoExperiment {
            plant: TwoMassParams {
                ks: 0.0,
                ..TwoMassParams::harmonic_drive()
            },
            ..d.clone()
        },
        "ks",
    );
    bad(
        ServoExperiment {
            static_load_torque: f64::NAN,
            ..d.clone()
        },
        "static_load_torque",
    );
    let e: ServoExperiment =
        toml::from_str("noise = true\nduration = 2.0\n[plant]\nks = 4.0").unwrap();
    assert!(e.noise && e.duration == 2.0 && e.plant.ks == 4.0 && e.s == 0.55);
    assert!(toml::from_str::<ServoExperiment>("nois = true").is_err());
}

fn print_errors(label: &str, o: &ObserverErrors) {
    for (name, r) in [
        ("whole", &o.whole),
        ("startup", &o.startup),
        ("window", &o.disturbance_window),
    ] {
        println!(
            "{label:>9} {name:>8}: theta_l {:.4e} rad  omega_l {:.4e} rad/s  T_L {:.4e} N m  | theta_m {:.4e}  omega_m {:.4e}",
            r.load_position, r.load_velocity, r.load_torque, r.motor_position, r.motor_velocity
        );
    }
}

/// The full-length C4 (no noise) and C5 (noise) numbers:
/// `cargo test -p bks-controller --test servo_experiment -- --ignored --nocapture`.
#[test]
#[ignore]
fn c4_c5_numbers() {
    for (label, e) in [
        ("C4", ServoExperiment::c4()),
        ("C5", ServoExperiment::c5()),
        (
            "C4 + T_L0 = 0.15 from t = 0",
            ServoExperiment {
                static_load_torque: 0.15,
                ..ServoExperiment::c4()
            },
        ),
        (
            "C5 + T_L0 = 0.15 from t = 0",
            ServoExperiment {
                static_load_torque: 0.15,
                ..ServoExperiment::c5()
            },
        ),
    ] {
        let r = run(&e).unwrap();
        let s = &r.summary;
        println!(
            "== {label}: s = {}, ESO omega_o = {:.1} rad/s, startup {:?} s, window {:?} s",
            s.s, s.eso_bandwidth, s.startup_interval, s.disturbance_window
        );
        print_errors("proposed", &s.proposed);
        print_errors("ESO", &s.eso);
        print_errors("TVG-DOB", &s.tvg_dob);
    }
}

/// Where the C5 errors come from and how they move with s and ω_o:
/// `cargo test -p bks-controller --test servo_experiment sweep -- --ignored --nocapture`.
#[test]
#[ignore]
fn sweep_noise_sources_s_and_bandwidth() {
    let line = |label: &str, e: ServoExperiment| {
        let r = run(&e).unwrap();
        let (p, q) = (&r.summary.proposed, &r.summary.eso);
        println!(
            "{label:<34} w_o {:>6.1} | T_L whole/start/window: chain {:.3e} {:.3e} {:.3e}  ESO {:.3e} {:.3e} {:.3e} | omega_l whole: chain {:.3e} ESO {:.3e} | theta_l whole: chain {:.3e} ESO {:.3e}",
            r.summary.eso_bandwidth,
            p.whole.load_torque, p.startup.load_torque, p.disturbance_window.load_torque,
            q.whole.load_torque, q.startup.load_torque, q.disturbance_window.load_torque,
            p.whole.load_velocity, q.whole.load_velocity, p.whole.load_position, q.whole.load_position,
        );
    };
    let c5 = ServoExperiment::c5();
    line(
        "C5 encoder noise only",
        ServoExperiment {
            torque_noise_sigma: 0.0,
            ..c5.clone()
        },
    );
    line(
        "C5 vibration only",
        ServoExperiment {
            encoder_noise_sigma: 0.0,
            ..c5.clone()
        },
    );
    for s in [0.3, 0.55, 0.7, 0.8, 0.9] {
        line(
            &format!("C4 s = {s} (ESO pole-matched)"),
            ServoExperiment {
                s,
                ..ServoExperiment::c4()
            },
        );
        line(
            &format!("C5 s = {s} (ESO pole-matched)"),
            ServoExperiment { s, ..c5.clone() },
        );
    }
    for w in [100.0, 200.0, 299.0, 600.0, 1000.0] {
        line(
            &format!("C4 s = 0.55, ESO w_o = {w}"),
            ServoExperiment {
                eso_bandwidth: Some(w),
                ..ServoExperiment::c4()
            },
        );
        line(
            &format!("C5 s = 0.55, ESO w_o = {w}"),
            ServoExperiment {
                eso_bandwidth: Some(w),
                ..c5.clone()
            },
        );
    }
}

/// Replays the recorded encoder samples and torques of a run through a fresh chain.
fn replay_chain(r: &ServoRun, e: &ServoExperiment) -> Vec<f64> {
    let mut chain = bks_controller::servo::ObserverChain::new(&e.plant, e.s, e.dt).unwrap();
    let mut out = Vec::with_capacity(r.time.len());
    for k in 0..r.time.len() {
        if k == 0 {
            chain.reset(r.measured_position[0]);
        } else {
            chain.step(r.measured_position[k], r.electromagnetic_torque[k - 1]);
        }
        out.push(chain.estimate().load_torque);
    }
    out
}

#[test]
fn recorded_samples_replay_to_the_same_estimates() {
    // The run records exactly what the observers saw: y(k) and T_e(k−1). Any other estimator
    // can therefore be evaluated offline on a ServoRun; the chain itself must replay bit for bit.
    let e = short(true);
    let r = run(&e).unwrap();
    assert_eq!(replay_chain(&r, &e), r.proposed.load_torque);
}

/// The paper's (44)–(47) read literally: the third state is the **total** acceleration â, it is
/// not added to the prediction (ã = â(k−1)), the prediction uses only the model acceleration
/// (T_e − T̂_s − b·ω̂)/J, and T̂_s, T̂_L come from (45), (47) with that â. Returns T̂_L(k).
fn paper_literal_chain(r: &ServoRun, e: &ServoExperiment) -> Vec<f64> {
    use bks_observer_tuning::{AbgObserver, Gains};
    let p = e.plant;
    let g = Gains::from_s(e.s, e.dt).unwrap();
    let (mut m, mut l) = (AbgObserver::new(g), AbgObserver::new(g));
    let y0 = r.measured_position[0];
    m.reset(y0, 0.0, 0.0);
    l.reset(y0, 0.0, 0.0);
    let phi = (-e.dt * p.ks / p.cs).exp();
    let (mut ts, mut tl, mut dth) = (0.0, 0.0, 0.0);
    let mut out = vec![0.0];
    for k in 1..r.time.len() {
        let (y, te) = (r.measured_position[k], r.electromagnetic_torque[k - 1]);
        // Prediction with the model acceleration only: known + residual = u_model.
        let u_m = (te - ts - p.b1 * m.velocity()) / p.j1;
        m.step(y, u_m - m.residual_acceleration());
        ts = te - p.b1 * m.velocity() - p.j1 * m.residual_acceleration(); // (45)
        dth = phi * dth + (1.0 - phi) * ts / p.ks; // (48)
        let u_l = (ts - tl - p.b2 * l.velocity()) / p.j2;
        l.step(y - dth, u_l - l.residual_acceleration());
        tl = ts - p.b2 * l.velocity() - p.j2 * l.residual_acceleration(); // (47)
        out.push(tl);
    }
    out
}

/// The literal reading against the implemented one on the C4/C5 runs:
/// `cargo test -p bks-controller --test servo_experiment literal -- --ignored --nocapture`.
#[test]
#[ignore]
fn paper_literal_reading_on_c4_c5() {
    for (label, e) in [("C4", ServoExperiment::c4()), ("C5", ServoExperiment::c5())] {
        let r = run(&e).unwrap();
        let lit = paper_literal_chain(&r, &e);
        let (whole, _) = rms(&r, &lit, &r.truth.load_torque, 0.0, e.duration);
        let (start, _) = rms(&r, &lit, &r.truth.load_torque, 0.0, e.startup_interval);
        let (win, _) = rms(&r, &lit, &r.truth.load_torque, 6.0, 8.0);
        let p = &r.summary.proposed;
        println!(
            "{label}: T_L RMS whole/startup/window: literal (44)-(47) {whole:.4e} {start:.4e} {win:.4e} | implemented {:.4e} {:.4e} {:.4e}",
            p.whole.load_torque, p.startup.load_torque, p.disturbance_window.load_torque
        );
    }
}
