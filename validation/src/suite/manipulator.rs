//! The manipulator experiments (SPEC §4–5, validation v2 of issue 15): cases 1–4 × controllers
//! × loops (`paper`, `direct`) × vibration noise off/on × paired seeds, each case run paired
//! with the reference run (no disturbance) of the same seed and noise realisation; a
//! robustness Monte Carlo; the cost of C8. The simulator is behind the [`ClosedLoop`] trait so
//! that the analysis (metrics, claims C2, C3, C8, figures, tables, CSV) is independent of — and
//! tested without — the controller crate (module [`super::synthetic`]).
//!
//! Every closed-loop comparison is decided by [`IntervalRule::V2`] on paired seeds: the 95 %
//! percentile-bootstrap interval of the median paired difference (candidate − baseline) must lie
//! below 0 and the effect be ≥ 2 % of the baseline's median, n ≥ 5 — the same rule for `--quick`
//! and the full run, only n differs. The bootstrap stream is seeded from the comparison's label
//! ([`crate::verdict::label_seed`]), so `summary.json` is a pure function of the inputs.

use super::record::{attributable_error, windows, RunMetrics, RunRecord};
use super::Part;
use crate::error::{Result, ValidationError};
use crate::montecarlo::{run_jobs, Progress};
use crate::report::csv::Csv;
use crate::report::svg::{Figure, LineChart, Series};
use crate::report::{NamedFigure, Section, Table};
use crate::stats::{median, Spread};
use crate::verdict::{
    claim_text, ClaimResult, Comparison, DecisionRule, IntervalRule, Outcome, Verdict,
};
use serde_json::json;

/// The controllers, by their CLI names (DESIGN §3).
pub const PD: &str = "pd";
/// The raw observer estimate (without BKS).
pub const RAW: &str = "raw";
/// BKS smoothing of the raw estimate (SPEC §4 reading (a)).
pub const BKS_SMOOTH: &str = "bks-smooth";
/// BKS prediction (reading (a′)).
pub const BKS_PREDICT: &str = "bks-predict";
/// BKS function-approximation adaptive law (reading (b)).
pub const BKS_ADAPTIVE: &str = "bks-adaptive";
/// Composite adaptation (reading (b′)).
pub const BKS_COMPOSITE: &str = "bks-composite";
/// Non-BKS control of `bks-smooth`: the boxcar (moving average) with the same window and restarts.
pub const BOXCAR: &str = "boxcar";
/// Non-BKS control of `bks-predict`: least-squares line extrapolation, same window and lag handling.
pub const LSQ_PREDICT: &str = "lsq-predict";
/// Stand-in for [14]: time-varying-gain DO with terminal sliding mode.
pub const TDO_SMC: &str = "tdo-smc";
/// Nonlinear disturbance observer (Chen 2000).
pub const NDOB: &str = "ndob";

/// The loops of SPEC §4 (`controller.loop`).
pub const PAPER: &str = "paper";
/// The direct loop (ê, ė̂ from the α-β-γ states).
pub const DIRECT: &str = "direct";
/// Both loops.
pub const LOOPS: [&str; 2] = [PAPER, DIRECT];

/// The four BKS readings of SPEC §4.
pub const READINGS: [&str; 4] = [BKS_SMOOTH, BKS_PREDICT, BKS_ADAPTIVE, BKS_COMPOSITE];

/// The estimators "with BKS" (= [`READINGS`]).
pub const WITH_BKS: [&str; 4] = READINGS;

/// The non-BKS control of a BKS reading (SPEC §4): `boxcar` for `bks-smooth`, `lsq-predict`
/// for `bks-predict`. `None` for `bks-adaptive` and `bks-composite`: the controller crate has
/// no adaptive law with a non-BKS basis, so for those two readings "BKS helps" cannot be
/// separated from "adaptation helps".
pub fn control_of(reading: &str) -> Option<&'static str> {
    match reading {
        BKS_SMOOTH => Some(BOXCAR),
        BKS_PREDICT => Some(LSQ_PREDICT),
        _ => None,
    }
}

/// What the control of `reading` isolates ("smoothing" for the boxcar, "lag removal" for the
/// least-squares predictor).
fn control_mechanism(reading: &str) -> &'static str {
    match reading {
        BKS_SMOOTH => "smoothing",
        _ => "lag removal",
    }
}

/// The colour of a controller in every figure.
pub fn colour_of(controller: &str) -> &'static str {
    match controller {
        PD => "#56B4E9",
        RAW => "#D55E00",
        BKS_SMOOTH => "#0072B2",
        BKS_ADAPTIVE => "#009E73",
        BKS_PREDICT => "#332288",
        BKS_COMPOSITE => "#117733",
        BOXCAR => "#999999",
        LSQ_PREDICT => "#882255",
        TDO_SMC => "#CC79A7",
        NDOB => "#E69F00",
        _ => "#000000",
    }
}

/// One closed-loop run to perform.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct RunSpec {
    /// Disturbance case, 0 (reference run) or 1–4.
    pub case: u8,
    /// Controller name.
    pub controller: &'static str,
    /// Loop, [`PAPER`] or [`DIRECT`] (ignored by `tdo-smc` and `ndob`, which have their own law).
    pub loop_kind: &'static str,
    /// Vibration noise on.
    pub noise: bool,
    /// Seed (model mismatch, noise).
    pub seed: u64,
}

/// A closed-loop simulator the suite can drive.
pub trait ClosedLoop: Sync {
    /// Simulated horizon, s.
    fn horizon(&self) -> f64;
    /// The disturbance window [t0, t1] of `case`, s.
    fn window(&self, case: u8) -> [f64; 2];
    /// End of the start-up interval (the settling-time search window), s.
    fn startup_end(&self) -> f64;
    /// Number of disturbed joints (SPEC §4: 3).
    fn disturbed_joints(&self) -> usize {
        3
    }
    /// Performs one run.
    fn run(&self, spec: &RunSpec) -> std::result::Result<RunRecord, String>;
    /// The reference run (case 0) of `spec`'s controller, loop, noise and seed, followed by the
    /// runs of `cases` (each ≥ 1) with the same seed and noise realisation, in that order. The
    /// default simulates each from scratch; a simulator may fork the cases from the reference
    /// (`puma::Puma` does) as long as the records are the same.
    fn run_paired(
        &self,
        spec: &RunSpec,
        cases: &[u8],
    ) -> std::result::Result<Vec<RunRecord>, String> {
        std::iter::once(0)
            .chain(cases.iter().copied())
            .map(|case| self.run(&RunSpec { case, ..*spec }))
            .collect()
    }
    /// The deterministic cost model of `controller`'s disturbance estimator: floating-point
    /// operations per control step, all joints, as `[lower, upper]` bounds (equal when the cost
    /// does not depend on the data), or `None` when it is not modelled. C8 is decided on the
    /// lower bounds (see `c8`); wall-clock times only go to `timings`.
    fn estimator_flops_per_step(&self, controller: &str) -> Option<[f64; 2]> {
        let _ = controller;
        None
    }
}

/// What to run.
#[derive(Debug, Clone, PartialEq)]
pub struct Plan {
    /// Disturbance cases of the comparison matrix.
    pub cases: Vec<u8>,
    /// Controllers of the comparison matrix, run in every loop of `loops` with `seeds`:
    /// `raw`, the BKS readings and their non-BKS controls.
    pub controllers: Vec<&'static str>,
    /// Loops of the comparison matrix.
    pub loops: Vec<&'static str>,
    /// Context controllers (`pd`, `tdo-smc`, `ndob`): loop `paper` only, `context_seeds`,
    /// reported in the tables, never in a verdict.
    pub context: Vec<&'static str>,
    /// Seeds of the context controllers (the first is the figure seed, as in `seeds`).
    pub context_seeds: Vec<u64>,
    /// Noise settings.
    pub noise: Vec<bool>,
    /// Paired seeds of the comparison matrix (n of every comparison).
    pub seeds: Vec<u64>,
    /// Robustness Monte Carlo: case, noise, seeds, controllers (loop `paper`).
    pub robustness: Option<(u8, bool, Vec<u64>, Vec<&'static str>)>,
    /// Timing repetitions per controller for C8 (sequential, interleaved), on this case.
    pub timing: Option<(u8, usize)>,
    /// Recovery tail after the pulse counted in the disturbance window, s.
    pub recovery_s: f64,
}

impl Plan {
    /// `controllers` then `context`.
    pub fn all_controllers(&self) -> Vec<&'static str> {
        let mut v = self.controllers.clone();
        v.extend(
            self.context
                .iter()
                .filter(|c| !self.controllers.contains(c)),
        );
        v
    }
}

