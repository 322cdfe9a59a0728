//! The manipulator experiments (SPEC §4–5): cases 1–4 × controllers × vibration noise off/on,
//! a robustness Monte Carlo, and the timing of C8. The simulator is behind the [`ClosedLoop`]
//! trait so that the analysis (metrics, claims C2, C3, C8, figures, tables, CSV) is independent
//! of — and tested without — the controller crate.

use super::record::{windows, RunMetrics, RunRecord};
use super::Part;
use crate::error::{Result, ValidationError};
use crate::montecarlo::{run_jobs, Progress};
use crate::report::csv::Csv;
use crate::report::svg::{Figure, LineChart, Series};
use crate::report::{NamedFigure, Section, Table};
use crate::stats::{median, Spread};
use crate::verdict::{claim_text, ClaimResult, Comparison, DecisionRule};
use serde_json::json;

/// The controllers, by their CLI names (DESIGN §3).
pub const PD: &str = "pd";
/// The raw observer estimate (without BKS).
pub const RAW: &str = "raw";
/// BKS smoothing of the raw estimate (SPEC §4 reading (a)).
pub const BKS_SMOOTH: &str = "bks-smooth";
/// BKS function-approximation adaptive law (reading (b)).
pub const BKS_ADAPTIVE: &str = "bks-adaptive";
/// Stand-in for [14]: time-varying-gain DO with terminal sliding mode.
pub const TDO_SMC: &str = "tdo-smc";
/// Nonlinear disturbance observer (Chen 2000).
pub const NDOB: &str = "ndob";

/// The colour of a controller in every figure.
pub fn colour_of(controller: &str) -> &'static str {
    match controller {
        PD => "#56B4E9",
        RAW => "#D55E00",
        BKS_SMOOTH => "#0072B2",
        BKS_ADAPTIVE => "#009E73",
        TDO_SMC => "#CC79A7",
        NDOB => "#E69F00",
        _ => "#000000",
    }
}

/// The estimators "with BKS".
pub const WITH_BKS: [&str; 2] = [BKS_SMOOTH, BKS_ADAPTIVE];

/// One closed-loop run to perform.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct RunSpec {
    /// Disturbance case, 0 (reference run) or 1–4.
    pub case: u8,
    /// Controller name.
    pub controller: &'static str,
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
    /// Controllers of the comparison matrix.
    pub controllers: Vec<&'static str>,
    /// Noise settings.
    pub noise: Vec<bool>,
    /// Seeds of the comparison matrix.
    pub seeds: Vec<u64>,
    /// Also run the reference (case 0) for the start-up figure.
    pub reference: bool,
    /// Robustness Monte Carlo: case, noise, seeds, controllers.
    pub robustness: Option<(u8, bool, Vec<u64>, Vec<&'static str>)>,
    /// Timing repetitions per controller for C8 (sequential), on this case.
    pub timing: Option<(u8, usize)>,
    /// Recovery tail after the pulse counted in the disturbance window, s.
    pub recovery_s: f64,
}

struct Job {
    spec: RunSpec,
    keep: bool,
}

struct Done {
    spec: RunSpec,
    m: RunMetrics,
    rec: Option<RunRecord>,
}

fn sim_err(spec: &RunSpec, e: String) -> ValidationError {
    ValidationError::Report {
        what: format!(
            "run case {} controller {} noise {} seed {}",
            spec.case,
            spec.controller,
            if spec.noise { "on" } else { "off" },
            spec.seed
        ),
        message: e,
    }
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
        let dist = if j.spec.case == 0 {
            [sim.horizon() * 0.5, sim.horizon() * 0.75]
        } else {
            sim.window(j.spec.case)
        };
        let w = windows(sim.startup_end(), dist, recovery, sim.horizon())?;
        let m = rec.metrics(&w, sim.disturbed_joints())?;
        Ok(Done {
            spec: j.spec,
            m,
            rec: j.keep.then_some(rec),
        })
    })
}

