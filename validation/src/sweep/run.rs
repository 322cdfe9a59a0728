//! The driver of `bks sweep PLAN --out DIR [--shard I/N] [--resume]`.
//!
//! 1. The output directory is checked before anything is written: a directory holding a sweep
//!    (`sweep.json`) is only reused with `--resume`, and then only for the same plan hash and
//!    shard; any other non-empty directory is refused. A new directory gets its manifest first.
//! 2. With `--resume`, the complete lines of `cells.jsonl` are kept (each checked against the
//!    plan); bytes after the last newline (a line torn by a kill) are cut off and that cell is
//!    run again.
//! 3. The remaining cells of the shard run in parallel (rayon, via
//!    [`crate::montecarlo::run_jobs`]: progress bar on a terminal only); each finished cell is
//!    appended as one whole line with a single `write` on an `O_APPEND` file (no user-space
//!    buffer, so a killed process loses at most the cells still running).
//! 4. When every cell of the shard is recorded, the final files are written
//!    ([`super::output::finalize`]).

use super::cells::{run_cell, Cell, Shard};
use super::output::{finalize, read_cells};
use super::plan::Plan;
use super::{CELLS, MANIFEST};
use crate::error::{Result, ValidationError};
use crate::montecarlo::{run_jobs, Progress};
use serde_json::{json, Value as Json};
use std::io::Write;
use std::path::Path;
use std::sync::Mutex;

/// What a run did.
#[derive(Debug, Clone)]
pub struct RunReport {
    /// Cells in the whole plan.
    pub cells_total: usize,
    /// Cells in this shard.
    pub cells_in_shard: usize,
    /// Cells found already recorded (`--resume`).
    pub cells_skipped: usize,
    /// Cells run now.
    pub cells_run: usize,
    /// Whether a torn last line was cut off and its cell redone.
    pub torn_line_redone: bool,
    /// The summary written.
    pub summary: Json,
}

fn sweep_err(what: impl Into<String>, message: impl Into<String>) -> ValidationError {
    ValidationError::Sweep {
        what: what.into(),
        message: message.into(),
    }
}

/// The manifest object of a sweep directory.
pub fn manifest(plan_hash: &str, spec: &super::plan::PlanSpec, shard: Option<Shard>) -> Json {
    json!({
        "plan_hash": plan_hash,
        "bks_version": env!("CARGO_PKG_VERSION"),
        "source_commit": env!("BKS_SOURCE_COMMIT"),
        "plan": spec,
        "shard": shard.map(|s| s.to_string()),
        "cells_total": spec.cell_count(),
        "cells_in_shard": shard.unwrap_or(Shard::ALL).cells(spec).len(),
    })
}

/// Why a manifest's cells cannot be mixed with this build's, if they were recorded by another
/// build of bks (another version or source commit; `None` for this build).
pub fn other_build(m: &Json) -> Option<String> {
    let (v, c) = (env!("CARGO_PKG_VERSION"), env!("BKS_SOURCE_COMMIT"));
    let (mv, mc) = (m["bks_version"].as_str(), m["source_commit"].as_str());
    (mv != Some(v) || mc != Some(c)).then(|| {
        format!(
            "was written by bks {} built from commit {}, this is bks {v} from commit {c}; a sweep's cells come from one build, so it is refused (rerun it into a new directory)",
            mv.unwrap_or("?"),
            mc.unwrap_or("(not recorded)")
        )
    })
}

/// Reads a sweep directory's manifest.
pub fn read_manifest(dir: &Path) -> Result<Json> {
    let path = dir.join(MANIFEST);
    let text =
        crate::limits::read_text_file("sweep manifest", &path, crate::limits::MAX_TOML_BYTES)
            .map_err(|e| super::output::located("sweep manifest", &path, e))?;
    serde_json::from_str(&text).map_err(|e| {
        sweep_err(
            path.display().to_string(),
            format!("not a sweep manifest: {e}"),
        )
    })
}