/// One paired group: the reference and every case of one (controller, loop, noise, seed).
struct Group {
    spec: RunSpec,
    keep: bool,
}

/// One robustness run.
struct Job {
    spec: RunSpec,
}

struct Done {
    spec: RunSpec,
    m: RunMetrics,
    rec: Option<RunRecord>,
}

fn sim_err(spec: &RunSpec, e: String) -> ValidationError {
    ValidationError::Report {
        what: format!(
            "run case {} controller {} loop {} noise {} seed {}",
            spec.case,
            spec.controller,
            spec.loop_kind,
            if spec.noise { "on" } else { "off" },
            spec.seed
        ),
        message: e,
    }
}

/// The metric windows of `case` (the reference run gets a nominal window in the second half).
fn case_windows(
    sim: &dyn ClosedLoop,
    case: u8,
    recovery: f64,
) -> Result<crate::metrics::MetricWindows> {
    let dist = if case == 0 {
        [sim.horizon() * 0.5, sim.horizon() * 0.75]
    } else {
        sim.window(case)
    };
    windows(sim.startup_end(), dist, recovery, sim.horizon())
}

/// Which records to keep for the figures: the figure seed, loop `paper`, noise off (all
/// cases) or the vibration-noise figure's case.
fn keep_record(spec: &RunSpec, noise_case: Option<u8>) -> bool {
    !spec.noise || Some(spec.case) == noise_case
}

fn execute_paired(
    sim: &dyn ClosedLoop,
    groups: &[Group],
    cases: &[u8],
    recovery: f64,
    noise_case: Option<u8>,
    progress: Progress,
) -> Result<Vec<Done>> {
    let out: Vec<Vec<Done>> = run_jobs(groups, "manipulator runs", progress, |g: &Group| {
        let recs = sim
            .run_paired(&g.spec, cases)
            .map_err(|e| sim_err(&g.spec, e))?;
        if recs.len() != cases.len() + 1 {
            return Err(sim_err(
                &g.spec,
                format!(
                    "{} records for {} cases + reference",
                    recs.len(),
                    cases.len()
                ),
            ));
        }
        let mut v = Vec::with_capacity(recs.len());
        let mut recs = recs.into_iter();
        let reference = recs.next().unwrap_or_default();
        let joints = sim.disturbed_joints();
        for (&case, rec) in cases.iter().zip(recs) {
            let spec = RunSpec { case, ..g.spec };
            let w = case_windows(sim, case, recovery)?;
            let mut m = rec.metrics(&w, joints)?;
            let (attr, base) = attributable_error(&rec, &reference, w.disturbance, joints)?;
            m.attributable_error = Some(attr);
            m.reference_window_error = Some(base);
            let keep = g.keep && keep_record(&spec, noise_case);
            v.push(Done {
                spec,
                m,
                rec: keep.then_some(rec),
            });
        }
        let w = case_windows(sim, 0, recovery)?;
        let m = reference.metrics(&w, joints)?;
        v.push(Done {
            spec: g.spec,
            m,
            rec: g.keep.then_some(reference),
        });
        Ok(v)
    })?;
    Ok(out.into_iter().flatten().collect())
}

fn execute(
    sim: &dyn ClosedLoop,
    jobs: &[Job],
    recovery: f64,
    label: &str,
    progress: Progress,
) -> Result<Vec<Done>> {
    run_jobs(jobs, label, progress, |j: &Job| {
        let rec = sim.run(&j.spec).map_err(|e| sim_err(&j.spec, e))?;
        let w = case_windows(sim, j.spec.case, recovery)?;
        let m = rec.metrics(&w, sim.disturbed_joints())?;
        Ok(Done {
            spec: j.spec,
            m,
            rec: None,
        })
    })
}

fn select<'a>(done: &'a [Done], case: u8, ctl: &str, lp: &str, noise: bool) -> Vec<&'a Done> {
    let mut v: Vec<&Done> = done
        .iter()
        .filter(|d| {
            d.spec.case == case
                && d.spec.controller == ctl
                && d.spec.loop_kind == lp
                && d.spec.noise == noise
        })
        .collect();
    v.sort_by_key(|d| d.spec.seed);
    v
}

fn values(done: &[&Done], f: impl Fn(&RunMetrics) -> Option<f64>) -> Option<Vec<f64>> {
    if done.is_empty() {
        return None;
    }
    done.iter().map(|d| f(&d.m)).collect()
}

fn onoff(b: bool) -> &'static str {
    if b {
        "on"
    } else {
        "off"
    }
}

fn med_cell(v: Option<Vec<f64>>, scale: f64, digits: usize) -> String {
    match v.and_then(|v| median(&v).ok()) {
        Some(m) => format!("{:.*}", digits, m * scale),
        None => "—".into(),
    }
}

fn outcome_word(o: Outcome) -> &'static str {
    match o {
        Outcome::Better => "better",
        Outcome::Worse => "worse",
        Outcome::NoClearDifference => "no clear difference",
    }
}

/// `median diff [lo, hi]` of an interval comparison, scaled.
fn ci_cell(c: &Comparison, scale: f64, digits: usize) -> (String, String) {
    match &c.interval {
        Some(iv) => (
            format!("{:+.*}", digits, iv.median_diff * scale),
            match (iv.ci_lo, iv.ci_hi) {
                (Some(l), Some(h)) => {
                    format!("[{:+.*}, {:+.*}]", digits, l * scale, digits, h * scale)
                }
                _ => "—".into(),
            },
        ),
        None => ("—".into(), "—".into()),
    }
}

/// The JSON form of one interval comparison for `summary.json` (`metrics.c2_comparisons`, …).
fn comparison_json(c: &Comparison) -> serde_json::Value {
    let mut o = serde_json::Map::new();
    for (k, v) in &c.factors {
        o.insert(k.clone(), json!(v));
    }
    o.insert("metric".into(), json!(c.metric));
    if let Some(iv) = &c.interval {
        o.insert("n".into(), json!(iv.n));
        o.insert("median_diff".into(), json!(iv.median_diff));
        o.insert("ci_lo".into(), json!(iv.ci_lo));
        o.insert("ci_hi".into(), json!(iv.ci_hi));
        o.insert("candidate_median".into(), json!(iv.candidate_median));
        o.insert("baseline_median".into(), json!(iv.baseline_median));
        o.insert("relative_effect".into(), json!(iv.relative_effect));
        o.insert("outcome".into(), json!(iv.outcome));
    }
    json!(o)
}

