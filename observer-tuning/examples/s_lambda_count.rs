//! Driver for deterministic instruction counts of [`s_from_tracking_index`] (the host is shared,
//! so wall-clock benches are noisy): `s_lambda_count I N` calls it N times at the I-th λ of the
//! `s_from_lambda` bench (benches/benches/tuning.rs). Per-call instructions =
//! (Ir(N = 3000) − Ir(N = 1000)) / 2000 under `valgrind --tool=callgrind`.
#![allow(missing_docs)]
use bks_observer_tuning::s_from_tracking_index;
use std::hint::black_box;

const LAMBDAS: [f64; 6] = [1e-12, 1e-6, 729.0 / 3410.0, 10.0, 1e4, 1e12];

fn main() {
    let mut args = std::env::args().skip(1);
    let parse = |a: Option<String>| a.and_then(|a| a.parse::<usize>().ok());
    let (Some(i), Some(n)) = (parse(args.next()), parse(args.next())) else {
        eprintln!("usage: s_lambda_count INDEX(0..6) N");
        std::process::exit(2);
    };
    let Some(&l) = LAMBDAS.get(i) else {
        eprintln!("INDEX must be in 0..6, got {i}");
        std::process::exit(2);
    };
    let mut acc = 0.0;
    for _ in 0..n {
        acc += s_from_tracking_index(black_box(l)).unwrap_or(f64::NAN);
    }
    println!("{}", black_box(acc));
}