/// Checks `out` for a run of `plan` (module docs, step 1); `Ok(true)` if it already holds this
/// sweep (resume), `Ok(false)` if it is absent or empty.
pub fn check_out_dir(out: &Path, plan: &Plan, shard: Option<Shard>, resume: bool) -> Result<bool> {
    let what = || format!("--out {}", out.display());
    if out.exists() && !out.is_dir() {
        return Err(sweep_err(what(), "exists and is not a directory"));
    }
    if out.join(MANIFEST).exists() {
        if !resume {
            return Err(sweep_err(
                what(),
                "already holds a sweep (sweep.json); pass --resume to finish it, or choose another directory",
            ));
        }
        let m = read_manifest(out)?;
        if let Some(why) = other_build(&m) {
            return Err(sweep_err(what(), why));
        }
        if m["plan_hash"].as_str() != Some(plan.hash.as_str()) {
            return Err(sweep_err(
                what(),
                format!(
                    "holds a sweep of another plan (plan hash {}, this plan {}); refusing to mix them",
                    m["plan_hash"], plan.hash
                ),
            ));
        }
        let here = shard.map(|s| s.to_string());
        if m["shard"] != json!(here) {
            return Err(sweep_err(
                what(),
                format!(
                    "holds shard {} of this plan, not {}",
                    m["shard"],
                    json!(here)
                ),
            ));
        }
        return Ok(true);
    }
    if out.is_dir() {
        let mut it = std::fs::read_dir(out).map_err(|e| sweep_err(what(), e.to_string()))?;
        if it.next().is_some() {
            return Err(sweep_err(
                what(),
                "is not empty and holds no sweep (no sweep.json)",
            ));
        }
    }
    Ok(false)
}

/// Runs the shard `shard` (`None` = the whole plan) of `plan` into `out` (module docs).
pub fn run(
    plan: &Plan,
    out: &Path,
    shard: Option<Shard>,
    resume: bool,
    progress: Progress,
) -> Result<RunReport> {
    let spec = &plan.spec;
    let sh = shard.unwrap_or(Shard::ALL);
    check_out_dir(out, plan, shard, resume)?;
    let io = |p: &Path, e: std::io::Error| ValidationError::Io {
        path: p.to_path_buf(),
        message: e.to_string(),
    };
    // One writer per directory: an exclusive advisory lock (flock) on the directory itself,
    // held until this run returns; a second `bks sweep` on the same --out is refused instead of
    // interleaving its lines with ours. Checked again under the lock (the other run may have
    // finished in between).
    let at_out = |e: std::io::Error| {
        sweep_err(
            format!("--out {}", out.display()),
            format!("cannot create or open the directory: {e}"),
        )
    };
    std::fs::create_dir_all(out).map_err(at_out)?;
    let lock = std::fs::File::open(out).map_err(at_out)?;
    if !crate::outdir::try_lock_exclusive(&lock).map_err(at_out)? {
        return Err(sweep_err(
            format!("--out {}", out.display()),
            "another bks sweep is writing to this directory (its lock is held); wait for it to finish or choose another directory",
        ));
    }
    let existing = check_out_dir(out, plan, shard, resume)?;
    if !existing {
        let mut text = serde_json::to_string_pretty(&manifest(&plan.hash, spec, shard))
            .map_err(|e| sweep_err(MANIFEST, e.to_string()))?;
        text.push('\n');
        crate::cli::common::write_atomic(&out.join(MANIFEST), text.as_bytes())
            .map_err(|e| sweep_err(out.join(MANIFEST).display().to_string(), format!("{e:#}")))?;
    }
    let cells_path = out.join(CELLS);
    let rec = read_cells(&cells_path, spec, sh)?;
    let torn = rec.file_len > rec.valid_len;
    if torn {
        let f = std::fs::OpenOptions::new()
            .write(true)
            .open(&cells_path)
            .map_err(|e| io(&cells_path, e))?;
        f.set_len(rec.valid_len).map_err(|e| io(&cells_path, e))?;
        f.sync_all().map_err(|e| io(&cells_path, e))?;
    }
    let mine = sh.cells(spec);
    let pending: Vec<Cell> = mine
        .iter()
        .filter(|c| !rec.cells.contains_key(&c.index))
        .cloned()
        .collect();
    let file = std::fs::OpenOptions::new()
        .create(true)
        .append(true)
        .open(&cells_path)
        .map_err(|e| io(&cells_path, e))?;
    let file = Mutex::new(file);
    run_jobs(&pending, "bks sweep", progress, |cell| -> Result<()> {
        let mut line = run_cell(plan, cell);
        line.push('\n');
        let mut f = file
            .lock()
            .map_err(|_| sweep_err(CELLS, "writer lock poisoned"))?;
        f.write_all(line.as_bytes())
            .map_err(|e| io(&cells_path, e))?;
        f.flush().map_err(|e| io(&cells_path, e))
    })?;
    drop(file);
    let done = read_cells(&cells_path, spec, sh)?;
    if let Some(c) = mine.iter().find(|c| !done.cells.contains_key(&c.index)) {
        return Err(sweep_err(
            cells_path.display().to_string(),
            format!("cell {} missing after the run", c.id(spec)),
        ));
    }
    let summary = finalize(out, spec, &plan.hash, &done.cells)?;
    drop(lock);
    Ok(RunReport {
        cells_total: spec.cell_count(),
        cells_in_shard: mine.len(),
        cells_skipped: mine.len() - pending.len(),
        cells_run: pending.len(),
        torn_line_redone: torn,
        summary,
    })
}