/// Runs the manipulator experiments and assembles claims C2, C3 and C8 with their report
/// material. `short` runs the robustness Monte Carlo and the timing of C8 (it may be `sim`
/// itself, or a shorter-horizon version of it to keep the run time down).
pub fn run(
    sim: &dyn ClosedLoop,
    short: &dyn ClosedLoop,
    plan: &Plan,
    progress: Progress,
) -> Result<Part> {
    let mut part = Part::default();
    let fig_seed = plan.seeds.first().copied();
    // Noise-on records are kept only for the case of the vibration-noise figure.
    let noise_case = if plan.cases.contains(&2) {
        Some(2)
    } else {
        plan.cases.first().copied()
    };
    if plan.cases.contains(&0) {
        return Err(ValidationError::Report {
            what: "manipulator plan".into(),
            message: "case 0 is the reference run of every case, not a case of its own".into(),
        });
    }
    let mut groups = Vec::new();
    let mut push = |controller, loop_kind, seeds: &[u64]| {
        for &noise in &plan.noise {
            for &seed in seeds {
                groups.push(Group {
                    spec: RunSpec {
                        case: 0,
                        controller,
                        loop_kind,
                        noise,
                        seed,
                    },
                    keep: Some(seed) == fig_seed && loop_kind == PAPER,
                });
            }
        }
    };
    for &controller in &plan.controllers {
        for &lp in &plan.loops {
            push(controller, lp, &plan.seeds);
        }
    }
    for &controller in &plan.context {
        if !plan.controllers.contains(&controller) {
            push(controller, PAPER, &plan.context_seeds);
        }
    }
    let clock = std::time::Instant::now();
    let lap = |part: &mut Part, name: &str, since: &mut f64| {
        let now = clock.elapsed().as_secs_f64();
        part.timings
            .insert(format!("manipulator.{name}"), now - *since);
        *since = now;
    };
    let mut since = 0.0;
    let done = execute_paired(
        sim,
        &groups,
        &plan.cases,
        plan.recovery_s,
        noise_case,
        progress,
    )?;
    lap(&mut part, "paired_runs", &mut since);
    let robust = match &plan.robustness {
        Some((case, noise, seeds, ctls)) => {
            let jobs: Vec<Job> = ctls
                .iter()
                .flat_map(|&controller| {
                    seeds.iter().map(move |&seed| Job {
                        spec: RunSpec {
                            case: *case,
                            controller,
                            loop_kind: PAPER,
                            noise: *noise,
                            seed,
                        },
                    })
                })
                .collect();
            execute(
                short,
                &jobs,
                plan.recovery_s,
                "robustness Monte Carlo",
                progress,
            )?
        }
        None => Vec::new(),
    };
    lap(&mut part, "robustness_runs", &mut since);

    c2(plan, &done, &mut part)?;
    c3(plan, &done, sim, &mut part)?;
    robustness_section(plan, &robust, short, &mut part)?;
    lap(&mut part, "analysis", &mut since);
    c8(short, plan, &mut part)?;
    lap(&mut part, "c8_timing", &mut since);
    figures(sim, plan, &done, &mut part)?;
    metrics_json(plan, &done, &robust, &mut part);
    lap(&mut part, "figures", &mut since);
    part.components.insert(
        "controller (manipulator closed loop)".into(),
        "available".into(),
    );
    Ok(part)
}

/// The (reading, loop) conditions of C2, their vs-control findings, as one clause per reading
/// and loop where the reading beat raw somewhere.
fn control_clauses(vs_raw: &[Comparison], vs_ctl: &[Comparison]) -> Vec<String> {
    let get = |c: &Comparison, k: &str| {
        c.factors
            .iter()
            .find(|(f, _)| f == k)
            .map(|(_, v)| v.clone())
            .unwrap_or_default()
    };
    let mut out = Vec::new();
    for reading in READINGS {
        for lp in LOOPS {
            let wins: Vec<&Comparison> = vs_raw
                .iter()
                .filter(|c| {
                    get(c, "reading") == reading
                        && get(c, "loop") == lp
                        && c.result.outcome == Outcome::Better
                })
                .collect();
            if wins.is_empty() {
                continue;
            }
            let Some(ctl) = control_of(reading) else {
                out.push(format!(
                    "{reading} (loop {lp}) has no non-BKS control, so the gain is not shown to come from BKS"
                ));
                continue;
            };
            let mut better = 0;
            let mut worse = 0;
            let mut tie = 0;
            for w in &wins {
                let m = vs_ctl.iter().find(|c| {
                    get(c, "reading") == reading
                        && get(c, "loop") == lp
                        && get(c, "case") == get(w, "case")
                        && get(c, "noise") == get(w, "noise")
                });
                match m.map(|c| c.result.outcome) {
                    Some(Outcome::Better) => better += 1,
                    Some(Outcome::Worse) => worse += 1,
                    _ => tie += 1,
                }
            }
            let n = wins.len();
            out.push(if better == n {
                format!("{reading} (loop {lp}) also beats its non-BKS control {ctl} in all {n} cells where it beats raw")
            } else if better == 0 {
                format!(
                    "{reading} (loop {lp}) does not beat its non-BKS control {ctl} in any of the {n} cells where it beats raw ({tie} no clear difference, {worse} worse): the gain is from {}, not from BKS",
                    control_mechanism(reading)
                )
            } else {
                format!(
                    "{reading} (loop {lp}) beats its non-BKS control {ctl} in {better} of the {n} cells where it beats raw ({tie} no clear difference, {worse} worse)"
                )
            });
        }
    }
    out
}

