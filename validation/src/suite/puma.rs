//! The real manipulator closed loop behind [`ClosedLoop`]: the scenario files shipped in
//! `validation/scenarios/` (embedded at compile time, parsed with [`crate::scenario`]), the
//! controllers of `bks_controller::build_controller_with` with the scenario's `[observer]`,
//! `[controller]`, `[estimator]` keys applied and `controller.loop` set from the run's loop
//! ([`RunSpec::loop_kind`]), one `Simulator` run per [`RunSpec`].
//!
//! **Paired runs** ([`ClosedLoop::run_paired`]): the reference run (case 0) and every case run of
//! one (controller, loop, noise, seed) share the seed, the model-mismatch factors and the noise
//! realisation. The reference is simulated once; at the control step k₀ = ⌊t0/dt⌋ − 1 before a
//! case's window opens, the simulator and the controller are cloned and the clone continues with
//! the case's disturbance (`Simulator::set_disturbance`). τ_d = 0 for t ≤ t0, so the case run is
//! bit-identical to the case simulated from t = 0 (tested), at the cost of its window and tail
//! only: with the full run's windows 10 + 4 + 4 + 5 + 5 = 28 simulated seconds instead of 50.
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
use bks_controller::control::ControlSettings;
use bks_controller::disturbance::Disturbance;
use bks_controller::{
    build_controller_with, ControlInput, Controller, LoopKind, Scenario, Signal, Simulator,
};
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

    fn settings(sc: &Scenario, spec: &RunSpec) -> std::result::Result<ControlSettings, String> {
        let mut set = sc.control_settings();
        set.controller.loop_kind = LoopKind::parse(spec.loop_kind).map_err(|e| e.to_string())?;
        Ok(set)
    }

    fn build(
        &self,
        spec: &RunSpec,
    ) -> std::result::Result<(Scenario, Simulator, bks_controller::AnyController), String> {
        let sc = self.scenario(spec)?;
        let sim = sc.build().map_err(|e| e.to_string())?;
        let ctl = build_controller_with(
            spec.controller,
            sim.plant().nominal(),
            sc.control_dt,
            &Self::settings(&sc, spec)?,
        )
        .map_err(|e| e.to_string())?;
        Ok((sc, sim, ctl))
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

/// Floating-point operations (add, subtract, multiply; `abs` and comparisons not counted) per
/// joint per control step of the disturbance estimator of each controller name, with the
/// defaults of `bks_controller::control::paper_config` (C8's load-independent cost model; the
/// rest of the controller — α-β-γ observer, computed torque, loop — is the same code for every
/// name). Counted from the estimators' `update` loops (controller crate, `estimator/`):
/// * `raw`: D̂ = r, a copy: 0;
/// * FIR readings `bks-smooth`, `bks-predict` and their controls `boxcar`, `lsq-predict`
///   (`BksSmooth::update`, `FirEstimator::update`): the dot product Σ_{i<m} w_i r_i, one
///   multiply and one add per window sample, m between `min_window` (after a restart) and
///   `window`: 2·m (the tables are precomputed: a lag correction costs nothing per step);
/// * `bks-adaptive` (`BksAdaptive::update`, leakage law): g = T·γ (1), then per basis function
///   w += g·(z·s − σ·w) (3 multiplies, 1 subtract, 1 add) and D̂ = Σ w·z (1 multiply, 1 add):
///   7·n_b + 1;
/// * `bks-composite` (projection law, κ > 0): the prediction Σ w·z (2·n_b), s = s₁ + κ(r − pred)
///   (1 subtract, 1 multiply, 1 add), g (1), per basis function step = g·z·s (2 multiplies) and
///   w + step (1 add), D̂ = Σ w·z (2·n_b): 7·n_b + 4.
///
/// n_b is the basis length of the estimator's operator (`basis_evaluator().len()`). `None`
/// for controllers without an estimator of this family (`pd`, `oracle`, `tdo-smc`, `ndob`) and
/// for a law the model does not cover.
pub fn estimator_flops_per_joint(controller: &str) -> Option<[f64; 2]> {
    use bks_controller::control::{paper_config, DhatSource};
    use bks_controller::estimator::{EstimatorSpec, WeightLaw};
    let cfg = paper_config(controller, 1).ok()?;
    let DhatSource::Estimator(spec) = &cfg.dhat else {
        return None;
    };
    match spec {
        EstimatorSpec::None => None,
        EstimatorSpec::Raw => Some([0.0, 0.0]),
        EstimatorSpec::BksSmooth(c) => Some([2.0 * c.min_window as f64, 2.0 * c.window as f64]),
        EstimatorSpec::Fir(c) => Some([2.0 * c.min_window as f64, 2.0 * c.window as f64]),
        EstimatorSpec::BksAdaptive(c) => {
            let nb = bks_operators::Operator::new(c.operator.clone())
                .ok()?
                .basis_evaluator()
                .len() as f64;
            let f = match (c.law, c.composite) {
                (WeightLaw::Leakage { .. }, None) => 7.0 * nb + 1.0,
                (WeightLaw::Projection { .. }, Some(_)) => 7.0 * nb + 4.0,
                _ => return None,
            };
            Some([f, f])
        }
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
        let (sc, mut sim, inner) = self.build(spec)?;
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
        let mut out = to_record(sim.recording());
        out.wall_time_s = wall;
        // Median call time × steps: robust to the occasional preempted call.
        out.control_time_s = Some(
            median_call_s(&mut ctl.calls).unwrap_or(ctl.spent.as_secs_f64() / steps.max(1) as f64)
                * steps as f64,
        );
        out.steps = steps;
        Ok(out)
    }

    fn run_paired(
        &self,
        spec: &RunSpec,
        cases: &[u8],
    ) -> std::result::Result<Vec<RunRecord>, String> {
        let base = RunSpec { case: 0, ..*spec };
        let (sc, mut sim, mut ctl) = self.build(&base)?;
        let n = sim.dof();
        let dt = sc.control_dt;
        // (fork step, slot, disturbance), earliest fork first.
        let mut forks = Vec::with_capacity(cases.len());
        for (slot, &case) in cases.iter().enumerate() {
            if case == 0 {
                return Err("run_paired: case 0 is the reference itself".into());
            }
            let cs = self.scenario(&RunSpec { case, ..*spec })?;
            let d = Disturbance::new(&cs.disturbance, n).map_err(|e| e.to_string())?;
            let k0 = ((d.window()[0] / dt).floor() as usize).saturating_sub(1);
            forks.push((k0, slot, d));
        }
        forks.sort_by_key(|f| (f.0, f.1));
        let mut out: Vec<Option<RunRecord>> = vec![None; cases.len()];
        for (k0, slot, d) in forks {
            while sim.steps_done() < k0 {
                if !sim.step(&mut ctl).map_err(|e| e.to_string())? {
                    break;
                }
            }
            let (mut fork, mut fctl) = (sim.clone(), ctl.clone());
            fork.set_disturbance(d).map_err(|e| e.to_string())?;
            fork.run(&mut fctl).map_err(|e| e.to_string())?;
            let mut r = to_record(fork.recording());
            r.steps = fork.steps_done();
            out[slot] = Some(r);
        }
        sim.run(&mut ctl).map_err(|e| e.to_string())?;
        let mut r = to_record(sim.recording());
        r.steps = sim.steps_done();
        let mut all = vec![r];
        all.extend(out.into_iter().flatten());
        Ok(all)
    }
}

/// The suite's columns of a recording (no timing: the caller fills it).
fn to_record(rec: &bks_controller::Recording) -> RunRecord {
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
    RunRecord {
        t: rec.times().to_vec(),
        error,
        torque: (0..n).map(|j| col(Signal::Tau, j)).collect(),
        d_true: (0..n).map(|j| col(Signal::D, j)).collect(),
        d_hat: if rec.has_estimate() {
            (0..n).map(|j| col(Signal::DHat, j)).collect()
        } else {
            Vec::new()
        },
        wall_time_s: 0.0,
        control_time_s: None,
        steps: 0,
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
            loop_kind: "paper",
            noise: true,
            seed: 3,
        };
        let mut sc = p.scenario(&spec).unwrap();
        sc.duration = 0.05;
        let mut sim = sc.build().unwrap();
        let mut c = build_controller_with(
            "bks-smooth",
            sim.plant().nominal(),
            sc.control_dt,
            &Puma::settings(&sc, &spec).unwrap(),
        )
        .unwrap();
        sim.run(&mut c).unwrap();
        assert_eq!(sim.recording().len(), 50);
        assert!(sim.recording().has_estimate());
    }

    /// The forked case runs of `run_paired` equal the cases simulated from t = 0, bit for bit
    /// (noise on: the measurement-noise RNG stream and the vibration noise must carry over),
    /// and the reference equals its own single run.
    #[test]
    fn forked_case_runs_equal_runs_from_scratch() {
        let p = Puma::new(true).unwrap();
        let spec = RunSpec {
            case: 0,
            controller: "bks-predict",
            loop_kind: "direct",
            noise: true,
            seed: 4,
        };
        let cases = [3, 1];
        let paired = p.run_paired(&spec, &cases).unwrap();
        assert_eq!(paired.len(), 3);
        for (i, case) in std::iter::once(0).chain(cases).enumerate() {
            let single = p.run(&RunSpec { case, ..spec }).unwrap();
            let a = &paired[i];
            assert_eq!(a.t, single.t, "case {case}");
            assert_eq!(a.error, single.error, "case {case}");
            assert_eq!(a.torque, single.torque, "case {case}");
            assert_eq!(a.d_hat, single.d_hat, "case {case}");
            assert_eq!(a.d_true, single.d_true, "case {case}");
        }
        // The cases did get their disturbance (the forks are not copies of the reference).
        assert_ne!(paired[1].error, paired[0].error);
        assert!(p.run_paired(&spec, &[0]).is_err());
    }

    /// `controller.loop` reaches the controller: the two loops give different runs (before
    /// issue 15 the suite called `build_controller`, which ignores the scenario keys).
    #[test]
    fn the_loop_of_the_spec_is_applied() {
        let p = Puma::new(true).unwrap();
        let spec = |loop_kind| RunSpec {
            case: 0,
            controller: "raw",
            loop_kind,
            noise: false,
            seed: 1,
        };
        let a = p.run(&spec("paper")).unwrap();
        let b = p.run(&spec("direct")).unwrap();
        assert_ne!(a.error, b.error);
        assert!(p.run(&spec("sideways")).unwrap_err().contains("sideways"));
    }

    /// The cost model against a hand count per estimator (Table-2 defaults: windows 7..42, the
    /// paper's BKS basis with n = 6, i.e. 7 basis functions), and its parameters against the
    /// estimators the controller crate actually builds (window lengths and basis length read
    /// back from the constructed objects).
    #[test]
    fn flop_model_matches_the_hand_count_and_the_built_estimators() {
        use bks_controller::control::{paper_config, DhatSource};
        use bks_controller::estimator::{BksAdaptive, EstimatorSpec, FirTable};
        let hand: [(&str, [f64; 2]); 7] = [
            ("raw", [0.0, 0.0]),
            ("bks-smooth", [14.0, 84.0]),
            ("bks-predict", [14.0, 84.0]),
            ("boxcar", [14.0, 84.0]),
            ("lsq-predict", [14.0, 84.0]),
            ("bks-adaptive", [50.0, 50.0]),
            ("bks-composite", [53.0, 53.0]),
        ];
        for (name, f) in hand {
            assert_eq!(estimator_flops_per_joint(name), Some(f), "{name}");
        }
        for name in ["pd", "oracle", "tdo-smc", "ndob", "nope"] {
            assert_eq!(estimator_flops_per_joint(name), None, "{name}");
        }
        for name in ["bks-predict", "boxcar", "lsq-predict"] {
            let DhatSource::Estimator(EstimatorSpec::Fir(c)) = paper_config(name, 6).unwrap().dhat
            else {
                panic!("{name} is not an FIR estimator");
            };
            let t = FirTable::new(&c).unwrap();
            let f = estimator_flops_per_joint(name).unwrap();
            assert_eq!(
                f,
                [2.0 * t.min_len() as f64, 2.0 * t.max_len() as f64],
                "{name}"
            );
            for m in [t.min_len(), t.max_len()] {
                assert_eq!(t.weights(m).len(), m, "{name}: one multiply-add per weight");
            }
        }
        for (name, per_joint_extra) in [("bks-adaptive", 1.0), ("bks-composite", 4.0)] {
            let DhatSource::Estimator(EstimatorSpec::BksAdaptive(c)) =
                paper_config(name, 6).unwrap().dhat
            else {
                panic!("{name} is not adaptive");
            };
            let nb = BksAdaptive::new(&c, 6).unwrap().weights(0).len() as f64;
            assert_eq!(nb, 7.0, "{name}");
            let f = estimator_flops_per_joint(name).unwrap();
            assert_eq!(f, [7.0 * nb + per_joint_extra; 2], "{name}");
        }
        let p = Puma::new(true).unwrap();
        assert_eq!(
            p.estimator_flops_per_step("bks-smooth"),
            Some([6.0 * 14.0, 6.0 * 84.0])
        );
    }
}
