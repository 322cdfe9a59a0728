//! `bks sweep` (DESIGN §3): parameter studies ([`crate::sweep`]).
//!
//! * `bks sweep PLAN --out DIR [--shard I/N] [--resume] [--json]` runs the plan's cells (or shard
//!   I of N) in parallel (rayon; `RAYON_NUM_THREADS` caps the threads) and writes DIR/sweep.json,
//!   cells.jsonl, summary.json, summary.csv, heatmap_*.svg, index.html; it reports cells/s.
//! * `bks sweep merge DIR… --out DIR [--json]` merges shard directories.
//! * `bks sweep PLAN --out DIR --emit-slurm FILE [--shards N] [--time T] [--cpus-per-task C]
//!   [--partition P] [--bks PATH]` writes an sbatch job-array script ([`crate::sweep::slurm`]).
//!
//! Bad input (plan, flags, directories) exits 2 with one line naming the file and key or the
//! flag, before anything is written.

use super::common::print_json;
use crate::montecarlo::Progress;
use crate::sweep::{self, Plan, Shard};
use anyhow::{Context, Result};
use serde_json::json;
use std::path::{Path, PathBuf};
use std::time::Instant;

/// Arguments of `bks sweep`.
#[derive(Debug, clap::Args)]
#[command(args_conflicts_with_subcommands = true, subcommand_negates_reqs = true)]
pub struct Args {
    /// `merge`: merge shard directories.
    #[command(subcommand)]
    pub command: Option<SweepCommand>,
    /// Plan file (TOML).
    #[arg(value_name = "PLAN", required = true)]
    pub plan: Option<PathBuf>,
    /// Output directory (for --emit-slurm: where the cluster run puts its results).
    #[arg(long, value_name = "DIR", required = true)]
    pub out: Option<PathBuf>,
    /// Run only shard I of N (1 <= I <= N).
    #[arg(long, value_name = "I/N", conflicts_with = "emit_slurm")]
    pub shard: Option<String>,
    /// Skip cells already recorded in DIR/cells.jsonl (finish an interrupted sweep).
    #[arg(long, conflicts_with = "emit_slurm")]
    pub resume: bool,
    /// Write an sbatch job-array script to FILE instead of running.
    #[arg(long, value_name = "FILE")]
    pub emit_slurm: Option<PathBuf>,
    /// Array size (shards) for --emit-slurm.
    #[arg(long, value_name = "N", default_value_t = 4, requires = "emit_slurm")]
    pub shards: usize,
    /// Time limit per array task for --emit-slurm (SLURM syntax).
    #[arg(
        long,
        value_name = "T",
        default_value = "01:00:00",
        requires = "emit_slurm"
    )]
    pub time: String,
    /// CPUs per array task for --emit-slurm.
    #[arg(long, value_name = "C", default_value_t = 1, requires = "emit_slurm")]
    pub cpus_per_task: usize,
    /// SLURM partition for --emit-slurm.
    #[arg(long, value_name = "P", requires = "emit_slurm")]
    pub partition: Option<String>,
    /// The bks binary the jobs run (default: this one).
    #[arg(long, value_name = "PATH", requires = "emit_slurm")]
    pub bks: Option<PathBuf>,
    /// Print exactly one JSON object on stdout.
    #[arg(long)]
    pub json: bool,
}

/// Subcommands of `bks sweep`.
#[derive(Debug, clap::Subcommand)]
pub enum SweepCommand {
    /// Merge shard directories into one (byte-identical to an unsharded run).
    Merge(MergeArgs),
}

/// Arguments of `bks sweep merge`.
#[derive(Debug, clap::Args)]
pub struct MergeArgs {
    /// Shard directories.
    #[arg(value_name = "DIR", required = true, num_args = 1..)]
    pub dirs: Vec<PathBuf>,
    /// Output directory.
    #[arg(long, value_name = "DIR")]
    pub out: PathBuf,
    /// Print exactly one JSON object on stdout.
    #[arg(long)]
    pub json: bool,
}

/// The library error as one message (its `Display` already carries the file and key; anyhow's
/// alternate form would repeat the wrapped source).
fn flat(e: crate::ValidationError) -> anyhow::Error {
    anyhow::anyhow!("{e}")
}

