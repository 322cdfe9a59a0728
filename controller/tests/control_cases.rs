//! Every controller of `build_controller` on the SPEC §4 reference run in all four disturbance
//! cases, on a short horizon (3 s, disturbance windows moved into it), with and without noise:
//! every run completes (the simulator stops with `Error::Diverged` on a non-finite or runaway
//! state), and every controller with a disturbance estimate does what an estimate is for, each
//! against the baseline of having none (no tuned threshold):
//! * over the pulse support its estimate is closer to the true D than D̂ = 0 is:
//!   RMS(D̂ − D) < RMS(D) on joints 1–3, without noise — with the 1e-4 rad position noise the
//!   α-β-γ residual's noise gain dominates (raw, case 1, joint 1: RMS(D̂ − D) ≈ 15 against
//!   RMS(D) ≈ 3.7 rad/s², printed), so there it is no design property — for every estimator
//!   built to estimate D. Not for
//!   `bks-adaptive` (reading (b)): its Ŵ is adapted to drive the sliding variable s₁ to zero,
//!   not to match D, and in case 2 (noise off) its RMS(D̂ − D) on joint 1 is 2.14 against
//!   RMS(D) = 1.95 rad/s² (measured when this check was written; the value is printed);
//!   `bks-composite` adds the prediction error against the raw estimate and is held to it;
//! * its window RMS tracking error on joints 1–3 (folded by RMS) is below that of `pd`
//!   (the same loop with D̂ = 0) in the same case and noise.
//!
//! `pd` with the Table 2 gains cannot hold the case 2 pulse (its error reaches ≈ 3.5 rad,
//! printed); it is only required to complete with a finite state. (Before issue 15 the only
//! check was max |e| < 1 rad, which a controller ignoring its estimate also passes.)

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

/// RMS over [t0, t1) of D̂ − D and of D on joint j.
fn estimate_rms(rec: &bks_controller::Recording, j: usize, t0: f64, t1: f64) -> (f64, f64) {
    let t = rec.times();
    let (mut e, mut d, mut c) = (0.0, 0.0, 0);
    for (k, (dh, dt)) in rec
        .joint(Signal::DHat, j)
        .zip(rec.joint(Signal::D, j))
        .enumerate()
    {
        if t[k] >= t0 && t[k] < t1 {
            e += (dh - dt) * (dh - dt);
            d += dt * dt;
            c += 1;
        }
    }
    ((e / c as f64).sqrt(), (d / c as f64).sqrt())
}

#[test]
fn every_controller_runs_every_case_without_divergence() {
    for noise in [false, true] {
        for case in 1..=4u8 {
            let sc = scenario(case, noise);
            let pulse = if case <= 2 { (1.0, 2.4) } else { (0.8, 2.6) };
            let fold = |rec: &bks_controller::Recording, w: (f64, f64)| {
                ((0..3)
                    .map(|j| window_rms(rec, j, w.0, w.1).powi(2))
                    .sum::<f64>()
                    / 3.0)
                    .sqrt()
            };
            let w = if case <= 2 { (1.0, 2.9) } else { (0.8, 3.0) };
            let pd_window = {
                let mut sim = sc.build().unwrap();
                let mut c = build_controller("pd", sim.plant().nominal(), sc.control_dt).unwrap();
                sim.run(&mut c).unwrap();
                fold(sim.recording(), w)
            };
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
                    let e = fold(rec, w);
                    assert!(
                        e < pd_window,
                        "case {case} {name} noise {noise}: window RMS {e} not below pd's {pd_window}"
                    );
                    assert!(rec.has_estimate(), "{name}");
                    for j in 0..3 {
                        let (err, d) = estimate_rms(rec, j, pulse.0, pulse.1);
                        println!(
                            "  joint {}: RMS(D_hat - D) {err:.3e}, RMS(D) {d:.3e}",
                            j + 1
                        );
                        if name == "bks-adaptive" || noise {
                            continue;
                        }
                        assert!(
                            err < d,
                            "case {case} {name} noise {noise} joint {}: RMS(D_hat - D) {err} >= RMS(D) {d}",
                            j + 1
                        );
                    }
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