fn c2(plan: &Plan, done: &[Done], part: &mut Part) -> Result<()> {
    let rule = IntervalRule::V2;
    let attr = |m: &RunMetrics| m.attributable_error;
    let metric = "disturbance-attributable window error RMS(e_case - e_ref), joints 1-3";
    let mut vs_raw = Vec::new();
    let mut vs_ctl = Vec::new();
    let mut t_raw = Table::new(
        "C2 decisive comparisons: disturbance-attributable window error RMS(e_case - e_ref) (joints 1-3 folded by RMS), each BKS reading vs raw, paired over seeds [mrad]",
        &[
            "loop", "reading", "case", "noise", "n", "reading", "raw", "median diff", "95 % CI",
            "outcome",
        ],
    );
    let mut t_ctl = Table::new(
        "C2 controls: the same metric, each BKS reading vs its non-BKS control (boxcar for bks-smooth, lsq-predict for bks-predict; none exists for bks-adaptive, bks-composite) [mrad]",
        &[
            "loop", "reading", "control", "case", "noise", "n", "reading", "control",
            "median diff", "95 % CI", "outcome",
        ],
    );
    for &lp in &plan.loops {
        for reading in READINGS {
            if !plan.controllers.contains(&reading) {
                continue;
            }
            for &case in &plan.cases {
                for &noise in &plan.noise {
                    let cs = case.to_string();
                    let factors = [
                        ("reading", reading),
                        ("loop", lp),
                        ("case", cs.as_str()),
                        ("noise", onoff(noise)),
                    ];
                    let Some(cand) = values(&select(done, case, reading, lp, noise), attr) else {
                        continue;
                    };
                    let mut pairs: Vec<(&str, Option<&'static str>)> = vec![(RAW, None)];
                    if let Some(ctl) = control_of(reading) {
                        if plan.controllers.contains(&ctl) {
                            pairs.push((ctl, Some(ctl)));
                        }
                    }
                    for (base_name, is_ctl) in pairs {
                        let Some(base) = values(&select(done, case, base_name, lp, noise), attr)
                        else {
                            continue;
                        };
                        let mut f = factors.to_vec();
                        f.push(("baseline", base_name));
                        let c = Comparison::with_interval(
                            &f,
                            &format!("{metric}, {reading} vs {base_name}"),
                            &cand,
                            &base,
                            rule,
                        )?;
                        let (md, ci) = ci_cell(&c, 1e3, 3);
                        let iv = c.interval.as_ref();
                        let cm = iv.map_or(f64::NAN, |i| i.candidate_median) * 1e3;
                        let bm = iv.map_or(f64::NAN, |i| i.baseline_median) * 1e3;
                        let mut row = vec![lp.to_string(), reading.to_string()];
                        if is_ctl.is_some() {
                            row.push(base_name.to_string());
                        }
                        row.extend([
                            cs.clone(),
                            onoff(noise).to_string(),
                            cand.len().to_string(),
                            format!("{cm:.3}"),
                            format!("{bm:.3}"),
                            md,
                            ci,
                            outcome_word(c.result.outcome).to_string(),
                        ]);
                        if is_ctl.is_some() {
                            t_ctl.row(row);
                            vs_ctl.push(c);
                        } else {
                            t_raw.row(row);
                            vs_raw.push(c);
                        }
                    }
                }
            }
        }
    }
    // Absolute errors next to the attributable ones (medians over seeds).
    let all = plan.all_controllers();
    let mut t_abs = Table::new(
        "Absolute window RMS tracking error (joints 1-3 folded by RMS) of the case runs, and in brackets the reference run's own error over the same window, median over seeds [mrad]",
        &[&["loop", "case", "noise"][..], &all[..]].concat(),
    );
    let mut t_est = Table::new(
        "Estimate quality and torque variation, case runs, median over seeds: window RMS |D_hat - D| / total variation of tau per second (all joints) [rad/s^2 / N m/s]",
        &[&["loop", "case", "noise"][..], &plan.controllers[..]].concat(),
    );
    for &lp in &plan.loops {
        for &case in &plan.cases {
            for &noise in &plan.noise {
                let mut row = vec![lp.to_string(), case.to_string(), onoff(noise).to_string()];
                for ctl in &all {
                    let sel = select(done, case, ctl, lp, noise);
                    let a = med_cell(values(&sel, |m| Some(m.window_error)), 1e3, 2);
                    let r = med_cell(values(&sel, |m| m.reference_window_error), 1e3, 2);
                    row.push(if a == "—" { a } else { format!("{a} ({r})") });
                }
                t_abs.row(row);
                let mut erow = vec![lp.to_string(), case.to_string(), onoff(noise).to_string()];
                for ctl in &plan.controllers {
                    let sel = select(done, case, ctl, lp, noise);
                    erow.push(format!(
                        "{} / {}",
                        med_cell(values(&sel, |m| m.window_estimation_error), 1.0, 2),
                        med_cell(values(&sel, |m| Some(m.chattering_per_s)), 1.0, 0)
                    ));
                }
                t_est.row(erow);
            }
        }
    }
    let v = crate::verdict::verdict_from(&vs_raw, "no run with and without BKS");
    let clauses = control_clauses(&vs_raw, &vs_ctl);
    let verdict = match (&v, clauses.is_empty()) {
        (Verdict::HoldsOnlyWhen(c), false) => Verdict::HoldsOnlyWhen(format!(
            "{c} (vs its non-BKS control: {})",
            clauses.join("; ")
        )),
        _ => v.clone(),
    };
    let tally = |cs: &[Comparison], reading: &str, lp: &str| {
        let mut n = [0usize; 3];
        for c in cs.iter().filter(|c| {
            c.factors.contains(&("reading".into(), reading.into()))
                && c.factors.contains(&("loop".into(), lp.into()))
        }) {
            n[match c.result.outcome {
                Outcome::Better => 0,
                Outcome::NoClearDifference => 1,
                Outcome::Worse => 2,
            }] += 1;
        }
        n
    };
    let mut ev = Vec::new();
    for &lp in &plan.loops {
        for reading in READINGS {
            let n = tally(&vs_raw, reading, lp);
            if n.iter().sum::<usize>() > 0 {
                ev.push(format!(
                    "{reading} vs raw, loop {lp}: better in {}, no clear difference in {}, worse in {} of {} (case, noise) cells",
                    n[0],
                    n[1],
                    n[2],
                    n.iter().sum::<usize>()
                ));
            }
        }
    }
    let mut evidence = if ev.is_empty() {
        "no run with and without BKS".to_string()
    } else {
        format!(
            "Attributable window error, {} paired seeds per cell: {}.",
            plan.seeds.len(),
            ev.join("; ")
        )
    };
    if !clauses.is_empty() {
        evidence.push_str(&format!(
            " Against the non-BKS controls: {}.",
            clauses.join("; ")
        ));
    }
    evidence.push_str(" bks-adaptive and bks-composite have no non-BKS control in this build.");
    let mut comps = vs_raw.clone();
    comps.extend(vs_ctl.iter().cloned());
    part.metrics.insert(
        "c2_comparisons".into(),
        json!(comps.iter().map(comparison_json).collect::<Vec<_>>()),
    );
    part.claims.push(ClaimResult::with_verdict(
        "C2",
        claim_text("C2"),
        &format!(
            "decided per (reading, loop, case, noise) on the disturbance-attributable window error (RMS over the window of e_case - e_ref, the reference run having the same seed and noise realisation), each BKS reading vs raw in the same loop, paired over {} seeds; {}; the comparisons with baseline = boxcar / lsq-predict (the non-BKS controls) qualify the verdict but do not decide it",
            plan.seeds.len(),
            rule.describe()
        ),
        evidence,
        verdict,
        comps,
    ));
    part.sections.push(Section {
        title: "Manipulator: disturbance rejection (C2)".into(),
        paragraphs: vec![
            format!(
                "PUMA 560, cases 1-4 of SPEC §4, loops {}, {} paired seed(s) per cell. The disturbance window is the pulse support [t0, t1] plus a {:.1} s recovery tail. \
                 Every case run is paired with the reference run (no disturbance) of the same controller, loop, seed and noise realisation; the decisive metric is the RMS over the window of e_case(t) - e_ref(t) (joints 1-3 folded by RMS), the error the disturbance causes. \
                 `raw` is the same controller with the raw alpha-beta-gamma estimate (without BKS); boxcar and lsq-predict are the non-BKS controls of bks-smooth and bks-predict; `pd` has D_hat = 0; tdo-smc and ndob are stand-in baselines (loop paper rows only).",
                plan.loops.join(", "),
                plan.seeds.len(),
                plan.recovery_s
            ),
            format!("Decision rule: {}.", rule.describe()),
        ],
        tables: vec![t_raw, t_ctl, t_abs, t_est],
        figures: Vec::new(),
    });
    Ok(())
}

fn c3(plan: &Plan, done: &[Done], sim: &dyn ClosedLoop, part: &mut Part) -> Result<()> {
    let rule = IntervalRule::V2;
    let cap = sim.startup_end();
    type Getter<'a> = Box<dyn Fn(&RunMetrics) -> Option<f64> + 'a>;
    // (name, unit, scale, decisive, getter); the start-up precedes every disturbance, so the
    // reference runs (case 0) carry it.
    let metrics: Vec<(&str, &str, f64, bool, Getter)> = vec![
        (
            "settling time",
            "s",
            1.0,
            true,
            Box::new(move |m: &RunMetrics| Some(m.settling_time_s.unwrap_or(cap))),
        ),
        (
            "overshoot",
            "mrad",
            1e3,
            true,
            Box::new(|m: &RunMetrics| Some(m.overshoot)),
        ),
        (
            "convergence time",
            "s",
            1.0,
            false,
            Box::new(move |m: &RunMetrics| Some(m.convergence_time_s.unwrap_or(cap))),
        ),
        (
            "start-up RMS error",
            "mrad",
            1e3,
            false,
            Box::new(|m: &RunMetrics| Some(m.startup_error)),
        ),
    ];
    let mut comps = Vec::new();
    let mut info = Vec::new();
    let mut t = Table::new(
        format!(
            "C3 comparisons on the reference runs' start-up [0, {cap} s): each BKS reading vs raw, paired over seeds; settling time = last exit from the 10 % band max(10 % |e(0)|, 1e-4 rad) (= {cap} s if not settled), overshoot = largest swing of e past zero, opposite to e(0); max over joints 1-3. Convergence time (first entry) and start-up RMS error are reported, never decisive"
        ),
        &[
            "metric", "decisive", "loop", "reading", "noise", "n", "reading", "raw",
            "median diff", "95 % CI", "outcome",
        ],
    );
    for (mname, unit, scale, decisive, get) in &metrics {
        for &lp in &plan.loops {
            for &noise in &plan.noise {
                let Some(base) = values(&select(done, 0, RAW, lp, noise), get) else {
                    continue;
                };
                for reading in READINGS {
                    let Some(cand) = values(&select(done, 0, reading, lp, noise), get) else {
                        continue;
                    };
                    let c = Comparison::with_interval(
                        &[
                            ("metric", mname),
                            ("reading", reading),
                            ("loop", lp),
                            ("noise", onoff(noise)),
                        ],
                        &format!(
                            "start-up {mname} [{}] (max over joints 1-3), {reading} vs raw",
                            if *unit == "mrad" { "rad" } else { unit }
                        ),
                        &cand,
                        &base,
                        rule,
                    )?;
                    let (md, ci) = ci_cell(&c, *scale, 3);
                    let iv = c.interval.as_ref();
                    t.row(vec![
                        mname.to_string(),
                        if *decisive { "yes" } else { "no" }.into(),
                        lp.to_string(),
                        reading.to_string(),
                        onoff(noise).to_string(),
                        cand.len().to_string(),
                        format!("{:.3}", iv.map_or(f64::NAN, |i| i.candidate_median) * scale),
                        format!("{:.3}", iv.map_or(f64::NAN, |i| i.baseline_median) * scale),
                        md,
                        ci,
                        outcome_word(c.result.outcome).to_string(),
                    ]);
                    if *decisive {
                        comps.push(c);
                    } else {
                        info.push(c);
                    }
                }
            }
        }
    }
    // Every controller (context ones included), medians.
    let all = plan.all_controllers();
    let mut t2 = Table::new(
        format!(
            "Start-up of every controller, reference runs, median over seeds (context controllers: loop paper, {} seed(s))",
            plan.context_seeds.len()
        ),
        &[&["metric", "loop", "noise"][..], &all[..]].concat(),
    );
    for (mname, unit, scale, _, get) in &metrics {
        for &lp in &plan.loops {
            for &noise in &plan.noise {
                let mut row = vec![
                    format!("{mname} [{unit}]"),
                    lp.to_string(),
                    onoff(noise).to_string(),
                ];
                for ctl in &all {
                    row.push(med_cell(
                        values(&select(done, 0, ctl, lp, noise), get),
                        *scale,
                        3,
                    ));
                }
                t2.row(row);
            }
        }
    }
    let mut ev = Vec::new();
    for m in ["settling time", "overshoot"] {
        for &lp in &plan.loops {
            let mut n = [0usize; 3];
            for c in comps.iter().filter(|c| {
                c.factors.contains(&("metric".into(), m.into()))
                    && c.factors.contains(&("loop".into(), lp.into()))
            }) {
                n[match c.result.outcome {
                    Outcome::Better => 0,
                    Outcome::NoClearDifference => 1,
                    Outcome::Worse => 2,
                }] += 1;
            }
            if n.iter().sum::<usize>() > 0 {
                ev.push(format!(
                    "{m}, loop {lp}: BKS better in {}, no clear difference in {}, worse in {} of {} (reading, noise) cells",
                    n[0], n[1], n[2], n.iter().sum::<usize>()
                ));
            }
        }
    }
    let conv_wins = info
        .iter()
        .filter(|c| {
            c.factors
                .contains(&("metric".into(), "convergence time".into()))
                && c.result.outcome == Outcome::Better
        })
        .count();
    ev.push(format!(
        "convergence time (first entry, not decisive): BKS better in {conv_wins} of {} cells",
        info.len() / 2
    ));
    let mut all_comps = comps.clone();
    all_comps.extend(info.iter().cloned());
    part.metrics.insert(
        "c3_comparisons".into(),
        json!(all_comps.iter().map(comparison_json).collect::<Vec<_>>()),
    );
    let verdict = crate::verdict::verdict_from(&comps, "no start-up runs");
    part.claims.push(ClaimResult::with_verdict(
        "C3",
        claim_text("C3"),
        &format!(
            "decided per (metric, reading, loop, noise) on the reference runs' start-up (no disturbance; {} paired seeds): settling time (last exit from max(10 % |e(0)|, 1e-4 rad) before {cap} s) and overshoot (largest swing of e past zero, to the side opposite e(0)), max over joints 1-3, each BKS reading vs raw; {}; convergence time (first entry) reported in the comparisons with metric = convergence time under metrics.c3_comparisons, never decisive",
            plan.seeds.len(),
            rule.describe()
        ),
        format!("Start-up: {}.", ev.join("; ")),
        verdict,
        comps,
    ));
    part.sections.push(Section {
        title: "Manipulator: start-up (C3)".into(),
        paragraphs: vec![
            format!(
                "q(0) = q_d(0) + 0.05 rad on joints 1-3; the start-up interval is [0, {cap} s) of the reference runs (no disturbance). Definitions (module `metrics`): settling time = the time after which |e| stays inside max(10 % of |e(0)|, 1e-4 rad) until {cap} s (last exit); overshoot = max over the interval of the swing past zero, -sign(e(0)) e(t); convergence time = first entry (rewards a fast swing through the band, so it never decides)."
            ),
            format!("Decision rule: {}.", rule.describe()),
        ],
        tables: vec![t, t2],
        figures: Vec::new(),
    });
    Ok(())
}
fn robustness_section(
    plan: &Plan,
    robust: &[Done],
    short: &dyn ClosedLoop,
    part: &mut Part,
) -> Result<()> {
    let Some((case, noise, seeds, ctls)) = &plan.robustness else {
        return Ok(());
    };
    let mut t = Table::new(
        format!("Robustness Monte Carlo: case {case}, noise {}, {} seeds (model-mismatch factors in [0.8, 1.2])", onoff(*noise), seeds.len()),
        &["controller", "metric", "median", "q10", "q90", "min", "max"],
    );
    let mut mc_ev = Vec::new();
    for ctl in ctls {
        let sel = select(robust, *case, ctl, PAPER, *noise);
        if let Some(v) = values(&sel, |m| Some(m.window_error)) {
            let s = Spread::of(&v)?;
            mc_ev.push(format!(
                "{ctl} {:.1} mrad [q10 {:.1}, q90 {:.1}]",
                s.median * 1e3,
                s.q10 * 1e3,
                s.q90 * 1e3
            ));
        }
        let rows: [(&str, Option<Vec<f64>>, f64); 3] = [
            (
                "window error [mrad]",
                values(&sel, |m| Some(m.window_error)),
                1e3,
            ),
            (
                "window max error [mrad]",
                values(&sel, |m| Some(m.window_max_error)),
                1e3,
            ),
            (
                "window estimation error",
                values(&sel, |m| m.window_estimation_error),
                1.0,
            ),
        ];
        for (name, v, scale) in rows {
            if let Some(v) = v {
                let s = Spread::of(&v)?;
                t.row(vec![
                    ctl.to_string(),
                    name.into(),
                    format!("{:.4}", s.median * scale),
                    format!("{:.4}", s.q10 * scale),
                    format!("{:.4}", s.q90 * scale),
                    format!("{:.4}", s.min * scale),
                    format!("{:.4}", s.max * scale),
                ]);
            }
        }
    }
    if let Some(c2) = part.claims.iter_mut().find(|c| c.id == "C2") {
        c2.evidence.push_str(&format!(
            " Robustness Monte Carlo (case {case}, noise {}, {} seeds, short scenario): window error {}.",
            onoff(*noise),
            seeds.len(),
            mc_ev.join(", ")
        ));
    }
    part.sections.push(Section {
        title: "Manipulator: robustness Monte Carlo".into(),
        paragraphs: vec![format!(
            "Each seed draws new link-mass and inertia factors for the nominal model and new noise realisations. Horizon {} s, disturbance window {:?} s, start-up interval [0, {} s).",
            short.horizon(),
            short.window(*case),
            short.startup_end()
        )],
        tables: vec![t],
        figures: Vec::new(),
    });
    Ok(())
}

/// The estimators of C8: raw and the four BKS readings (timed), plus the two non-BKS controls
/// (cost model only).
const C8_TIMED: [&str; 5] = [RAW, BKS_SMOOTH, BKS_PREDICT, BKS_ADAPTIVE, BKS_COMPOSITE];
const C8_MODELLED: [&str; 7] = [
    RAW,
    BKS_SMOOTH,
    BKS_PREDICT,
    BKS_ADAPTIVE,
    BKS_COMPOSITE,
    BOXCAR,
    LSQ_PREDICT,
];

/// C8 "the method costs more computation (measure how much)".
///
/// The verdict is decided on the deterministic cost model of
/// [`ClosedLoop::estimator_flops_per_step`] (floating-point operations of the estimator per
/// control step; the rest of the controller is the same code for raw and every BKS reading),
/// with the rule [`DecisionRule::DETERMINISTIC`] on the lower bounds: a load-independent figure
/// that cannot change between two runs of the same code. The wall-clock cost is measured too —
/// `reps` interleaved repetitions (raw, bks-smooth, bks-predict, bks-adaptive, bks-composite,
/// raw, …) so that machine load affects all alike — and summarised as the median over
/// repetitions of the per-repetition ratio t_reading / t_raw with its 95 % bootstrap interval
/// (`timings.c8.<reading>.time_ratio{,_ci_lo,_ci_hi}`): only in `timings` and the report's
/// table, never in the claim's evidence or comparisons. Without a cost model the verdict falls
/// back to the timings under [`IntervalRule::V2`], and the rule says so.
fn c8(sim: &dyn ClosedLoop, plan: &Plan, part: &mut Part) -> Result<()> {
    let Some((case, reps)) = plan.timing else {
        return Ok(());
    };
    let ctls = C8_TIMED;
    let mut cost: Vec<Vec<f64>> = vec![Vec::new(); ctls.len()];
    let mut ctl_cost: Vec<Vec<f64>> = vec![Vec::new(); ctls.len()];
    let spec = |controller, seed| RunSpec {
        case,
        controller,
        loop_kind: PAPER,
        noise: false,
        seed,
    };
    // One untimed warm-up run of each (caches, lazy initialisation).
    for &controller in &ctls {
        let s = spec(controller, 999);
        sim.run(&s).map_err(|e| sim_err(&s, e))?;
    }
    for r in 0..reps.max(1) {
        for (i, &controller) in ctls.iter().enumerate() {
            let s = spec(controller, 1000 + r as u64);
            let rec = sim.run(&s).map_err(|e| sim_err(&s, e))?;
            let steps = rec.steps.max(1) as f64;
            cost[i].push(rec.wall_time_s / steps);
            if let Some(c) = rec.control_time_s {
                ctl_cost[i].push(c / steps);
            }
        }
    }
    let med = |v: &[f64]| median(v).unwrap_or(f64::NAN);
    let use_ctl = ctl_cost.iter().all(|v| v.len() == cost[0].len());
    let times = if use_ctl { &ctl_cost } else { &cost };
    let time_name = if use_ctl {
        "controller+estimator time per step (median call)"
    } else {
        "closed-loop wall time per step"
    };
    let mut t = Table::new(
        format!(
            "Cost per control step: estimator operations (cost model, all 6 joints; decisive) and wall-clock time ({reps} interleaved repetitions; median, and the median per-repetition ratio to raw with its 95 % bootstrap interval)"
        ),
        &[
            "controller",
            "estimator flops / step",
            "whole step [µs]",
            "controller + estimator [µs]",
            "time ratio to raw [95 % CI]",
        ],
    );
    let mut flops_json = serde_json::Map::new();
    for ctl in C8_MODELLED {
        let m = sim.estimator_flops_per_step(ctl);
        flops_json.insert(
            ctl.to_string(),
            match m {
                Some(r) => json!({"lower": r[0], "upper": r[1]}),
                None => serde_json::Value::Null,
            },
        );
        let flops = match m {
            Some(m) if m[0] == m[1] => format!("{}", m[0]),
            Some(m) => format!("{}–{}", m[0], m[1]),
            None => "—".into(),
        };
        let Some(i) = ctls.iter().position(|c| *c == ctl) else {
            t.row(vec![
                ctl.to_string(),
                flops,
                "not timed".into(),
                "—".into(),
                "—".into(),
            ]);
            continue;
        };
        part.timings
            .insert(format!("c8.{ctl}.whole_step_s"), med(&cost[i]));
        if !ctl_cost[i].is_empty() {
            part.timings
                .insert(format!("c8.{ctl}.controller_s"), med(&ctl_cost[i]));
        }
        let ratio_cell = if i == 0 {
            "1".to_string()
        } else {
            let ratios: Vec<f64> = times[i]
                .iter()
                .zip(&times[0])
                .map(|(a, b)| a / b.max(f64::MIN_POSITIVE))
                .collect();
            match crate::sweep::bootstrap::paired_median_ci(
                &ratios,
                0.95,
                IntervalRule::V2.resamples,
                crate::verdict::label_seed(&format!("c8 time ratio {ctl}")),
            ) {
                Ok(Some(ci)) => {
                    part.timings
                        .insert(format!("c8.{ctl}.time_ratio"), ci.mean_diff);
                    if let (Some(lo), Some(hi)) = (ci.ci_lo, ci.ci_hi) {
                        part.timings
                            .insert(format!("c8.{ctl}.time_ratio_ci_lo"), lo);
                        part.timings
                            .insert(format!("c8.{ctl}.time_ratio_ci_hi"), hi);
                        format!("{:.2} [{lo:.2}, {hi:.2}]", ci.mean_diff)
                    } else {
                        format!("{:.2}", ci.mean_diff)
                    }
                }
                _ => "—".into(),
            }
        };
        t.row(vec![
            ctl.to_string(),
            flops,
            format!("{:.2}", med(&cost[i]) * 1e6),
            if ctl_cost[i].is_empty() {
                "—".into()
            } else {
                format!("{:.2}", med(&ctl_cost[i]) * 1e6)
            },
            ratio_cell,
        ]);
    }
    let model: Option<Vec<[f64; 2]>> = ctls
        .iter()
        .map(|c| sim.estimator_flops_per_step(c))
        .collect();
    let mut comps = Vec::new();
    let mut ev = Vec::new();
    let rule_text = match &model {
        Some(m) => {
            let rule = DecisionRule::DETERMINISTIC;
            for (i, ctl) in ctls.iter().enumerate().skip(1) {
                // Candidate = without BKS: "better" (cheaper) means BKS costs more: C8 holds.
                comps.push(Comparison::new(
                    &[("estimator", ctl)],
                    &format!(
                        "estimator flops per control step (cost model, lower bound): raw vs {ctl}"
                    ),
                    &[m[0][0]],
                    &[m[i][0]],
                    rule,
                )?);
                let range = if m[i][0] == m[i][1] {
                    format!("{}", m[i][0])
                } else {
                    format!("{}–{}", m[i][0], m[i][1])
                };
                ev.push(format!(
                    "{ctl} {range} vs raw {} estimator flops per control step",
                    m[0][0]
                ));
            }
            format!(
                "deterministic cost model (estimator floating-point operations per control step, lower bounds; load-independent; wall-clock ratios with intervals only in timings.c8.*); holds if raw is cheaper than the BKS estimator: {}",
                rule.describe()
            )
        }
        None => {
            let rule = IntervalRule::V2;
            for (i, ctl) in ctls.iter().enumerate().skip(1) {
                comps.push(Comparison::with_interval(
                    &[("estimator", ctl)],
                    &format!("{time_name}: raw vs {ctl}"),
                    &times[0],
                    &times[i],
                    rule,
                )?);
                ev.push(format!("{ctl} vs raw: {time_name}"));
            }
            format!(
                "{time_name} (no cost model: a timing verdict, which machine load can change), {reps} interleaved sequential repetitions; holds if raw is cheaper than the BKS estimator: {}",
                rule.describe()
            )
        }
    };
    part.claims.push(ClaimResult::from_comparisons(
        "C8",
        claim_text("C8"),
        &rule_text,
        format!(
            "{}. Measured wall-clock cost per step and its ratio to raw (median over interleaved repetitions, 95 % interval) in summary.json timings.c8.* and the report's table.",
            ev.join("; ")
        ),
        comps,
    ));
    if model.is_some() {
        part.metrics
            .insert("c8_estimator_flops_per_step".into(), json!(flops_json));
    }
    part.sections.push(Section {
        title: "Computation cost (C8)".into(),
        paragraphs: vec![format!(
            "Case {case}, one thread, {reps} repetitions per controller, interleaved. The verdict uses the estimators' operation counts (deterministic, load-independent; cost model in `suite::puma::estimator_flops_per_joint`, tied to the estimator code by its tests); the times are the measured answer to \"how much\" on this machine and load, with the ratio's interval showing how much the load moved it."
        )],
        tables: vec![t],
        figures: Vec::new(),
    });
    Ok(())
}
fn slice(rec: &RunRecord, t0: f64, t1: f64) -> (usize, usize) {
    let lo = rec.t.partition_point(|&x| x < t0);
    let hi = rec.t.partition_point(|&x| x <= t1);
    (lo, hi.max(lo))
}

fn kept<'a>(done: &'a [Done], case: u8, ctl: &str, noise: bool) -> Option<&'a RunRecord> {
    done.iter()
        .find(|d| {
            d.spec.case == case
                && d.spec.controller == ctl
                && d.spec.loop_kind == PAPER
                && d.spec.noise == noise
                && d.rec.is_some()
        })
        .and_then(|d| d.rec.as_ref())
}

