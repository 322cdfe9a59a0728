//! Where the claims hold (issue 15, items 5 and 6): the sensitivity maps of the
//! disturbance-attributable C2 error and the loop picture |E/D|(f).
//!
//! **Maps.** The maps are *shipped*, not recomputed by `bks validate`: each plan in
//! `validation/sweeps/map-*.toml` runs as `bks sweep PLAN --out DIR` (one command; a few minutes
//! on two cores, see the README), and its `paired.csv` — the decisive scalar's paired comparison
//! per cell — is committed as `validation/sweeps/results/map-*.csv` and compiled into the binary.
//! The decisive scalar is `attributable_window_rms_error` (the case's window RMS error minus the
//! same seed's reference run with the disturbance off, max over joints), so a map cell is the
//! median over seeds of (reading − raw) of that difference, with its 95 % bootstrap interval.
//!
//! A cell counts as a **win** for the reading under the validation-v2 rule
//! ([`IntervalRule::V2`]): the interval lies below 0, the median effect is at least the rule's
//! margin of raw's median, and n ≥ the rule's minimum; a **loss** in the mirror case.
//! [`boundary_sentence`] turns the win set into one sentence per reading.
//!
//! **Loop picture.** [`loop_picture`] runs the linear closed-loop analysis
//! (`bks_controller::analysis`, the model behind `bks loop`) for every estimator in both loops and
//! plots |E/D|(f); its sentence compares the DC gains from the estimate error D − D̂ to the
//! tracking error of the two loops.

use super::Part;
use crate::error::{Result, ValidationError};
use crate::report::plots::Heatmap;
use crate::report::svg::{Figure, LineChart, Series};
use crate::report::{NamedFigure, Section, Table};
use crate::verdict::IntervalRule;
use bks_controller::analysis::LinearLoop;
use bks_controller::control::{paper_config_with, ControlSettings, LoopKind};

/// The BKS readings the maps compare with raw, in report order.
pub const READINGS: [&str; 4] = ["bks-smooth", "bks-predict", "bks-adaptive", "bks-composite"];

/// A shipped map: plan file stem, its CSV text, the row and column factor keys, and a phrase
/// for the fixed conditions.
pub struct ShippedMap {
    /// Plan stem, e.g. `map-s-measurement` (plan `validation/sweeps/<stem>.toml`).
    pub stem: &'static str,
    /// The sweep's `paired.csv`, as committed.
    pub csv: &'static str,
    /// Row factor key.
    pub row_key: &'static str,
    /// Column factor key.
    pub col_key: &'static str,
    /// Short axis names for sentences.
    pub row_name: &'static str,
    /// Short axis names for sentences.
    pub col_name: &'static str,
    /// What is held fixed.
    pub fixed: &'static str,
}

/// The maps shipped with this build (module docs).
pub const SHIPPED: [ShippedMap; 3] = [
    ShippedMap {
        stem: "map-s-measurement",
        csv: include_str!("../../sweeps/results/map-s-measurement.csv"),
        row_key: "observer.s",
        col_key: "noise.measurement_sigma",
        row_name: "s",
        col_name: "measurement σ",
        fixed: "vibration off",
    },
    ShippedMap {
        stem: "map-s-vibration",
        csv: include_str!("../../sweeps/results/map-s-vibration.csv"),
        row_key: "observer.s",
        col_key: "noise.vibration_sigma",
        row_name: "s",
        col_name: "vibration σ",
        fixed: "measurement σ 1e-4 rad",
    },
    ShippedMap {
        stem: "map-window-evalx",
        csv: include_str!("../../sweeps/results/map-window-evalx.csv"),
        row_key: "estimator.window",
        col_key: "estimator.eval_x",
        row_name: "m",
        col_name: "x",
        fixed: "s = 0.55, measurement σ 1e-3 rad, vibration off",
    },
];

