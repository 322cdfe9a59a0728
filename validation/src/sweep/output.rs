//! Sweep outputs: reading `cells.jsonl` (torn last line detected), the summary
//! (`summary.json`, `summary.csv`), heatmap SVGs of the decisive metric and `index.html`.
//!
//! Summary, per factor combination × controller, for every metric and joint (and for the
//! decisive scalar, see [`decisive_value`]): `n` (cells with a value), the `median` over seeds
//! (type 7, `crate::stats::median`), and for a non-baseline controller `paired`: the mean of the
//! paired differences (controller − baseline, same seed) with the 95 % percentile bootstrap
//! interval of [`super::bootstrap`] (2000 resamples, RNG keyed by combination, controller,
//! metric and joint). A cell whose run failed (e.g. diverged) has no metrics and is counted in
//! `failed`; a null metric value (e.g. no settling) is left out of that metric's n.
//!
//! The summary is a pure function of the plan spec and the set of cell lines, and cells are
//! written in plan order, so a merged sweep's files equal an unsharded run's byte for byte.

use super::bootstrap::{paired_mean_ci, paired_median_ci, PairedDiff, LEVEL, RESAMPLES};
use super::cells::{Cell, Shard};
use super::plan::{fnv1a64, JointSel, PlanSpec};
use crate::error::{Result, ValidationError};
use crate::report::svg::esc;
use serde_json::{json, Value as Json};
use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::path::Path;

/// One recorded cell: its index, the line as written, and the parsed object.
#[derive(Debug, Clone, PartialEq)]
pub struct CellLine {
    /// Cell index in plan order.
    pub index: usize,
    /// The JSON line as written (no newline).
    pub raw: String,
    /// The parsed line.
    pub value: Json,
}

/// The complete lines of a `cells.jsonl` and the byte length they span (a torn tail — bytes
/// after the last newline — is excluded and reported by `valid_len < file length`).
#[derive(Debug, Clone, Default)]
pub struct Recorded {
    /// Distinct recorded cells, by index.
    pub cells: BTreeMap<usize, CellLine>,
    /// Bytes of the file up to and including the last newline.
    pub valid_len: u64,
    /// Total file length.
    pub file_len: u64,
}

fn sweep_err(what: impl Into<String>, message: impl Into<String>) -> ValidationError {
    ValidationError::Sweep {
        what: what.into(),
        message: message.into(),
    }
}

/// Largest cell line `read_cells` accepts on average (a line holds one cell's labels and
/// metrics: ~1 KB in the shipped plans).
pub const MAX_CELL_LINE_BYTES: u64 = 64 << 10;
const CELLS_WHAT: &str = "sweep cells file";

/// A `crate::limits` read error as a sweep error on `path` (its text minus the repeated path).
pub(crate) fn located(what: &str, path: &Path, e: anyhow::Error) -> ValidationError {
    let shown = path.display().to_string();
    let msg = format!("{e:#}");
    let prefix = format!("{what} {shown}: ");
    sweep_err(
        shown,
        msg.strip_prefix(&prefix).map(str::to_string).unwrap_or(msg),
    )
}

