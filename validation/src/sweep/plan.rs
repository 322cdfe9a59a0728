//! The sweep plan file (TOML) and its validation.
//!
//! ```toml
//! [sweep]
//! base = "../scenarios/case2.toml"      # a scenario file, relative to this plan file
//! controllers = ["raw", "bks-smooth"]   # names of bks_controller::CONTROLLER_NAMES
//! baseline = "raw"                      # paired comparisons are made against it
//! seeds = 8                             # seeds 1..=8, or an explicit list [3, 5, 11]
//! decisive = "window_rms_error"         # metric of the heatmaps (default window_rms_error)
//! decisive_joint = "max"                # "max" over joints (default) or a joint number 1..=dof
//! attributable = false                  # true: each cell also runs its reference (module docs)
//!
//! [factors]                             # dotted scenario keys; the grid is their product
//! "noise.measurement_sigma" = [1e-4, 1e-3]
//! duration = [1.0, 2.0]
//! ```
//!
//! A factor is a list of values for one dotted scenario key; a nested table inside `[factors]`
//! (`noise.measurement_sigma = [..]` without quotes) is the same factor. Factors are ordered by
//! key (byte order), values in the order given. A seed s sets `nominal.seed = s` and the noise
//! seeds `noise.vibration_seed = 7s + 1`, `noise.measurement_seed = 7s + 2`, as the validation
//! suite does per Monte Carlo seed (`suite::puma`); those three keys cannot be factors.
//!
//! With `attributable = true` every cell also runs its reference — the same scenario tree with
//! `disturbance.case = 0` ([`reference_table`]): same seed, same noise seeds, same window — and
//! records [`ATTRIBUTABLE_METRICS`], of which `attributable_window_rms_error` (case − reference)
//! can be the decisive metric. That is the disturbance-attributable error of issue 15.
//!
//! Checked before anything is written, each error naming the plan (or base) file and the key:
//! unknown keys in the plan, an empty or non-list factor, a duplicate value, a value the scenario
//! rejects (unknown dotted key, wrong type, semantic check, `Scenario::build`), every factor
//! combination (built and probed with each controller for two control periods), controller names,
//! the baseline, seeds and the decisive metric.

use crate::error::{Result, ScenarioError, ValidationError};
use crate::scenario::{self, Check};
use bks_controller::{Scenario, CONTROLLER_NAMES};
use serde::{Deserialize, Serialize};
use serde_json::Value as Json;
use std::path::{Path, PathBuf};

/// Keys a seed sets on every cell (module docs); they cannot be factors.
pub const SEED_KEYS: [&str; 3] = [
    "nominal.seed",
    "noise.vibration_seed",
    "noise.measurement_seed",
];

/// Per-joint metrics of every cell (the `bks simulate` metrics), any of which can be decisive.
pub const METRICS: [&str; 7] = [
    "rms_error",
    "max_error",
    "window_rms_error",
    "estimation_rms_error",
    "settling_time_s",
    "effort",
    "chattering",
];

/// Metrics added to every cell when the plan sets `attributable = true` (one value per joint):
/// the window RMS error of the reference run (the same cell with `disturbance.case = 0`: same
/// seed, same noise realisation, same window) and the disturbance-attributable window error,
/// the case's `window_rms_error` minus the reference's (issue 15, item 1).
pub const ATTRIBUTABLE_METRICS: [&str; 2] = [
    "reference_window_rms_error",
    "attributable_window_rms_error",
];

/// Largest number of cells a plan may span (guards against a typo making 10¹² cells).
pub const MAX_CELLS: usize = 10_000_000;
/// Largest seed in a seed list: the noise seeds 7s + 1, 7s + 2 must fit a TOML integer (i64).
pub const MAX_SEED: i64 = (i64::MAX - 2) / 7;
/// Largest seed count accepted by `seeds = N`.
pub const MAX_SEEDS: u64 = 100_000;

