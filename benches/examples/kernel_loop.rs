//! A bare timing loop over one PUMA 560 dynamics kernel, for same-minute comparisons with
//! other programs (`benches/pinocchio/run.py` interleaves it with Pinocchio) and for
//! instruction counts under callgrind (difference of two iteration counts). The criterion
//! benches (`benches/dynamics.rs`) time the same calls with the same inputs.
//!
//! `cargo run --release -p bks-benches --example kernel_loop -- {rnea|mm|fd} N` prints
//! `<kernel>: X ns/iter` on stderr (RNEA with armature and friction; the mass matrix with
//! armature, both triangles copied out; forward dynamics = RNEA bias + CRBA + LDLᵀ).
//! q = qn of SPEC §4, q̇ = 0.5, q̈ = 1 (rad, rad/s, rad/s²) for every joint.

use bks_controller::dynamics::{forward_dynamics, mass_matrix, rnea};
use bks_controller::robot::presets::{puma560, PUMA560_QN};
use bks_controller::Data;
use std::hint::black_box;
use std::process::ExitCode;

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let (what, iters) = match args.as_slice() {
        [w, n] if ["rnea", "mm", "fd"].contains(&w.as_str()) => match n.parse::<usize>() {
            Ok(n) if n > 0 => (w.clone(), n),
            _ => {
                eprintln!("error: N must be a positive integer, got {n:?}");
                return ExitCode::from(2);
            }
        },
        _ => {
            eprintln!("usage: kernel_loop {{rnea|mm|fd}} N");
            return ExitCode::from(2);
        }
    };
    let m = puma560();
    let mut d = Data::new(&m);
    let q = PUMA560_QN.to_vec();
    let (qd, qdd) = (vec![0.5; 6], vec![1.0; 6]);
    let (mut tau, mut mm, mut out) = (vec![0.0; 6], vec![0.0; 36], vec![0.0; 6]);
    if let Err(e) = rnea(&m, &mut d, &q, &qd, &qdd, &mut tau) {
        eprintln!("error: {e}");
        return ExitCode::from(2);
    }
    let t0 = std::time::Instant::now();
    for _ in 0..iters {
        let r = match what.as_str() {
            "rnea" => rnea(
                &m,
                &mut d,
                black_box(&q),
                black_box(&qd),
                black_box(&qdd),
                &mut out,
            ),
            "mm" => mass_matrix(&m, &mut d, black_box(&q), &mut mm),
            _ => forward_dynamics(
                &m,
                &mut d,
                black_box(&q),
                black_box(&qd),
                black_box(&tau),
                &mut out,
            ),
        };
        if let Err(e) = r {
            eprintln!("error: {e}");
            return ExitCode::from(2);
        }
        black_box((&out, &mm));
    }
    let ns = t0.elapsed().as_nanos() as f64 / iters as f64;
    eprintln!("{what}: {ns:.1} ns/iter");
    ExitCode::SUCCESS
}
