//! Benchmark: one `bks loop` analysis (issue 13 item 4) — building the closed-loop state-space
//! model and analysing it (faer eigenvalues of A, 60-point |E/D|(f) by reduced complex solves,
//! DC gain and group delay) — for `bks-smooth` in the paper loop at window m = 42 (dim 48) and
//! m = 250 (dim 256). Target: ≤ 1 ms at m = 42. The eigenvalues alone are timed alongside (the
//! O(dim³) part).
#![allow(missing_docs)] // criterion_group! generates undocumented items; bench targets are not library API
use bks_controller::analysis::LinearLoop;
use bks_controller::control::{paper_config_with, ControlSettings};
use criterion::{criterion_group, criterion_main, Criterion};
use std::hint::black_box;

fn loop_analysis(c: &mut Criterion) {
    let mut g = c.benchmark_group("loop_analysis/bks-smooth_paper");
    for m in [42usize, 250] {
        let mut s = ControlSettings::default();
        s.estimator.window = Some(m);
        let cfg = paper_config_with("bks-smooth", 1, &s).unwrap();
        g.bench_function(format!("analysis_m{m}"), |b| {
            b.iter(|| {
                let ll = LinearLoop::new(black_box(&cfg), 1e-3, 0).unwrap();
                ll.analyse(&cfg).unwrap()
            })
        });
        let ll = LinearLoop::new(&cfg, 1e-3, 0).unwrap();
        g.bench_function(format!("eigenvalues_only_m{m}"), |b| {
            b.iter(|| black_box(&ll).poles().unwrap())
        });
    }
    g.finish();
}

criterion_group!(benches, loop_analysis);
criterion_main!(benches);