/// One map cell: the paired comparison (reading − raw) of the decisive scalar.
#[derive(Debug, Clone, PartialEq)]
pub struct MapCell {
    /// Pairs.
    pub n: usize,
    /// Median paired difference, rad.
    pub median: f64,
    /// 95 % bootstrap interval (absent for n < 2).
    pub ci: Option<(f64, f64)>,
    /// Raw's median of the decisive scalar, rad.
    pub baseline_median: f64,
}

impl MapCell {
    /// +1 win, −1 loss, 0 undecided, under `rule` (module docs).
    pub fn outcome(&self, rule: &IntervalRule) -> i8 {
        let Some((lo, hi)) = self.ci else { return 0 };
        if self.n < rule.min_n {
            return 0;
        }
        let rel = -self.median / self.baseline_median.abs().max(f64::MIN_POSITIVE);
        if hi < 0.0 && rel >= rule.margin {
            1
        } else if lo > 0.0 && rel <= -rule.margin {
            -1
        } else {
            0
        }
    }
}

/// A grid for one (loop, reading): `cells[r][c]`, `None` where the CSV has no value.
#[derive(Debug, Clone, PartialEq)]
pub struct MapGrid {
    /// Row levels as written in the CSV.
    pub rows: Vec<String>,
    /// Column levels.
    pub cols: Vec<String>,
    /// The cells.
    pub cells: Vec<Vec<Option<MapCell>>>,
}

fn map_err(what: &str, message: String) -> ValidationError {
    ValidationError::Report {
        what: what.to_string(),
        message,
    }
}

/// Parses a sweep `paired.csv` into one grid per (loop, controller): rows = the levels of
/// `row_key`, columns = those of `col_key`, in order of first appearance. Every other factor
/// except `controller.loop` must be single-valued.
///
/// # Errors
/// A missing column, a malformed number, a second level of another factor, a cell given twice.
pub fn parse_paired_csv(
    what: &str,
    text: &str,
    row_key: &str,
    col_key: &str,
) -> Result<Vec<((String, String), MapGrid)>> {
    let mut lines = text.lines();
    let header: Vec<&str> = lines
        .next()
        .ok_or_else(|| map_err(what, "empty file".into()))?
        .split(',')
        .collect();
    let col = |name: &str| {
        header
            .iter()
            .position(|h| *h == name)
            .ok_or_else(|| map_err(what, format!("no column `{name}`")))
    };
    let (il, ictl) = (col("controller.loop")?, col("controller")?);
    if lines.clone().next().is_none() {
        return Ok(Vec::new());
    }
    let (ir, ic) = (col(row_key)?, col(col_key)?);
    let (inn, imed, ilo, ihi, ibm) = (
        col("n")?,
        col("median_diff")?,
        col("median_ci_lo")?,
        col("median_ci_hi")?,
        col("baseline_median")?,
    );
    let factor_cols: Vec<usize> = (1..ictl).filter(|&i| ![ir, ic, il].contains(&i)).collect();
    let mut fixed: Vec<Option<String>> = vec![None; header.len()];
    let mut rows: Vec<String> = Vec::new();
    let mut cols: Vec<String> = Vec::new();
    let mut raw: Vec<(String, String, String, String, MapCell)> = Vec::new();
    for (k, line) in lines.enumerate() {
        let at = |m: String| map_err(what, format!("line {}: {m}", k + 2));
        let f: Vec<&str> = line.split(',').collect();
        if f.len() != header.len() {
            return Err(at(format!(
                "{} fields for {} columns",
                f.len(),
                header.len()
            )));
        }
        for &i in &factor_cols {
            match &fixed[i] {
                None => fixed[i] = Some(f[i].to_string()),
                Some(v) if v == f[i] => {}
                Some(v) => {
                    return Err(at(format!(
                        "factor `{}` has two levels ({v}, {}); a map has two axes and the loop",
                        header[i], f[i]
                    )))
                }
            }
        }
        let num = |i: usize| -> Result<Option<f64>> {
            if f[i].is_empty() {
                return Ok(None);
            }
            f[i].parse::<f64>()
                .map(Some)
                .map_err(|_| at(format!("`{}` = `{}` is not a number", header[i], f[i])))
        };
        let n = if f[inn].is_empty() {
            0
        } else {
            f[inn]
                .parse::<usize>()
                .map_err(|_| at(format!("`n` = `{}` is not a count", f[inn])))?
        };
        if !rows.iter().any(|r| r == f[ir]) {
            rows.push(f[ir].to_string());
        }
        if !cols.iter().any(|c| c == f[ic]) {
            cols.push(f[ic].to_string());
        }
        let (Some(median), Some(bm)) = (num(imed)?, num(ibm)?) else {
            continue;
        };
        let ci = match (num(ilo)?, num(ihi)?) {
            (Some(a), Some(b)) => Some((a, b)),
            _ => None,
        };
        raw.push((
            f[il].to_string(),
            f[ictl].to_string(),
            f[ir].to_string(),
            f[ic].to_string(),
            MapCell {
                n,
                median,
                ci,
                baseline_median: bm,
            },
        ));
    }
    let mut out: Vec<((String, String), MapGrid)> = Vec::new();
    for (lp, ctl, r, c, cell) in raw {
        let key = (lp.clone(), ctl.clone());
        let idx = match out.iter().position(|(k, _)| *k == key) {
            Some(i) => i,
            None => {
                out.push((
                    key,
                    MapGrid {
                        rows: rows.clone(),
                        cols: cols.clone(),
                        cells: vec![vec![None; cols.len()]; rows.len()],
                    },
                ));
                out.len() - 1
            }
        };
        let ri = rows.iter().position(|x| *x == r).unwrap_or(0);
        let ci = cols.iter().position(|x| *x == c).unwrap_or(0);
        let slot = &mut out[idx].1.cells[ri][ci];
        if slot.is_some() {
            return Err(map_err(
                what,
                format!("cell loop = {lp}, {ctl}, {row_key} = {r}, {col_key} = {c} given twice"),
            ));
        }
        *slot = Some(cell);
    }
    Ok(out)
}

