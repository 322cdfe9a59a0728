//! Operator kernels (issue 2 item 4): evaluation cost per point at n = 6, 40, 1000, 10⁶, plus
//! both sides of the Horner / windowed-sum switch (160, 161) and 10⁵ (the
//! fast coefficient-form path, with the direct basis sum timed alongside where affordable), and
//! the preparation cost (cell means by adaptive Gauss–Legendre, then the banded transform).
//!
//! Run: `cargo bench -p bks-benches --bench operators -- --warm-up-time 1 --measurement-time 3`.
#![allow(missing_docs)] // criterion_group! generates undocumented items; bench targets are not library API

use bks_operators::{Func, Operator, OperatorSpec};
use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion, Throughput};
use std::hint::black_box;

/// Deterministic evaluation points in (0, 1) (golden-ratio sequence).
fn points(m: usize) -> Vec<f64> {
    (0..m)
        .map(|i| ((i as f64 + 0.5) * 0.618_033_988_749_894_9).fract())
        .collect()
}

/// Exact cell means of exp on the classical Kantorovich cells (setup for large n, where the
/// quadrature would dominate the setup time).
fn exp_means(n: usize) -> Vec<f64> {
    let big = (n + 1) as f64;
    (0..=n)
        .map(|k| big * ((k as f64 + 1.0) / big).exp() - big * (k as f64 / big).exp())
        .collect()
}

fn eval(c: &mut Criterion) {
    let xs = points(256);
    let mut g = c.benchmark_group("operators/eval_per_point");
    g.throughput(Throughput::Elements(xs.len() as u64));
    for &n in &[6_usize, 40, 160, 161, 1000, 100_000, 1_000_000] {
        let op = Operator::new(OperatorSpec::Bk { n }).unwrap();
        let p = op.prepare_values(&exp_means(n)).unwrap();
        g.bench_with_input(BenchmarkId::new("bk_fast", n), &n, |b, _| {
            b.iter(|| {
                let mut s = 0.0;
                for &x in &xs {
                    s += p.eval(black_box(x)).unwrap();
                }
                s
            })
        });
        if n <= 40 {
            g.bench_with_input(BenchmarkId::new("bk_direct_sum", n), &n, |b, _| {
                b.iter(|| {
                    let mut s = 0.0;
                    for &x in &xs {
                        s += p.eval_direct(black_box(x));
                    }
                    s
                })
            });
        }
    }
    let bks = Operator::new(OperatorSpec::bks_paper()).unwrap();
    let p = bks.prepare_fn(f64::exp).unwrap();
    g.bench_function(BenchmarkId::new("bks_paper_fast", 6), |b| {
        b.iter(|| {
            let mut s = 0.0;
            for &x in &xs {
                s += p.eval(black_box(x)).unwrap();
            }
            s
        })
    });
    g.finish();
}

fn prepare(c: &mut Criterion) {
    let mut g = c.benchmark_group("operators/prepare_cell_means");
    g.sample_size(10);
    for &n in &[6_usize, 40, 1000] {
        let op = Operator::new(OperatorSpec::Bks {
            n,
            lambdas: vec![0.0; n - 1],
            stancu_a: 0.0,
            stancu_b: 0.0,
        })
        .unwrap();
        g.bench_with_input(BenchmarkId::new("bks_exp", n), &n, |b, _| {
            b.iter(|| op.prepare(&Func(f64::exp)).unwrap())
        });
    }
    g.finish();
}

criterion_group!(benches, eval, prepare);
criterion_main!(benches);
