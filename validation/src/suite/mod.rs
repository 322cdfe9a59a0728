//! The validation suite: one experiment per claim (or group of claims), each returning its
//! [`ClaimResult`]s plus the report sections, figures and CSV files behind them. A claim whose
//! component is not available in this build is reported as "not measured (component missing)",
//! never with a made-up verdict.
//!
//! Wall-clock time is read here only to report timings (and C8's cost per step); it never
//! influences a simulated number.

use crate::error::Result;
use crate::montecarlo::Progress;
use crate::report::{csv::Csv, NamedFigure, Report, Section, Summary};
use crate::verdict::{ClaimResult, CLAIMS};
use std::collections::BTreeMap;
use std::time::Instant;

pub mod manipulator;
pub mod maps;
pub mod observer;
pub mod operators;
pub mod puma;
pub mod record;
pub mod servo;
pub mod synthetic;

/// How much to run.
#[derive(Debug, Clone, PartialEq)]
pub struct SuiteConfig {
    /// `--quick`: shorter horizons, fewer seeds.
    pub quick: bool,
    /// Monte Carlo seeds for the robustness runs.
    pub seeds: usize,
    /// Paired seeds per main closed-loop cell (controller × loop × case × noise): the n of
    /// every C2/C3 comparison (issue 15: ≥ 20 in the full run, ≥ 5 with `--quick`).
    pub comparison_seeds: usize,
    /// Seeds of the context controllers (`pd`, `tdo-smc`, `ndob`; tables only).
    pub context_seeds: usize,
    /// Run the manipulator analysis on a synthetic loop with a known answer instead of the
    /// suite (`bks validate --synthetic MODE`; the other claims are "not measured").
    pub synthetic: Option<synthetic::Mode>,
    /// Noise seeds of the servo-joint C5 Monte Carlo (one servo run costs about 1 s: its
    /// band-limited noise is a long multisine evaluated at every RK4 stage).
    pub servo_seeds: usize,
    /// Progress bars.
    pub progress: Progress,
}

impl SuiteConfig {
    /// The full run (≥ 50 robustness seeds) or the quick one.
    pub fn new(quick: bool) -> Self {
        if quick {
            Self {
                quick,
                seeds: 8,
                comparison_seeds: 5,
                context_seeds: 1,
                synthetic: None,
                servo_seeds: 5,
                progress: Progress::Auto,
            }
        } else {
            Self {
                quick,
                seeds: 50,
                comparison_seeds: 20,
                context_seeds: 5,
                synthetic: None,
                servo_seeds: 10,
                progress: Progress::Auto,
            }
        }
    }
}

/// What one experiment contributes to the report.
#[derive(Debug, Default)]
pub struct Part {
    /// Claims decided here.
    pub claims: Vec<ClaimResult>,
    /// Sections.
    pub sections: Vec<Section>,
    /// Figures.
    pub figures: Vec<NamedFigure>,
    /// CSV files.
    pub csvs: Vec<(String, Csv)>,
    /// Numbers for `summary.json`, under the experiment's key.
    pub metrics: serde_json::Map<String, serde_json::Value>,
    /// Components used and their status.
    pub components: BTreeMap<String, String>,
    /// Wall-clock measurements (s) for `summary.json`'s `timings` section — the only place a
    /// load-dependent number goes; no verdict reads them.
    pub timings: BTreeMap<String, f64>,
}

impl Part {
    /// Appends another part.
    pub fn merge(&mut self, other: Part) {
        self.claims.extend(other.claims);
        self.sections.extend(other.sections);
        self.figures.extend(other.figures);
        self.csvs.extend(other.csvs);
        self.metrics.extend(other.metrics);
        self.components.extend(other.components);
        self.timings.extend(other.timings);
    }
}

