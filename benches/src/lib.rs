//! # bks-benches
//!
//! Criterion benchmarks of accuracy and speed; the benches live in `benches/benches/`.