fn absolute(p: &Path) -> Result<PathBuf> {
    std::path::absolute(p)
        .with_context(|| format!("{}: cannot make the path absolute", p.display()))
}

/// Runs `bks sweep`.
pub fn run(args: &Args) -> Result<()> {
    if let Some(SweepCommand::Merge(m)) = &args.command {
        return merge(m);
    }
    let (Some(plan_path), Some(out)) = (&args.plan, &args.out) else {
        anyhow::bail!("PLAN and --out DIR are required");
    };
    let shard = args
        .shard
        .as_deref()
        .map(Shard::parse)
        .transpose()
        .map_err(flat)?;
    let plan = Plan::load(plan_path).map_err(flat)?;
    if let Some(file) = &args.emit_slurm {
        return emit(args, &plan, plan_path, out, file);
    }
    let start = Instant::now();
    let r = sweep::run::run(&plan, out, shard, args.resume, Progress::Auto).map_err(flat)?;
    let wall = start.elapsed().as_secs_f64();
    let rate = if wall > 0.0 {
        r.cells_run as f64 / wall
    } else {
        0.0
    };
    let threads = rayon::current_num_threads();
    if args.json {
        return print_json(&json!({
            "plan_hash": plan.hash,
            "out": out.display().to_string(),
            // null when the whole plan runs (no --shard): a documented null.
            "shard": shard.map(|s| s.to_string()),
            "cells_total": r.cells_total,
            "cells_in_shard": r.cells_in_shard,
            "cells_skipped": r.cells_skipped,
            "cells_run": r.cells_run,
            "cells_failed": r.summary["cells_failed"],
            "torn_line_redone": r.torn_line_redone,
            "threads": threads,
            "wall_time_s": wall,
            "cells_per_s": rate,
        }));
    }
    crate::outln!(
        "bks sweep: plan {} (hash {}), shard {}: {} of {} cells run ({} already recorded{}), {} failed",
        plan_path.display(),
        plan.hash,
        shard.unwrap_or(Shard::ALL),
        r.cells_run,
        r.cells_in_shard,
        r.cells_skipped,
        if r.torn_line_redone { ", a torn last line redone" } else { "" },
        r.summary["cells_failed"],
    )?;
    crate::outln!(
        "bks sweep: {:.2} cells/s on {threads} threads ({:.2} s); results in {}/index.html",
        rate,
        wall,
        out.display()
    )?;
    Ok(())
}

fn emit(args: &Args, plan: &Plan, plan_path: &Path, out: &Path, file: &Path) -> Result<()> {
    let bks = match &args.bks {
        Some(p) => absolute(p)?,
        None => std::env::current_exe().context("--bks: cannot find this executable")?,
    };
    let opts = sweep::slurm::SlurmOptions {
        shards: args.shards,
        time: args.time.clone(),
        cpus_per_task: args.cpus_per_task,
        partition: args.partition.clone(),
    };
    let text = sweep::slurm::script(
        &opts,
        &bks,
        &absolute(plan_path)?,
        &absolute(out)?,
        &plan.hash,
        plan.spec.cell_count(),
    )
    .map_err(flat)?;
    super::common::write_atomic(file, text.as_bytes())
        .with_context(|| format!("--emit-slurm {}", file.display()))?;
    if args.json {
        return print_json(&json!({
            "script": file.display().to_string(),
            "plan_hash": plan.hash,
            "shards": args.shards,
            "cells_total": plan.spec.cell_count(),
            "out": out.display().to_string(),
        }));
    }
    crate::outln!(
        "bks sweep: wrote {} ({} cells, {} shards); submit with `bash {}`",
        file.display(),
        plan.spec.cell_count(),
        args.shards,
        file.display()
    )?;
    Ok(())
}

fn merge(m: &MergeArgs) -> Result<()> {
    let r = sweep::merge::merge(&m.dirs, &m.out).map_err(flat)?;
    if m.json {
        return print_json(&json!({
            "plan_hash": r.plan_hash,
            "out": m.out.display().to_string(),
            "inputs": r.inputs,
            "cells": r.cells,
            "cells_failed": r.summary["cells_failed"],
        }));
    }
    crate::outln!(
        "bks sweep merge: {} directories, {} cells (plan hash {}) -> {}/index.html",
        r.inputs,
        r.cells,
        r.plan_hash,
        m.out.display()
    )?;
    Ok(())
}