fn case_figure(
    sim: &dyn ClosedLoop,
    plan: &Plan,
    done: &[Done],
    case: u8,
    noise: bool,
    name: &str,
    title: &str,
) -> Result<Option<(NamedFigure, Csv)>> {
    let [t0, t1] = sim.window(case);
    let (a, b) = (t0 - 1.0, (t1 + 1.0).min(sim.horizon()));
    let joints = sim.disturbed_joints();
    let err_ctls: Vec<&str> = [RAW, BKS_SMOOTH, BKS_ADAPTIVE, TDO_SMC, NDOB]
        .into_iter()
        .filter(|c| plan.all_controllers().contains(c))
        .collect();
    let Some(raw) = kept(done, case, RAW, noise) else {
        return Ok(None);
    };
    let mut panels = Vec::new();
    let mut csv = Csv::new();
    let (lo, hi) = slice(raw, a, b);
    csv = csv.column("t_s", raw.t[lo..hi].to_vec());
    for j in 0..joints.min(raw.joints()) {
        let mut ep = LineChart::new(
            format!("joint {} tracking error", j + 1),
            "t [s]",
            "e [mrad]",
        )
        .band(t0, t1, "disturbance");
        let mut dp = LineChart::new(
            format!("joint {} disturbance and estimate", j + 1),
            "t [s]",
            "D, D_hat",
        )
        .band(t0, t1, "disturbance");
        // The raw run's D as a CSV column (kept for readers of the CSV); in the chart every
        // controller's D̂ is drawn against its **own** run's D (the runs' D differ: D depends on
        // the state the controller produced).
        if let Some(d) = raw.d_true.get(j) {
            csv = csv.column(format!("d_true_j{}", j + 1), d[lo..hi].to_vec());
        }
        for ctl in &err_ctls {
            if let Some(r) = kept(done, case, ctl, noise) {
                let (l, h) = slice(r, a, b);
                let e: Vec<f64> = r.error[j][l..h].iter().map(|v| v * 1e3).collect();
                csv = if h - l == hi - lo {
                    csv.column(format!("e_j{}_{ctl}", j + 1), r.error[j][l..h].to_vec())
                } else {
                    csv
                };
                ep = ep.with(Series::new(*ctl, r.t[l..h].to_vec(), e).colour(colour_of(ctl)));
                if let (Some(dh), Some(d)) = (r.d_hat.get(j), r.d_true.get(j)) {
                    if [RAW, BKS_SMOOTH, BKS_ADAPTIVE].contains(ctl) {
                        dp = dp
                            .with(
                                Series::new(
                                    format!("D ({ctl} run)"),
                                    r.t[l..h].to_vec(),
                                    d[l..h].to_vec(),
                                )
                                .colour(colour_of(ctl)),
                            )
                            .with(
                                Series::new(
                                    format!("D_hat {ctl}"),
                                    r.t[l..h].to_vec(),
                                    dh[l..h].to_vec(),
                                )
                                .colour(colour_of(ctl))
                                .dashed(),
                            );
                        if h - l == hi - lo {
                            csv = csv
                                .column(format!("d_true_j{}_{ctl}", j + 1), d[l..h].to_vec())
                                .column(format!("d_hat_j{}_{ctl}", j + 1), dh[l..h].to_vec());
                        }
                    }
                }
            }
        }
        panels.push(ep.size(620.0, 260.0));
        panels.push(dp.size(620.0, 260.0));
    }
    let fig = Figure::new(title, panels, 2);
    Ok(Some((
        NamedFigure {
            name: name.into(),
            caption: title.into(),
            svg: fig.render(name)?,
        },
        csv,
    )))
}

