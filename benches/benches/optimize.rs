//! Benchmarks: shape-parameter optimisation (SPEC §2.4, issue 6) — one LP at n = 40 on a
//! 2001-point grid for each family (model built outside the timed closure), the model build
//! itself, the least-squares QP, a size sweep of the BKS LP, and a brute-force α search as the
//! reference alongside.
#![allow(missing_docs)] // criterion_group! generates undocumented items; bench targets are not library API
use bks_operators::optimize::{
    solve, AffineResidual, Objective, ShapeFamily, ShapeProblem, SolveOptions,
};
use bks_operators::{Func, Operator};
use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion};
use std::hint::black_box;

fn f(x: f64) -> f64 {
    (10.0 * x).sin()
}

fn grid(m: usize) -> Vec<f64> {
    (0..m).map(|i| i as f64 / (m - 1) as f64).collect()
}

fn optimize_n40(c: &mut Criterion) {
    let g = grid(2001);
    let mut group = c.benchmark_group("optimize_n40_grid2001");
    group.sample_size(10);
    for family in [
        ShapeFamily::AlphaBk,
        ShapeFamily::LambdaBk,
        ShapeFamily::Bks,
    ] {
        let pb = ShapeProblem::new(family, 40).unwrap();
        let model = AffineResidual::new(&pb, &Func(f), &g).unwrap();
        group.bench_function(BenchmarkId::new("lp", family.name()), |b| {
            b.iter(|| solve(black_box(&pb), black_box(&model), &SolveOptions::default()).unwrap())
        });
    }
    let pb = ShapeProblem::new(ShapeFamily::Bks, 40).unwrap();
    group.bench_function("model/bks", |b| {
        b.iter(|| AffineResidual::new(black_box(&pb), &Func(f), black_box(&g)).unwrap())
    });
    let model = AffineResidual::new(&pb, &Func(f), &g).unwrap();
    let qp = SolveOptions::with_objective(Objective::LeastSquares);
    group.bench_function("qp/bks", |b| {
        b.iter(|| solve(black_box(&pb), black_box(&model), &qp).unwrap())
    });
    // Reference: brute-force α on 201 values with the real operator (prepare + 2001 evals each).
    let pa = ShapeProblem::new(ShapeFamily::AlphaBk, 40).unwrap();
    let values = AffineResidual::new(&pa, &Func(f), &g)
        .unwrap()
        .functional_values()
        .to_vec();
    group.bench_function("brute_force_201/alpha-bk", |b| {
        b.iter(|| {
            (0..=200)
                .map(|k| {
                    let op = Operator::new(pa.spec(&[k as f64 / 200.0])).unwrap();
                    let p = op.prepare_values(&values).unwrap();
                    g.iter()
                        .map(|&x| (p.eval_unchecked(x) - f(x)).abs())
                        .fold(0.0, f64::max)
                })
                .fold(f64::INFINITY, f64::min)
        })
    });
    group.finish();
}

fn bks_sweep(c: &mut Criterion) {
    let g = grid(2001);
    let mut group = c.benchmark_group("optimize_bks_lp_sweep_grid2001");
    group.sample_size(10);
    for n in [6usize, 20, 40, 80] {
        let pb = ShapeProblem::new(ShapeFamily::Bks, n).unwrap();
        let model = AffineResidual::new(&pb, &Func(f), &g).unwrap();
        group.bench_with_input(BenchmarkId::from_parameter(n), &n, |b, _| {
            b.iter(|| solve(&pb, &model, &SolveOptions::default()).unwrap())
        });
    }
    group.finish();
}

criterion_group!(benches, optimize_n40, bks_sweep);
criterion_main!(benches);
