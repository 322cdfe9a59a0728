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
    /// Max over the disturbed joints of the start-up overshoot ([`metrics::overshoot`]: the
    /// swing past zero, opposite to e(0)), rad.
    pub overshoot: f64,
    /// Disturbance-attributable window error (issue 15; C2's decisive metric), rad: over the
    /// disturbance window, per disturbed joint the RMS of δe(t) = e_case(t) − e_ref(t), the
    /// difference to the reference run (no disturbance) with the same seed, model mismatch and
    /// noise realisation, folded by RMS over the joints ([`attributable_error`]). `None` for
    /// the reference run itself or a run without its reference.
    pub attributable_error: Option<f64>,
    /// The reference run's own window RMS error over this case's window (same fold), rad —
    /// the part of [`RunMetrics::window_error`] the disturbance did not cause.
    pub reference_window_error: Option<f64>,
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
            overshoot: (0..k)
                .map(|j| metrics::overshoot(&self.t, &self.error[j], w.startup))
                .collect::<Result<Vec<f64>>>()?
                .into_iter()
                .fold(0.0, f64::max),
            attributable_error: None,
            reference_window_error: None,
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

/// The disturbance-attributable error of `case` against its reference run `reference` (same
/// seed and noise, no disturbance) over `w`: per joint j < `disturbed` the RMS over `w` of
/// δe_j = e_case,j − e_ref,j, then the RMS over those joints (SPEC §5 "how a verdict is
/// decided"; [`RunMetrics::attributable_error`]). Also returns the reference's own window RMS
/// error (same fold).
///
/// Why δe and not RMS(e_case) − RMS(e_ref) or |e_case| − |e_ref|: in the linearised loop
/// e_case = e_ref + G_{e←τd} τ_d exactly, so δe is the response to the disturbance alone (the
/// shared noise realisation and reference-tracking residual cancel sample by sample), and its
/// RMS is ≥ 0 and zero iff the disturbance has no effect. A difference of magnitudes can be
/// negative and rewards a controller whose reference residual happens to be cancelled by the
/// disturbance.
///
/// # Errors
/// Different time grids or joint counts; non-finite samples; an empty window.
pub fn attributable_error(
    case: &RunRecord,
    reference: &RunRecord,
    w: Window,
    disturbed: usize,
) -> Result<(f64, f64)> {
    if case.t != reference.t {
        return Err(ValidationError::LengthMismatch {
            what: "reference run time grid".into(),
            got: reference.t.len(),
            expected: case.t.len(),
        });
    }
    let n = case.joints();
    if reference.joints() != n || n == 0 {
        return Err(ValidationError::LengthMismatch {
            what: "reference run joints".into(),
            got: reference.joints(),
            expected: n,
        });
    }
    let k = disturbed.clamp(1, n);
    let mut attr = Vec::with_capacity(k);
    let mut base = Vec::with_capacity(k);
    for j in 0..k {
        let d: Vec<f64> = case.error[j]
            .iter()
            .zip(&reference.error[j])
            .map(|(a, b)| a - b)
            .collect();
        attr.push(metrics::rms_in(&case.t, &d, w)?);
        base.push(metrics::rms_in(&reference.t, &reference.error[j], w)?);
    }
    Ok((metrics::rms_of(&attr)?, metrics::rms_of(&base)?))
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
        band: metrics::SettlingBand::TEN_PERCENT,
    })
}
