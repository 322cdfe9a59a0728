//! The validation report: a data model ([`Report`]) and its writers — `summary.json`
//! (serde_json), `report.md`, a self-contained `index.html` (inline CSS and SVG), SVG figures
//! ([`svg`]) and CSV signals ([`csv`]).
//!
//! # Atomicity
//! The whole report directory appears atomically: every file is first written into a sibling
//! staging directory `DIR.tmp-<pid>`; only when all of them are written is the staging directory
//! renamed to `DIR`. If `DIR` already exists it is first renamed to `DIR.old-<pid>` and removed
//! after the swap, so a reader sees the complete old report, then (for the instant between the
//! two renames) no report, then the complete new one — never a mixture or a half-written file.
//! On any error the staging directory is removed and `DIR` is left as it was.

pub mod csv;
pub mod html;
pub mod markdown;
pub mod plots;
pub mod svg;

use crate::error::{Result, ValidationError};
use crate::verdict::{ClaimResult, Comparison};
use plots::{ForestPlot, ForestRow};
use serde::Serialize;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// A table of text cells.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Table {
    /// Caption above the table.
    pub caption: String,
    /// Column headings.
    pub header: Vec<String>,
    /// Rows of cells (each as long as the header).
    pub rows: Vec<Vec<String>>,
}

impl Table {
    /// An empty table with a caption and headings.
    pub fn new(caption: impl Into<String>, header: &[&str]) -> Self {
        Self {
            caption: caption.into(),
            header: header.iter().map(|s| s.to_string()).collect(),
            rows: Vec::new(),
        }
    }

    /// Appends a row.
    pub fn row(&mut self, cells: Vec<String>) {
        self.rows.push(cells);
    }
}

/// A figure: file stem, caption and its SVG text.
#[derive(Debug, Clone, PartialEq)]
pub struct NamedFigure {
    /// File stem, e.g. `fig05_case1_errors` (written as `fig05_case1_errors.svg`).
    pub name: String,
    /// Caption.
    pub caption: String,
    /// The SVG document.
    pub svg: String,
}

/// A section of the report.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Section {
    /// Heading.
    pub title: String,
    /// Paragraphs (plain text; Markdown-escaped where needed by the writers).
    pub paragraphs: Vec<String>,
    /// Tables.
    pub tables: Vec<Table>,
    /// Names of figures (from [`Report::figures`]) shown in this section.
    pub figures: Vec<String>,
}

/// What goes into `summary.json`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Summary {
    /// Tool name and version.
    pub tool: String,
    /// Whether this was a `--quick` run.
    pub quick: bool,
    /// One entry per claim C1–C8.
    pub claims: Vec<ClaimResult>,
    /// Measured numbers, by experiment.
    pub metrics: serde_json::Value,
    /// Wall time of each stage and the total, s.
    pub timings: BTreeMap<String, f64>,
    /// Components and whether they were available (`available` / `missing`).
    pub components: BTreeMap<String, String>,
    /// Files written, relative to the report directory.
    pub files: Vec<String>,
}

/// A complete report.
#[derive(Debug, Clone, PartialEq)]
pub struct Report {
    /// Title.
    pub title: String,
    /// The summary.
    pub summary: Summary,
    /// Sections in order.
    pub sections: Vec<Section>,
    /// Figures.
    pub figures: Vec<NamedFigure>,
    /// CSV files: file stem and content.
    pub csvs: Vec<(String, csv::Csv)>,
}

fn io_err(path: &Path, e: std::io::Error) -> ValidationError {
    ValidationError::Io {
        path: path.to_path_buf(),
        message: e.to_string(),
    }
}

fn check_name(name: &str) -> Result<()> {
    let ok = !name.is_empty()
        && name
            .chars()
            .all(|c| c.is_ascii_alphanumeric() || c == '_' || c == '-' || c == '.')
        && !name.starts_with('.');
    if ok {
        Ok(())
    } else {
        Err(ValidationError::Report {
            what: format!("file name `{name}`"),
            message: "allowed: ASCII letters, digits, `_`, `-`, `.` (not leading)".into(),
        })
    }
}