fn figures(sim: &dyn ClosedLoop, plan: &Plan, done: &[Done], part: &mut Part) -> Result<()> {
    let mut names = Vec::new();
    // Figures 2-3 analogue: reference run start-up.
    if let Some(raw) = kept(done, 0, RAW, false) {
        let end = (sim.startup_end() * 1.5).min(sim.horizon());
        let mut panels = Vec::new();
        for j in 0..raw.joints() {
            let mut p = LineChart::new(
                format!("joint {} tracking error, reference run", j + 1),
                "t [s]",
                "e [mrad]",
            );
            for ctl in [PD, RAW, BKS_SMOOTH, BKS_ADAPTIVE, TDO_SMC, NDOB] {
                if let Some(r) = kept(done, 0, ctl, false) {
                    let (l, h) = slice(r, 0.0, end);
                    p = p.with(
                        Series::new(
                            ctl,
                            r.t[l..h].to_vec(),
                            r.error[j][l..h].iter().map(|v| v * 1e3).collect(),
                        )
                        .colour(colour_of(ctl)),
                    );
                }
            }
            panels.push(p.size(620.0, 240.0));
        }
        let name = "fig02_reference_startup";
        let title = "Reference run (no external disturbance): start-up tracking errors";
        part.figures.push(NamedFigure {
            name: name.into(),
            caption: title.into(),
            svg: Figure::new(title, panels, 2).render(name)?,
        });
        names.push(name.to_string());
    }
    // Figure 4 analogue: the lumped disturbance of each case.
    let mut panels = Vec::new();
    for &case in &plan.cases {
        if let Some(raw) = kept(done, case, RAW, false) {
            let mut p = LineChart::new(
                format!("case {case}: true lumped disturbance D"),
                "t [s]",
                "D",
            );
            let [t0, t1] = sim.window(case);
            p = p.band(t0, t1, "window");
            for j in 0..sim.disturbed_joints().min(raw.joints()) {
                p = p.with(Series::new(
                    format!("joint {}", j + 1),
                    raw.t.clone(),
                    raw.d_true[j].clone(),
                ));
            }
            panels.push(p.size(620.0, 260.0));
        }
    }
    if !panels.is_empty() {
        let name = "fig04_disturbances";
        let title = "Disturbance cases 1-4 (lumped D seen by the estimators)";
        part.figures.push(NamedFigure {
            name: name.into(),
            caption: title.into(),
            svg: Figure::new(title, panels, 2).render(name)?,
        });
        names.push(name.to_string());
    }
    // Figures 5-8: one per case; figure 9: vibration noise (case 2).
    for (k, &case) in plan.cases.iter().enumerate() {
        let name = format!("fig{:02}_case{case}", 5 + k);
        let title =
            format!("Case {case}: tracking error and disturbance estimate, with and without BKS");
        if let Some((f, c)) = case_figure(sim, plan, done, case, false, &name, &title)? {
            part.figures.push(f);
            part.csvs.push((format!("signals_case{case}"), c));
            names.push(name);
        }
    }
    let noise_case = if plan.cases.contains(&2) {
        Some(2)
    } else {
        plan.cases.first().copied()
    };
    if let (true, Some(case)) = (plan.noise.contains(&true), noise_case) {
        let name = format!("fig09_case{case}_vibration_noise");
        let title =
            format!("Case {case} with vibration noise: tracking error and disturbance estimate");
        if let Some((f, c)) = case_figure(sim, plan, done, case, true, &name, &title)? {
            part.figures.push(f);
            part.csvs.push((format!("signals_case{case}_noise"), c));
            names.push(name);
        }
    }
    part.sections.push(Section {
        title: "Manipulator figures".into(),
        paragraphs: vec![format!(
            "Figures use seed {}; the CSV files hold the plotted signals at full rate.",
            plan.seeds.first().copied().unwrap_or(0)
        )],
        tables: Vec::new(),
        figures: names,
    });
    Ok(())
}

