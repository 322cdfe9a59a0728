//! Benchmarks: observer tuning (SPEC §3). Targets (issue 3): ≤ 100 ns per s-from-λ solve and
//! ≤ 2 µs for the full design + verification (gains, poles three ways, Jury, DC gain). For scale,
//! python-control needs ~240 µs to build the transfer function and compute its poles and DC gain.
//!
//! Group `verification`, at λ ∈ {729/3410 (the design point s = 0.55), 1e-6 (s ≈ 0.990, the three
//! poles clustered near z = 1), 1e4 (s ≈ 2e-4)}:
//! - `full_design_and_verify/λ`: `Gains::from_tracking_index` + `verify_poles` (closed form,
//!   eigenvalues by the crate's 3×3 Francis-QR kernel, roots of (54), Jury) + DC gain — the
//!   target;
//! - `full_design_and_verify_nalgebra/λ`: the same with the eigenvalues from nalgebra's general
//!   `Schur` (`eigenvalue_poles_nalgebra`), the reference route, timed alongside;
//! - `verify_without_eigenvalues` at the design point.
//!
//! Group `verification_components` (1 s warm-up, 1 s measurement), per λ: `gains`,
//! `closed_form_poles`, `eigenvalues_kernel`, `eigenvalues_nalgebra`, `roots_of_54`, `jury`,
//! `dc_gain`. Group `s_from_lambda` runs 1 s + 2 s per id.
#![allow(missing_docs)] // criterion_group! generates undocumented items; bench targets are not library API
use bks_observer_tuning::poles::max_pole_distance;
use bks_observer_tuning::{
    characteristic_polynomial, closed_form_poles, eigenvalue_poles, eigenvalue_poles_nalgebra,
    jury_stable, polynomial_poles, s_from_tracking_index, s_from_tracking_index_paper,
    verify_poles, AbgObserver, Gains, TransferFunction, PAPER_FORMULA_MAX_LAMBDA,
};
use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion};
use std::hint::black_box;

const LAMBDAS: [f64; 6] = [1e-12, 1e-6, 729.0 / 3410.0, 10.0, 1e4, 1e12];

fn s_from_lambda(c: &mut Criterion) {
    let mut g = c.benchmark_group("s_from_lambda");
    // ~60–100 ns per call: 2 s of measurement is ≥ 20 M iterations.
    g.warm_up_time(std::time::Duration::from_secs(1));
    g.measurement_time(std::time::Duration::from_secs(2));
    for &l in &LAMBDAS {
        g.bench_with_input(BenchmarkId::new("stable_halley", l), &l, |b, &l| {
            b.iter(|| s_from_tracking_index(black_box(l)))
        });
        if l <= PAPER_FORMULA_MAX_LAMBDA {
            // The paper's (53), the reference implementation, timed alongside.
            g.bench_with_input(BenchmarkId::new("paper_53", l), &l, |b, &l| {
                b.iter(|| s_from_tracking_index_paper(black_box(l)))
            });
        }
    }
    g.finish();
}

/// `verify_poles` with nalgebra's eigenvalues in place of the kernel's (same closed form, roots
/// of (54), Jury test and discrepancy/radius bookkeeping).
fn verify_poles_nalgebra(gains: &Gains) -> (f64, f64, bool) {
    let closed = closed_form_poles(gains.s()).unwrap();
    let eig = eigenvalue_poles_nalgebra(gains).unwrap();
    let roots = polynomial_poles(gains);
    let disc = max_pole_distance(&closed, &eig)
        .max(max_pole_distance(&closed, &roots))
        .max(max_pole_distance(&eig, &roots));
    let radius = closed.iter().map(|z| z.norm()).fold(0.0, f64::max);
    let poly = characteristic_polynomial(gains.alpha(), gains.beta(), gains.gamma()).unwrap();
    (disc, radius, jury_stable(&poly).unwrap())
}