impl Summary {
    /// One sentence counting the verdicts, e.g. `Of 8 claims: 3 hold, 3 hold only when …,
    /// 2 do not hold, 0 not measured.`
    pub fn verdict_counts(&self) -> String {
        let n = |k: &str| self.claims.iter().filter(|c| c.verdict_kind == k).count();
        format!(
            "Of {} claims: {} hold, {} hold only under a named condition, {} do not hold, {} not measured.",
            self.claims.len(),
            n("holds"),
            n("holds_only_when"),
            n("does_not_hold"),
            n("not_measured")
        )
    }
}

/// The forest-plot row of one comparison — **the one place that maps a claim's comparison to
/// (label, median, lo, hi, n)**; a comparison type with a median paired difference and its
/// bootstrap interval plugs in here. Today's [`Comparison`] carries the paired *relative
/// improvement* (baseline − candidate)/scale and the quantile band its decision rule uses; the
/// row shows its negative in % (candidate − baseline, negative = candidate better), so the sign
/// convention matches the maps.
pub fn forest_row(c: &Comparison) -> ForestRow {
    let r = &c.result;
    // Conditions first: they tell the rows apart; a long label is cut at its end.
    let label = if c.factors.is_empty() {
        c.metric.clone()
    } else {
        format!("{} | {}", c.label(), c.metric)
    };
    // Validation v2: the decisive numbers are the median paired difference and its bootstrap
    // interval (IntervalRule), scaled by the baseline's median; older comparisons keep their
    // relative-improvement quantiles.
    if let Some(iv) = &c.interval {
        let scale = iv.baseline_median.abs().max(f64::MIN_POSITIVE) / 100.0;
        return ForestRow {
            label,
            median: iv.median_diff / scale + 0.0,
            lo: iv.ci_lo.map(|v| v / scale + 0.0),
            hi: iv.ci_hi.map(|v| v / scale + 0.0),
            n: iv.n,
        };
    }
    ForestRow {
        label,
        median: -100.0 * r.median_improvement + 0.0,
        lo: Some(-100.0 * r.improvement_high + 0.0),
        hi: Some(-100.0 * r.improvement_low + 0.0),
        n: r.n,
    }
}

/// Experiment sections placed right after a claim's evidence section (claim id, title prefixes).
pub const RELATED_SECTIONS: [(&str, &[&str]); 1] =
    [("C2", &["The loop picture", "Where C2 holds"])];

/// Axis label of [`forest_row`]'s values.
pub const FOREST_AXIS: &str =
    "paired relative difference (candidate − baseline) / scale, % — negative: candidate better";

/// The headline of a claim: its decisive comparison — the one most favourable to the claim (the
/// largest median relative improvement), so a claim that does not hold fails even at its best,
/// and a claim that holds (only when …) shows the comparison that carries it. `None` for a claim
/// decided without comparisons (e.g. a direct numerical check; its evidence says how).
///
/// Among the comparisons the rule decided *better*, the largest improvement wins; only when
/// none is better does the largest improvement overall (then "no clear difference" or "worse")
/// head the claim — so a decided win is never hidden behind a larger but undecided median.
pub fn headline(c: &ClaimResult) -> Option<(ForestRow, &Comparison)> {
    fn best<'a>(it: impl Iterator<Item = &'a Comparison>) -> Option<&'a Comparison> {
        it.filter(|k| k.result.median_improvement.is_finite())
            .max_by(|a, b| {
                a.result
                    .median_improvement
                    .total_cmp(&b.result.median_improvement)
            })
    }
    best(
        c.comparisons
            .iter()
            .filter(|k| k.result.outcome == crate::verdict::Outcome::Better),
    )
    .or_else(|| best(c.comparisons.iter()))
    .map(|k| (forest_row(k), k))
}

/// The verdict as the verdict table shows it: at most [`VERDICT_CELL_CHARS`] characters, a
/// longer condition list cut at a term boundary with the number of terms left (the full verdict
/// heads the claim's section).
pub fn verdict_cell(c: &ClaimResult) -> String {
    let full = c.verdict.to_string();
    if full.chars().count() <= VERDICT_CELL_CHARS {
        return full;
    }
    let terms: Vec<&str> = full.split(" or ").collect();
    let mut out = String::new();
    let mut used = 0;
    for t in &terms {
        let add = if used == 0 { t.len() } else { t.len() + 4 };
        if used > 0 && out.chars().count() + add > VERDICT_CELL_CHARS {
            break;
        }
        if used > 0 {
            out.push_str(" or ");
        }
        out.push_str(t);
        used += 1;
    }
    if used < terms.len() {
        out.push_str(&format!(
            " or … ({} more conditions; the full list heads the claim's section)",
            terms.len() - used
        ));
    }
    out
}

