//! # bks-benches
//!
//! Criterion benchmarks of accuracy and speed for the bks workspace; the benches live in
//! `benches/benches/`, the figures measured on the reference machine and every target of the
//! issues next to its measured value are in `benches/README.md`.
//!
//! | bench target | what |
//! |---|---|
//! | `operators` | evaluation per point at n = 6, 40, 1000, 10⁶ (coefficient form vs direct sum), preparation (cell means) |
//! | `tuning` | s from λ (stable Halley vs the paper's (53)), full design + verification, observer steps |
//! | `dynamics` | RNEA, mass matrix (CRBA and the RNEA-column oracle), forward dynamics for PUMA 560 and planar2; the 10-s reference run |
//! | `closed_loop` | one control step for 6 joints per controller; the 10-s case-2 closed-loop run per controller |
//! | `optimize` | one shape optimisation (LP, QP) at n = 40 on a 2001-point grid; BKS LP size sweep |
//! | `validation` | the whole `bks validate --quick` suite (report assembly, no files) |
//! | `accuracy` | the sup-norm error of each operator at n = 6, 40, 400 for the Table 1 functions, reported as a criterion measurement (and written to `benches/accuracy.csv`) |
//!
//! Run everything with `cargo bench -p bks-benches` (about 10 minutes on 2 cores), or one target
//! with `cargo bench -p bks-benches --bench accuracy`. This library has no API of its own.