fn select<'a>(done: &'a [Done], case: u8, ctl: &str, noise: bool) -> Vec<&'a Done> {
    let mut v: Vec<&Done> = done
        .iter()
        .filter(|d| d.spec.case == case && d.spec.controller == ctl && d.spec.noise == noise)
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

fn mrad(x: f64) -> String {
    format!("{:.3}", x * 1e3)
}

fn med_cell(v: Option<Vec<f64>>, scale: f64, digits: usize) -> String {
    match v.and_then(|v| median(&v).ok()) {
        Some(m) => format!("{:.*}", digits, m * scale),
        None => "—".into(),
    }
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
    let mut jobs = Vec::new();
    for &case in &plan.cases {
        for &controller in &plan.controllers {
            for &noise in &plan.noise {
                for &seed in &plan.seeds {
                    let keep = Some(seed) == fig_seed && (!noise || Some(case) == noise_case);
                    jobs.push(Job {
                        spec: RunSpec {
                            case,
                            controller,
                            noise,
                            seed,
                        },
                        keep,
                    });
                }
            }
        }
    }
    if plan.reference {
        if let Some(seed) = fig_seed {
            for &controller in &plan.controllers {
                jobs.push(Job {
                    spec: RunSpec {
                        case: 0,
                        controller,
                        noise: false,
                        seed,
                    },
                    keep: true,
                });
            }
        }
    }
    let done = execute(sim, &jobs, plan.recovery_s, "manipulator runs", progress)?;
    let robust = match &plan.robustness {
        Some((case, noise, seeds, ctls)) => {
            let jobs: Vec<Job> = ctls
                .iter()
                .flat_map(|&controller| {
                    seeds.iter().map(move |&seed| Job {
                        spec: RunSpec {
                            case: *case,
                            controller,
                            noise: *noise,
                            seed,
                        },
                        keep: false,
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

    c2(plan, &done, &mut part)?;
    c3(plan, &done, &robust, sim, short, &mut part)?;
    robustness_section(plan, &robust, short, &mut part)?;
    c8(short, plan, &mut part)?;
    figures(sim, plan, &done, &mut part)?;
    metrics_json(plan, &done, &robust, &mut part);
    part.components.insert(
        "controller (manipulator closed loop)".into(),
        "available".into(),
    );
    Ok(part)
}

fn c2(plan: &Plan, done: &[Done], part: &mut Part) -> Result<()> {
    let rule = DecisionRule::CLOSED_LOOP;
    let mut comps = Vec::new();
    let mut ev = Vec::new();
    let mut table = Table::new(
        "Median disturbance-window RMS tracking error over seeds, joints 1-3 folded by RMS [mrad]",
        &[&["case", "noise"][..], &plan.controllers[..]].concat(),
    );
    let mut est_table = Table::new(
        "Median disturbance-window RMS estimation error |D_hat - D|, joints 1-3 folded by RMS",
        &[
            "case",
            "noise",
            "raw",
            "bks-smooth",
            "bks-adaptive",
            "tdo-smc",
            "ndob",
        ],
    );
    for &case in &plan.cases {
        for &noise in &plan.noise {
            let mut row = vec![case.to_string(), onoff(noise).to_string()];
            for ctl in &plan.controllers {
                row.push(med_cell(
                    values(&select(done, case, ctl, noise), |m| Some(m.window_error)),
                    1e3,
                    3,
                ));
            }
            table.row(row);
            let mut erow = vec![case.to_string(), onoff(noise).to_string()];
            for ctl in [RAW, BKS_SMOOTH, BKS_ADAPTIVE, TDO_SMC, NDOB] {
                erow.push(med_cell(
                    values(&select(done, case, ctl, noise), |m| {
                        m.window_estimation_error
                    }),
                    1.0,
                    3,
                ));
            }
            est_table.row(erow);
            let Some(base) = values(&select(done, case, RAW, noise), |m| Some(m.window_error))
            else {
                continue;
            };
            for est in WITH_BKS {
                let Some(cand) = values(&select(done, case, est, noise), |m| Some(m.window_error))
                else {
                    continue;
                };
                let c = Comparison::new(
                    &[
                        ("estimator", est),
                        ("case", &case.to_string()),
                        ("noise", onoff(noise)),
                    ],
                    "window RMS tracking error (joints 1-3), with BKS vs raw",
                    &cand,
                    &base,
                    rule,
                )?;
                ev.push(format!(
                    "case {case} noise {}: {est} {} vs raw {} mrad ({:+.1} %)",
                    onoff(noise),
                    mrad(c.result.candidate_median),
                    mrad(c.result.baseline_median),
                    -100.0 * c.result.median_improvement
                ));
                comps.push(c);
            }
        }
    }
    let evidence = if ev.is_empty() {
        "no run with and without BKS".to_string()
    } else {
        format!("Median window error: {}.", ev.join("; "))
    };
    part.claims.push(ClaimResult::from_comparisons(
        "C2",
        claim_text("C2"),
        &format!(
            "per (estimator, case, noise), paired over {} seeds: window RMS error of bks-* vs raw; {}",
            plan.seeds.len(),
            rule.describe()
        ),
        evidence,
        comps,
    ));
    part.sections.push(Section {
        title: "Manipulator: disturbance rejection (C2)".into(),
        paragraphs: vec![format!(
            "PUMA 560, cases 1-4 of SPEC §4, {} seed(s) per cell. The disturbance window is the pulse support [t0, t1] plus a {:.1} s recovery tail. \
             `raw` is the same controller with the raw alpha-beta-gamma estimate (without BKS), `pd` has D_hat = 0; tdo-smc and ndob are stand-in baselines.",
            plan.seeds.len(),
            plan.recovery_s
        )],
        tables: vec![table, est_table],
        figures: Vec::new(),
    });
    Ok(())
}

fn c3(
    plan: &Plan,
    done: &[Done],
    robust: &[Done],
    sim: &dyn ClosedLoop,
    short: &dyn ClosedLoop,
    part: &mut Part,
) -> Result<()> {
    let rule = DecisionRule::CLOSED_LOOP;
    let use_robust = plan.robustness.is_some() && !robust.is_empty();
    let cap = if use_robust {
        short.startup_end()
    } else {
        sim.startup_end()
    };
    let settle = |m: &RunMetrics| Some(m.settling_time_s.unwrap_or(cap));
    // Prefer the robustness Monte Carlo (more seeds); start-up precedes every disturbance, so
    // one case suffices (using several identical start-ups would fake the seed count).
    let (source, sets): (String, Vec<(u8, bool)>) = match &plan.robustness {
        Some((case, noise, seeds, _)) if !robust.is_empty() => (
            format!("robustness Monte Carlo, {} seeds", seeds.len()),
            vec![(*case, *noise)],
        ),
        _ => (
            format!("comparison runs, {} seed(s)", plan.seeds.len()),
            plan.noise
                .iter()
                .filter_map(|&n| plan.cases.first().map(|&c| (c, n)))
                .collect(),
        ),
    };
    let pool: &[Done] = if source.starts_with("robustness") {
        robust
    } else {
        done
    };
    type Getter<'a> = Box<dyn Fn(&RunMetrics) -> Option<f64> + 'a>;
    let conv = move |m: &RunMetrics| Some(m.convergence_time_s.unwrap_or(cap));
    let mut metrics: Vec<(&str, &str, Getter)> = vec![
        ("convergence time", "s", Box::new(conv)),
        (
            "start-up RMS error",
            "mrad",
            Box::new(|m: &RunMetrics| Some(m.startup_error * 1e3)),
        ),
    ];
    // The settling time (last exit from the band) enters the verdict only if some run settled:
    // if none did, every value is the cap and the comparison says nothing.
    let any_settled = pool.iter().any(|d| d.m.settling_time_s.is_some());
    if any_settled {
        metrics.push(("settling time", "s", Box::new(settle)));
    }
    let mut comps = Vec::new();
    let mut ev = Vec::new();
    for (case, noise) in &sets {
        let (case, noise) = (*case, *noise);
        for (mname, unit, get) in &metrics {
            let Some(base) = values(&select(pool, case, RAW, noise), get) else {
                continue;
            };
            for est in WITH_BKS {
                let Some(cand) = values(&select(pool, case, est, noise), get) else {
                    continue;
                };
                let c = Comparison::new(
                    &[
                        ("metric", mname),
                        ("estimator", est),
                        ("noise", onoff(noise)),
                    ],
                    &format!("{mname} after start-up (max or RMS over joints 1-3)"),
                    &cand,
                    &base,
                    rule,
                )?;
                ev.push(format!(
                    "{mname}, noise {}: {est} {:.3} vs raw {:.3} {unit}",
                    onoff(noise),
                    c.result.candidate_median,
                    c.result.baseline_median
                ));
                comps.push(c);
            }
        }
    }
    if !any_settled {
        ev.push(format!(
            "no run settled into the band max(2 % |e(0)|, 1e-4 rad) before {cap} s, so the settling time is reported but not compared"
        ));
    }
    let mut table = Table::new(
        format!(
            "Start-up, median over seeds of {source}: convergence time to 10 % of |e(0)| [s], start-up RMS error [mrad], settling time [s] (2 % band, floor 1e-4 rad; = {cap} s if not settled)"
        ),
        &[&["metric", "case", "noise"][..], &plan.controllers[..]].concat(),
    );
    let all_metrics: Vec<(&str, Getter)> = vec![
        ("convergence time", Box::new(conv)),
        (
            "start-up RMS error",
            Box::new(|m: &RunMetrics| Some(m.startup_error * 1e3)),
        ),
        ("settling time", Box::new(settle)),
    ];
    for (mname, get) in &all_metrics {
        for &(case, noise) in &sets {
            let mut row = vec![
                mname.to_string(),
                case.to_string(),
                onoff(noise).to_string(),
            ];
            for ctl in &plan.controllers {
                row.push(med_cell(
                    values(&select(pool, case, ctl, noise), get),
                    1.0,
                    3,
                ));
            }
            table.row(row);
        }
    }
    // Every controller, from the comparison runs (their own horizon and start-up interval).
    let cap2 = sim.startup_end();
    let mut table2 = Table::new(
        format!(
            "Start-up of every controller, comparison runs (case {}, {} seed(s), start-up interval [0, {cap2} s)): same metrics; settling time = {cap2} s if not settled",
            plan.cases.first().copied().unwrap_or(0),
            plan.seeds.len()
        ),
        &[&["metric", "noise"][..], &plan.controllers[..]].concat(),
    );
    let metrics2: Vec<(&str, Getter)> = vec![
        (
            "convergence time",
            Box::new(move |m: &RunMetrics| Some(m.convergence_time_s.unwrap_or(cap2))),
        ),
        (
            "start-up RMS error",
            Box::new(|m: &RunMetrics| Some(m.startup_error * 1e3)),
        ),
        (
            "settling time",
            Box::new(move |m: &RunMetrics| Some(m.settling_time_s.unwrap_or(cap2))),
        ),
    ];
    if let Some(&case) = plan.cases.first() {
        for (mname, get) in &metrics2 {
            for &noise in &plan.noise {
                let mut row = vec![mname.to_string(), onoff(noise).to_string()];
                for ctl in &plan.controllers {
                    row.push(med_cell(
                        values(&select(done, case, ctl, noise), get),
                        1.0,
                        3,
                    ));
                }
                table2.row(row);
            }
        }
    }
    part.claims.push(ClaimResult::from_comparisons(
        "C3",
        claim_text("C3"),
        &format!(
            "per (metric, estimator, noise), paired over seeds ({source}): convergence time (first entry into 10 % of |e(0)|, max over joints 1-3), start-up RMS error on [0, {cap} s), and the settling time (last exit from max(2 % |e(0)|, 1e-4 rad)) when any run settled; bks-* vs raw; {}",
            rule.describe()
        ),
        if ev.is_empty() { "no start-up runs".into() } else { format!("Start-up, medians: {}.", ev.join("; ")) },
        comps,
    ));
    part.sections.push(Section {
        title: "Manipulator: start-up (C3)".into(),
        paragraphs: vec![format!(
            "q(0) = q_d(0) + 0.05 rad on joints 1-3. Definitions (module `metrics`): convergence time = first time |e| <= 10 % of |e(0)|; settling time = the time after which |e| stays inside max(2 % of |e(0)|, 1e-4 rad) until {cap} s; start-up RMS error over [0, {cap} s)."
        )],
        tables: vec![table, table2],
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
        let sel = select(robust, *case, ctl, *noise);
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

/// C8 "the method costs more computation (measure how much)".
///
/// The verdict is decided on the deterministic cost model of
/// [`ClosedLoop::estimator_flops_per_step`] (floating-point operations of the estimator per
/// control step; the rest of the controller is the same code for raw and both BKS readings), with
/// the rule [`DecisionRule::DETERMINISTIC`] on the lower bounds: it cannot change between two runs
/// of the same code. The wall-clock cost per step (median of `reps` interleaved repetitions) is
/// still measured — "how much" in seconds — but only reported: in the section's table and in
/// `summary.json`'s `timings` (`c8.<controller>.whole_step_s`, `c8.<controller>.controller_s`),
/// never in the claim's evidence or comparisons. Without a cost model (a simulator that does not
/// provide one) the verdict falls back to the timings, and the rule says so.
fn c8(sim: &dyn ClosedLoop, plan: &Plan, part: &mut Part) -> Result<()> {
    let Some((case, reps)) = plan.timing else {
        return Ok(());
    };
    // Sequential and interleaved (raw, bks-smooth, bks-adaptive, raw, …) so that machine load
    // affects all alike.
    let ctls = [RAW, BKS_SMOOTH, BKS_ADAPTIVE];
    let mut cost: Vec<Vec<f64>> = vec![Vec::new(); ctls.len()];
    let mut ctl_cost: Vec<Vec<f64>> = vec![Vec::new(); ctls.len()];
    // One untimed warm-up run of each (caches, lazy initialisation).
    for &controller in &ctls {
        let spec = RunSpec {
            case,
            controller,
            noise: false,
            seed: 999,
        };
        sim.run(&spec).map_err(|e| sim_err(&spec, e))?;
    }
    for r in 0..reps.max(1) {
        for (i, &controller) in ctls.iter().enumerate() {
            let spec = RunSpec {
                case,
                controller,
                noise: false,
                seed: 1000 + r as u64,
            };
            let rec = sim.run(&spec).map_err(|e| sim_err(&spec, e))?;
            let steps = rec.steps.max(1) as f64;
            cost[i].push(rec.wall_time_s / steps);
            if let Some(c) = rec.control_time_s {
                ctl_cost[i].push(c / steps);
            }
        }
    }
    let model: Option<Vec<[f64; 2]>> = ctls
        .iter()
        .map(|c| sim.estimator_flops_per_step(c))
        .collect();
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
            "Cost per control step: estimator operations (cost model) and wall-clock time, median of {} sequential repetitions [µs]",
            reps
        ),
        &[
            "controller",
            "estimator flops / step",
            "whole step [µs]",
            "controller + estimator [µs]",
            "time ratio to raw",
        ],
    );
    for (i, ctl) in ctls.iter().enumerate() {
        part.timings
            .insert(format!("c8.{ctl}.whole_step_s"), med(&cost[i]));
        if !ctl_cost[i].is_empty() {
            part.timings
                .insert(format!("c8.{ctl}.controller_s"), med(&ctl_cost[i]));
        }
        let flops = match &model {
            Some(m) if m[i][0] == m[i][1] => format!("{}", m[i][0]),
            Some(m) => format!("{}–{}", m[i][0], m[i][1]),
            None => "—".into(),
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
            format!("{:.2}", med(&times[i]) / med(&times[0])),
        ]);
    }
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
                    "deterministic cost model (estimator floating-point operations per control step, lower bounds; wall-clock times only in timings.c8.*); holds if raw is cheaper than the BKS estimator: {}",
                    rule.describe()
            )
        }
        None => {
            let rule = DecisionRule::CLOSED_LOOP;
            for (i, ctl) in ctls.iter().enumerate().skip(1) {
                comps.push(Comparison::new(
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
            "{}. Measured wall-clock cost per step in summary.json timings.c8.* and the report's table.",
            ev.join("; ")
        ),
        comps,
    ));
    if let Some(m) = &model {
        part.metrics.insert(
            "c8_estimator_flops_per_step".into(),
            json!(ctls
                .iter()
                .zip(m)
                .map(|(c, r)| (c.to_string(), json!({"lower": r[0], "upper": r[1]})))
                .collect::<serde_json::Map<_, _>>()),
        );
    }
    part.sections.push(Section {
        title: "Computation cost (C8)".into(),
        paragraphs: vec![format!(
            "Case {case}, one thread, {reps} repetitions per controller, interleaved. The verdict uses the estimators' operation counts (deterministic); the times are the measured answer to \"how much\" on this machine and load."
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
        .filter(|c| plan.controllers.contains(c))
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
            "window_error_rad": get(&|m| Some(m.window_error)),
            "window_max_error_rad": get(&|m| Some(m.window_max_error)),
            "rms_error_rad": get(&|m| Some(m.rms_error)),
            "settling_time_s": get(&|m| m.settling_time_s),
            "window_estimation_error": get(&|m| m.window_estimation_error),
            "effort": get(&|m| Some(m.effort)),
            "chattering_per_s": get(&|m| Some(m.chattering_per_s)),
        })
    };
    let mut cells = Vec::new();
    for &case in &plan.cases {
        for &noise in &plan.noise {
            for ctl in &plan.controllers {
                let mut v = summarise(select(done, case, ctl, noise));
                if let Some(o) = v.as_object_mut() {
                    o.insert("case".into(), json!(case));
                    o.insert("noise".into(), json!(noise));
                    o.insert("controller".into(), json!(ctl));
                }
                cells.push(v);
            }
        }
    }
    part.metrics
        .insert("manipulator_medians".into(), json!(cells));
    if let Some((case, noise, _, ctls)) = &plan.robustness {
        let r: serde_json::Map<String, serde_json::Value> = ctls
            .iter()
            .map(|c| {
                let sel = select(robust, *case, c, *noise);
                let spread =
                    values(&sel, |m| Some(m.window_error)).and_then(|v| Spread::of(&v).ok());
                (c.to_string(), json!({"window_error_rad": spread}))
            })
            .collect();
        part.metrics.insert(
            "robustness".into(),
            json!({"case": case, "noise": noise, "controllers": r}),
        );
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::verdict::Verdict;

    /// A synthetic "simulator": error = start-up transient + a window bump whose size depends
    /// on the controller and case; D̂ = D + bias. BKS-smooth beats raw in cases 1 and 3 only.
    struct Fake;

    impl ClosedLoop for Fake {
        fn horizon(&self) -> f64 {
            4.0
        }
        fn window(&self, _case: u8) -> [f64; 2] {
            [2.0, 3.0]
        }
        fn startup_end(&self) -> f64 {
            1.5
        }
        fn run(&self, s: &RunSpec) -> std::result::Result<RunRecord, String> {
            let n = 400;
            let t: Vec<f64> = (0..n).map(|k| k as f64 * 0.01).collect();
            let jitter = 1.0 + 0.02 * ((s.seed as f64) * 1.7).sin();
            let bump = jitter
                * match (s.controller, s.case) {
                    (BKS_SMOOTH, 1) | (BKS_SMOOTH, 3) => 0.5,
                    (BKS_SMOOTH, _) => 1.5,
                    (BKS_ADAPTIVE, _) => 3.0,
                    (PD, _) => 5.0,
                    _ => 1.0,
                };
            let tau_c = if s.controller == BKS_SMOOTH { 0.1 } else { 0.2 };
            let e: Vec<f64> = t
                .iter()
                .map(|&x| {
                    0.05 * (-x / tau_c).exp()
                        + if (2.0..3.0).contains(&x) {
                            1e-3 * bump
                        } else {
                            0.0
                        }
                })
                .collect();
            let d: Vec<f64> = t
                .iter()
                .map(|&x| if (2.0..3.0).contains(&x) { 10.0 } else { 0.0 })
                .collect();
            let dh: Vec<f64> = d.iter().map(|v| v + 0.1 * bump).collect();
            Ok(RunRecord {
                t,
                error: vec![e; 3],
                torque: vec![vec![1.0; n]; 3],
                d_true: vec![d; 3],
                d_hat: if s.controller == PD {
                    vec![]
                } else {
                    vec![dh; 3]
                },
                wall_time_s: 1e-3 * if s.controller == RAW { 1.0 } else { 1.5 },
                control_time_s: None,
                steps: n,
            })
        }
        fn estimator_flops_per_step(&self, controller: &str) -> Option<[f64; 2]> {
            match controller {
                RAW => Some([0.0, 0.0]),
                BKS_SMOOTH => Some([42.0, 252.0]),
                BKS_ADAPTIVE => Some([147.0, 147.0]),
                _ => None,
            }
        }
    }

    fn plan() -> Plan {
        Plan {
            cases: vec![1, 2, 3, 4],
            controllers: vec![PD, RAW, BKS_SMOOTH, BKS_ADAPTIVE],
            noise: vec![false],
            seeds: vec![1, 2, 3, 4, 5],
            reference: true,
            robustness: Some((
                2,
                false,
                (10..30).collect(),
                vec![RAW, BKS_SMOOTH, BKS_ADAPTIVE],
            )),
            timing: Some((2, 3)),
            recovery_s: 0.5,
        }
    }

    #[test]
    fn end_to_end_verdicts_follow_the_synthetic_numbers() {
        let part = run(&Fake, &Fake, &plan(), Progress::Hidden).unwrap();
        let get = |id: &str| {
            part.claims
                .iter()
                .find(|c| c.id == id)
                .unwrap()
                .verdict
                .clone()
        };
        // BKS-smooth wins only in cases 1 and 3; bks-adaptive never.
        assert_eq!(
            get("C2"),
            Verdict::HoldsOnlyWhen(
                "estimator = bks-smooth and case = 1, or estimator = bks-smooth and case = 3"
                    .into()
            )
        );
        // Start-up: bks-smooth settles faster, bks-adaptive the same as raw.
        assert_eq!(
            get("C3"),
            Verdict::HoldsOnlyWhen("estimator = bks-smooth".into())
        );
        // BKS is 1.5x as costly: C8 holds.
        assert_eq!(get("C8"), Verdict::Holds);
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
        let e = run(&Bad, &Bad, &plan(), Progress::Hidden)
            .unwrap_err()
            .to_string();
        assert!(e.contains("diverged") && e.contains("controller"), "{e}");
    }
}
