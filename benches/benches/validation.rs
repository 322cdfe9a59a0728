//! Benchmarks: the whole `bks validate --quick` suite (report assembly, without writing files).
#![allow(missing_docs)] // criterion_group! generates undocumented items; bench targets are not library API
use bks_validation::montecarlo::Progress;
use bks_validation::suite::{self, SuiteConfig};
use criterion::{criterion_group, criterion_main, Criterion};
use std::time::Duration;

fn validate_quick(c: &mut Criterion) {
    let mut cfg = SuiteConfig::new(true);
    cfg.progress = Progress::Hidden;
    let mut g = c.benchmark_group("validate");
    g.sample_size(10).measurement_time(Duration::from_secs(20));
    g.bench_function("quick", |b| {
        b.iter(|| suite::run(std::hint::black_box(&cfg)).map(|r| r.summary.claims.len()))
    });
    g.finish();
}

criterion_group!(benches, validate_quick);
criterion_main!(benches);