/// Longest verdict shown in the verdict table (see [`verdict_cell`]).
pub const VERDICT_CELL_CHARS: usize = 400;

/// The headline in words: `label: median [lo, hi] %, n = …`.
pub fn headline_text(c: &ClaimResult) -> String {
    match headline(c) {
        None => "— (no paired comparison; see the claim's section)".into(),
        Some((r, k)) => format!(
            "{}: {:+.1} % [{:+.1}, {:+.1}], n = {} — {} ({}; negative = candidate better)",
            r.label,
            r.median,
            r.lo.unwrap_or(f64::NAN),
            r.hi.unwrap_or(f64::NAN),
            r.n,
            match k.result.outcome {
                crate::verdict::Outcome::Better => "candidate better",
                crate::verdict::Outcome::Worse => "candidate worse",
                crate::verdict::Outcome::NoClearDifference => "no clear difference",
            },
            // The interval of a median paired difference can pass −100 % of the baseline's
            // median (pairs whose baseline exceeds that median): say what the % is of.
            if k.interval.is_some() {
                "median paired difference and its interval, in % of the baseline's median"
            } else {
                "relative effect as its metric defines it, for paired samples (c − b)/max(|b|, |c|); median and the rule's quantiles"
            }
        ),
    }
}

impl Report {
    /// The report as rendered (issue 15, item 7): the figures and sections derived from the
    /// claims are added — a forest plot of every claim's headline (`forest_headlines`), and per
    /// claim a section "Cx — evidence" with its rule, evidence, every comparison in a table and a
    /// forest plot of them (`forest_cx`) — placed before the experiment sections.
    ///
    /// A forest plot whose rows fail [`ForestPlot::check`] is left out and its section says why
    /// (the report is still written).
    ///
    /// # Errors
    /// None today; the `Result` keeps room for derived views that can fail.
    pub fn with_claim_views(&self) -> Result<Report> {
        let mut r = self.clone();
        let mut sections = Vec::new();
        let heads: Vec<ForestRow> = self
            .summary
            .claims
            .iter()
            .filter_map(|c| {
                headline(c).map(|(mut row, _)| {
                    row.label = format!("{}: {}", c.id, row.label);
                    row
                })
            })
            .collect();
        let mut overview = Section {
            title: "Headlines — the decisive comparison of each claim".into(),
            ..Section::default()
        };
        overview.paragraphs.push(
            "Each claim's decisive comparison is the one most favourable to the claim (largest median improvement): a claim that does not hold fails even there. Dot: median paired difference; bar: the interval its decision rule uses; n: pairs.".into(),
        );
        if !heads.is_empty() {
            let svg = ForestPlot {
                title: "Decisive comparison per claim".into(),
                x_label: FOREST_AXIS.into(),
                rows: heads,
                decimals: 1,
            }
            .render();
            match svg {
                Ok(svg) => {
                    r.figures.push(NamedFigure {
                        name: "forest_headlines".into(),
                        caption: "Forest plot of the claims' decisive paired comparisons.".into(),
                        svg,
                    });
                    overview.figures.push("forest_headlines".into());
                }
                // A bad row costs the plot, not the report: the reason is printed instead.
                Err(e) => overview
                    .paragraphs
                    .push(format!("Forest plot omitted: {e}")),
            }
        }
        sections.push(overview);
        for c in &self.summary.claims {
            let mut sec = Section {
                title: format!("{} — evidence: {}", c.id, c.verdict),
                ..Section::default()
            };
            sec.paragraphs.push(format!("Claim: {}", c.claim));
            sec.paragraphs.push(format!("Decision rule: {}", c.rule));
            sec.paragraphs.push(format!("Evidence: {}", c.evidence));
            if !c.comparisons.is_empty() {
                let mut t = Table::new(
                    format!("{}: every comparison behind the verdict", c.id),
                    &[
                        "conditions",
                        "metric",
                        "outcome",
                        "n",
                        "candidate median",
                        "baseline median",
                        "median difference (candidate − baseline)/scale, % (negative = candidate better)",
                        "rule interval, %",
                    ],
                );
                for k in &c.comparisons {
                    let p = &k.result;
                    t.row(vec![
                        k.label(),
                        k.metric.clone(),
                        format!("{:?}", p.outcome),
                        p.n.to_string(),
                        format!("{:.4e}", p.candidate_median),
                        format!("{:.4e}", p.baseline_median),
                        // `+ 0.0` turns −0 into 0.
                        format!("{:+.1}", -100.0 * p.median_improvement + 0.0),
                        format!(
                            "[{:+.1}, {:+.1}]",
                            -100.0 * p.improvement_high + 0.0,
                            -100.0 * p.improvement_low + 0.0
                        ),
                    ]);
                }
                sec.tables.push(t);
                // One metric for all rows: it goes into the title and the rows show conditions.
                let one_metric = c
                    .comparisons
                    .iter()
                    .all(|k| k.metric == c.comparisons[0].metric);
                let rows: Vec<ForestRow> = c
                    .comparisons
                    .iter()
                    .map(|k| {
                        let mut row = forest_row(k);
                        if one_metric && !k.factors.is_empty() {
                            row.label = k.label();
                        }
                        row
                    })
                    .collect();
                let name = format!("forest_{}", c.id.to_lowercase());
                let title = if one_metric {
                    format!("{}: {}", c.id, c.comparisons[0].metric)
                } else {
                    format!("{}: paired comparisons", c.id)
                };
                let svg = ForestPlot {
                    title,
                    x_label: FOREST_AXIS.into(),
                    rows,
                    decimals: 1,
                }
                .render();
                match svg {
                    Ok(svg) => {
                        r.figures.push(NamedFigure {
                            name: name.clone(),
                            caption: format!(
                                "{}: every paired comparison, median and rule interval.",
                                c.id
                            ),
                            svg,
                        });
                        sec.figures.push(name);
                    }
                    Err(e) => sec.paragraphs.push(format!("Forest plot omitted: {e}")),
                }
            }
            sections.push(sec);
            // Sections that explain this claim follow its evidence (e.g. the loop picture and
            // the sensitivity maps next to C2).
            for (id, prefixes) in RELATED_SECTIONS {
                if c.id == id {
                    let (moved, rest): (Vec<Section>, Vec<Section>) =
                        std::mem::take(&mut r.sections)
                            .into_iter()
                            .partition(|s| prefixes.iter().any(|p| s.title.starts_with(p)));
                    r.sections = rest;
                    sections.extend(moved);
                }
            }
        }
        sections.extend(std::mem::take(&mut r.sections));
        r.sections = sections;
        Ok(r)
    }

