//! `bks sweep`: parameter studies over a grid of scenario settings × controllers × seeds, on one
//! machine (rayon) or as shards of a SLURM job array that are merged afterwards (DESIGN §3).
//!
//! * [`plan`] — the plan file (TOML): `[sweep]` base scenario, controllers, baseline, seeds,
//!   decisive metric; `[factors]` dotted scenario keys whose value lists span the grid (their
//!   Cartesian product). Every problem is an error naming the plan (or base) file and the key.
//! * [`cells`] — the cells (factor values, controller, seed) in their fixed order with stable ids,
//!   shard selection `--shard I/N`, and running one cell: the factor values are set on the base
//!   scenario's TOML tree **before** it is deserialised into `bks_controller::Scenario`, so any
//!   key the scenario supports can be a factor; the metrics are those of `bks simulate`.
//! * [`bootstrap`] — the paired difference against the baseline with a percentile bootstrap
//!   confidence interval (seeded, so a summary is a pure function of the cells).
//! * [`output`] — `cells.jsonl` (append in whole lines; a torn last line is detected), the
//!   summary (`summary.json`, `summary.csv`), heatmap SVGs and `index.html`.
//! * [`run`] — the driver behind `bks sweep PLAN --out DIR [--shard I/N] [--resume]`.
//! * [`merge`] — `bks sweep merge DIR… --out DIR` (refuses shards of different plans).
//! * [`slurm`] — `--emit-slurm FILE`: an sbatch job-array script plus a dependent merge job.
//!
//! Determinism: a cell's result depends only on the plan and the cell (seeded RNGs, no wall
//! clock), and the summary only on the set of cell lines, so the merged `summary.json` of any
//! sharding is byte-identical to the unsharded one.

pub mod bootstrap;
pub mod cells;
pub mod merge;
pub mod output;
pub mod plan;
pub mod run;
pub mod slurm;

pub use cells::{Cell, Shard};
pub use plan::Plan;

/// The manifest file every sweep directory carries (plan hash, plan, shard).
pub const MANIFEST: &str = "sweep.json";
/// The per-cell results file, one JSON object per line.
pub const CELLS: &str = "cells.jsonl";
