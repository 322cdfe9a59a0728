//! Benchmarks: shape optimisation (placeholder until it lands).
#![allow(missing_docs)] // criterion_group! generates undocumented items; bench targets are not library API
use criterion::{criterion_group, criterion_main, Criterion};

fn placeholder(c: &mut Criterion) {
    c.bench_function("noop", |b| b.iter(|| std::hint::black_box(1.0_f64) + 1.0));
}

criterion_group!(benches, placeholder);
criterion_main!(benches);