    /// All files of the report: (relative name, bytes). `summary.files` is filled in. The claim
    /// views of [`Report::with_claim_views`] are added first.
    pub fn render(&self) -> Result<Vec<(String, Vec<u8>)>> {
        let view = self.with_claim_views()?;
        view.render_as_is()
    }

    fn render_as_is(&self) -> Result<Vec<(String, Vec<u8>)>> {
        let mut files: Vec<(String, Vec<u8>)> = Vec::new();
        for f in &self.figures {
            check_name(&f.name)?;
            files.push((format!("{}.svg", f.name), f.svg.clone().into_bytes()));
        }
        for (name, c) in &self.csvs {
            check_name(name)?;
            files.push((format!("{name}.csv"), c.render(name)?.into_bytes()));
        }
        files.push(("report.md".into(), markdown::render(self).into_bytes()));
        files.push(("index.html".into(), html::render(self).into_bytes()));
        let mut summary = self.summary.clone();
        summary.files = files.iter().map(|(n, _)| n.clone()).collect();
        summary.files.push("summary.json".into());
        let json = serde_json::to_vec_pretty(&summary).map_err(|e| ValidationError::Report {
            what: "summary.json".into(),
            message: e.to_string(),
        })?;
        files.push(("summary.json".into(), json));
        let mut seen = std::collections::BTreeSet::new();
        for (n, _) in &files {
            if !seen.insert(n.clone()) {
                return Err(ValidationError::Report {
                    what: format!("file `{n}`"),
                    message: "written twice".into(),
                });
            }
        }
        Ok(files)
    }

