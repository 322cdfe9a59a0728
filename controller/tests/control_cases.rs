//! Every controller of `build_controller` on the SPEC §4 reference run in all four disturbance
//! cases, on a short horizon (3 s, disturbance windows moved into it), with and without noise:
//! every run completes (the simulator stops with `Error::Diverged` on a non-finite or runaway
//! state) and, for every controller with a disturbance estimate, the error stays below 1 rad
//! (20× the start-up offset; a no-divergence check, not a performance claim). `pd` (D̂ = 0)
//! with the Table 2 gains cannot hold the case 2 pulse (its error reaches ≈ 3.5 rad, printed);
//! it is only required to complete with a finite state.

use bks_controller::disturbance::DisturbanceSpec;
use bks_controller::sim::Signal;
use bks_controller::{build_controller, Controller, Scenario, CONTROLLER_NAMES};

/// Short-horizon scenario of case `case` (1–4) with the pulse moved to [1.0, 2.4] s (cases 1–2)
/// or [0.8, 2.6] s (cases 3–4).
fn scenario(case: u8, noise: bool) -> Scenario {
    let mut s = Scenario {
        duration: 3.0,
        ..Scenario::default()
    };
    s.disturbance = DisturbanceSpec {
        window: Some(if case <= 2 { [1.0, 2.4] } else { [0.8, 2.6] }),
        ..DisturbanceSpec::case(case)
    };
    s.noise.vibration = noise;
    s.noise.measurement = noise;
    s
}

fn window_rms(rec: &bks_controller::Recording, j: usize, t0: f64, t1: f64) -> f64 {
    let t = rec.times();
    let (mut s, mut c) = (0.0, 0);
    for (k, (q, qd)) in rec
        .joint(Signal::Q, j)
        .zip(rec.joint(Signal::QDesired, j))
        .enumerate()
    {
        if t[k] >= t0 && t[k] < t1 {
            s += (q - qd) * (q - qd);
            c += 1;
        }
    }
    (s / c as f64).sqrt()
}

#[test]
fn every_controller_runs_every_case_without_divergence() {
    for noise in [false, true] {
        for case in 1..=4u8 {
            let sc = scenario(case, noise);
            for name in CONTROLLER_NAMES {
                let mut sim = sc.build().unwrap();
                let mut c = build_controller(name, sim.plant().nominal(), sc.control_dt).unwrap();
                assert_eq!(c.name(), name);
                sim.run(&mut c)
                    .unwrap_or_else(|e| panic!("case {case} {name} noise {noise}: {e}"));
                let rec = sim.recording();
                let w = if case <= 2 { (1.0, 2.9) } else { (0.8, 3.0) };
                let r: Vec<String> = (0..3)
                    .map(|j| format!("{:.3e}", window_rms(rec, j, w.0, w.1)))
                    .collect();
                let max: f64 = (0..6)
                    .flat_map(|j| {
                        rec.joint(Signal::Q, j)
                            .zip(rec.joint(Signal::QDesired, j))
                            .map(|(a, b)| (a - b).abs())
                    })
                    .fold(0.0, f64::max);
                println!(
                    "noise {noise} case {case} {name:13} window rms j1-3 {r:?} max|e| {max:.3e}"
                );
                assert!(max.is_finite(), "{name}");
                if name != "pd" {
                    assert!(
                        max < 1.0,
                        "case {case} {name} noise {noise}: max|e| = {max}"
                    );
                }
            }
        }
    }
}

#[test]
fn run_named_matches_a_manual_run() {
    let sc = Scenario {
        duration: 0.3,
        ..scenario(2, false)
    };
    let rec = bks_controller::control::run_named(&sc, "bks-smooth").unwrap();
    let mut sim = sc.build().unwrap();
    let mut c = build_controller("bks-smooth", sim.plant().nominal(), sc.control_dt).unwrap();
    sim.run(&mut c).unwrap();
    assert_eq!(&rec, sim.recording());
    assert!(matches!(
        bks_controller::control::run_named(&sc, "pid"),
        Err(bks_controller::ControlError::UnknownController { .. })
    ));
}
