//! Synthetic closed loops with known answers, for testing the manipulator analysis (claims C2,
//! C3, C8) end to end — in unit tests and through the CLI (`bks validate --synthetic MODE`):
//! a suite that cannot tell a must-win from a must-lose set-up is broken.
//!
//! A run is 4 s at 100 Hz, start-up interval [0, 1.5) s, disturbance window [2, 3] s for every
//! case, three joints. Per joint the tracking error is
//! e(t) = 0.05·exp(−t/τ) − a_s·swing(t) + a_r·sin(2π·1.3·t + seed) + [case ≥ 1] 10⁻³·b·j(seed)·1_{[2,3)}(t)
//! with the start-up time constant τ, an overshoot swing (a half sine on [0.6, 1.0] s), a
//! reference-tracking residual a_r common to the reference and the case run (so the absolute
//! error carries it and the attributable error removes it), the disturbance bump b and a seed
//! factor j(seed) = 1 + 0.05·sin(1.7·seed) shared by all controllers (paired seeds). D̂ = D + 0.1·b.
//!
//! | mode | BKS readings | raw, controls, context |
//! |---|---|---|
//! | `must-win` | b = 0.5, τ = 0.1 s, a_s = 1 mrad, 100 flops | b = 1, τ = 0.2 s, a_s = 3 mrad, raw 0 flops |
//! | `must-lose` | b = 2, τ = 0.3 s, a_s = 8 mrad, 0 flops | b = 1, τ = 0.2 s, a_s = 3 mrad, raw 100 flops |
//! | `lag-only` | bks-predict in loop `direct`: b = 0.5 (and so is lsq-predict there); bks-predict τ = 0.05 s with a_r = 5 mrad (fast first entry, never settles) | b = 1 |
//!
//! a_r = 1 mrad except where stated.

use super::manipulator::{self as m, ClosedLoop, Plan, RunSpec};
use super::record::RunRecord;
use std::f64::consts::PI;

/// Which answer the synthetic loop is built to give.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Mode {
    /// Every BKS reading clearly better than raw and than its control; faster settling, less
    /// overshoot; BKS costs more.
    MustWin,
    /// Every BKS reading clearly worse; BKS cheaper.
    MustLose,
    /// Only bks-predict in the direct loop beats raw, and lsq-predict does exactly as well.
    LagOnly,
}

impl Mode {
    /// The CLI names.
    pub const NAMES: [&'static str; 3] = ["must-win", "must-lose", "lag-only"];

    /// Parses a CLI name.
    pub fn parse(name: &str) -> Option<Self> {
        match name {
            "must-win" => Some(Mode::MustWin),
            "must-lose" => Some(Mode::MustLose),
            "lag-only" => Some(Mode::LagOnly),
            _ => None,
        }
    }
}

/// The synthetic closed loop (module docs).
#[derive(Debug, Clone, Copy)]
pub struct Synthetic {
    mode: Mode,
}

impl Synthetic {
    /// A synthetic loop of `mode`.
    pub fn new(mode: Mode) -> Self {
        Self { mode }
    }

    /// The plan of a synthetic suite with `seeds` paired seeds (the real suite's shape).
    pub fn plan(seeds: usize) -> Plan {
        Plan {
            cases: vec![1, 2, 3, 4],
            controllers: vec![
                m::RAW,
                m::BKS_SMOOTH,
                m::BKS_PREDICT,
                m::BKS_ADAPTIVE,
                m::BKS_COMPOSITE,
                m::BOXCAR,
                m::LSQ_PREDICT,
            ],
            loops: m::LOOPS.to_vec(),
            context: vec![m::PD, m::TDO_SMC, m::NDOB],
            context_seeds: crate::montecarlo::seeds(1, 1),
            noise: vec![false, true],
            seeds: crate::montecarlo::seeds(1, seeds),
            robustness: Some((
                2,
                false,
                crate::montecarlo::seeds(10, 6),
                vec![m::RAW, m::BKS_SMOOTH, m::BKS_ADAPTIVE],
            )),
            timing: Some((2, 3)),
            recovery_s: 0.5,
        }
    }

    fn is_reading(c: &str) -> bool {
        m::READINGS.contains(&c)
    }

    /// (bump b, τ, swing a_s, residual a_r).
    fn shape(&self, s: &RunSpec) -> (f64, f64, f64, f64) {
        let r = Self::is_reading(s.controller);
        match self.mode {
            Mode::MustWin if r => (0.5, 0.1, 1e-3, 1e-3),
            Mode::MustLose if r => (2.0, 0.3, 8e-3, 1e-3),
            Mode::LagOnly => {
                let fast = s.loop_kind == m::DIRECT
                    && (s.controller == m::BKS_PREDICT || s.controller == m::LSQ_PREDICT);
                let b = if fast { 0.5 } else { 1.0 };
                if s.controller == m::BKS_PREDICT {
                    (b, 0.05, 3e-3, 5e-3)
                } else {
                    (b, 0.2, 3e-3, 1e-3)
                }
            }
            _ => (1.0, 0.2, 3e-3, 1e-3),
        }
    }
}

impl ClosedLoop for Synthetic {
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
        let jitter = 1.0 + 0.05 * ((s.seed as f64) * 1.7).sin();
        let (b, tau, a_s, a_r) = self.shape(s);
        let inside = |x: f64| (2.0..3.0).contains(&x) && s.case > 0;
        let e: Vec<f64> = t
            .iter()
            .map(|&x| {
                let swing = if (0.6..1.0).contains(&x) {
                    (PI * (x - 0.6) / 0.4).sin()
                } else {
                    0.0
                };
                0.05 * (-x / tau).exp() - a_s * swing
                    + a_r * (2.0 * PI * 1.3 * x + s.seed as f64).sin()
                    + if inside(x) { 1e-3 * b * jitter } else { 0.0 }
            })
            .collect();
        let d: Vec<f64> = t
            .iter()
            .map(|&x| if inside(x) { 10.0 } else { 0.0 })
            .collect();
        let dh: Vec<f64> = d.iter().map(|v| v + 0.1 * b).collect();
        Ok(RunRecord {
            t,
            error: vec![e; 3],
            torque: vec![vec![1.0; n]; 3],
            d_true: vec![d; 3],
            d_hat: if s.controller == m::PD {
                vec![]
            } else {
                vec![dh; 3]
            },
            wall_time_s: 1e-3,
            control_time_s: None,
            steps: n,
        })
    }
    fn estimator_flops_per_step(&self, controller: &str) -> Option<[f64; 2]> {
        let reading = Self::is_reading(controller);
        let raw = controller == m::RAW;
        if !(reading || raw || controller == m::BOXCAR || controller == m::LSQ_PREDICT) {
            return None;
        }
        let cheap = match self.mode {
            Mode::MustLose => reading,
            _ => raw,
        };
        Some(if cheap { [0.0, 0.0] } else { [100.0, 100.0] })
    }
}
