//! The closed-loop data the suite analyses, independent of how the controller crate records
//! it: one run as per-joint columns sampled at the control instants.

use crate::error::{Result, ValidationError};
use crate::metrics::{self, JointMetrics, JointSignals, MetricWindows, Window};
use serde::Serialize;

/// One closed-loop run, columns per joint (`error[j][k]` is joint j at time `t[k]`).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct RunRecord {
    /// Control instants, s.
    pub t: Vec<f64>,
    /// Tracking error q_d − q per joint, rad.
    pub error: Vec<Vec<f64>>,
    /// Applied torque per joint, N·m.
    pub torque: Vec<Vec<f64>>,
    /// True lumped disturbance D per joint (in the units the estimate uses).
    pub d_true: Vec<Vec<f64>>,
    /// Its estimate D̂ per joint (empty when the controller has none).
    pub d_hat: Vec<Vec<f64>>,
    /// Wall time of the run, s (measured by the runner; only for C8).
    pub wall_time_s: f64,
    /// Wall time spent in the controller/estimator alone, s, if the runner can separate it.
    pub control_time_s: Option<f64>,
    /// Control steps simulated.
    pub steps: usize,
}

/// The per-run numbers the claims use.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RunMetrics {
    /// Per-joint metrics.
    pub joints: Vec<JointMetrics>,
    /// RMS over the disturbed joints of their window RMS tracking error, rad.
    pub window_error: f64,
    /// RMS over the disturbed joints of their whole-run RMS tracking error, rad.
    pub rms_error: f64,
    /// Max over the disturbed joints of |e| in the window, rad.
    pub window_max_error: f64,
    /// RMS over the disturbed joints of their start-up RMS error, rad.
    pub startup_error: f64,
    /// Max over the disturbed joints of the settling time, s; `None` if one did not settle.
    pub settling_time_s: Option<f64>,
    /// Max over the disturbed joints of the convergence time (10 % of |e(0)|), s; `None` if one
    /// never got there.
    pub convergence_time_s: Option<f64>,
    /// RMS over the disturbed joints of the window estimation error (None without D̂).
    pub window_estimation_error: Option<f64>,
    /// RMS over the disturbed joints of the whole-run estimation error.
    pub estimation_error: Option<f64>,
    /// Sum over joints of ∫τ² dt.
    pub effort: f64,
    /// Sum over joints of the total variation of τ per second.
    pub chattering_per_s: f64,
    /// Wall time per control step, s.
    pub cost_per_step_s: f64,
    /// Controller-only time per step, s, when known.
    pub control_cost_per_step_s: Option<f64>,
}

impl RunRecord {
    /// Number of joints.
    pub fn joints(&self) -> usize {
        self.error.len()
    }

    /// Computes [`RunMetrics`], folding the first `disturbed` joints (SPEC §4: joints 1–3).
    pub fn metrics(&self, w: &MetricWindows, disturbed: usize) -> Result<RunMetrics> {
        let n = self.joints();
        if n == 0 || self.torque.len() != n {
            return Err(ValidationError::LengthMismatch {
                what: "torque columns".into(),
                got: self.torque.len(),
                expected: n,
            });
        }
        let has_est = !self.d_hat.is_empty();
        if has_est && (self.d_hat.len() != n || self.d_true.len() != n) {
            return Err(ValidationError::LengthMismatch {
                what: "disturbance columns".into(),
                got: self.d_hat.len().min(self.d_true.len()),
                expected: n,
            });
        }
        let joints: Vec<JointMetrics> = (0..n)
            .map(|j| {
                metrics::joint_metrics(
                    &JointSignals {
                        t: &self.t,
                        error: &self.error[j],
                        torque: &self.torque[j],
                        d_true: has_est.then(|| self.d_true[j].as_slice()),
                        d_hat: has_est.then(|| self.d_hat[j].as_slice()),
                    },
                    w,
                )
            })
            .collect::<Result<_>>()?;
        let k = disturbed.clamp(1, n);
        let fold = |f: &dyn Fn(&JointMetrics) -> f64| -> Result<f64> {
            metrics::rms_of(&joints[..k].iter().map(f).collect::<Vec<_>>())
        };
        let fold_opt = |f: &dyn Fn(&JointMetrics) -> Option<f64>| -> Result<Option<f64>> {
            let v: Option<Vec<f64>> = joints[..k].iter().map(f).collect();
            v.map(|v| metrics::rms_of(&v)).transpose()
        };
        let settle: Option<Vec<f64>> = joints[..k].iter().map(|m| m.settling_time_s).collect();
        let conv: Option<Vec<f64>> = joints[..k].iter().map(|m| m.convergence_time_s).collect();
        Ok(RunMetrics {
            window_error: fold(&|m| m.window_rms_error)?,
            rms_error: fold(&|m| m.rms_error)?,
            window_max_error: joints[..k]
                .iter()
                .map(|m| m.window_max_error)
                .fold(0.0, f64::max),
            startup_error: fold(&|m| m.startup_rms_error)?,
            settling_time_s: settle.map(|v| v.into_iter().fold(0.0, f64::max)),
            convergence_time_s: conv.map(|v| v.into_iter().fold(0.0, f64::max)),
            window_estimation_error: fold_opt(&|m| m.window_estimation_rms_error)?,
            estimation_error: fold_opt(&|m| m.estimation_rms_error)?,
            effort: joints.iter().map(|m| m.effort_integral).sum(),
            chattering_per_s: joints.iter().map(|m| m.chattering_per_s).sum(),
            cost_per_step_s: metrics::cost_per_step(self.wall_time_s, self.steps.max(1))?,
            control_cost_per_step_s: self
                .control_time_s
                .map(|c| metrics::cost_per_step(c, self.steps.max(1)))
                .transpose()?,
            joints,
        })
    }
}

/// The metric windows of a disturbance case: start-up `[0, startup_end)`, disturbance
/// `[t0, t1 + recovery)` (the pulse support plus a recovery tail, clipped to the horizon).
pub fn windows(
    startup_end: f64,
    dist: [f64; 2],
    recovery: f64,
    horizon: f64,
) -> Result<MetricWindows> {
    Ok(MetricWindows {
        startup: Window::new(0.0, startup_end)?,
        disturbance: Window::new(dist[0], (dist[1] + recovery).min(horizon + 1e-9))?,
        band: metrics::SettlingBand::DEFAULT,
    })
}
