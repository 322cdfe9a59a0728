//! `bks sweep merge DIR… --out DIR`: the union of shard directories, written as if the plan had
//! run unsharded (same manifest, cells in plan order, same summary — byte for byte).
//!
//! Refused, before anything is written: directories of different plans (plan hash), a torn or
//! inconsistent `cells.jsonl`, a cell recorded twice with different results, any cell of the plan
//! missing (a shard not run or not finished: resume it first), and an `--out` that holds a shard
//! or another plan's sweep or is a non-empty non-sweep directory. An `--out` holding the merged
//! sweep of the same plan is rewritten (re-running a merge job is harmless).

use super::cells::Shard;
use super::output::{finalize, read_cells, CellLine};
use super::plan::PlanSpec;
use super::run::{manifest, read_manifest};
use super::{CELLS, MANIFEST};
use crate::error::{Result, ValidationError};
use serde_json::Value as Json;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

fn sweep_err(what: impl Into<String>, message: impl Into<String>) -> ValidationError {
    ValidationError::Sweep {
        what: what.into(),
        message: message.into(),
    }
}

/// What a merge did.
#[derive(Debug, Clone)]
pub struct MergeReport {
    /// The plan hash.
    pub plan_hash: String,
    /// Cells merged (= cells of the plan).
    pub cells: usize,
    /// Directories read.
    pub inputs: usize,
    /// The summary written.
    pub summary: Json,
}

/// Merges `dirs` into `out` (module docs).
pub fn merge(dirs: &[PathBuf], out: &Path) -> Result<MergeReport> {
    let first = dirs
        .first()
        .ok_or_else(|| sweep_err("bks sweep merge", "no shard directories given"))?;
    let m0 = read_manifest(first)?;
    let hash = m0["plan_hash"]
        .as_str()
        .ok_or_else(|| sweep_err(first.join(MANIFEST).display().to_string(), "no plan_hash"))?
        .to_string();
    let spec: PlanSpec = serde_json::from_value(m0["plan"].clone()).map_err(|e| {
        sweep_err(
            first.join(MANIFEST).display().to_string(),
            format!("bad plan: {e}"),
        )
    })?;
    let mut cells: BTreeMap<usize, CellLine> = BTreeMap::new();
    for dir in dirs {
        let mpath = dir.join(MANIFEST).display().to_string();
        let m = read_manifest(dir)?;
        if let Some(why) = super::run::other_build(&m) {
            return Err(sweep_err(mpath, why));
        }
        if m["plan_hash"].as_str() != Some(hash.as_str()) {
            return Err(sweep_err(
                mpath,
                format!(
                    "plan hash {} differs from {}'s {hash}: shards of different plans are not merged",
                    m["plan_hash"],
                    first.display()
                ),
            ));
        }
        let shard = match m["shard"].as_str() {
            None => Shard::ALL,
            Some(s) => Shard::parse(s).map_err(|e| sweep_err(mpath.clone(), e.to_string()))?,
        };
        let cpath = dir.join(CELLS);
        let rec = read_cells(&cpath, &spec, shard)?;
        if rec.file_len > rec.valid_len {
            return Err(sweep_err(
                cpath.display().to_string(),
                "ends in a torn line (the shard was interrupted); finish it with --resume first",
            ));
        }
        for (i, c) in rec.cells {
            match cells.get(&i) {
                Some(prev) if prev.raw != c.raw => {
                    return Err(sweep_err(
                        cpath.display().to_string(),
                        format!(
                            "cell {} differs from its record in another directory",
                            c.value["id"]
                        ),
                    ))
                }
                Some(_) => {}
                None => {
                    cells.insert(i, c);
                }
            }
        }
    }
    let total = spec.cell_count();
    if cells.len() != total {
        let missing = (0..total).filter(|i| !cells.contains_key(i)).count();
        let first_missing = (0..total)
            .find(|i| !cells.contains_key(i))
            .map(|i| super::cells::Cell::at(&spec, i).id(&spec))
            .unwrap_or_default();
        return Err(sweep_err(
            "bks sweep merge",
            format!(
                "{missing} of {total} cells missing (first: {first_missing}); run or resume the missing shards"
            ),
        ));
    }
    // The output directory.
    let what = format!("--out {}", out.display());
    if out.exists() && !out.is_dir() {
        return Err(sweep_err(what, "exists and is not a directory"));
    }
    if out.join(MANIFEST).exists() {
        let m = read_manifest(out)?;
        if m["plan_hash"].as_str() != Some(hash.as_str()) || !m["shard"].is_null() {
            return Err(sweep_err(
                what,
                "holds a shard or another plan's sweep; merge into a new directory",
            ));
        }
    } else if out.is_dir()
        && std::fs::read_dir(out)
            .map_err(|e| sweep_err(what.clone(), e.to_string()))?
            .next()
            .is_some()
    {
        return Err(sweep_err(
            what,
            "is not empty and holds no sweep (no sweep.json)",
        ));
    }
    let mut text = serde_json::to_string_pretty(&manifest(&hash, &spec, None))
        .map_err(|e| sweep_err(MANIFEST, e.to_string()))?;
    text.push('\n');
    crate::cli::common::write_atomic(&out.join(MANIFEST), text.as_bytes())
        .map_err(|e| sweep_err(out.join(MANIFEST).display().to_string(), format!("{e:#}")))?;
    let summary = finalize(out, &spec, &hash, &cells)?;
    Ok(MergeReport {
        plan_hash: hash,
        cells: total,
        inputs: dirs.len(),
        summary,
    })
}
