//! The `bks` subcommands (DESIGN §3). One module per command; each exposes a clap `Args` struct
//! and a `run` function. Every command takes `--json` and then prints exactly one JSON object.

pub mod approx;
pub mod common;
pub mod dynamics;
pub mod loop_;
pub mod moments;
pub mod simulate;
pub mod sweep;
pub mod table1;
pub mod tune;
pub mod validate;
