//! # bks-validation
//!
//! The closed-loop validation suite of the bks toolkit (SPEC §5) and the `bks` command-line
//! tool (DESIGN §3). Each `bks` subcommand lives in its own module under [`cli`]; the binary in
//! `src/main.rs` only parses the command line and maps every error to exit status 2 with one line
//! on stderr.
//!
//! The library parts of the suite:
//! * [`metrics`] — tracking, estimation, settling, effort and chattering metrics on plain slices;
//! * [`stats`] — median, quantiles and spread over Monte Carlo seeds;
//! * [`verdict`] — the documented decision rules turning numbers into verdicts on C1–C8;
//! * [`montecarlo`] — the parallel seed harness with a terminal-only progress bar;
//! * [`scenario`] — scenario-file loading with file/line/key error messages;
//! * [`report`] — Markdown, HTML, SVG, CSV and JSON writers (the directory appears atomically);
//! * [`suite`] — the experiments behind each claim, assembling the [`report::Report`];
//! * [`sweep`] — `bks sweep`: parameter studies, sharded for SLURM job arrays, and their merge.

pub mod cli;
pub mod error;
pub mod limits;
pub mod metrics;
pub mod montecarlo;
pub mod outdir;
pub mod report;
pub mod scenario;
pub mod stats;
pub mod suite;
pub mod sweep;
pub mod verdict;

pub use error::{Result, ScenarioError, ValidationError};