/// One experiment: a name (for timings) and the function that runs it.
type Experiment = (&'static str, fn(&SuiteConfig) -> Result<Part>);

fn operators_c1_c7(cfg: &SuiteConfig) -> Result<Part> {
    operators::run(cfg.quick)
}

fn observer_c6(cfg: &SuiteConfig) -> Result<Part> {
    observer::run(cfg.quick)
}

/// The manipulator plan of a full or quick run (see [`SuiteConfig`]).
pub fn manipulator_plan(cfg: &SuiteConfig) -> manipulator::Plan {
    use manipulator::*;
    manipulator::Plan {
        cases: vec![1, 2, 3, 4],
        controllers: vec![
            RAW,
            BKS_SMOOTH,
            BKS_PREDICT,
            BKS_ADAPTIVE,
            BKS_COMPOSITE,
            BOXCAR,
            LSQ_PREDICT,
        ],
        loops: LOOPS.to_vec(),
        context: vec![PD, TDO_SMC, NDOB],
        context_seeds: crate::montecarlo::seeds(1, cfg.context_seeds),
        noise: vec![false, true],
        seeds: crate::montecarlo::seeds(1, cfg.comparison_seeds),
        robustness: Some((
            2,
            false,
            crate::montecarlo::seeds(101, cfg.seeds),
            vec![RAW, BKS_SMOOTH, BKS_ADAPTIVE],
        )),
        timing: Some((2, if cfg.quick { 5 } else { 10 })),
        recovery_s: 0.5,
    }
}

/// The full run simulates the comparison matrix over the shipped 10-s scenarios and the
/// robustness Monte Carlo and the C8 timing over their 4-s version (disturbance moved to
/// [2, 3] s), which keeps 50 seeds × 3 controllers inside the time budget; `--quick` uses the
/// 4-s version throughout.
fn manipulator_c2_c3_c8(cfg: &SuiteConfig) -> Result<Part> {
    let puma = puma::Puma::new(cfg.quick)?;
    let short = puma::Puma::new(true)?;
    manipulator::run(&puma, &short, &manipulator_plan(cfg), cfg.progress)
}

/// The shipped sensitivity maps and the loop picture (issue 15, items 5–6; [`maps`]).
fn maps_and_loop_picture(_cfg: &SuiteConfig) -> Result<Part> {
    maps::run()
}

fn servo_c4_c5(cfg: &SuiteConfig) -> Result<Part> {
    servo::run(cfg.quick, cfg.servo_seeds, cfg.progress)
}

const EXPERIMENTS: [Experiment; 5] = [
    ("operators", operators_c1_c7),
    ("observer", observer_c6),
    ("manipulator", manipulator_c2_c3_c8),
    ("maps_and_loop_picture", maps_and_loop_picture),
    ("servo", servo_c4_c5),
];

/// The synthetic suite: the manipulator analysis on [`synthetic::Synthetic`] with
/// `cfg.comparison_seeds` seeds; every other claim "not measured".
fn synthetic_part(cfg: &SuiteConfig, mode: synthetic::Mode) -> Result<Part> {
    let sim = synthetic::Synthetic::new(mode);
    let mut plan = synthetic::Synthetic::plan(cfg.comparison_seeds);
    plan.context_seeds = crate::montecarlo::seeds(1, cfg.context_seeds);
    let mut part = manipulator::run(&sim, &sim, &plan, cfg.progress)?;
    for (id, text) in CLAIMS {
        if !part.claims.iter().any(|c| c.id == id) {
            part.claims.push(ClaimResult::not_measured(
                id,
                text,
                "this experiment (synthetic run of the manipulator analysis only)",
            ));
        }
    }
    part.components
        .insert("synthetic closed loop".into(), format!("{mode:?}"));
    Ok(part)
}

/// Runs every experiment and assembles the report. Claims come out in the order C1–C8.
pub fn run(cfg: &SuiteConfig) -> Result<Report> {
    let start = Instant::now();
    let mut all = Part::default();
    let mut timings = BTreeMap::new();
    if let Some(mode) = cfg.synthetic {
        let t0 = Instant::now();
        all.merge(synthetic_part(cfg, mode)?);
        timings.insert("synthetic".to_string(), t0.elapsed().as_secs_f64());
    } else {
        for (name, f) in EXPERIMENTS {
            let t0 = Instant::now();
            let part = f(cfg)?;
            timings.insert(name.to_string(), t0.elapsed().as_secs_f64());
            all.merge(part);
        }
    }
    all.claims.sort_by_key(|c| {
        CLAIMS
            .iter()
            .position(|(id, _)| *id == c.id)
            .unwrap_or(usize::MAX)
    });
    timings.extend(std::mem::take(&mut all.timings));
    timings.insert("total".into(), start.elapsed().as_secs_f64());
    Ok(Report {
        title: "BKS validation report".into(),
        summary: Summary {
            tool: format!("bks {}", env!("CARGO_PKG_VERSION")),
            quick: cfg.quick,
            claims: all.claims,
            metrics: serde_json::Value::Object(all.metrics),
            timings,
            components: all.components,
            files: Vec::new(),
        },
        sections: all.sections,
        figures: all.figures,
        csvs: all.csvs,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_claim_appears_once_in_order() {
        let mut cfg = SuiteConfig::new(true);
        cfg.progress = Progress::Hidden;
        let r = run(&cfg).unwrap();
        let ids: Vec<&str> = r.summary.claims.iter().map(|c| c.id.as_str()).collect();
        assert_eq!(ids, ["C1", "C2", "C3", "C4", "C5", "C6", "C7", "C8"]);
    }
}
