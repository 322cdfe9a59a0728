//! The real manipulator closed loop behind [`ClosedLoop`]: the scenario files shipped in
//! `validation/scenarios/` (embedded at compile time, parsed with [`crate::scenario`]), the
//! controllers of `bks_controller::build_controller`, one `Simulator` run per [`RunSpec`].
//!
//! Per run the suite overrides: `nominal.seed` = seed (model-mismatch factors); with noise,
//! `noise.vibration = noise.measurement = true` and seeds 7·seed + 1, 7·seed + 2. With
//! `--quick` the horizon is 4 s and the disturbance windows move to [2, 3] s (cases 1–2) and
//! [1.5, 3.5] s (cases 3–4), start-up interval [0, 1.5) s; the full run uses the files as they
//! are (10 s, windows [6, 8] and [5, 9] s, start-up interval [0, 4.5) s).
//!
//! Tracking error e = q_d − q (true q), torque τ (applied, ZOH), D and D̂ in the acceleration
//! form of the controller crate (rad/s²). The controller's own compute time is measured by a
//! wrapper around `Controller::control` (C8): the median call time × steps.

use super::manipulator::{ClosedLoop, RunSpec};
use super::record::RunRecord;
use crate::error::{Result, ScenarioError, ValidationError};
use crate::scenario::{self, Check, Issue};
use bks_controller::{build_controller, ControlInput, Controller, Scenario, Signal};
use std::path::Path;
use std::time::{Duration, Instant};

/// The shipped scenario files: (file name, text).
pub const SCENARIO_FILES: [(&str, &str); 5] = [
    (
        "reference.toml",
        include_str!("../../scenarios/reference.toml"),
    ),
    ("case1.toml", include_str!("../../scenarios/case1.toml")),
    ("case2.toml", include_str!("../../scenarios/case2.toml")),
    ("case3.toml", include_str!("../../scenarios/case3.toml")),
    ("case4.toml", include_str!("../../scenarios/case4.toml")),
];

impl Check for Scenario {
    fn check(&self) -> Vec<Issue> {
        let mut v = Vec::new();
        let pos = |key: &str, x: f64, v: &mut Vec<Issue>| {
            if !(x.is_finite() && x > 0.0) {
                v.push(Issue::new(
                    key,
                    format!("is {x}; allowed: a finite number > 0"),
                ));
            }
        };
        pos("duration", self.duration, &mut v);
        pos("control_dt", self.control_dt, &mut v);
        pos("plant_dt", self.plant_dt, &mut v);
        if self.robot_model.is_none() && !["puma560", "planar2"].contains(&self.robot.as_str()) {
            v.push(Issue::new(
                "robot",
                format!(
                    "`{}` is not a preset; allowed: puma560, planar2 (or give [robot_model])",
                    self.robot
                ),
            ));
        }
        if self.record_every != 1 {
            v.push(Issue::new(
                "record_every",
                format!("is {}; the validation suite needs 1", self.record_every),
            ));
        }
        if self.disturbance.case > 4 {
            v.push(Issue::new(
                "disturbance.case",
                format!("is {}; allowed: 0..=4", self.disturbance.case),
            ));
        }
        v
    }
}

/// Loads and checks one scenario file from disk (file, line and key in every error).
pub fn load_scenario(path: &Path) -> std::result::Result<Scenario, ScenarioError> {
    let s: Scenario = scenario::load(path)?;
    s.build().map_err(|e| ScenarioError {
        file: path.to_path_buf(),
        line: None,
        key: None,
        message: e.to_string(),
    })?;
    Ok(s)
}

/// The shipped scenarios, parsed and checked: index = case (0 = reference run).
pub fn shipped() -> std::result::Result<Vec<Scenario>, ScenarioError> {
    SCENARIO_FILES
        .iter()
        .map(|(name, text)| {
            scenario::parse::<Scenario>(text, &Path::new("validation/scenarios").join(name))
        })
        .collect()
}

/// Times the controller's `control` calls: the total, and every call (preallocated, so the
/// wrapper does not allocate inside the loop) for a median that is robust to preemption by
/// other processes.
struct Timed<C> {
    inner: C,
    spent: Duration,
    calls: Vec<u32>,
}