/// Reads `path` (missing file = nothing recorded) and checks every complete line: valid JSON
/// whose `index` is a cell of `shard` and whose `id` is that cell's id. A repeated cell must be
/// byte-identical to its first record (then it counts once); otherwise it is an error.
pub fn read_cells(path: &Path, spec: &PlanSpec, shard: Shard) -> Result<Recorded> {
    // Bounded read (issue 17's hostile-input rule): a regular file no larger than the plan's
    // cells can fill, MAX_CELL_LINE_BYTES each.
    let cap = (spec.cell_count() as u64)
        .saturating_mul(MAX_CELL_LINE_BYTES)
        .saturating_add(MAX_CELL_LINE_BYTES);
    let bytes = match crate::limits::read_bytes_if_exists(CELLS_WHAT, path, cap) {
        Ok(Some(b)) => b,
        Ok(None) => return Ok(Recorded::default()),
        Err(e) => return Err(located(CELLS_WHAT, path, e)),
    };
    let valid_len = bytes.iter().rposition(|&b| b == b'\n').map_or(0, |i| i + 1);
    let text = std::str::from_utf8(&bytes[..valid_len])
        .map_err(|e| sweep_err(path.display().to_string(), format!("not UTF-8: {e}")))?;
    let mut cells = BTreeMap::new();
    let total = spec.cell_count();
    for (ln, line) in text.lines().enumerate() {
        let at = || format!("{}:{}", path.display(), ln + 1);
        let value: Json = serde_json::from_str(line)
            .map_err(|e| sweep_err(at(), format!("not a JSON cell line: {e}")))?;
        let index = value["index"]
            .as_u64()
            .map(|i| i as usize)
            .filter(|&i| i < total)
            .ok_or_else(|| sweep_err(at(), format!("`index` missing or not in 0..{total}")))?;
        if !shard.holds(index) {
            return Err(sweep_err(
                at(),
                format!("cell {index} is not in shard {shard}"),
            ));
        }
        let id = Cell::at(spec, index).id(spec);
        if value["id"].as_str() != Some(id.as_str()) {
            return Err(sweep_err(
                at(),
                format!("`id` is {}, expected {id} for cell {index}", value["id"]),
            ));
        }
        match cells.get(&index) {
            Some(CellLine { raw, .. }) if raw == line => {}
            Some(_) => {
                return Err(sweep_err(
                    at(),
                    format!("cell {id} recorded twice with different results"),
                ))
            }
            None => {
                cells.insert(
                    index,
                    CellLine {
                        index,
                        raw: line.to_string(),
                        value,
                    },
                );
            }
        }
    }
    Ok(Recorded {
        cells,
        valid_len: valid_len as u64,
        file_len: bytes.len() as u64,
    })
}

/// The decisive scalar of a cell: the decisive metric at the chosen joint, or its maximum over
/// joints (`None` if the cell failed or any needed value is null).
pub fn decisive_value(spec: &PlanSpec, cell: &Json) -> Option<f64> {
    let arr = cell["metrics"][spec.decisive.as_str()].as_array()?;
    match spec.decisive_joint {
        JointSel::Joint(j) => arr.get(j - 1)?.as_f64(),
        JointSel::Max => arr
            .iter()
            .map(Json::as_f64)
            .try_fold(f64::NEG_INFINITY, |m, v| v.map(|v| m.max(v)))
            .filter(|m| m.is_finite()),
    }
}

fn stat_json(values: &[Option<f64>], base: Option<&[Option<f64>]>, key: &str) -> Result<Json> {
    let present: Vec<f64> = values.iter().flatten().copied().collect();
    let median = if present.is_empty() {
        Json::Null
    } else {
        json!(crate::stats::median(&present)?)
    };
    let mut o = json!({ "n": present.len(), "median": median });
    if let Some(b) = base {
        let d: Vec<f64> = values
            .iter()
            .zip(b)
            .filter_map(|(x, y)| Some((*x)? - (*y)?))
            .collect();
        let seed = fnv1a64(key.as_bytes());
        o["paired"] = match paired_mean_ci(&d, LEVEL, RESAMPLES, seed)? {
            None => Json::Null,
            Some(PairedDiff {
                n,
                mean_diff,
                ci_lo,
                ci_hi,
            }) => json!({ "n": n, "mean_diff": mean_diff, "ci": [ci_lo, ci_hi] }),
        };
        // The validation-v2 statistic (verdict::IntervalRule::V2): the median paired
        // difference with its percentile bootstrap interval, same resampling key.
        o["paired_median"] = match paired_median_ci(&d, LEVEL, RESAMPLES, seed)? {
            None => Json::Null,
            Some(PairedDiff {
                n,
                mean_diff: median_diff,
                ci_lo,
                ci_hi,
            }) => json!({ "n": n, "median_diff": median_diff, "ci": [ci_lo, ci_hi] }),
        };
    }
    Ok(o)
}