/// Which joint the decisive scalar of a cell is taken from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum JointSel {
    /// The largest value over joints (null if any joint's value is null).
    Max,
    /// One joint, 1-based.
    Joint(usize),
}

/// One factor: a dotted scenario key and its values (in plan order).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Factor {
    /// Dotted scenario key, e.g. `noise.measurement_sigma`.
    pub key: String,
    /// The values, as JSON (converted from TOML).
    pub values: Vec<Json>,
}

/// The resolved plan: everything that determines the cells and the summary. It is stored in
/// every sweep directory's manifest, so `merge` needs no plan file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PlanSpec {
    /// The base scenario path as written in the plan.
    pub base: String,
    /// Controller names, in plan order.
    pub controllers: Vec<String>,
    /// The baseline controller (one of `controllers`).
    pub baseline: String,
    /// The seeds, in order.
    pub seeds: Vec<u64>,
    /// The decisive metric (one of [`METRICS`]).
    pub decisive: String,
    /// The decisive joint selection.
    pub decisive_joint: JointSel,
    /// The factors, sorted by key.
    pub factors: Vec<Factor>,
    /// Whether every cell also runs its reference (disturbance off) and records
    /// [`ATTRIBUTABLE_METRICS`]. Absent from the manifest when false, so plans without the key
    /// keep their hash.
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    pub attributable: bool,
}

impl PlanSpec {
    /// The per-joint metrics of every cell: [`METRICS`], plus [`ATTRIBUTABLE_METRICS`] when
    /// `attributable`.
    pub fn metrics(&self) -> Vec<&'static str> {
        let mut m = METRICS.to_vec();
        if self.attributable {
            m.extend(ATTRIBUTABLE_METRICS);
        }
        m
    }

    /// Number of factor combinations (product of the value counts; 1 with no factors).
    pub fn combinations(&self) -> usize {
        self.factors.iter().map(|f| f.values.len()).product()
    }

    /// Total number of cells: combinations × controllers × seeds.
    pub fn cell_count(&self) -> usize {
        self.combinations() * self.controllers.len() * self.seeds.len()
    }

    /// The value index of each factor in combination `combo` (row-major: the last factor varies
    /// fastest).
    pub fn combo_digits(&self, mut combo: usize) -> Vec<usize> {
        let mut d = vec![0; self.factors.len()];
        for (i, f) in self.factors.iter().enumerate().rev() {
            d[i] = combo % f.values.len();
            combo /= f.values.len();
        }
        d
    }

    /// The factor values of combination `combo` as a JSON object {key: value}.
    pub fn combo_json(&self, combo: usize) -> Json {
        let mut m = serde_json::Map::new();
        for (f, &i) in self.factors.iter().zip(&self.combo_digits(combo)) {
            m.insert(f.key.clone(), f.values[i].clone());
        }
        Json::Object(m)
    }
}

