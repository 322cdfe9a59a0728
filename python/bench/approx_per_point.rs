//! The Rust side of the `approx` per-point benchmark (issue 19, benches/README.md): the same
//! call the Python binding makes — prepare L_n(exp) from a closure, then evaluate it at 10⁶
//! points into a new vector — timed here in Rust. `python/bench/approx_per_point.py` times
//! `bks.Operator("bk", n).approx(math.exp, x)` on the same points.
//!
//! Run: `cargo run --release -p bks-python --example approx_per_point` (prints one JSON line per n:
//! the median over 15 repetitions of the time per point, ns).
#![allow(missing_docs)]

use bks_operators::{Operator, OperatorSpec};
use std::hint::black_box;
use std::time::Instant;

/// The benchmark's points: the golden-ratio sequence in (0, 1) of the criterion bench.
fn points(m: usize) -> Vec<f64> {
    (0..m)
        .map(|i| ((i as f64 + 0.5) * 0.618_033_988_749_894_9).fract())
        .collect()
}

fn main() {
    let xs = points(1_000_000);
    for n in [6_usize, 40, 1000] {
        let op = Operator::new(OperatorSpec::Bk { n }).expect("valid operator");
        let mut times = Vec::new();
        for _ in 0..15 {
            let t0 = Instant::now();
            let p = op.prepare_fn(f64::exp).expect("exp is finite");
            // The binding checks every x first, then evaluates without the check.
            assert!(xs.iter().all(|x| (0.0..=1.0).contains(x)));
            let out: Vec<f64> = xs.iter().map(|&x| p.eval_unchecked(x)).collect();
            black_box(&out);
            times.push(t0.elapsed().as_secs_f64());
        }
        times.sort_by(f64::total_cmp);
        let median = times[times.len() / 2];
        println!(
            "{{\"side\": \"rust\", \"operator\": \"bk\", \"n\": {n}, \"points\": {}, \"ns_per_point\": {:.2}}}",
            xs.len(),
            median / xs.len() as f64 * 1e9
        );
    }
}