/// The summary groups of one factor combination, one per controller (module docs); `b` is the
/// baseline's index, `dof` the joints recorded. values[ctrl][metric][joint][seed].
fn combination_groups(
    spec: &PlanSpec,
    cells: &BTreeMap<usize, CellLine>,
    combo: usize,
    b: usize,
    dof: usize,
) -> Result<Vec<Json>> {
    let (ns, nc) = (spec.seeds.len(), spec.controllers.len());
    let metric_names = spec.metrics();
    let mut groups = Vec::with_capacity(nc);
    let cell_of = |c: usize, s: usize| cells.get(&((combo * nc + c) * ns + s)).map(|l| &l.value);
    let table = |c: usize| -> Vec<Vec<Vec<Option<f64>>>> {
        metric_names
            .iter()
            .map(|m| {
                (0..dof)
                    .map(|j| {
                        (0..ns)
                            .map(|s| cell_of(c, s).and_then(|v| v["metrics"][*m][j].as_f64()))
                            .collect()
                    })
                    .collect()
            })
            .collect()
    };
    let decisive = |c: usize| -> Vec<Option<f64>> {
        (0..ns)
            .map(|s| cell_of(c, s).and_then(|v| decisive_value(spec, v)))
            .collect()
    };
    let base_t = table(b);
    let base_d = decisive(b);
    for c in 0..nc {
        let n_rec = (0..ns).filter(|&s| cell_of(c, s).is_some()).count();
        let n_fail = (0..ns)
            .filter(|&s| cell_of(c, s).is_some_and(|v| !v["error"].is_null()))
            .count();
        let name = &spec.controllers[c];
        let t = table(c);
        let mut metrics = serde_json::Map::new();
        for (mi, m) in metric_names.iter().enumerate() {
            let per_joint: Vec<Json> = (0..dof)
                .map(|j| {
                    stat_json(
                        &t[mi][j],
                        (c != b).then_some(base_t[mi][j].as_slice()),
                        &format!("{combo}/{name}/{m}/{j}"),
                    )
                })
                .collect::<Result<_>>()?;
            metrics.insert((*m).to_string(), Json::Array(per_joint));
        }
        groups.push(json!({
            "combination": combo,
            "factors": spec.combo_json(combo),
            "controller": name,
            "cells": n_rec,
            "failed": n_fail,
            "decisive": stat_json(
                &decisive(c),
                (c != b).then_some(base_d.as_slice()),
                &format!("{combo}/{name}/decisive"),
            )?,
            "metrics": Json::Object(metrics),
        }));
    }
    Ok(groups)
}

/// The summary object (module docs). `cells` may be a subset of the plan (a shard).
pub fn summary(spec: &PlanSpec, hash: &str, cells: &BTreeMap<usize, CellLine>) -> Result<Json> {
    let b = spec
        .controllers
        .iter()
        .position(|c| *c == spec.baseline)
        .ok_or_else(|| sweep_err("plan", "baseline not among the controllers"))?;
    let dof = cells
        .values()
        .filter_map(|c| c.value["metrics"]["rms_error"].as_array().map(Vec::len))
        .max()
        .unwrap_or(0);
    // The combinations are summarised in parallel (rayon; each statistic's resampling stream is
    // keyed by its name, and the groups are collected in combination order, so the summary does
    // not depend on the threads).
    use rayon::prelude::*;
    let groups: Vec<Json> = (0..spec.combinations())
        .into_par_iter()
        .map(|combo| combination_groups(spec, cells, combo, b, dof))
        .collect::<Result<Vec<_>>>()?
        .into_iter()
        .flatten()
        .collect();
    let total = |key: &str| -> u64 { groups.iter().filter_map(|g| g[key].as_u64()).sum() };
    let (recorded, failed) = (total("cells"), total("failed"));
    Ok(json!({
        "plan_hash": hash,
        "cells_planned": spec.cell_count(),
        "cells_recorded": recorded,
        "cells_failed": failed,
        "controllers": spec.controllers,
        "baseline": spec.baseline,
        "seeds": spec.seeds,
        "factors": spec.factors,
        "decisive": { "metric": spec.decisive, "joint": spec.decisive_joint },
        "paired_statistic": format!(
            "mean of paired differences (controller - baseline, same seed); {LEVEL} percentile bootstrap interval, {RESAMPLES} resamples"
        ),
        "groups": groups,
    }))
}