/// A parsed, checked plan: the spec, the base scenario tree and its hash.
#[derive(Debug, Clone)]
pub struct Plan {
    /// The plan file.
    pub file: PathBuf,
    /// The resolved base scenario path.
    pub base_file: PathBuf,
    /// The resolved plan.
    pub spec: PlanSpec,
    /// The base scenario as a TOML tree.
    pub base: toml::Table,
    /// The factor values as TOML (same shape as `spec.factors`).
    pub factor_values: Vec<Vec<toml::Value>>,
    /// The disturbance window [t0, t1] (s) of each combination (for the window metrics).
    pub windows: Vec<[f64; 2]>,
    /// The plan hash (hex): FNV-1a 64 of the canonical JSON of the spec, the base scenario
    /// tree, the bks version and the source commit bks was built from (`BKS_SOURCE_COMMIT`,
    /// `build.rs`). Shards with different hashes are never merged, and `--resume` refuses a
    /// directory written under another hash — so cells from another committed build are never
    /// mixed in (uncommitted edits are not seen).
    pub hash: String,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawPlan {
    sweep: RawSweep,
    #[serde(default)]
    factors: toml::Table,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawSweep {
    base: String,
    controllers: Vec<String>,
    baseline: String,
    seeds: toml::Value,
    #[serde(default)]
    decisive: Option<String>,
    #[serde(default)]
    decisive_joint: Option<toml::Value>,
    #[serde(default)]
    attributable: bool,
}

/// An error on `key` of `file`, with the key's line when it can be found in `text`.
fn err(file: &Path, text: &str, key: &str, line_key: &str, message: String) -> ValidationError {
    ValidationError::Scenario(ScenarioError {
        file: file.to_path_buf(),
        line: scenario::line_of_key(text, line_key),
        key: Some(key.to_string()),
        message,
    })
}

/// Sets the dotted `key` on `table`, creating intermediate tables as needed.
///
/// # Errors
/// An empty segment, or an intermediate key that holds a non-table value.
pub fn set_dotted(table: &mut toml::Table, key: &str, value: toml::Value) -> Result<(), String> {
    let parts: Vec<&str> = key.split('.').collect();
    if parts.iter().any(|p| p.is_empty()) {
        return Err(format!("`{key}` has an empty segment"));
    }
    let mut t = table;
    for (i, p) in parts[..parts.len() - 1].iter().enumerate() {
        let entry = t
            .entry(p.to_string())
            .or_insert_with(|| toml::Value::Table(toml::Table::new()));
        t = match entry {
            toml::Value::Table(inner) => inner,
            other => {
                return Err(format!(
                    "`{}` is a {} in the base scenario, not a table",
                    parts[..=i].join("."),
                    other.type_str()
                ))
            }
        };
    }
    t.insert(parts[parts.len() - 1].to_string(), value);
    Ok(())
}

/// Flattens `[factors]` into (dotted key, values); a nested table is a key prefix.
fn flatten(
    prefix: &str,
    t: &toml::Table,
    out: &mut Vec<(String, toml::Value)>,
) -> std::result::Result<(), (String, String)> {
    for (k, v) in t {
        let key = if prefix.is_empty() {
            k.clone()
        } else {
            format!("{prefix}.{k}")
        };
        match v {
            toml::Value::Table(inner) => flatten(&key, inner, out)?,
            toml::Value::Array(_) => out.push((key, v.clone())),
            other => {
                return Err((
                    key,
                    format!(
                        "is a {}; allowed: a non-empty list of values, e.g. [1e-4, 1e-3]",
                        other.type_str()
                    ),
                ))
            }
        }
    }
    Ok(())
}

/// Deserialises a scenario tree and runs the semantic checks and `Scenario::build`.
pub fn scenario_of(table: &toml::Table) -> Result<Scenario, String> {
    let s: Scenario = toml::Value::Table(table.clone())
        .try_into()
        .map_err(|e: toml::de::Error| one_line(e.message()))?;
    if let Some(issue) = s.check().into_iter().next() {
        return Err(format!("key `{}`: {}", issue.key, issue.message));
    }
    // The same size bounds as `bks simulate` (without --allow-large): a factor such as
    // duration = [1e300] must be refused here, not abort a cell on a capacity overflow.
    let lim = crate::limits::Limits::new(false);
    if let Some(issue) = crate::scenario::check_simulation(&s, &lim)
        .into_iter()
        .next()
    {
        return Err(format!("key `{}`: {}", issue.key, issue.message));
    }
    s.build().map_err(|e| e.to_string())?;
    Ok(s)
}

/// Whether every float in a TOML value (recursively) is finite: a NaN or ±inf factor value is
/// refused even where the base scenario would not read it (e.g. a noise σ with noise off).
fn all_finite(v: &toml::Value) -> bool {
    match v {
        toml::Value::Float(f) => f.is_finite(),
        toml::Value::Array(a) => a.iter().all(all_finite),
        toml::Value::Table(t) => t.values().all(all_finite),
        _ => true,
    }
}

fn one_line(s: &str) -> String {
    s.split('\n')
        .map(str::trim)
        .filter(|l| !l.is_empty())
        .collect::<Vec<_>>()
        .join(" ")
}

/// Applies a seed (module docs) to a scenario tree.
pub fn apply_seed(table: &mut toml::Table, seed: u64) -> Result<(), String> {
    let int = |x: u64| {
        i64::try_from(x)
            .map(toml::Value::Integer)
            .map_err(|_| format!("seed {seed} too large"))
    };
    set_dotted(table, "nominal.seed", int(seed)?)?;
    set_dotted(
        table,
        "noise.vibration_seed",
        int(seed.wrapping_mul(7).wrapping_add(1))?,
    )?;
    set_dotted(
        table,
        "noise.measurement_seed",
        int(seed.wrapping_mul(7).wrapping_add(2))?,
    )?;
    Ok(())
}

/// The reference of a cell's scenario tree (issue 15, item 1): the same tree with the
/// disturbance switched off (`disturbance.case = 0`, window key removed); seed, noise and every
/// other key unchanged, so the noise realisation is the same.
pub fn reference_table(table: &toml::Table) -> Result<toml::Table, String> {
    let mut t = table.clone();
    set_dotted(&mut t, "disturbance.case", toml::Value::Integer(0))?;
    if let Some(toml::Value::Table(d)) = t.get_mut("disturbance") {
        d.remove("window");
    }
    Ok(t)
}

/// FNV-1a 64-bit hash of `bytes` (identity of a plan, not security).
pub fn fnv1a64(bytes: &[u8]) -> u64 {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for &b in bytes {
        h ^= b as u64;
        h = h.wrapping_mul(0x0000_0100_0000_01b3);
    }
    h
}

/// Compact TOML rendering of a value for error messages.
fn show(v: &toml::Value) -> String {
    let s = v.to_string();
    if s.len() > 40 {
        format!(
            "{}…",
            &s[..s.char_indices().nth(40).map_or(s.len(), |(i, _)| i)]
        )
    } else {
        s
    }
}

impl Plan {
    /// Reads and checks the plan `file` (module docs); every error names the file and key.
    pub fn load(file: &Path) -> Result<Plan> {
        // Bounded like every other input file (crate::limits): regular files of at most
        // MAX_TOML_BYTES; a device, FIFO or huge file is refused, not read.
        let text = scenario::read_toml_file(file).map_err(ValidationError::Scenario)?;
        Self::parse(&text, file)
    }

    /// Parses and checks plan text; `file` names the plan in errors and anchors `base`.
    pub fn parse(text: &str, file: &Path) -> Result<Plan> {
        let raw: RawPlan = scenario::parse_unchecked(text, file)?;
        let e = |key: &str, msg: String| err(file, text, key, key, msg);
        let s = &raw.sweep;

        // Controllers and baseline.
        if s.controllers.is_empty() {
            return Err(e(
                "sweep.controllers",
                "empty; allowed: a non-empty list of controller names".into(),
            ));
        }
        for (i, c) in s.controllers.iter().enumerate() {
            if !CONTROLLER_NAMES.contains(&c.as_str()) {
                return Err(e(
                    "sweep.controllers",
                    format!(
                        "`{c}` is not a controller; allowed: {}",
                        CONTROLLER_NAMES.join(", ")
                    ),
                ));
            }
            if s.controllers[..i].contains(c) {
                return Err(e("sweep.controllers", format!("`{c}` is listed twice")));
            }
        }
        if !s.controllers.contains(&s.baseline) {
            return Err(e(
                "sweep.baseline",
                format!(
                    "`{}` is not one of sweep.controllers ({})",
                    s.baseline,
                    s.controllers.join(", ")
                ),
            ));
        }

        // Seeds.
        let seeds: Vec<u64> = match &s.seeds {
            toml::Value::Integer(n) if (1..=MAX_SEEDS as i64).contains(n) => {
                (1..=*n as u64).collect()
            }
            toml::Value::Integer(n) => {
                return Err(e(
                    "sweep.seeds",
                    format!("is {n}; allowed: 1..={MAX_SEEDS} (seeds 1..=N) or a list of seeds"),
                ))
            }
            toml::Value::Array(a) => {
                let mut v = Vec::with_capacity(a.len());
                for (i, x) in a.iter().enumerate() {
                    match x {
                        toml::Value::Integer(k) if *k >= 0 && *k <= MAX_SEED => {
                            if v.contains(&(*k as u64)) {
                                return Err(e("sweep.seeds", format!("seed {k} is listed twice")));
                            }
                            v.push(*k as u64)
                        }
                        other => {
                            return Err(e(
                                "sweep.seeds",
                                format!(
                                    "item {} is {}; allowed: an integer 0..={MAX_SEED}",
                                    i + 1,
                                    show(other)
                                ),
                            ))
                        }
                    }
                }
                if v.is_empty() {
                    return Err(e(
                        "sweep.seeds",
                        "empty list; allowed: at least one seed".into(),
                    ));
                }
                v
            }
            other => {
                return Err(e(
                    "sweep.seeds",
                    format!(
                        "is a {}; allowed: a count N (seeds 1..=N) or a list of integer seeds",
                        other.type_str()
                    ),
                ))
            }
        };

        // Decisive metric.
        let decisive = s
            .decisive
            .clone()
            .unwrap_or_else(|| "window_rms_error".into());
        let allowed: Vec<&str> = METRICS
            .iter()
            .chain(if s.attributable {
                &ATTRIBUTABLE_METRICS[..]
            } else {
                &[]
            })
            .copied()
            .collect();
        if !allowed.contains(&decisive.as_str()) {
            let hint = if ATTRIBUTABLE_METRICS.contains(&decisive.as_str()) {
                " (the attributable metrics need `attributable = true`)"
            } else {
                ""
            };
            return Err(e(
                "sweep.decisive",
                format!(
                    "`{decisive}` is not a metric of this plan{hint}; allowed: {}",
                    allowed.join(", ")
                ),
            ));
        }

        // Base scenario: parsed with file/line/key errors of its own.
        let base_file = file
            .parent()
            .filter(|p| !p.as_os_str().is_empty())
            .unwrap_or(Path::new("."))
            .join(&s.base);
        if let (Ok(a), Ok(b)) = (base_file.canonicalize(), file.canonicalize()) {
            if a == b {
                return Err(e(
                    "sweep.base",
                    format!(
                        "`{}` is this plan file itself; allowed: a scenario file",
                        s.base
                    ),
                ));
            }
        }
        let base_text = scenario::read_toml_file(&base_file).map_err(|er| {
            e(
                "sweep.base",
                format!("cannot read {}: {}", base_file.display(), er.message),
            )
        })?;
        let base_scn: Scenario = scenario::parse(&base_text, &base_file)?;
        let base: toml::Table = toml::from_str(&base_text).map_err(|er| {
            ValidationError::Scenario(ScenarioError {
                file: base_file.clone(),
                line: None,
                key: None,
                message: one_line(er.message()),
            })
        })?;
        let dof = base_scn
            .build()
            .map_err(|er| {
                ValidationError::Scenario(ScenarioError {
                    file: base_file.clone(),
                    line: None,
                    key: None,
                    message: er.to_string(),
                })
            })?
            .plant()
            .dof();
        let decisive_joint = match &s.decisive_joint {
            None => JointSel::Max,
            Some(toml::Value::String(m)) if m == "max" => JointSel::Max,
            Some(toml::Value::Integer(j)) if *j >= 1 && (*j as usize) <= dof => {
                JointSel::Joint(*j as usize)
            }
            Some(other) => {
                return Err(e(
                    "sweep.decisive_joint",
                    format!("is {}; allowed: \"max\" or a joint 1..={dof}", show(other)),
                ))
            }
        };

        // Factors: flatten, check each value alone on the base scenario.
        let mut flat = Vec::new();
        flatten("", &raw.factors, &mut flat).map_err(|(k, m)| {
            err(
                file,
                text,
                &format!("factors.\"{k}\""),
                &format!("factors.{k}"),
                m,
            )
        })?;
        flat.sort_by(|a, b| a.0.cmp(&b.0));
        let mut factors = Vec::new();
        let mut factor_values = Vec::new();
        for (key, arr) in flat {
            let fe = |m: String| {
                err(
                    file,
                    text,
                    &format!("factors.\"{key}\""),
                    &format!("factors.{key}"),
                    m,
                )
            };
            let toml::Value::Array(values) = arr else {
                unreachable!("flatten keeps arrays only")
            };
            if values.is_empty() {
                return Err(fe("empty list; allowed: at least one value".into()));
            }
            if SEED_KEYS.contains(&key.as_str()) {
                return Err(fe(format!(
                    "is set per cell from sweep.seeds (keys {}); vary sweep.seeds instead",
                    SEED_KEYS.join(", ")
                )));
            }
            let mut json_values = Vec::with_capacity(values.len());
            for (i, v) in values.iter().enumerate() {
                if values[..i].contains(v) {
                    return Err(fe(format!("value {} ({}) is listed twice", i + 1, show(v))));
                }
                if !all_finite(v) {
                    return Err(fe(format!(
                        "value {} ({}) is not finite; allowed: finite numbers",
                        i + 1,
                        show(v)
                    )));
                }
                let mut t = base.clone();
                set_dotted(&mut t, &key, v.clone()).map_err(&fe)?;
                scenario_of(&t).map_err(|m| {
                    fe(format!(
                        "value {} ({}) rejected by the scenario: {m}",
                        i + 1,
                        show(v)
                    ))
                })?;
                json_values.push(
                    serde_json::to_value(v)
                        .map_err(|er| fe(format!("value {} cannot be stored: {er}", i + 1)))?,
                );
            }
            factors.push(Factor {
                key: key.clone(),
                values: json_values,
            });
            factor_values.push(values);
        }

        let spec = PlanSpec {
            base: s.base.clone(),
            controllers: s.controllers.clone(),
            baseline: s.baseline.clone(),
            seeds,
            decisive,
            decisive_joint,
            factors,
            attributable: s.attributable,
        };
        let cells = spec
            .factors
            .iter()
            .try_fold(spec.controllers.len() * spec.seeds.len(), |acc, f| {
                acc.checked_mul(f.values.len())
            })
            .filter(|&n| n <= MAX_CELLS);
        if cells.is_none() {
            return Err(e(
                "factors",
                format!("the grid spans more than {MAX_CELLS} cells; split the study"),
            ));
        }

        let hash_input = serde_json::json!({
            "bks_version": env!("CARGO_PKG_VERSION"),
            "source_commit": env!("BKS_SOURCE_COMMIT"),
            "spec": spec,
            "base": serde_json::to_value(&base).map_err(|er| e("sweep.base", er.to_string()))?,
        });
        let hash = format!("{:016x}", fnv1a64(hash_input.to_string().as_bytes()));
        let mut plan = Plan {
            file: file.to_path_buf(),
            base_file,
            spec,
            base,
            factor_values,
            windows: Vec::new(),
            hash,
        };

        // Every combination, with every controller probed over two control periods.
        for combo in 0..plan.spec.combinations() {
            let ce = |m: String| {
                err(
                    file,
                    text,
                    "factors",
                    "factors",
                    format!("combination {}: {m}", plan.spec.combo_json(combo)),
                )
            };
            let mut t = plan.combo_table(combo).map_err(&ce)?;
            apply_seed(&mut t, plan.spec.seeds[0]).map_err(&ce)?;
            let scn = scenario_of(&t).map_err(&ce)?;
            let sim = scn.build().map_err(|er| ce(er.to_string()))?;
            let dist = sim.plant().disturbance();
            plan.windows.push(if dist.case() == 0 {
                // As `bks simulate`: without a disturbance the window is [0.5, 0.75]·horizon.
                [0.5 * scn.duration, 0.75 * scn.duration]
            } else {
                dist.window()
            });
            if plan.spec.attributable {
                let r = reference_table(&t).map_err(&ce)?;
                scenario_of(&r).map_err(|m| ce(format!("its reference (disturbance off): {m}")))?;
            }
            let mut probe = scn.clone();
            probe.duration = 2.0 * scn.control_dt;
            for c in &plan.spec.controllers {
                bks_controller::control::run_named(&probe, c).map_err(|er| {
                    err(
                        file,
                        text,
                        "sweep.controllers",
                        "sweep.controllers",
                        format!(
                            "`{c}` cannot run combination {}: {er}",
                            plan.spec.combo_json(combo)
                        ),
                    )
                })?;
            }
        }
        Ok(plan)
    }

    /// The base scenario tree with combination `combo`'s factor values set.
    pub fn combo_table(&self, combo: usize) -> Result<toml::Table, String> {
        let mut t = self.base.clone();
        for ((f, vals), &i) in self
            .spec
            .factors
            .iter()
            .zip(&self.factor_values)
            .zip(&self.spec.combo_digits(combo))
        {
            set_dotted(&mut t, &f.key, vals[i].clone())?;
        }
        Ok(t)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn set_dotted_creates_tables_and_refuses_to_overwrite_a_value_with_a_table() {
        let mut t: toml::Table =
            toml::from_str("duration = 1.0\n[noise]\nmeasurement = true\n").unwrap();
        set_dotted(&mut t, "limits.q_max", toml::Value::Float(5.0)).unwrap();
        set_dotted(&mut t, "noise.measurement_sigma", toml::Value::Float(1e-3)).unwrap();
        assert_eq!(t["limits"]["q_max"].as_float(), Some(5.0));
        assert_eq!(t["noise"]["measurement"].as_bool(), Some(true));
        assert_eq!(t["noise"]["measurement_sigma"].as_float(), Some(1e-3));
        let e = set_dotted(&mut t, "duration.x", toml::Value::Integer(1)).unwrap_err();
        assert!(e.contains("`duration` is a float"), "{e}");
        assert!(set_dotted(&mut t, "noise..x", toml::Value::Integer(1)).is_err());
        assert!(set_dotted(&mut t, "", toml::Value::Integer(1)).is_err());
    }

    #[test]
    fn seeds_set_the_suite_keys() {
        let mut t = toml::Table::new();
        apply_seed(&mut t, 3).unwrap();
        assert_eq!(t["nominal"]["seed"].as_integer(), Some(3));
        assert_eq!(t["noise"]["vibration_seed"].as_integer(), Some(22));
        assert_eq!(t["noise"]["measurement_seed"].as_integer(), Some(23));
        assert!(apply_seed(&mut t, u64::MAX).is_err());
    }

    #[test]
    fn combinations_vary_the_last_factor_fastest() {
        let spec = PlanSpec {
            base: "b".into(),
            controllers: vec!["raw".into()],
            baseline: "raw".into(),
            seeds: vec![1],
            decisive: "rms_error".into(),
            decisive_joint: JointSel::Max,
            attributable: false,
            factors: vec![
                Factor {
                    key: "a".into(),
                    values: vec![1.into(), 2.into()],
                },
                Factor {
                    key: "b".into(),
                    values: vec![10.into(), 20.into(), 30.into()],
                },
            ],
        };
        assert_eq!(spec.combinations(), 6);
        let got: Vec<Vec<usize>> = (0..6).map(|c| spec.combo_digits(c)).collect();
        assert_eq!(
            got,
            vec![
                vec![0, 0],
                vec![0, 1],
                vec![0, 2],
                vec![1, 0],
                vec![1, 1],
                vec![1, 2]
            ]
        );
    }

    #[test]
    fn fnv1a64_reference_values() {
        // Published FNV-1a 64 test vectors (Fowler/Noll/Vo): "" and "a".
        assert_eq!(fnv1a64(b""), 0xcbf29ce484222325);
        assert_eq!(fnv1a64(b"a"), 0xaf63dc4c8601ec8c);
    }
}