fn verification(c: &mut Criterion) {
    let mut g = c.benchmark_group("verification");
    for &l in &[729.0 / 3410.0, 1e-6, 1e4] {
        g.bench_with_input(
            BenchmarkId::new("full_design_and_verify", l),
            &l,
            |b, &l| {
                b.iter(|| {
                    let gains = Gains::from_tracking_index(black_box(l), 1e-3).unwrap();
                    let v = verify_poles(&gains);
                    let dc = TransferFunction::position(&gains).dc_gain();
                    (v, dc)
                })
            },
        );
        g.bench_with_input(
            BenchmarkId::new("full_design_and_verify_nalgebra", l),
            &l,
            |b, &l| {
                b.iter(|| {
                    let gains = Gains::from_tracking_index(black_box(l), 1e-3).unwrap();
                    let v = verify_poles_nalgebra(&gains);
                    let dc = TransferFunction::position(&gains).dc_gain();
                    (v, dc)
                })
            },
        );
    }
    // Everything but the eigenvalues, at the design point.
    g.bench_function("verify_without_eigenvalues", |b| {
        b.iter(|| {
            let gains = Gains::from_tracking_index(black_box(729.0 / 3410.0), 1e-3).unwrap();
            let closed = closed_form_poles(gains.s());
            let roots = polynomial_poles(&gains);
            let poly =
                characteristic_polynomial(gains.alpha(), gains.beta(), gains.gamma()).unwrap();
            let stable = jury_stable(&poly);
            let dc = TransferFunction::position(&gains).dc_gain();
            (closed, roots, stable, dc)
        })
    });
    g.finish();
}

/// Where the verification's time goes, per λ (nanosecond-scale parts: 1 s warm-up and 1 s of
/// measurement each keep the whole `cargo bench` within its 15-min budget).
fn verification_components(c: &mut Criterion) {
    let mut g = c.benchmark_group("verification_components");
    g.warm_up_time(std::time::Duration::from_secs(1));
    g.measurement_time(std::time::Duration::from_secs(1));
    for &l in &[729.0 / 3410.0, 1e-6, 1e4] {
        let gains = Gains::from_tracking_index(l, 1e-3).unwrap();
        g.bench_with_input(BenchmarkId::new("gains", l), &l, |b, &l| {
            b.iter(|| Gains::from_tracking_index(black_box(l), 1e-3).unwrap())
        });
        g.bench_with_input(BenchmarkId::new("closed_form_poles", l), &l, |b, _| {
            b.iter(|| closed_form_poles(black_box(gains.s())))
        });
        g.bench_with_input(BenchmarkId::new("eigenvalues_kernel", l), &l, |b, _| {
            b.iter(|| eigenvalue_poles(black_box(&gains)))
        });
        g.bench_with_input(BenchmarkId::new("eigenvalues_nalgebra", l), &l, |b, _| {
            b.iter(|| eigenvalue_poles_nalgebra(black_box(&gains)))
        });
        g.bench_with_input(BenchmarkId::new("roots_of_54", l), &l, |b, _| {
            b.iter(|| polynomial_poles(black_box(&gains)))
        });
        let poly = characteristic_polynomial(gains.alpha(), gains.beta(), gains.gamma()).unwrap();
        g.bench_with_input(BenchmarkId::new("jury", l), &l, |b, _| {
            b.iter(|| jury_stable(black_box(&poly)))
        });
        g.bench_with_input(BenchmarkId::new("dc_gain", l), &l, |b, _| {
            b.iter(|| TransferFunction::position(black_box(&gains)).dc_gain())
        });
    }
    g.finish();
}

fn observer_step(c: &mut Criterion) {
    let gains = Gains::from_s(0.55, 1e-3).unwrap();
    let mut g = c.benchmark_group("observer");
    g.bench_function("step_1000", |b| {
        let mut obs = AbgObserver::new(gains);
        b.iter(|| {
            for k in 0..1000 {
                obs.step(black_box(k as f64 * 1e-3), black_box(0.5));
            }
            obs.residual_acceleration()
        })
    });
    g.finish();
}

criterion_group!(
    benches,
    s_from_lambda,
    verification,
    verification_components,
    observer_step
);
criterion_main!(benches);