fn csv_field(s: &str) -> String {
    if s.contains([',', '"', '\n']) {
        format!("\"{}\"", s.replace('"', "\"\""))
    } else {
        s.to_string()
    }
}

fn num(v: &Json) -> String {
    v.as_f64().map(|x| x.to_string()).unwrap_or_default()
}

fn plain(v: &Json) -> String {
    match v {
        Json::String(s) => s.clone(),
        other => other.to_string(),
    }
}

/// `summary.csv`: one row per combination × controller × metric × joint (plus the decisive
/// scalar, joint `decisive`).
pub fn summary_csv(spec: &PlanSpec, summary: &Json) -> String {
    let mut out = String::from("combination");
    for f in &spec.factors {
        out.push(',');
        out.push_str(&csv_field(&f.key));
    }
    out.push_str(",controller,metric,joint,n,median,n_pairs,mean_diff,ci_lo,ci_hi\n");
    let empty = Vec::new();
    for g in summary["groups"].as_array().unwrap_or(&empty) {
        let mut head = g["combination"].to_string();
        for f in &spec.factors {
            head.push(',');
            head.push_str(&csv_field(&plain(&g["factors"][f.key.as_str()])));
        }
        head.push(',');
        head.push_str(&csv_field(g["controller"].as_str().unwrap_or("")));
        let row = |out: &mut String, metric: &str, joint: &str, s: &Json| {
            let p = &s["paired"];
            let _ = writeln!(
                out,
                "{head},{metric},{joint},{},{},{},{},{},{}",
                s["n"],
                num(&s["median"]),
                p["n"].as_u64().map(|x| x.to_string()).unwrap_or_default(),
                num(&p["mean_diff"]),
                num(&p["ci"][0]),
                num(&p["ci"][1]),
            );
        };
        row(&mut out, &spec.decisive, "decisive", &g["decisive"]);
        for m in spec.metrics() {
            for (j, s) in g["metrics"][m]
                .as_array()
                .unwrap_or(&empty)
                .iter()
                .enumerate()
            {
                row(&mut out, m, &(j + 1).to_string(), s);
            }
        }
    }
    out
}

/// `paired.csv`: the decisive scalar's paired comparison per combination and non-baseline
/// controller, compact enough to ship with a plan — combination, the factor values, controller,
/// baseline, n, the median paired difference and its 95 % bootstrap interval (validation v2), the
/// paired mean difference and its interval, and the baseline's median.
pub fn paired_csv(spec: &PlanSpec, summary: &Json) -> String {
    let mut out = String::from("combination");
    for f in &spec.factors {
        out.push(',');
        out.push_str(&csv_field(&f.key));
    }
    out.push_str(",controller,baseline,metric,n,median_diff,median_ci_lo,median_ci_hi,mean_diff,mean_ci_lo,mean_ci_hi,baseline_median\n");
    let empty = Vec::new();
    let groups = summary["groups"].as_array().unwrap_or(&empty);
    let base_median = |combo: &Json| {
        groups
            .iter()
            .find(|g| g["combination"] == *combo && g["controller"] == spec.baseline.as_str())
            .map_or(String::new(), |g| num(&g["decisive"]["median"]))
    };
    for g in groups
        .iter()
        .filter(|g| g["controller"] != spec.baseline.as_str())
    {
        let _ = write!(out, "{}", g["combination"]);
        for f in &spec.factors {
            out.push(',');
            out.push_str(&csv_field(&plain(&g["factors"][f.key.as_str()])));
        }
        let (pm, p) = (&g["decisive"]["paired_median"], &g["decisive"]["paired"]);
        let _ = writeln!(
            out,
            ",{},{},{},{},{},{},{},{},{},{},{}",
            csv_field(g["controller"].as_str().unwrap_or("")),
            csv_field(&spec.baseline),
            csv_field(&spec.decisive),
            pm["n"].as_u64().map(|x| x.to_string()).unwrap_or_default(),
            num(&pm["median_diff"]),
            num(&pm["ci"][0]),
            num(&pm["ci"][1]),
            num(&p["mean_diff"]),
            num(&p["ci"][0]),
            num(&p["ci"][1]),
            base_median(&g["combination"]),
        );
    }
    out
}

