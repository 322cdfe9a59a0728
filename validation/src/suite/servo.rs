//! Claims C4 and C5 on the two-mass servo joint of `bks_controller::servo` (SPEC §5, the
//! paper's figures 10–13).
//!
//! One run of `servo::run` feeds the same encoder samples and torques to the proposed observer
//! chain (44)–(48) and to the baselines, which run as passive estimators: the labelled stand-in
//! for [14] (`tvg_dob`, time-varying-gain DOB) and Gao's bandwidth-tuned ESO. The quantities are
//! the load-side position, velocity and the load (disturbance) torque; the intervals are the
//! start-up interval, the disturbance window and the whole run (RMS of estimate − truth, as
//! computed by the controller crate).
//!
//! Rule: per (baseline, quantity, interval), the proposed chain's RMS error must be lower than
//! the baseline's ([`DecisionRule::CLOSED_LOOP`] over the seeds; C4 has no randomness and
//! so one run, C5 one run per noise seed). C4 compares the noise-free run
//! (`servo_c4.toml`), C5 the noisy one (`servo_c5.toml`).

use super::Part;
use crate::error::{Result, ValidationError};
use crate::montecarlo::{run_seeds, Progress};
use crate::report::svg::{Figure, LineChart, Series};
use crate::report::{NamedFigure, Section, Table};
use crate::scenario::{self, Check, Issue};
use crate::verdict::{claim_text, ClaimResult, Comparison, DecisionRule};
use bks_controller::servo::{
    self, ErrorSummary, EstimateTrace, ObserverErrors, RmsErrors, ServoExperiment, ServoRun,
};
use serde_json::json;
use std::path::Path;

/// The shipped servo scenario files.
pub const SERVO_FILES: [(&str, &str); 2] = [
    (
        "servo_c4.toml",
        include_str!("../../scenarios/servo_c4.toml"),
    ),
    (
        "servo_c5.toml",
        include_str!("../../scenarios/servo_c5.toml"),
    ),
];

impl Check for ServoExperiment {
    fn check(&self) -> Vec<Issue> {
        let mut v = Vec::new();
        for (key, x) in [
            ("duration", self.duration),
            ("dt", self.dt),
            ("startup_interval", self.startup_interval),
        ] {
            if !(x.is_finite() && x > 0.0) {
                v.push(Issue::new(
                    key,
                    format!("is {x}; allowed: a finite number > 0"),
                ));
            }
        }
        if v.is_empty() {
            if let Err(e) = self.validate() {
                v.push(Issue::new(field_of(&e.to_string()), e.to_string()));
            }
        }
        v
    }
}

fn field_of(msg: &str) -> String {
    // "servo parameter NAME = …" → NAME.
    msg.strip_prefix("servo parameter ")
        .and_then(|r| r.split_whitespace().next())
        .unwrap_or("(scenario)")
        .to_string()
}

fn se(what: &str, e: impl std::fmt::Display) -> ValidationError {
    ValidationError::component(&format!("controller servo {what}"), e)
}