impl<C: Controller> Controller for Timed<C> {
    fn name(&self) -> &'static str {
        self.inner.name()
    }
    fn control(
        &mut self,
        input: &ControlInput<'_>,
        tau_out: &mut [f64],
    ) -> std::result::Result<(), bks_controller::Error> {
        let t0 = Instant::now();
        let r = self.inner.control(input, tau_out);
        let d = t0.elapsed();
        self.spent += d;
        if self.calls.len() < self.calls.capacity() {
            self.calls.push(d.as_nanos().min(u32::MAX as u128) as u32);
        }
        r
    }
    fn estimate(&self) -> Option<&[f64]> {
        self.inner.estimate()
    }
}

fn median_call_s(calls: &mut [u32]) -> Option<f64> {
    if calls.is_empty() {
        return None;
    }
    calls.sort_unstable();
    Some(calls[calls.len() / 2] as f64 * 1e-9)
}

/// The PUMA 560 suite.
#[derive(Debug, Clone)]
pub struct Puma {
    scenarios: Vec<Scenario>,
    quick: bool,
}

impl Puma {
    /// The shipped scenarios, full or `--quick` timing (module docs).
    pub fn new(quick: bool) -> Result<Self> {
        let scenarios = shipped()?;
        for (s, (name, _)) in scenarios.iter().zip(SCENARIO_FILES) {
            if s.record_every != 1 {
                return Err(ValidationError::Scenario(ScenarioError {
                    file: name.into(),
                    line: None,
                    key: Some("record_every".into()),
                    message: "must be 1".into(),
                }));
            }
        }
        Ok(Self { scenarios, quick })
    }

    fn scenario(&self, spec: &RunSpec) -> std::result::Result<Scenario, String> {
        let mut s = self
            .scenarios
            .get(spec.case as usize)
            .cloned()
            .ok_or_else(|| format!("no scenario for case {}", spec.case))?;
        if self.quick {
            s.duration = self.horizon();
            if spec.case > 0 {
                s.disturbance.window = Some(self.window(spec.case));
            }
        }
        s.nominal.seed = spec.seed;
        s.noise.vibration = spec.noise;
        s.noise.measurement = spec.noise;
        s.noise.vibration_seed = spec.seed.wrapping_mul(7).wrapping_add(1);
        s.noise.measurement_seed = spec.seed.wrapping_mul(7).wrapping_add(2);
        Ok(s)
    }
}

/// Floating-point operations per joint per control step of the estimators of
/// `build_controller`'s defaults, counted from their update loops (C8's cost model; the rest of
/// the controller — observer, computed torque — is the same code for all three):
/// * `raw`: D̂ = r, a copy: 0;
/// * `bks-smooth`: D̂_j = Σ_{i<m} w_i r_i, one multiply and one add per window sample, m between
///   the window after a restart (`min_window`) and the full window (`window`): 2·m;
/// * `bks-adaptive`: per basis function (`basis_evaluator().len()` of them) the leakage law
///   w += g·(z·s − σ·w) (3 multiplies, 1 subtract, 1 add) and the dot product Σ w·z (1 multiply,
///   1 add): 7 per basis function.
///
/// `None` for other controllers or when the defaults cannot be built.
pub fn estimator_flops_per_joint(controller: &str) -> Option<[f64; 2]> {
    use bks_controller::estimator::{BksAdaptiveConfig, BksSmoothConfig, WeightLaw};
    match controller {
        "raw" => Some([0.0, 0.0]),
        "bks-smooth" => {
            let c = BksSmoothConfig::default();
            Some([2.0 * c.min_window as f64, 2.0 * c.window as f64])
        }
        "bks-adaptive" => {
            let c = BksAdaptiveConfig::default();
            if !matches!(c.law, WeightLaw::Leakage { .. }) {
                return None;
            }
            let op = bks_operators::Operator::new(c.operator).ok()?;
            let nb = op.basis_evaluator().len() as f64;
            Some([7.0 * nb, 7.0 * nb])
        }
        _ => None,
    }
}

impl ClosedLoop for Puma {
    fn estimator_flops_per_step(&self, controller: &str) -> Option<[f64; 2]> {
        let n = self.scenarios.first()?.true_model().ok()?.dof() as f64;
        estimator_flops_per_joint(controller).map(|[lo, hi]| [lo * n, hi * n])
    }

    fn horizon(&self) -> f64 {
        if self.quick {
            4.0
        } else {
            self.scenarios.first().map_or(10.0, |s| s.duration)
        }
    }