fn file_part(s: &str) -> String {
    s.chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || c == '-' {
                c
            } else {
                '_'
            }
        })
        .collect()
}

/// Relative paired difference of the decisive scalar, % of the baseline's median, per group.
fn relative(summary: &Json, spec: &PlanSpec) -> BTreeMap<(usize, String), (Option<f64>, bool)> {
    let mut base_median = BTreeMap::new();
    let empty = Vec::new();
    let groups = summary["groups"].as_array().unwrap_or(&empty);
    for g in groups {
        if g["controller"] == spec.baseline.as_str() {
            base_median.insert(
                g["combination"].as_u64().unwrap_or(0) as usize,
                g["decisive"]["median"].as_f64(),
            );
        }
    }
    let mut out = BTreeMap::new();
    for g in groups {
        let combo = g["combination"].as_u64().unwrap_or(0) as usize;
        let p = &g["decisive"]["paired"];
        let rel = match (
            p["mean_diff"].as_f64(),
            base_median.get(&combo).copied().flatten(),
        ) {
            (Some(d), Some(m)) if m != 0.0 => Some(100.0 * d / m.abs()),
            _ => None,
        };
        let sig = match (p["ci"][0].as_f64(), p["ci"][1].as_f64()) {
            (Some(lo), Some(hi)) => lo > 0.0 || hi < 0.0,
            _ => false,
        };
        out.insert(
            (combo, g["controller"].as_str().unwrap_or("").to_string()),
            (rel, sig),
        );
    }
    out
}