/// A set of level indices as words: `x ≥ v` / `x ≤ v` / `a ≤ x ≤ b` for a contiguous run
/// touching an end or inside, else `x ∈ {…}`.
fn levels_phrase(name: &str, levels: &[String], idx: &[usize]) -> String {
    let contiguous = idx.windows(2).all(|w| w[1] == w[0] + 1);
    match idx {
        [] => String::new(),
        [i] => format!("{name} = {}", levels[*i]),
        _ if contiguous && idx[0] == 0 => format!("{name} ≤ {}", levels[*idx.last().unwrap_or(&0)]),
        _ if contiguous && *idx.last().unwrap_or(&0) == levels.len() - 1 => {
            format!("{name} ≥ {}", levels[idx[0]])
        }
        _ if contiguous => format!(
            "{} ≤ {name} ≤ {}",
            levels[idx[0]],
            levels[*idx.last().unwrap_or(&0)]
        ),
        _ => format!(
            "{name} ∈ {{{}}}",
            idx.iter()
                .map(|&i| levels[i].as_str())
                .collect::<Vec<_>>()
                .join(", ")
        ),
    }
}

/// Describes the cells where `f(cell)` holds, as a disjunction of row-groups × column sets
/// (rows with the same column set are grouped); empty string when none.
fn describe(
    grid: &MapGrid,
    row_name: &str,
    col_name: &str,
    hit: &dyn Fn(&MapCell) -> bool,
) -> String {
    let sets: Vec<Vec<usize>> = grid
        .cells
        .iter()
        .map(|r| {
            r.iter()
                .enumerate()
                .filter(|(_, c)| c.as_ref().is_some_and(hit))
                .map(|(i, _)| i)
                .collect()
        })
        .collect();
    let mut groups: Vec<(Vec<usize>, Vec<usize>)> = Vec::new(); // (rows, cols)
    for (r, set) in sets.iter().enumerate() {
        if set.is_empty() {
            continue;
        }
        match groups.iter_mut().find(|(_, c)| c == set) {
            Some(g) => g.0.push(r),
            None => groups.push((vec![r], set.clone())),
        }
    }
    groups
        .iter()
        .map(|(rs, cs)| {
            let all_rows = rs.len() == grid.rows.len();
            let all_cols = cs.len() == grid.cols.len();
            match (all_rows, all_cols) {
                (true, true) => "everywhere".to_string(),
                (true, false) => levels_phrase(col_name, &grid.cols, cs),
                (false, true) => levels_phrase(row_name, &grid.rows, rs),
                (false, false) => format!(
                    "{} with {}",
                    levels_phrase(row_name, &grid.rows, rs),
                    levels_phrase(col_name, &grid.cols, cs)
                ),
            }
        })
        .collect::<Vec<_>>()
        .join("; or ")
}