    fn window(&self, case: u8) -> [f64; 2] {
        match (self.quick, case) {
            (true, 1 | 2) => [2.0, 3.0],
            (true, _) => [1.5, 3.5],
            (false, 1 | 2) => [6.0, 8.0],
            (false, _) => [5.0, 9.0],
        }
    }

    fn startup_end(&self) -> f64 {
        if self.quick {
            1.5
        } else {
            4.5
        }
    }

    fn run(&self, spec: &RunSpec) -> std::result::Result<RunRecord, String> {
        let sc = self.scenario(spec)?;
        let mut sim = sc.build().map_err(|e| e.to_string())?;
        let inner = build_controller(spec.controller, sim.plant().nominal(), sc.control_dt)
            .map_err(|e| e.to_string())?;
        let steps_planned = (sc.duration / sc.control_dt).ceil() as usize + 1;
        let mut ctl = Timed {
            inner,
            spent: Duration::ZERO,
            calls: Vec::with_capacity(steps_planned),
        };
        let t0 = Instant::now();
        sim.run(&mut ctl).map_err(|e| e.to_string())?;
        let wall = t0.elapsed().as_secs_f64();
        let steps = sim.steps_done();
        let rec = sim.recording();
        let n = rec.dof();
        let col = |s: Signal, j: usize| rec.joint(s, j).collect::<Vec<f64>>();
        let error: Vec<Vec<f64>> = (0..n)
            .map(|j| {
                col(Signal::QDesired, j)
                    .iter()
                    .zip(col(Signal::Q, j))
                    .map(|(d, q)| d - q)
                    .collect()
            })
            .collect();
        Ok(RunRecord {
            t: rec.times().to_vec(),
            error,
            torque: (0..n).map(|j| col(Signal::Tau, j)).collect(),
            d_true: (0..n).map(|j| col(Signal::D, j)).collect(),
            d_hat: if rec.has_estimate() {
                (0..n).map(|j| col(Signal::DHat, j)).collect()
            } else {
                Vec::new()
            },
            wall_time_s: wall,
            // Median call time × steps: robust to the occasional preempted call.
            control_time_s: Some(
                median_call_s(&mut ctl.calls)
                    .unwrap_or(ctl.spent.as_secs_f64() / steps.max(1) as f64)
                    * steps as f64,
            ),
            steps,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shipped_scenarios_parse_check_and_build() {
        let s = shipped().unwrap();
        assert_eq!(s.len(), 5);
        for (i, sc) in s.iter().enumerate() {
            assert_eq!(sc.disturbance.case as usize, i);
            sc.build().unwrap();
        }
    }

    #[test]
    fn bad_scenarios_name_file_line_and_key() {
        let text = SCENARIO_FILES[2]
            .1
            .replace("duration = 10.0", "duration = -1.0");
        let e = scenario::parse::<Scenario>(&text, Path::new("case2.toml"))
            .unwrap_err()
            .to_string();
        assert!(
            e.starts_with("case2.toml:") && e.contains("key `duration`") && e.contains("-1"),
            "{e}"
        );
        let text = SCENARIO_FILES[2]
            .1
            .replace("seed = 1", "seed = 1\nsped = 3");
        let e = scenario::parse::<Scenario>(&text, Path::new("case2.toml"))
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("key `nominal.sped`") && e.contains("unknown field"),
            "{e}"
        );
        let text = SCENARIO_FILES[2]
            .1
            .replace("robot = \"puma560\"", "robot = \"kuka\"");
        let e = scenario::parse::<Scenario>(&text, Path::new("case2.toml"))
            .unwrap_err()
            .to_string();
        assert!(e.starts_with("case2.toml:5: key `robot`"), "{e}");
    }

    #[test]
    fn one_short_run_records_every_signal() {
        let p = Puma::new(true).unwrap();
        let spec = RunSpec {
            case: 2,
            controller: "bks-smooth",
            noise: true,
            seed: 3,
        };
        let mut sc = p.scenario(&spec).unwrap();
        sc.duration = 0.05;
        let mut sim = sc.build().unwrap();
        let mut c = build_controller("bks-smooth", sim.plant().nominal(), sc.control_dt).unwrap();
        sim.run(&mut c).unwrap();
        assert_eq!(sim.recording().len(), 50);
        assert!(sim.recording().has_estimate());
    }
}
