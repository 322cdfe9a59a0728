//! Benchmark: `bks sweep` throughput in cells per second (issue 14), on one rayon thread and on
//! two (the 2-core target: ≥ 1.8× the one-thread rate).
//!
//! Two plans: `validation/sweeps/small.toml` (12 cells: 2 noise levels × raw, bks-smooth × 3
//! seeds; 1-s PUMA 560 runs at 1 kHz), where the fixed start-up and finalisation weigh, and
//! `validation/sweeps/throughput.toml` (the same with 30 seeds, 120 cells), a study's shape.
//! Each runs through `bks_validation::sweep::run::run` into a fresh directory per iteration, so
//! the time includes writing cells.jsonl, the summary (bootstrap), heatmaps and index.html —
//! the work of a real sweep. Criterion reports elements/s = cells/s.
#![allow(missing_docs)] // criterion_group! generates undocumented items; bench targets are not library API
use bks_validation::montecarlo::Progress;
use bks_validation::sweep::{run::run, Plan};
use criterion::{criterion_group, criterion_main, BatchSize, Criterion, Throughput};
use std::path::Path;

fn cells_per_second(c: &mut Criterion) {
    for name in ["small", "throughput"] {
        one_plan(c, name);
    }
}

fn one_plan(c: &mut Criterion, name: &str) {
    let file =
        Path::new(env!("CARGO_MANIFEST_DIR")).join(format!("../validation/sweeps/{name}.toml"));
    let plan = Plan::load(&file).expect("plan");
    let cells = plan.spec.cell_count() as u64;
    let root = std::env::temp_dir().join(format!("bks-sweep-bench-{}-{name}", std::process::id()));
    let mut g = c.benchmark_group("sweep/cells_per_second");
    g.sample_size(10);
    g.throughput(Throughput::Elements(cells));
    for threads in [1usize, 2] {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .expect("pool");
        let mut k = 0u64;
        g.bench_function(format!("{name}_plan_{threads}_threads"), |b| {
            b.iter_batched(
                || {
                    k += 1;
                    let d = root.join(format!("{threads}-{k}"));
                    let _ = std::fs::remove_dir_all(&d);
                    d
                },
                |d| {
                    pool.install(|| run(&plan, &d, None, false, Progress::Hidden))
                        .expect("sweep");
                    d
                },
                BatchSize::PerIteration,
            )
        });
    }
    g.finish();
    let _ = std::fs::remove_dir_all(&root);
}

criterion_group!(benches, cells_per_second);
criterion_main!(benches);
