//! Benchmarks: PUMA 560 dynamics kernels and the 10-s SPEC §4 reference run (issue 4).
//!
//! Pinocchio reference on this machine: RNEA 673 ns, mass matrix 318 ns, forward dynamics
//! 1145 ns, the same 10-s loop 114 ms. Targets: RNEA ≤ 500 ns, mass matrix ≤ 320 ns, forward
//! dynamics ≤ 1.1 µs, the 10-s run ≤ 100 ms (plant only) / ≤ 120 ms (with control).
//! The oracle implementations (mass matrix from n unit-acceleration RNEA calls) are timed
//! alongside.
#![allow(missing_docs)] // criterion_group! generates undocumented items; bench targets are not library API
use bks_controller::dynamics::{forward_dynamics, mass_matrix, rnea};
use bks_controller::robot::presets::{planar2, puma560, PUMA560_QN};
use bks_controller::{
    ComputedTorquePd, ControlInput, Controller, Data, Error, Friction, Model, Scenario,
};
use criterion::{criterion_group, criterion_main, Criterion};
use std::hint::black_box;

fn kernels(c: &mut Criterion) {
    for (name, m) in [("puma560", puma560()), ("planar2", planar2())] {
        let n = m.dof();
        let mut d = Data::new(&m);
        let q: Vec<f64> = if n == 6 {
            PUMA560_QN.to_vec()
        } else {
            vec![0.3, -0.4]
        };
        let (qd, qdd) = (vec![0.5; n], vec![1.0; n]);
        let (mut tau, mut mm, mut out) = (vec![0.0; n], vec![0.0; n * n], vec![0.0; n]);
        let mut g = c.benchmark_group(format!("dynamics/{name}"));
        g.bench_function("rnea", |b| {
            b.iter(|| {
                rnea(
                    &m,
                    &mut d,
                    black_box(&q),
                    black_box(&qd),
                    black_box(&qdd),
                    &mut tau,
                )
                .unwrap()
            })
        });
        g.bench_function("mass_matrix_crba", |b| {
            b.iter(|| mass_matrix(&m, &mut d, black_box(&q), &mut mm).unwrap())
        });
        let mf: Model = m.with_friction(Friction::OFF);
        g.bench_function("mass_matrix_oracle_rnea_columns", |b| {
            b.iter(|| {
                let zero = [0.0; 8];
                let mut e = [0.0; 8];
                let mut bias = [0.0; 8];
                rnea(
                    &mf,
                    &mut d,
                    black_box(&q),
                    &zero[..n],
                    &zero[..n],
                    &mut bias[..n],
                )
                .unwrap();
                for j in 0..n {
                    e[j] = 1.0;
                    rnea(&mf, &mut d, &q, &zero[..n], &e[..n], &mut out).unwrap();
                    e[j] = 0.0;
                    for i in 0..n {
                        mm[i * n + j] = out[i] - bias[i];
                    }
                }
            })
        });
        rnea(&m, &mut d, &q, &qd, &qdd, &mut tau).unwrap();
        g.bench_function("forward_dynamics", |b| {
            b.iter(|| {
                forward_dynamics(
                    &m,
                    &mut d,
                    black_box(&q),
                    black_box(&qd),
                    black_box(&tau),
                    &mut out,
                )
                .unwrap()
            })
        });
        g.finish();
    }
}

/// τ = 0: plant cost only (integration, D recording).
struct ZeroTorque;
impl Controller for ZeroTorque {
    fn name(&self) -> &'static str {
        "zero"
    }
    fn control(&mut self, _: &ControlInput<'_>, tau: &mut [f64]) -> Result<(), Error> {
        tau.iter_mut().for_each(|v| *v = 0.0);
        Ok(())
    }
}

fn reference_run(c: &mut Criterion) {
    let mut g = c.benchmark_group("reference_run_10s");
    g.sample_size(10);
    let s = Scenario::default(); // SPEC §4: 10 s, 1 kHz control, RK4 0.5 ms, record every step
    g.bench_function("plant_only", |b| {
        b.iter(|| {
            let mut sim = s.build().unwrap();
            sim.run(&mut ZeroTorque).unwrap();
            black_box(sim.recording().len())
        })
    });
    g.bench_function("pd_control", |b| {
        b.iter(|| {
            let mut sim = s.build().unwrap();
            let mut pd =
                ComputedTorquePd::new(sim.plant().nominal(), &[400.0; 6], &[40.0; 6]).unwrap();
            sim.run(&mut pd).unwrap();
            black_box(sim.recording().len())
        })
    });
    g.finish();
}

criterion_group!(benches, kernels, reference_run);
criterion_main!(benches);