/// The boundary sentence of one reading on one map (module docs): where it beats raw in each
/// loop, or "nowhere on this grid", plus how many cells it loses.
pub fn boundary_sentence(
    reading: &str,
    grids: &[(String, &MapGrid)],
    row_name: &str,
    col_name: &str,
    rule: &IntervalRule,
) -> String {
    let total: usize = grids
        .iter()
        .map(|(_, g)| g.cells.iter().flatten().filter(|c| c.is_some()).count())
        .sum();
    let count = |sign: i8| -> usize {
        grids
            .iter()
            .map(|(_, g)| {
                g.cells
                    .iter()
                    .flatten()
                    .flatten()
                    .filter(|c| c.outcome(rule) == sign)
                    .count()
            })
            .sum()
    };
    let (wins, losses) = (count(1), count(-1));
    let tail = format!(
        " ({wins} of {total} cells better, {losses} worse, {} undecided)",
        total - wins - losses
    );
    if wins == 0 {
        return format!("{reading} beats raw nowhere on this grid{tail}.");
    }
    let parts: Vec<String> = grids
        .iter()
        .filter_map(|(lp, g)| {
            let d = describe(g, row_name, col_name, &|c| c.outcome(rule) == 1);
            (!d.is_empty()).then(|| format!("loop = {lp}: {d}"))
        })
        .collect();
    let everywhere = wins == total;
    if everywhere {
        format!("{reading} beats raw everywhere on this grid{tail}.")
    } else {
        format!("{reading} beats raw only when {}{tail}.", parts.join("; "))
    }
}