/// Heatmaps of the decisive metric: for each non-baseline controller and each pair of factors
/// (rows × columns; a single factor gives one row), the paired mean difference against the
/// baseline in % of the baseline's median, the median over the other factors' levels when there
/// are more than two factors. `*` marks a cell (no other factors) whose interval excludes 0.
/// Returns (file name, SVG text).
pub fn heatmaps(spec: &PlanSpec, summary: &Json) -> Vec<(String, String)> {
    let rel = relative(summary, spec);
    let nf = spec.factors.len();
    let mut pairs: Vec<(usize, Option<usize>)> = Vec::new();
    if nf == 1 {
        pairs.push((0, None));
    }
    for a in 0..nf {
        for b in a + 1..nf {
            pairs.push((a, Some(b)));
        }
    }
    let mut out = Vec::new();
    for ctrl in spec.controllers.iter().filter(|c| **c != spec.baseline) {
        for &(a, b) in &pairs {
            let fa = &spec.factors[a];
            let cols: Vec<String> = match b {
                Some(b) => spec.factors[b].values.iter().map(plain).collect(),
                None => vec![String::new()],
            };
            let mut grid = vec![vec![Vec::new(); cols.len()]; fa.values.len()];
            let mut sig = vec![vec![false; cols.len()]; fa.values.len()];
            for combo in 0..spec.combinations() {
                let d = spec.combo_digits(combo);
                let (r, c) = (d[a], b.map_or(0, |b| d[b]));
                if let Some((v, s)) = rel.get(&(combo, ctrl.clone())) {
                    if let Some(v) = v {
                        grid[r][c].push(*v);
                    }
                    sig[r][c] = *s;
                }
            }
            let cell: Vec<Vec<Option<f64>>> = grid
                .iter()
                .map(|row| row.iter().map(|v| crate::stats::median(v).ok()).collect())
                .collect();
            let vmax = cell
                .iter()
                .flatten()
                .flatten()
                .fold(0.0f64, |m, v| m.max(v.abs()))
                .max(1e-12);
            let aggregated = nf > 2;
            let (cw, ch, left, top) = (96.0, 40.0, 150.0, 78.0);
            let w = left + cw * cols.len() as f64 + 20.0;
            let h = top + ch * fa.values.len() as f64 + 46.0;
            let mut s = String::new();
            let _ = writeln!(
                s,
                r#"<svg xmlns="http://www.w3.org/2000/svg" width="{w}" height="{h}" viewBox="0 0 {w} {h}" font-family="sans-serif" font-size="12">"#
            );
            let title = format!(
                "{} vs {}: paired mean difference of {} ({}), % of baseline median",
                ctrl,
                spec.baseline,
                spec.decisive,
                match spec.decisive_joint {
                    JointSel::Max => "max over joints".to_string(),
                    JointSel::Joint(j) => format!("joint {j}"),
                }
            );
            let _ = writeln!(
                s,
                r#"<text x="8" y="18" font-weight="bold">{}</text>"#,
                esc(&title)
            );
            let sub = if aggregated {
                "median over the other factors' levels; green = lower than baseline".to_string()
            } else {
                "* = 95 % bootstrap interval excludes 0; green = lower than baseline".to_string()
            };
            let _ = writeln!(s, r#"<text x="8" y="36">{}</text>"#, esc(&sub));
            if let Some(b) = b {
                let _ = writeln!(
                    s,
                    r#"<text x="{}" y="{}" text-anchor="middle">{}</text>"#,
                    left + cw * cols.len() as f64 / 2.0,
                    top - 22.0,
                    esc(&spec.factors[b].key)
                );
            }
            let _ = writeln!(
                s,
                r#"<text x="8" y="{}">{}</text>"#,
                top - 6.0,
                esc(&fa.key)
            );
            for (ci, c) in cols.iter().enumerate() {
                let _ = writeln!(
                    s,
                    r#"<text x="{}" y="{}" text-anchor="middle">{}</text>"#,
                    left + cw * (ci as f64 + 0.5),
                    top - 6.0,
                    esc(c)
                );
            }
            for (ri, rv) in fa.values.iter().enumerate() {
                let y = top + ch * ri as f64;
                let _ = writeln!(
                    s,
                    r#"<text x="{}" y="{}" text-anchor="end">{}</text>"#,
                    left - 8.0,
                    y + ch / 2.0 + 4.0,
                    esc(&plain(rv))
                );
                for ci in 0..cols.len() {
                    let x = left + cw * ci as f64;
                    let (fill, label) = match cell[ri][ci] {
                        None => ("#dddddd".to_string(), "—".to_string()),
                        Some(v) => {
                            let t = (v / vmax).clamp(-1.0, 1.0);
                            // Okabe–Ito green (#009E73) for lower, vermillion (#D55E00) for higher.
                            let (r, g, bl) = if t < 0.0 {
                                (0.0, 158.0, 115.0)
                            } else {
                                (213.0, 94.0, 0.0)
                            };
                            let a = t.abs();
                            let mix = |c: f64| (255.0 + (c - 255.0) * a).round() as u8;
                            let star = if sig[ri][ci] && !aggregated { "*" } else { "" };
                            (
                                format!("#{:02x}{:02x}{:02x}", mix(r), mix(g), mix(bl)),
                                format!("{v:+.1}%{star}"),
                            )
                        }
                    };
                    let _ = writeln!(
                        s,
                        r##"<rect x="{x}" y="{y}" width="{cw}" height="{ch}" fill="{fill}" stroke="#ffffff"/><text x="{}" y="{}" text-anchor="middle">{}</text>"##,
                        x + cw / 2.0,
                        y + ch / 2.0 + 4.0,
                        esc(&label)
                    );
                }
            }
            s.push_str("</svg>\n");
            let name = match b {
                Some(b) => format!(
                    "heatmap_{}_x_{}_{}.svg",
                    file_part(&fa.key),
                    file_part(&spec.factors[b].key),
                    file_part(ctrl)
                ),
                None => format!("heatmap_{}_{}.svg", file_part(&fa.key), file_part(ctrl)),
            };
            out.push((name, s));
        }
    }
    out
}

fn fmt_opt(v: &Json) -> String {
    v.as_f64().map_or("—".into(), |x| format!("{x:.4e}"))
}

/// `index.html`: the plan, the heatmaps and a table of the decisive metric per group.
pub fn index_html(spec: &PlanSpec, summary: &Json, heatmap_files: &[String]) -> String {
    let mut h = String::from(
        "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>bks sweep</title>\n<style>body{font-family:sans-serif;margin:2em}table{border-collapse:collapse}td,th{border:1px solid #ccc;padding:3px 8px;text-align:right}</style></head><body>\n",
    );
    let _ = writeln!(h, "<h1>bks sweep</h1>");
    let _ = writeln!(
        h,
        "<p>Plan hash <code>{}</code>; base scenario <code>{}</code>; {} cells planned, {} recorded, {} failed; controllers {} (baseline <b>{}</b>); seeds {:?}.</p>",
        esc(summary["plan_hash"].as_str().unwrap_or("")),
        esc(&spec.base),
        summary["cells_planned"],
        summary["cells_recorded"],
        summary["cells_failed"],
        esc(&spec.controllers.join(", ")),
        esc(&spec.baseline),
        spec.seeds
    );
    let _ = writeln!(
        h,
        "<p>Decisive metric: <code>{}</code>. Paired statistic: {}. Files: <a href=\"summary.json\">summary.json</a>, <a href=\"summary.csv\">summary.csv</a>, <a href=\"paired.csv\">paired.csv</a>, <a href=\"cells.jsonl\">cells.jsonl</a>.</p>",
        esc(&spec.decisive),
        esc(summary["paired_statistic"].as_str().unwrap_or(""))
    );
    for f in heatmap_files {
        let _ = writeln!(h, "<p><img src=\"{0}\" alt=\"{0}\"></p>", esc(f));
    }
    h.push_str("<table><tr><th>#</th>");
    for f in &spec.factors {
        let _ = write!(h, "<th>{}</th>", esc(&f.key));
    }
    h.push_str("<th>controller</th><th>n</th><th>median</th><th>paired mean diff</th><th>95 % CI</th><th>failed</th></tr>\n");
    let empty = Vec::new();
    for g in summary["groups"].as_array().unwrap_or(&empty) {
        let d = &g["decisive"];
        let _ = write!(h, "<tr><td>{}</td>", g["combination"]);
        for f in &spec.factors {
            let _ = write!(h, "<td>{}</td>", esc(&plain(&g["factors"][f.key.as_str()])));
        }
        let p = &d["paired"];
        let _ = writeln!(
            h,
            "<td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>[{}, {}]</td><td>{}</td></tr>",
            esc(g["controller"].as_str().unwrap_or("")),
            d["n"],
            fmt_opt(&d["median"]),
            fmt_opt(&p["mean_diff"]),
            fmt_opt(&p["ci"][0]),
            fmt_opt(&p["ci"][1]),
            g["failed"]
        );
    }
    h.push_str("</table>\n</body></html>\n");
    h
}

/// Writes the final files of a sweep directory from the recorded cells: `cells.jsonl` in plan
/// order, `summary.json`, `summary.csv`, the heatmaps and `index.html` (each atomically).
/// Returns the summary.
pub fn finalize(
    dir: &Path,
    spec: &PlanSpec,
    hash: &str,
    cells: &BTreeMap<usize, CellLine>,
) -> Result<Json> {
    let write = |name: &str, bytes: &[u8]| -> Result<()> {
        crate::cli::common::write_atomic(&dir.join(name), bytes)
            .map_err(|e| sweep_err(dir.join(name).display().to_string(), format!("{e:#}")))
    };
    let mut lines = String::new();
    for c in cells.values() {
        lines.push_str(&c.raw);
        lines.push('\n');
    }
    write(super::CELLS, lines.as_bytes())?;
    let s = summary(spec, hash, cells)?;
    let mut text =
        serde_json::to_string_pretty(&s).map_err(|e| sweep_err("summary.json", e.to_string()))?;
    text.push('\n');
    write("summary.json", text.as_bytes())?;
    write("summary.csv", summary_csv(spec, &s).as_bytes())?;
    write("paired.csv", paired_csv(spec, &s).as_bytes())?;
    let maps = heatmaps(spec, &s);
    for (name, svg) in &maps {
        write(name, svg.as_bytes())?;
    }
    let names: Vec<String> = maps.into_iter().map(|(n, _)| n).collect();
    write("index.html", index_html(spec, &s, &names).as_bytes())?;
    Ok(s)
}