fn metrics_json(plan: &Plan, done: &[Done], robust: &[Done], part: &mut Part) {
    let summarise = |sel: Vec<&Done>| {
        let get =
            |f: &dyn Fn(&RunMetrics) -> Option<f64>| values(&sel, f).and_then(|v| median(&v).ok());
        json!({
            "seeds": sel.len(),
            "attributable_error_rad": get(&|m| m.attributable_error),
            "window_error_rad": get(&|m| Some(m.window_error)),
            "reference_window_error_rad": get(&|m| m.reference_window_error),
            "window_max_error_rad": get(&|m| Some(m.window_max_error)),
            "rms_error_rad": get(&|m| Some(m.rms_error)),
            "settling_time_s": get(&|m| m.settling_time_s),
            "overshoot_rad": get(&|m| Some(m.overshoot)),
            "convergence_time_s": get(&|m| m.convergence_time_s),
            "window_estimation_error": get(&|m| m.window_estimation_error),
            "effort": get(&|m| Some(m.effort)),
            "chattering_per_s": get(&|m| Some(m.chattering_per_s)),
        })
    };
    let mut cells = Vec::new();
    let all = plan.all_controllers();
    for case in std::iter::once(0).chain(plan.cases.iter().copied()) {
        for &lp in &plan.loops {
            for &noise in &plan.noise {
                for ctl in &all {
                    let sel = select(done, case, ctl, lp, noise);
                    if sel.is_empty() {
                        continue;
                    }
                    let mut v = summarise(sel);
                    if let Some(o) = v.as_object_mut() {
                        o.insert("case".into(), json!(case));
                        o.insert("loop".into(), json!(lp));
                        o.insert("noise".into(), json!(noise));
                        o.insert("controller".into(), json!(ctl));
                    }
                    cells.push(v);
                }
            }
        }
    }
    part.metrics
        .insert("manipulator_medians".into(), json!(cells));
    if let Some((case, noise, _, ctls)) = &plan.robustness {
        let r: serde_json::Map<String, serde_json::Value> = ctls
            .iter()
            .map(|c| {
                let sel = select(robust, *case, c, PAPER, *noise);
                let spread =
                    values(&sel, |m| Some(m.window_error)).and_then(|v| Spread::of(&v).ok());
                (c.to_string(), json!({"window_error_rad": spread}))
            })
            .collect();
        part.metrics.insert(
            "robustness".into(),
            json!({"case": case, "noise": noise, "loop": PAPER, "controllers": r}),
        );
    }
}