/// The maps section: one heatmap per (map, reading, loop) and one boundary sentence per
/// (map, reading).
pub fn maps_part() -> Result<Part> {
    let rule = IntervalRule::V2;
    let mut part = Part::default();
    let mut intro = Section {
        title: "Where C2 holds — sensitivity maps (shipped sweeps)".into(),
        ..Section::default()
    };
    intro.paragraphs.push(format!(
        "Each cell: the median over seeds of (reading − raw) of the disturbance-attributable window error — the case's window RMS tracking error minus that of the same seed's reference run with the disturbance off (same noise realisation), max over joints, in mrad; negative = the reading's disturbance-attributable error is smaller. * = better under the decision rule: {}. The maps are shipped with their results (validation/sweeps/results/*.csv) and are not recomputed by bks validate; each is re-run with one command, `bks sweep validation/sweeps/<plan>.toml --out DIR`, whose paired.csv replaces the shipped file.",
        rule.describe()
    ));
    intro.paragraphs.push("Caveat: the comparison is against raw only; whether a win is due to BKS or to the lag handling alone is the question of the per-loop comparisons against the non-BKS controls (boxcar, lsq-predict) in C2's evidence. Where the noise dominates the window error, raw's attributable error can be close to 0 (the disturbance is masked), and a cell's relative effect is then measured against a tiny baseline.".into());
    part.sections.push(intro);
    let mut boundary = serde_json::Map::new();
    for m in &SHIPPED {
        let mut sec = Section {
            title: format!(
                "Where C2 holds — {} × {} ({}; plan {}.toml)",
                m.row_name, m.col_name, m.fixed, m.stem
            ),
            ..Section::default()
        };
        let grids = parse_paired_csv(m.stem, m.csv, m.row_key, m.col_key)?;
        if grids.is_empty() {
            sec.paragraphs.push(format!(
                "{}: no results shipped in this build (validation/sweeps/results/{}.csv has no rows).",
                m.stem, m.stem
            ));
        }
        let mut sentences = serde_json::Map::new();
        for reading in READINGS {
            let mine: Vec<(String, &MapGrid)> = grids
                .iter()
                .filter(|((_, c), _)| c == reading)
                .map(|((l, _), g)| (l.clone(), g))
                .collect();
            if mine.is_empty() {
                continue;
            }
            let sentence = boundary_sentence(reading, &mine, m.row_name, m.col_name, &rule);
            sec.paragraphs.push(sentence.clone());
            sentences.insert(reading.to_string(), sentence.into());
            let panels: Vec<Heatmap> = mine
                .iter()
                .map(|(lp, g)| {
                    let values: Vec<Vec<f64>> = g
                        .cells
                        .iter()
                        .map(|r| {
                            r.iter()
                                .map(|c| c.as_ref().map_or(f64::NAN, |c| 1e3 * c.median))
                                .collect()
                        })
                        .collect();
                    let marks: Vec<Vec<bool>> = g
                        .cells
                        .iter()
                        .map(|r| {
                            r.iter()
                                .map(|c| c.as_ref().is_some_and(|c| c.outcome(&rule) == 1))
                                .collect()
                        })
                        .collect();
                    Heatmap {
                        title: format!("{reading} − raw, loop = {lp}"),
                        subtitle: format!(
                            "attributable window error, median paired diff. [mrad]; {}",
                            m.fixed
                        ),
                        row_key: m.row_key.into(),
                        col_key: m.col_key.into(),
                        rows: g.rows.clone(),
                        cols: g.cols.clone(),
                        values,
                        marks,
                        decimals: 2,
                    }
                })
                .collect();
            let svg = Heatmap::side_by_side(&panels)?;
            let name = format!("map_{}_{}", &m.stem[4..], reading).replace('-', "_");
            sec.figures.push(name.clone());
            part.figures.push(NamedFigure {
                name,
                caption: format!(
                    "{reading} vs raw, loops {} (left to right): attributable C2 window error over {} × {} ({}); * = better under the rule; each panel has its own colour scale.",
                    mine.iter().map(|(l, _)| l.as_str()).collect::<Vec<_>>().join(", "),
                    m.row_key,
                    m.col_key,
                    m.fixed
                ),
                svg,
            });
        }
        boundary.insert(m.stem.to_string(), serde_json::Value::Object(sentences));
        part.sections.push(sec);
    }
    part.metrics
        .insert("maps_boundary".into(), serde_json::Value::Object(boundary));
    Ok(part)
}

/// Estimators of the loop picture.
pub const LOOP_ESTIMATORS: [&str; 7] = [
    "raw",
    "bks-smooth",
    "bks-predict",
    "bks-adaptive",
    "bks-composite",
    "boxcar",
    "lsq-predict",
];