type Quantity = (&'static str, fn(&RmsErrors) -> f64);
type Interval = (&'static str, fn(&ObserverErrors) -> RmsErrors);
type Baseline = (&'static str, fn(&ErrorSummary) -> ObserverErrors);

const QUANTITIES: [Quantity; 3] = [
    ("position", |r| r.load_position),
    ("velocity", |r| r.load_velocity),
    ("disturbance", |r| r.load_torque),
];

const INTERVALS: [Interval; 3] = [
    ("start-up", |o| o.startup),
    ("window", |o| o.disturbance_window),
    ("whole run", |o| o.whole),
];

const BASELINES: [Baseline; 2] = [("tvg-dob [14] stand-in", |s| s.tvg_dob), ("eso", |s| s.eso)];

fn claim(id: &str, summaries: &[ErrorSummary], seeds: usize, part: &mut Part) -> Result<()> {
    let rule = DecisionRule::CLOSED_LOOP;
    let mut comps = Vec::new();
    let mut ev = Vec::new();
    let mut t = Table::new(
        format!("{id}: median RMS estimation error over {seeds} run(s) (load position rad, velocity rad/s, load torque N m)"),
        &["interval", "quantity", "proposed", "tvg-dob [14]", "eso", "eso + static compliance"],
    );
    for (iname, ifn) in INTERVALS {
        for (qname, qfn) in QUANTITIES {
            let vals = |f: &dyn Fn(&ErrorSummary) -> ObserverErrors| -> Vec<f64> {
                summaries.iter().map(|s| qfn(&ifn(&f(s)))).collect()
            };
            let prop = vals(&|s| s.proposed);
            let med = |v: &[f64]| {
                crate::stats::median(v)
                    .map(|m| format!("{m:.3e}"))
                    .unwrap_or_else(|_| "—".into())
            };
            t.row(vec![
                iname.into(),
                qname.into(),
                med(&prop),
                med(&vals(&|s| s.tvg_dob)),
                med(&vals(&|s| s.eso)),
                med(&vals(&|s| s.eso_static_compliance)),
            ]);
            for (bname, bfn) in BASELINES {
                let base = vals(&bfn);
                let c = Comparison::new(
                    &[
                        ("baseline", bname),
                        ("quantity", qname),
                        ("interval", iname),
                    ],
                    "RMS estimation error, proposed chain vs baseline",
                    &prop,
                    &base,
                    rule,
                )?;
                ev.push(format!(
                    "{qname} {iname} vs {bname}: {:.3e} vs {:.3e}",
                    c.result.candidate_median, c.result.baseline_median
                ));
                comps.push(c);
            }
        }
    }
    part.claims.push(ClaimResult::from_comparisons(
        id,
        claim_text(id),
        &format!("per (baseline, quantity, interval): RMS estimation error of the proposed chain vs the baseline over {seeds} run(s); {}", rule.describe()),
        format!("Median RMS error, proposed vs baseline: {}.", ev.join("; ")),
        comps,
    ));
    part.sections.push(Section {
        title: format!("Servo joint ({id})"),
        paragraphs: vec![
            "Two-mass joint of bks_controller::servo; the observers run passively on the same encoder samples. 'eso + static compliance' is the ESO with the shaft deflection the chain models (separates estimator quality from the shaft model).".into(),
        ],
        tables: vec![t],
        figures: Vec::new(),
    });
    Ok(())
}

fn figure(
    run: &ServoRun,
    est: &EstimateTrace,
    label: &str,
    name: &str,
    title: &str,
) -> Result<NamedFigure> {
    let t = &run.time;
    let [t0, t1] = run.summary.disturbance_window;
    let su = run.summary.startup_interval[1];
    let err = |a: &[f64], b: &[f64]| a.iter().zip(b).map(|(x, y)| x - y).collect::<Vec<f64>>();
    let p1 = LineChart::new("load position estimation error", "t [s]", "rad")
        .with(Series::new(
            label,
            t.clone(),
            err(&est.load_position, &run.truth.load_position),
        ))
        .band(0.0, su, "start-up")
        .band(t0, t1, "disturbance");
    let p2 = LineChart::new("load velocity estimation error", "t [s]", "rad/s")
        .with(Series::new(
            label,
            t.clone(),
            err(&est.load_velocity, &run.truth.load_velocity),
        ))
        .band(0.0, su, "start-up")
        .band(t0, t1, "disturbance");
    let p3 = LineChart::new("load torque (disturbance) and estimate", "t [s]", "N m")
        .with(Series::new(
            "true T_L",
            t.clone(),
            run.truth.load_torque.clone(),
        ))
        .with(
            Series::new(
                format!("{label} estimate"),
                t.clone(),
                est.load_torque.clone(),
            )
            .dashed(),
        )
        .band(0.0, su, "start-up")
        .band(t0, t1, "disturbance");
    let p4 = LineChart::new("load torque estimation error", "t [s]", "N m")
        .with(Series::new(
            label,
            t.clone(),
            err(&est.load_torque, &run.truth.load_torque),
        ))
        .band(0.0, su, "start-up")
        .band(t0, t1, "disturbance");
    let panels = vec![
        p1.size(620.0, 260.0),
        p2.size(620.0, 260.0),
        p3.size(620.0, 260.0),
        p4.size(620.0, 260.0),
    ];
    Ok(NamedFigure {
        name: name.into(),
        caption: title.into(),
        svg: Figure::new(title, panels, 2).render(name)?,
    })
}

/// Runs C4 and C5. `seeds` noise seeds for C5; `quick` shortens the runs to 4 s with the pulse
/// on [2, 3] s.
pub fn run(quick: bool, seeds: usize, progress: Progress) -> Result<Part> {
    let mut parsed: Vec<ServoExperiment> = SERVO_FILES
        .iter()
        .map(|(n, text)| {
            scenario::parse::<ServoExperiment>(text, &Path::new("validation/scenarios").join(n))
        })
        .collect::<std::result::Result<_, _>>()?;
    if quick {
        for e in &mut parsed {
            e.duration = 4.0;
            e.disturbance_window = [2.0, 3.0];
        }
    }
    let (c4, c5) = (parsed[0].clone(), parsed[1].clone());
    let mut part = Part::default();
    let run4 = servo::run(&c4).map_err(|e| se("C4 run", e))?;
    claim("C4", &[run4.summary], 1, &mut part)?;
    let seed_list = crate::montecarlo::seeds(1, seeds.max(1));
    let summaries: Vec<ErrorSummary> =
        run_seeds(&seed_list, "servo C5 Monte Carlo", progress, |s| {
            let mut e = c5.clone();
            e.torque_noise_seed = 2 * s + 1;
            e.encoder_noise_seed = 2 * s + 2;
            servo::run(&e)
                .map(|r| r.summary)
                .map_err(|e| se("C5 run", e))
        })?;
    claim("C5", &summaries, seed_list.len(), &mut part)?;
    let run5 = {
        let mut e = c5.clone();
        e.torque_noise_seed = 3;
        e.encoder_noise_seed = 4;
        servo::run(&e).map_err(|e| se("C5 figure run", e))?
    };
    let figs = [
        (
            &run4,
            &run4.tvg_dob,
            "[14] stand-in",
            "fig10_servo_baseline",
            "Servo joint, no noise: estimates of the [14] stand-in (tvg-dob)",
        ),
        (
            &run4,
            &run4.proposed,
            "proposed",
            "fig11_servo_proposed",
            "Servo joint, no noise: estimates of the proposed observer chain",
        ),
        (
            &run5,
            &run5.tvg_dob,
            "[14] stand-in",
            "fig12_servo_baseline_noise",
            "Servo joint with vibration noise: estimates of the [14] stand-in (tvg-dob)",
        ),
        (
            &run5,
            &run5.proposed,
            "proposed",
            "fig13_servo_proposed_noise",
            "Servo joint with vibration noise: estimates of the proposed observer chain",
        ),
    ];
    let mut names = Vec::new();
    for (r, est, label, name, title) in figs {
        part.figures.push(figure(r, est, label, name, title)?);
        names.push(name.to_string());
    }
    if let Some(sec) = part.sections.iter_mut().find(|s| s.title.contains("C5")) {
        sec.figures = names[2..].to_vec();
    }
    if let Some(sec) = part.sections.iter_mut().find(|s| s.title.contains("C4")) {
        sec.figures = names[..2].to_vec();
    }
    part.metrics.insert(
        "servo".into(),
        json!({"c4": run4.summary, "c5_seeds": seed_list.len(), "c5_first": summaries.first()}),
    );
    part.components.insert(
        "controller (two-mass servo joint)".into(),
        "available".into(),
    );
    Ok(part)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn servo_files_parse_and_bad_keys_are_located() {
        for (n, text) in SERVO_FILES {
            scenario::parse::<ServoExperiment>(text, Path::new(n)).unwrap();
        }
        let bad = SERVO_FILES[0].1.replace("s = 0.55", "s = 1.5");
        let e = scenario::parse::<ServoExperiment>(&bad, Path::new("servo_c4.toml"))
            .unwrap_err()
            .to_string();
        assert!(e.contains("servo_c4.toml:") && e.contains("key `s`"), "{e}");
    }

    #[test]
    fn c4_c5_are_measured_quickly() {
        let p = run(true, 2, Progress::Hidden).unwrap();
        let ids: Vec<&str> = p.claims.iter().map(|c| c.id.as_str()).collect();
        assert_eq!(ids, ["C4", "C5"]);
        assert!(p.claims.iter().all(|c| c.comparisons.len() == 18));
        assert_eq!(p.figures.len(), 4);
    }
}