#[cfg(test)]
mod tests {
    use super::super::synthetic::{Mode, Synthetic};
    use super::*;

    fn verdicts(mode: Mode) -> (Verdict, Verdict, Verdict, Part) {
        let sim = Synthetic::new(mode);
        let part = run(&sim, &sim, &Synthetic::plan(5), Progress::Hidden).unwrap();
        let get = |id: &str| {
            part.claims
                .iter()
                .find(|c| c.id == id)
                .unwrap()
                .verdict
                .clone()
        };
        (get("C2"), get("C3"), get("C8"), part)
    }

    #[test]
    fn must_win_holds_everywhere() {
        let (c2, c3, c8, part) = verdicts(Mode::MustWin);
        assert_eq!(c2, Verdict::Holds);
        assert_eq!(c3, Verdict::Holds);
        assert_eq!(c8, Verdict::Holds);
        let c2 = part.claims.iter().find(|c| c.id == "C2").unwrap();
        // 2 loops x 4 readings x 4 cases x 2 noise vs raw, 2 x 2 x 4 x 2 vs the controls.
        assert_eq!(c2.comparisons.len(), 64 + 32);
        for c in &c2.comparisons {
            let iv = c.interval.as_ref().unwrap();
            assert_eq!(iv.n, 5);
            assert!(iv.ci_hi.unwrap() < 0.0, "{}", c.label());
        }
        assert!(c2
            .evidence
            .contains("also beats its non-BKS control boxcar"));
        assert!(part.figures.iter().any(|f| f.name == "fig05_case1"));
        assert!(part
            .figures
            .iter()
            .any(|f| f.name == "fig02_reference_startup"));
        assert!(part.csvs.iter().any(|(n, _)| n == "signals_case4"));
        for (n, c) in &part.csvs {
            c.render(n).unwrap();
        }
    }

    #[test]
    fn must_lose_does_not_hold() {
        let (c2, c3, c8, _) = verdicts(Mode::MustLose);
        assert_eq!(c2, Verdict::DoesNotHold);
        assert_eq!(c3, Verdict::DoesNotHold);
        assert_eq!(c8, Verdict::DoesNotHold);
    }

    #[test]
    fn a_win_only_from_lag_removal_is_named_as_such() {
        // bks-predict beats raw only in the direct loop, and lsq-predict does exactly as well;
        // the reference residual is large for bks-predict (absolute error would hide the win).
        let (c2, c3, _, part) = verdicts(Mode::LagOnly);
        assert_eq!(
            c2,
            Verdict::HoldsOnlyWhen(
                "reading = bks-predict and loop = direct (vs its non-BKS control: bks-predict (loop direct) does not beat its non-BKS control lsq-predict in any of the 8 cells where it beats raw (8 no clear difference, 0 worse): the gain is from lag removal, not from BKS)".into()
            )
        );
        // Convergence time favours bks-predict here (it swings through the band early) but
        // settling time and overshoot do not: C3 does not hold.
        assert_eq!(c3, Verdict::DoesNotHold);
        let c3m = part.metrics["c3_comparisons"].as_array().unwrap();
        assert!(c3m.iter().any(|c| c["metric"]
            .as_str()
            .unwrap()
            .starts_with("start-up convergence time")
            && c["outcome"] == "better"));
    }

    #[test]
    fn fewer_than_five_seeds_never_decide() {
        let sim = Synthetic::new(Mode::MustWin);
        let part = run(&sim, &sim, &Synthetic::plan(4), Progress::Hidden).unwrap();
        for id in ["C2", "C3"] {
            let c = part.claims.iter().find(|c| c.id == id).unwrap();
            assert_eq!(c.verdict, Verdict::DoesNotHold, "{id}");
        }
    }

    #[test]
    fn a_failing_run_is_an_error_naming_the_run() {
        struct Bad;
        impl ClosedLoop for Bad {
            fn horizon(&self) -> f64 {
                1.0
            }
            fn window(&self, _: u8) -> [f64; 2] {
                [0.5, 0.6]
            }
            fn startup_end(&self) -> f64 {
                0.3
            }
            fn run(&self, _: &RunSpec) -> std::result::Result<RunRecord, String> {
                Err("diverged at t = 0.4 s".into())
            }
        }
        let e = run(&Bad, &Bad, &Synthetic::plan(5), Progress::Hidden)
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("diverged") && e.contains("controller") && e.contains("loop"),
            "{e}"
        );
    }
}