/// The loop picture (module docs): |E/D|(f) per estimator in both loops, a table of the DC gains
/// and group delays, and the generated sentence on the paper loop's lag sensitivity.
pub fn loop_picture() -> Result<Part> {
    let dt = 1e-3;
    let mut part = Part::default();
    let mut panels = Vec::new();
    let mut t = Table::new(
        "Linear closed loop (one joint, q̈ = u + D, 1 kHz, Table 2 gains, s = 0.55)",
        &[
            "loop",
            "estimator",
            "DC gain (D − D̂) → e [s²]",
            "group delay D → D̂ [samples]",
            "spectral radius",
            "|E/D| at 1 Hz [s²]",
        ],
    );
    let mut dc = std::collections::BTreeMap::new();
    let mut metrics = serde_json::Map::new();
    for lk in [LoopKind::Paper, LoopKind::Direct] {
        let mut chart = LineChart::new(
            format!("|E/D|(f), loop = {}", lk.name()),
            "log10 f [Hz]",
            "20 log10 |E/D| [dB re 1 s²]",
        )
        .size(620.0, 340.0);
        for name in LOOP_ESTIMATORS {
            let mut settings = ControlSettings::default();
            settings.controller.loop_kind = lk;
            let cfg = paper_config_with(name, 1, &settings)
                .map_err(|e| map_err("loop picture", format!("{name}: {e}")))?;
            let ll = LinearLoop::new(&cfg, dt, 0)
                .map_err(|e| map_err("loop picture", format!("{name}: {e}")))?;
            let a = ll
                .analyse(&cfg)
                .map_err(|e| map_err("loop picture", format!("{name}: {e}")))?;
            let x: Vec<f64> = a.freq_hz.iter().map(|f| f.log10()).collect();
            let y: Vec<f64> = a.magnitude.iter().map(|m| 20.0 * m.log10()).collect();
            let at1 = a
                .freq_hz
                .iter()
                .zip(&a.magnitude)
                .min_by(|p, q| (p.0.ln().abs()).total_cmp(&q.0.ln().abs()))
                .map_or(f64::NAN, |(_, m)| *m);
            // An unstable linearised loop has no steady-state response: say so in the legend.
            let legend = if a.stable {
                name.to_string()
            } else {
                format!("{name} (UNSTABLE linear loop)")
            };
            let mut s = Series::new(legend, x, y);
            if name == "boxcar" || name == "lsq-predict" {
                s = s.dashed();
            }
            chart = chart.with(s);
            t.row(vec![
                lk.name().into(),
                name.into(),
                format!("{:.4}", a.dc_gain_estimate_error_to_error),
                // `+ 0.0` turns a negative zero into 0.00.
                a.group_delay_samples
                    .map_or("—".into(), |g| format!("{:.2}", g + 0.0)),
                format!(
                    "{:.6}{}",
                    a.spectral_radius,
                    if a.stable { "" } else { " (UNSTABLE)" }
                ),
                format!("{at1:.3e}"),
            ]);
            dc.insert((lk.name(), name), a.dc_gain_estimate_error_to_error);
            metrics.insert(
                format!("{}/{name}", lk.name()),
                serde_json::json!({
                    "dc_gain_estimate_error_to_error": a.dc_gain_estimate_error_to_error,
                    "group_delay_samples": a.group_delay_samples,
                    "spectral_radius": a.spectral_radius,
                    "magnitude_at_1hz": at1,
                }),
            );
        }
        panels.push(chart);
    }
    let svg = Figure::new(
        "Disturbance-to-error response of the linear closed loop",
        panels,
        2,
    )
    .render("fig_loop_picture")?;
    let (gp, gd) = (
        dc.get(&("paper", "bks-smooth"))
            .copied()
            .unwrap_or(f64::NAN),
        dc.get(&("direct", "bks-smooth"))
            .copied()
            .unwrap_or(f64::NAN),
    );
    let sentence = format!(
        "Why the paper's loop is lag-sensitive: an estimate error D − D̂ (for a lagging estimator about the lag times dD/dt) reaches the tracking error with DC gain {gp:.4} s² in the paper's loop ((26) with observer (27)) but {gd:.4} s² (= 1/K_p) in the direct loop, {:.1}× larger, so every sample of estimator lag costs the paper's loop about {:.0}× more tracking error than the direct loop.",
        gp / gd,
        gp / gd
    );
    let unstable: Vec<String> = metrics
        .iter()
        .filter(|(_, v)| v["spectral_radius"].as_f64().is_some_and(|r| r >= 1.0))
        .map(|(k, _)| k.clone())
        .collect();
    let sentence = if unstable.is_empty() {
        sentence
    } else {
        format!(
            "{sentence} The linearised loop is unstable (spectral radius ≥ 1) for {}; its |E/D| curve is not a steady-state response.",
            unstable.join(", ")
        )
    };
    part.metrics.insert(
        "loop_picture".into(),
        serde_json::json!({"per_loop_estimator": metrics, "sentence": sentence}),
    );
    part.figures.push(NamedFigure {
        name: "fig_loop_picture".into(),
        caption: "|E/D|(f) per estimator, paper loop (left) and direct loop (right), from the linear closed-loop analysis (bks loop); dashed: the non-BKS controls.".into(),
        svg,
    });
    part.sections.push(Section {
        title: "The loop picture — |E/D|(f) next to C2".into(),
        paragraphs: vec![sentence],
        tables: vec![t],
        figures: vec!["fig_loop_picture".into()],
    });
    Ok(part)
}

