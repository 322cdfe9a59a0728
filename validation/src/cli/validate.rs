//! `bks validate [--out DIR] [--quick] [--json]` (DESIGN §3): runs the whole validation suite
//! and writes DIR/summary.json (claims [{id, verdict, evidence, …}], metrics, timings),
//! report.md, index.html, the SVG figures and the CSV signals. The directory appears atomically
//! (see `bks_validation::report`); nothing is written if the suite fails.

use crate::montecarlo::Progress;
use crate::suite::{self, SuiteConfig};
use anyhow::{bail, Context, Result};
use std::path::PathBuf;
use std::time::Instant;

/// Arguments of `bks validate`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// Directory to write the report into (replaced as a whole).
    #[arg(long, value_name = "DIR", default_value = "target/bks-report")]
    pub out: PathBuf,
    /// Shorter horizons and fewer seeds (a smoke run of every experiment).
    #[arg(long)]
    pub quick: bool,
    /// Monte Carlo seeds for the robustness runs (default: 50, or 8 with --quick).
    #[arg(long, value_name = "N", allow_negative_numbers = true)]
    pub seeds: Option<usize>,
    /// Raise the bound on --seeds to its large value (README "Limits").
    #[arg(long)]
    pub allow_large: bool,
    /// Self-test of the manipulator analysis (C2, C3, C8) on a synthetic closed loop whose
    /// answer is known: must-win (every claim holds), must-lose (none holds), lag-only (C2 holds
    /// only for bks-predict in the direct loop, from lag removal). Other claims: not measured.
    #[arg(long, value_name = "MODE")]
    pub synthetic: Option<String>,
    /// Print exactly one JSON object on stdout (the summary, plus `out` and `wall_time_s`).
    #[arg(long)]
    pub json: bool,
}

/// Runs `bks validate`.
pub fn run(args: &Args) -> Result<()> {
    let start = Instant::now();
    let mut cfg = SuiteConfig::new(args.quick);
    if let Some(n) = args.seeds {
        if n == 0 {
            bail!("--seeds 0: allowed: an integer >= 1");
        }
        let lim = crate::limits::Limits::new(args.allow_large);
        lim.at_most(
            "--seeds",
            n,
            lim.seeds(),
            "each seed runs the robustness simulations once",
        )?;
        cfg.seeds = n;
    }
    if let Some(m) = &args.synthetic {
        match suite::synthetic::Mode::parse(m) {
            Some(mode) => cfg.synthetic = Some(mode),
            None => bail!(
                "--synthetic {m}: allowed: {}",
                suite::synthetic::Mode::NAMES.join(", ")
            ),
        }
    }
    // Refuse a bad --out and prove the location writable before the suite runs.
    let out = crate::outdir::OutDir::prepare(&args.out)?;
    if args.json {
        cfg.progress = Progress::Hidden;
    }
    let report = suite::run(&cfg).context("validation suite")?;
    let rendered = report
        .render()
        .with_context(|| format!("--out {}: rendering the report", args.out.display()))?;
    let paths = out.commit(&rendered)?;
    let files: Vec<String> = paths
        .iter()
        .filter_map(|p| p.file_name().map(|n| n.to_string_lossy().to_string()))
        .collect();
    let wall = start.elapsed().as_secs_f64();
    let summary = &report.summary;
    if args.json {
        let mut v = serde_json::to_value(summary).context("serialising the summary")?;
        if let Some(o) = v.as_object_mut() {
            o.insert("out".into(), args.out.display().to_string().into());
            o.insert("files".into(), files.clone().into());
            o.insert("wall_time_s".into(), wall.into());
        }
        crate::cli::common::print_json(&v)?;
    } else {
        crate::outln!("{:<4} {:<50} evidence", "id", "verdict")?;
        for c in &summary.claims {
            let mut ev = c.evidence.clone();
            if ev.chars().count() > 100 {
                ev = ev.chars().take(97).collect::<String>() + "...";
            }
            crate::outln!("{:<4} {:<50} {}", c.id, c.verdict.to_string(), ev)?;
        }
        crate::outln!(
            "report: {}/index.html ({} files, {:.1} s{})",
            args.out.display(),
            summary
                .files
                .len()
                .max(report.figures.len() + report.csvs.len() + 3),
            wall,
            if args.quick { ", --quick" } else { "" }
        )?;
    }
    Ok(())
}
