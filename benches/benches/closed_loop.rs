//! Benchmarks: the control step and the closed loop (issue 5).
//!
//! Targets: one control step of the paper's controller (α-β-γ bank + observer (27) + estimator +
//! law (26) + computed torque on the nominal model) for the 6-joint PUMA 560 ≤ 2 µs; the 10-s
//! SPEC §4 reference run (case 2, plant RK4 at 0.5 ms, control at 1 kHz) ≤ 120 ms including
//! control. The computed-torque RNEA alone is timed alongside as the floor of a step.
#![allow(missing_docs)] // criterion_group! generates undocumented items; bench targets are not library API
use bks_controller::control::{paper_config, PaperController};
use bks_controller::disturbance::DisturbanceSpec;
use bks_controller::dynamics::rnea;
use bks_controller::robot::presets::{puma560, PUMA560_QN};
use bks_controller::{build_controller, Data, Scenario};
use criterion::{criterion_group, criterion_main, BatchSize, Criterion};
use std::hint::black_box;

fn control_step(c: &mut Criterion) {
    let model = puma560().with_friction(bks_controller::Friction::OFF);
    let n = model.dof();
    let mut g = c.benchmark_group("closed_loop/control_step_6dof");
    {
        let mut d = Data::new(&model);
        let (qd, u, mut tau) = ([0.1; 6], [0.5; 6], [0.0; 6]);
        g.bench_function("rnea_floor", |b| {
            b.iter(|| {
                rnea(
                    &model,
                    &mut d,
                    black_box(&PUMA560_QN),
                    black_box(&qd),
                    black_box(&u),
                    &mut tau,
                )
                .unwrap()
            })
        });
    }
    for name in ["pd", "raw", "bks-smooth", "bks-adaptive"] {
        let cfg = paper_config(name, n).unwrap();
        let mut ctl = PaperController::new(&cfg, &model, 1e-3).unwrap();
        let (mut tau, qdd_d) = ([0.0; 6], [0.2; 6]);
        let mut k = 0usize;
        g.bench_function(name, |b| {
            b.iter(|| {
                // a slowly moving measurement so that windows and restarts behave as in a run
                k += 1;
                let t = k as f64 * 1e-3;
                let mut q = PUMA560_QN;
                let mut q_d = PUMA560_QN;
                let mut qd_d = [0.0; 6];
                for j in 0..6 {
                    q[j] += 0.01 * (3.0 * t + j as f64).sin();
                    q_d[j] += 0.01 * (3.0 * t).sin();
                    qd_d[j] = 0.03 * (3.0 * t).cos();
                }
                ctl.control_measured(&model, black_box(&q), &q_d, &qd_d, &qdd_d, &mut tau)
                    .unwrap();
                black_box(tau[0])
            })
        });
    }
    g.finish();
}

fn reference_run(c: &mut Criterion) {
    let mut g = c.benchmark_group("closed_loop/puma560_10s_case2");
    g.sample_size(10);
    let sc = Scenario {
        disturbance: DisturbanceSpec::case(2),
        ..Scenario::default()
    };
    for name in ["pd", "raw", "bks-smooth", "bks-adaptive", "tdo-smc", "ndob"] {
        g.bench_function(name, |b| {
            b.iter_batched(
                || {
                    let sim = sc.build().unwrap();
                    let ctl = build_controller(name, sim.plant().nominal(), sc.control_dt).unwrap();
                    (sim, ctl)
                },
                |(mut sim, mut ctl)| {
                    sim.run(&mut ctl).unwrap();
                    black_box(sim.steps_done())
                },
                BatchSize::LargeInput,
            )
        });
    }
    g.finish();
}

criterion_group!(benches, control_step, reference_run);
criterion_main!(benches);