/// The maps and the loop picture (one suite experiment; no claims of its own).
pub fn run() -> Result<Part> {
    let mut p = loop_picture()?;
    p.merge(maps_part()?);
    Ok(p)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A synthetic paired.csv: rows s ∈ {0.3, 0.5, 0.7}, columns σ ∈ {1e-4, 1e-3, 1e-2}; the
    /// reading wins (interval below 0, 50 % effect) exactly where `win(loop, r, c)`, is clearly
    /// worse where `lose(..)`, undecided elsewhere.
    fn synthetic(
        win: &dyn Fn(&str, usize, usize) -> bool,
        lose: &dyn Fn(&str, usize, usize) -> bool,
    ) -> String {
        let mut s = String::from("combination,controller.loop,noise.measurement_sigma,observer.s,controller,baseline,metric,n,median_diff,median_ci_lo,median_ci_hi,mean_diff,mean_ci_lo,mean_ci_hi,baseline_median\n");
        let mut k = 0;
        for lp in ["paper", "direct"] {
            for (r, sv) in ["0.3", "0.5", "0.7"].iter().enumerate() {
                for (c, sig) in ["0.0001", "0.001", "0.01"].iter().enumerate() {
                    let (m, lo, hi) = if win(lp, r, c) {
                        (-0.005, -0.007, -0.003)
                    } else if lose(lp, r, c) {
                        (0.005, 0.003, 0.007)
                    } else {
                        (-0.001, -0.004, 0.002)
                    };
                    s.push_str(&format!("{k},{lp},{sig},{sv},bks-smooth,raw,attributable_window_rms_error,8,{m},{lo},{hi},{m},{lo},{hi},0.01\n"));
                    k += 1;
                }
            }
        }
        s
    }

    fn sentence(csv: &str) -> String {
        let g = parse_paired_csv("t", csv, "observer.s", "noise.measurement_sigma").unwrap();
        let mine: Vec<(String, &MapGrid)> = g.iter().map(|((l, _), g)| (l.clone(), g)).collect();
        boundary_sentence("bks-smooth", &mine, "s", "σ", &IntervalRule::V2)
    }

    #[test]
    fn boundary_sentence_names_the_known_region() {
        // Wins only in the direct loop for s ≥ 0.5 and σ ≥ 1e-3; loses in the paper loop at s = 0.3.
        let csv = synthetic(
            &|lp, r, c| lp == "direct" && r >= 1 && c >= 1,
            &|lp, r, _| lp == "paper" && r == 0,
        );
        assert_eq!(
            sentence(&csv),
            "bks-smooth beats raw only when loop = direct: s ≥ 0.5 with σ ≥ 0.001 (4 of 18 cells better, 3 worse, 11 undecided)."
        );
        // Two row groups with different column sets, one interior run.
        let csv = synthetic(
            &|lp, r, c| lp == "paper" && ((r == 0 && c == 1) || (r == 2)),
            &|_, _, _| false,
        );
        assert_eq!(
            sentence(&csv),
            "bks-smooth beats raw only when loop = paper: s = 0.3 with σ = 0.001; or s = 0.7 (4 of 18 cells better, 0 worse, 14 undecided)."
        );
    }

    #[test]
    fn boundary_sentence_nowhere_and_everywhere() {
        let none = synthetic(&|_, _, _| false, &|_, _, _| true);
        assert_eq!(
            sentence(&none),
            "bks-smooth beats raw nowhere on this grid (0 of 18 cells better, 18 worse, 0 undecided)."
        );
        let all = synthetic(&|_, _, _| true, &|_, _, _| false);
        assert!(
            sentence(&all).starts_with("bks-smooth beats raw everywhere on this grid (18 of 18")
        );
    }

    #[test]
    fn a_small_effect_or_small_n_is_not_a_win() {
        let rule = IntervalRule::V2;
        let c = MapCell {
            n: 8,
            median: -1e-5,
            ci: Some((-2e-5, -0.5e-5)),
            baseline_median: 0.01,
        };
        assert_eq!(c.outcome(&rule), 0, "0.1 % effect is below the 2 % margin");
        let c = MapCell {
            n: 4,
            median: -5e-3,
            ci: Some((-7e-3, -3e-3)),
            baseline_median: 0.01,
        };
        assert_eq!(c.outcome(&rule), 0, "n below the rule's minimum");
        let c = MapCell {
            n: 1,
            median: -5e-3,
            ci: None,
            baseline_median: 0.01,
        };
        assert_eq!(c.outcome(&rule), 0);
    }

    #[test]
    fn malformed_csv_is_a_typed_error() {
        let good = synthetic(&|_, _, _| false, &|_, _, _| false);
        let bad_num = good.replacen(",-0.001,", ",x,", 1);
        let e =
            parse_paired_csv("t", &bad_num, "observer.s", "noise.measurement_sigma").unwrap_err();
        assert!(e.to_string().contains("is not a number"), "{e}");
        let e = parse_paired_csv("t", &good, "observer.s", "nope").unwrap_err();
        assert!(e.to_string().contains("no column `nope`"), "{e}");
        let mut dup = good.clone();
        let second = good.lines().nth(1).unwrap();
        dup.push_str(second);
        dup.push('\n');
        let e = parse_paired_csv("t", &dup, "observer.s", "noise.measurement_sigma").unwrap_err();
        assert!(e.to_string().contains("given twice"), "{e}");
        assert!(parse_paired_csv("t", "", "a", "b").is_err());
    }

    #[test]
    fn a_missing_cell_is_drawn_marked_not_dropped() {
        // Drop one data line: that cell is None and renders as n/a.
        let csv = synthetic(&|_, _, _| true, &|_, _, _| false);
        let cut: String = csv
            .lines()
            .enumerate()
            .filter(|(i, _)| *i != 3)
            .map(|(_, l)| format!("{l}\n"))
            .collect();
        let g = parse_paired_csv("t", &cut, "observer.s", "noise.measurement_sigma").unwrap();
        let paper = &g[0].1;
        assert!(paper.cells[0][2].is_none());
        let h = Heatmap {
            title: "x".into(),
            subtitle: String::new(),
            row_key: "s".into(),
            col_key: "σ".into(),
            rows: paper.rows.clone(),
            cols: paper.cols.clone(),
            values: paper
                .cells
                .iter()
                .map(|r| {
                    r.iter()
                        .map(|c| c.as_ref().map_or(f64::NAN, |c| c.median))
                        .collect()
                })
                .collect(),
            marks: vec![],
            decimals: 3,
        };
        assert_eq!(h.render().unwrap().matches(">n/a<").count(), 1);
    }
}