    /// Writes the report into `dir` atomically (module docs). Returns the paths written.
    pub fn write(&self, dir: &Path) -> Result<Vec<PathBuf>> {
        let files = self.render()?;
        write_dir_atomic(dir, &files)
    }
}

/// Writes `files` (relative name, bytes) as the directory `dir`, atomically (module docs).
pub fn write_dir_atomic(dir: &Path, files: &[(String, Vec<u8>)]) -> Result<Vec<PathBuf>> {
    let name = dir
        .file_name()
        .ok_or_else(|| ValidationError::Io {
            path: dir.to_path_buf(),
            message: "has no directory name".into(),
        })?
        .to_string_lossy()
        .to_string();
    let parent = dir
        .parent()
        .filter(|p| !p.as_os_str().is_empty())
        .unwrap_or(Path::new("."));
    std::fs::create_dir_all(parent).map_err(|e| io_err(parent, e))?;
    let pid = std::process::id();
    let stage = parent.join(format!("{name}.tmp-{pid}"));
    let old = parent.join(format!("{name}.old-{pid}"));
    if stage.exists() {
        std::fs::remove_dir_all(&stage).map_err(|e| io_err(&stage, e))?;
    }
    let result = (|| {
        std::fs::create_dir(&stage).map_err(|e| io_err(&stage, e))?;
        for (n, bytes) in files {
            let p = stage.join(n);
            std::fs::write(&p, bytes).map_err(|e| io_err(&p, e))?;
        }
        let had_old = dir.exists();
        if had_old {
            if old.exists() {
                std::fs::remove_dir_all(&old).map_err(|e| io_err(&old, e))?;
            }
            std::fs::rename(dir, &old).map_err(|e| io_err(dir, e))?;
        }
        if let Err(e) = std::fs::rename(&stage, dir) {
            if had_old {
                let _ = std::fs::rename(&old, dir);
            }
            return Err(io_err(dir, e));
        }
        if had_old {
            std::fs::remove_dir_all(&old).map_err(|e| io_err(&old, e))?;
        }
        Ok(())
    })();
    if result.is_err() && stage.exists() {
        let _ = std::fs::remove_dir_all(&stage);
    }
    result?;
    Ok(files.iter().map(|(n, _)| dir.join(n)).collect())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::verdict::{claim_text, ClaimResult};

    fn tmpdir(tag: &str) -> PathBuf {
        let d = std::env::temp_dir().join(format!("bks-report-test-{tag}-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&d);
        std::fs::create_dir_all(&d).unwrap();
        d
    }

    pub(crate) fn sample_report() -> Report {
        let chart = svg::LineChart::new("e", "t [s]", "e [rad]").with(svg::Series::new(
            "raw",
            vec![0.0, 1.0, 2.0],
            vec![0.0, 1.0, 0.5],
        ));
        let mut t = Table::new("numbers", &["a", "b|c"]);
        t.row(vec!["1".into(), "<2>".into()]);
        Report {
            title: "BKS validation".into(),
            summary: Summary {
                tool: "bks 0.1.0".into(),
                quick: true,
                claims: vec![ClaimResult::not_measured(
                    "C4",
                    claim_text("C4"),
                    "servo joint",
                )],
                metrics: serde_json::json!({"x": 1.0}),
                timings: BTreeMap::from([("total".to_string(), 1.5)]),
                components: BTreeMap::from([("servo".to_string(), "missing".to_string())]),
                files: vec![],
            },
            sections: vec![Section {
                title: "S".into(),
                paragraphs: vec!["para & <b>".into()],
                tables: vec![t],
                figures: vec!["fig01".into()],
            }],
            figures: vec![NamedFigure {
                name: "fig01".into(),
                caption: "cap".into(),
                svg: chart.render("fig01").unwrap(),
            }],
            csvs: vec![(
                "signals".into(),
                csv::Csv::new().column("t", vec![0.0, 1.0]),
            )],
        }
    }

    fn claim_with_two_comparisons() -> ClaimResult {
        use crate::verdict::{Comparison, DecisionRule};
        let rule = DecisionRule {
            margin: 0.05,
            tail: 0.1,
        };
        let better = Comparison::new(
            &[("case", "2")],
            "window error",
            &[1.0, 1.0, 1.0, 1.0],
            &[2.0, 2.0, 2.0, 2.0],
            rule,
        )
        .unwrap();
        let worse = Comparison::new(
            &[("case", "1")],
            "window error",
            &[3.0, 3.0, 3.0, 3.0],
            &[2.0, 2.0, 2.0, 2.0],
            rule,
        )
        .unwrap();
        ClaimResult::from_comparisons(
            "C2",
            claim_text("C2"),
            "rule",
            "ev".into(),
            vec![worse, better],
        )
    }

    #[test]
    fn headline_is_the_comparison_most_favourable_to_the_claim() {
        let c = claim_with_two_comparisons();
        let (row, k) = headline(&c).unwrap();
        assert_eq!(k.label(), "case = 2");
        // (2 − 1)/2 = 50 % improvement, shown as candidate − baseline = −50 %.
        assert_eq!((row.median, row.n), (-50.0, 4));
        assert_eq!(
            headline_text(&c),
            "case = 2 | window error: -50.0 % [-50.0, -50.0], n = 4 — candidate better (relative effect as its metric defines it, for paired samples (c − b)/max(|b|, |c|); median and the rule's quantiles; negative = candidate better)"
        );
        let none = ClaimResult::not_measured("C4", claim_text("C4"), "x");
        assert!(headline(&none).is_none());
    }

    #[test]
    fn headline_prefers_a_decided_win_and_long_verdicts_are_cut_in_the_table() {
        let mut c = claim_with_two_comparisons();
        // Make the larger improvement undecided: the smaller, decided win must head the claim.
        let (i_big, i_small) = if c.comparisons[0].result.median_improvement
            > c.comparisons[1].result.median_improvement
        {
            (0, 1)
        } else {
            (1, 0)
        };
        c.comparisons[i_big].result.outcome = crate::verdict::Outcome::NoClearDifference;
        c.comparisons[i_small].result.outcome = crate::verdict::Outcome::Better;
        let (_, k) = headline(&c).unwrap();
        assert_eq!(k.label(), c.comparisons[i_small].label());
        // No decided win at all: the largest improvement.
        c.comparisons[i_small].result.outcome = crate::verdict::Outcome::Worse;
        let (_, k) = headline(&c).unwrap();
        assert_eq!(k.label(), c.comparisons[i_big].label());
        let terms: Vec<String> = (0..40)
            .map(|i| format!("(case = {i}, noise = off)"))
            .collect();
        c.verdict = crate::verdict::Verdict::HoldsOnlyWhen(terms.join(" or "));
        let cell = verdict_cell(&c);
        assert!(cell.chars().count() < VERDICT_CELL_CHARS + 80, "{cell}");
        assert!(cell.starts_with("holds only when (case = 0, noise = off) or (case = 1"));
        assert!(cell.contains("more conditions"), "{cell}");
        c.verdict = crate::verdict::Verdict::Holds;
        assert_eq!(verdict_cell(&c), "holds");
    }

    #[test]
    fn a_bad_comparison_costs_its_forest_plot_not_the_report() {
        let mut c = claim_with_two_comparisons();
        c.comparisons[0].result.median_improvement = f64::NAN;
        let mut r = sample_report();
        r.summary.claims.push(c);
        let v = r.with_claim_views().unwrap();
        let sec = v
            .sections
            .iter()
            .find(|s| s.title.starts_with("C2 — evidence"))
            .unwrap();
        assert!(
            sec.paragraphs
                .iter()
                .any(|p| p.starts_with("Forest plot omitted: ") && p.contains("median NaN")),
            "{:?}",
            sec.paragraphs
        );
        assert!(!v.figures.iter().any(|f| f.name == "forest_c2"));
        // The headline skips the non-finite comparison and takes the finite one.
        assert_eq!(
            headline(&v.summary.claims[1]).unwrap().1.label(),
            "case = 2"
        );
        assert!(r.render().is_ok());
    }

    #[test]
    fn claim_views_add_forest_plots_and_evidence_sections_before_the_experiments() {
        let mut r = sample_report();
        r.summary.claims.push(claim_with_two_comparisons());
        r.sections.insert(
            0,
            Section {
                title: "The loop picture — t".into(),
                ..Section::default()
            },
        );
        let v = r.with_claim_views().unwrap();
        let names: Vec<&str> = v.figures.iter().map(|f| f.name.as_str()).collect();
        assert!(
            names.contains(&"forest_headlines") && names.contains(&"forest_c2"),
            "{names:?}"
        );
        let titles: Vec<&str> = v.sections.iter().map(|s| s.title.as_str()).collect();
        assert!(titles[0].starts_with("Headlines"));
        assert!(titles.iter().any(|t| t.starts_with("C2 — evidence")));
        assert_eq!(*titles.last().unwrap(), "S", "experiment sections follow");
        let c2 = titles
            .iter()
            .position(|t| t.starts_with("C2 — evidence"))
            .unwrap();
        assert_eq!(
            titles[c2 + 1],
            "The loop picture — t",
            "moved next to C2: {titles:?}"
        );
        assert_eq!(
            titles.iter().filter(|t| t.starts_with("The loop")).count(),
            1
        );
        let c2 = v.figures.iter().find(|f| f.name == "forest_c2").unwrap();
        assert_eq!(c2.svg.matches("<circle").count(), 2);
        let files = r.render().unwrap();
        let md = String::from_utf8(files.iter().find(|f| f.0 == "report.md").unwrap().1.clone())
            .unwrap();
        assert!(
            md.contains("| C2 |") && md.contains("-50.0 % [-50.0, -50.0], n = 4"),
            "{md}"
        );
        assert!(md.contains("Evidence: ev"));
        assert!(files.iter().any(|f| f.0 == "forest_c2.svg"));
    }

    #[test]
    fn writes_every_file_and_replaces_an_old_report() {
        let base = tmpdir("write");
        let dir = base.join("report");
        let r = sample_report();
        let paths = r.write(&dir).unwrap();
        for n in [
            "report.md",
            "index.html",
            "summary.json",
            "fig01.svg",
            "signals.csv",
        ] {
            assert!(dir.join(n).is_file(), "{n}");
        }
        assert_eq!(paths.len(), 5);
        std::fs::write(dir.join("stale.txt"), "x").unwrap();
        r.write(&dir).unwrap();
        assert!(
            !dir.join("stale.txt").exists(),
            "old report replaced as a whole"
        );
        let leftovers: Vec<_> = std::fs::read_dir(&base)
            .unwrap()
            .map(|e| e.unwrap().file_name())
            .collect();
        assert_eq!(leftovers.len(), 1, "{leftovers:?}");
        let json: serde_json::Value =
            serde_json::from_slice(&std::fs::read(dir.join("summary.json")).unwrap()).unwrap();
        assert_eq!(json["claims"][0]["id"], "C4");
        assert!(json["files"]
            .as_array()
            .unwrap()
            .iter()
            .any(|f| f == "index.html"));
        let _ = std::fs::remove_dir_all(&base);
    }

    #[test]
    fn a_failing_render_leaves_the_old_report_untouched() {
        let base = tmpdir("fail");
        let dir = base.join("report");
        sample_report().write(&dir).unwrap();
        let before = std::fs::read(dir.join("summary.json")).unwrap();
        let mut bad = sample_report();
        bad.csvs.push((
            "ragged".into(),
            csv::Csv::new().column("a", vec![1.0]).column("b", vec![]),
        ));
        bad.summary.quick = false;
        assert!(bad.write(&dir).is_err());
        assert_eq!(std::fs::read(dir.join("summary.json")).unwrap(), before);
        let mut bad2 = sample_report();
        bad2.figures[0].name = "../escape".into();
        assert!(bad2.write(&dir).is_err());
        let leftovers = std::fs::read_dir(&base).unwrap().count();
        assert_eq!(leftovers, 1);
        let _ = std::fs::remove_dir_all(&base);
    }
}
