//! Closed-loop metrics on plain sample slices (so they work with whatever recording the
//! controller crate exposes): RMS / max tracking error over the whole run, the start-up interval
//! and the disturbance window; disturbance-estimation RMS error against the true D; settling
//! time after start-up; control effort; chattering; cost per step.
//!
//! # Conventions
//! * A signal is a slice `x` sampled at the times `t` (same length, `t` strictly increasing,
//!   all samples finite — anything else is an error, never a panic).
//! * A [`Window`] is the half-open interval `[start, end)` in seconds; a metric "in a window"
//!   uses exactly the samples with `start <= t_k < end`. [`Window::ALL`] selects every sample.
//! * RMS is the root of the arithmetic mean of the squared samples in the window (the control
//!   loop samples uniformly, so this equals the time-RMS).
//! * **Settling time** ([`settling_time`]): with `e₀ = |e(t_first)|` the error at the first sample
//!   of the search window and the band `b = max(rel · e₀, abs)`, the settling time is
//!   `t_s − t_first`, where `t_s` is the first sample after the *last* sample in the search
//!   window with `|e| > b`. It is `Some(0)` if the error never leaves the band, and `None`
//!   ("did not settle") if the last sample of the search window is still outside the band. The
//!   search window should end before any disturbance starts, so only the start-up transient
//!   counts. Default band: 2 % of the initial error, floor 1e-4 rad ([`SettlingBand::DEFAULT`]).
//! * **Convergence time** ([`convergence_time`]): time until |e| first falls to 10 % of |e₀|
//!   (first entry; the offset is removed even if a residual larger than the band remains).
//! * **Effort**: RMS torque over the window, and the energy-like integral ∫τ² dt (trapezoid rule).
//! * **Chattering**: total variation Σ|τ_{k+1} − τ_k| over the window, also reported per second.

use crate::error::{Result, ValidationError};
use serde::Serialize;

/// A half-open time window `[start, end)` in seconds.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Window {
    /// Start time, s (inclusive).
    pub start: f64,
    /// End time, s (exclusive).
    pub end: f64,
}

impl Window {
    /// Every sample.
    pub const ALL: Window = Window {
        start: f64::NEG_INFINITY,
        end: f64::INFINITY,
    };

    /// A window `[start, end)`; errors if `start` or `end` is NaN or `start >= end`.
    pub fn new(start: f64, end: f64) -> Result<Self> {
        if start.is_nan() || end.is_nan() || start >= end {
            return Err(ValidationError::BadWindow {
                start,
                end,
                reason: "need start < end".into(),
            });
        }
        Ok(Self { start, end })
    }

    /// Whether `t` is inside the window.
    pub fn contains(&self, t: f64) -> bool {
        self.start <= t && t < self.end
    }

    /// The boolean mask of the samples of `t` inside the window.
    pub fn mask(&self, t: &[f64]) -> Vec<bool> {
        t.iter().map(|&x| self.contains(x)).collect()
    }

    /// The index range of the samples inside the window (`t` increasing), or an error if the
    /// window holds no sample.
    pub fn range(&self, t: &[f64]) -> Result<std::ops::Range<usize>> {
        let lo = t.partition_point(|&x| x < self.start);
        let hi = t.partition_point(|&x| x < self.end);
        if lo >= hi {
            return Err(ValidationError::BadWindow {
                start: self.start,
                end: self.end,
                reason: "holds no sample".into(),
            });
        }
        Ok(lo..hi)
    }
}

/// Checks that `t` is non-empty, finite and strictly increasing.
pub fn check_time(t: &[f64]) -> Result<()> {
    // One branch-free pass decides (every metric re-checks the same time vector); only a bad
    // vector takes the checks below, which name the first offending sample.
    let mut ok = t.first().is_some_and(|t0| t0.is_finite());
    for k in 1..t.len() {
        ok &= (t[k] > t[k - 1]) & t[k].is_finite();
    }
    if ok {
        return Ok(());
    }
    check_finite("time vector", t)?;
    for k in 1..t.len() {
        if t[k] <= t[k - 1] {
            return Err(ValidationError::TimeNotIncreasing {
                index: k,
                value: t[k],
            });
        }
    }
    Ok(())
}

fn check_finite(what: &str, x: &[f64]) -> Result<()> {
    if x.is_empty() {
        return Err(ValidationError::EmptySignal { what: what.into() });
    }
    if let Some((index, &value)) = x.iter().enumerate().find(|(_, v)| !v.is_finite()) {
        return Err(ValidationError::NonFinite {
            what: what.into(),
            index,
            value,
        });
    }
    Ok(())
}

/// Checks `x` against the time vector `t` (same length, finite).
pub fn check_signal(what: &str, t: &[f64], x: &[f64]) -> Result<()> {
    if x.len() != t.len() {
        return Err(ValidationError::LengthMismatch {
            what: what.into(),
            got: x.len(),
            expected: t.len(),
        });
    }
    check_finite(what, x)
}

/// RMS of `x` over the samples of `t` inside `w`.
pub fn rms_in(t: &[f64], x: &[f64], w: Window) -> Result<f64> {
    check_time(t)?;
    check_signal("signal", t, x)?;
    let r = w.range(t)?;
    let n = r.len() as f64;
    Ok((x[r].iter().map(|v| v * v).sum::<f64>() / n).sqrt())
}

/// Maximum of |x| over the samples of `t` inside `w`.
pub fn max_abs_in(t: &[f64], x: &[f64], w: Window) -> Result<f64> {
    check_time(t)?;
    check_signal("signal", t, x)?;
    let r = w.range(t)?;
    Ok(x[r].iter().fold(0.0_f64, |m, v| m.max(v.abs())))
}

/// RMS of the estimation error `estimate − truth` over the samples inside `w`.
pub fn estimation_rms_in(t: &[f64], truth: &[f64], estimate: &[f64], w: Window) -> Result<f64> {
    check_time(t)?;
    check_signal("true disturbance", t, truth)?;
    check_signal("disturbance estimate", t, estimate)?;
    let r = w.range(t)?;
    let n = r.len() as f64;
    let ss: f64 = r.map(|k| (estimate[k] - truth[k]).powi(2)).sum();
    Ok((ss / n).sqrt())
}

/// ∫ x² dt over the samples inside `w` (trapezoid rule; 0 for a single sample).
pub fn integral_sq_in(t: &[f64], x: &[f64], w: Window) -> Result<f64> {
    check_time(t)?;
    check_signal("signal", t, x)?;
    let r = w.range(t)?;
    let (a, b) = (r.start, r.end);
    Ok((a + 1..b)
        .map(|k| 0.5 * (x[k] * x[k] + x[k - 1] * x[k - 1]) * (t[k] - t[k - 1]))
        .sum())
}

/// Total variation Σ|x_{k+1} − x_k| over the samples inside `w`.
pub fn total_variation_in(t: &[f64], x: &[f64], w: Window) -> Result<f64> {
    check_time(t)?;
    check_signal("signal", t, x)?;
    let r = w.range(t)?;
    Ok((r.start + 1..r.end).map(|k| (x[k] - x[k - 1]).abs()).sum())
}

/// The settling band `b = max(rel · |e₀|, abs)` (module docs).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct SettlingBand {
    /// Fraction of the initial error, ≥ 0.
    pub rel: f64,
    /// Absolute floor of the band (signal units), ≥ 0.
    pub abs: f64,
}

impl SettlingBand {
    /// 2 % of the initial error with a 1e-4 floor.
    pub const DEFAULT: SettlingBand = SettlingBand {
        rel: 0.02,
        abs: 1e-4,
    };

    /// The start-up band of claim C3 (issue 15): 10 % of the initial error with a 1e-4 floor
    /// (the floor keeps a run that starts on the reference from needing |e| = 0).
    pub const TEN_PERCENT: SettlingBand = SettlingBand {
        rel: 0.10,
        abs: 1e-4,
    };

    /// A band; errors unless `rel`, `abs` are finite, ≥ 0 and not both 0.
    pub fn new(rel: f64, abs: f64) -> Result<Self> {
        for (name, v) in [("settling rel", rel), ("settling abs", abs)] {
            if !(v.is_finite() && v >= 0.0) {
                return Err(ValidationError::BadParameter {
                    name: name.into(),
                    value: v,
                    allowed: "finite and >= 0".into(),
                });
            }
        }
        if rel == 0.0 && abs == 0.0 {
            return Err(ValidationError::BadParameter {
                name: "settling band".into(),
                value: 0.0,
                allowed: "rel > 0 or abs > 0".into(),
            });
        }
        Ok(Self { rel, abs })
    }
}

/// Settling time of `e` within the search window `w` (module docs for the exact rule).
/// `Ok(None)` means the error had not settled by the end of the window.
pub fn settling_time(t: &[f64], e: &[f64], w: Window, band: SettlingBand) -> Result<Option<f64>> {
    check_time(t)?;
    check_signal("tracking error", t, e)?;
    let r = w.range(t)?;
    let b = (band.rel * e[r.start].abs()).max(band.abs);
    let last_out = r.clone().rev().find(|&k| e[k].abs() > b);
    Ok(match last_out {
        None => Some(0.0),
        Some(k) if k + 1 >= r.end => None,
        Some(k) => Some(t[k + 1] - t[r.start]),
    })
}

/// Convergence time of `e` within the search window `w`: the time from the first sample until
/// |e| first enters the band `rel · |e₀|` (e₀ the error at the first sample), `Some(0)` if it
/// starts inside, `None` if it never enters within the window. Unlike [`settling_time`] it does
/// not require the error to stay inside: it measures how fast the start-up offset is removed
/// even when a tracking residual larger than the band remains.
pub fn convergence_time(t: &[f64], e: &[f64], w: Window, rel: f64) -> Result<Option<f64>> {
    check_time(t)?;
    check_signal("tracking error", t, e)?;
    if !(rel.is_finite() && rel > 0.0) {
        return Err(ValidationError::BadParameter {
            name: "convergence rel".into(),
            value: rel,
            allowed: "finite and > 0".into(),
        });
    }
    let r = w.range(t)?;
    let b = rel * e[r.start].abs();
    Ok(r.clone()
        .find(|&k| e[k].abs() <= b)
        .map(|k| t[k] - t[r.start]))
}

/// Overshoot of the start-up transient in the search window `w`: how far the error swings
/// past zero, to the side opposite its initial value, max_{t ∈ w} max(0, −sign(e₀)·e(t)), e₀ the
/// error at the window's first sample (the classic step-response overshoot, in signal units; a
/// monotone decay has none). With e₀ = 0 every excursion counts: max |e|.
///
/// # Errors
/// An empty window; non-finite samples; bad time grid.
pub fn overshoot(t: &[f64], e: &[f64], w: Window) -> Result<f64> {
    check_time(t)?;
    check_signal("tracking error", t, e)?;
    let r = w.range(t)?;
    let e0 = e[r.start];
    let side = if e0 > 0.0 {
        -1.0
    } else if e0 < 0.0 {
        1.0
    } else {
        0.0
    };
    Ok(e[r].iter().fold(0.0, |m: f64, &v| {
        m.max(if side == 0.0 { v.abs() } else { side * v })
    }))
}

/// The windows the per-joint metrics use.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct MetricWindows {
    /// The start-up interval (also the settling-time search window).
    pub startup: Window,
    /// The disturbance window.
    pub disturbance: Window,
    /// The settling band.
    pub band: SettlingBand,
}

/// One joint's signals, sample-aligned with `t`.
#[derive(Debug, Clone, Copy)]
pub struct JointSignals<'a> {
    /// Sample times, s.
    pub t: &'a [f64],
    /// Tracking error q_d − q (or q − q_d; only |e| is used), rad.
    pub error: &'a [f64],
    /// Applied torque τ, N·m.
    pub torque: &'a [f64],
    /// True lumped disturbance D, if recorded.
    pub d_true: Option<&'a [f64]>,
    /// Its estimate D̂, if the controller has one.
    pub d_hat: Option<&'a [f64]>,
}

/// Per-joint metrics of one run (see the module docs for every definition).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct JointMetrics {
    /// RMS tracking error over the whole run.
    pub rms_error: f64,
    /// Max |e| over the whole run.
    pub max_error: f64,
    /// RMS error in the start-up interval.
    pub startup_rms_error: f64,
    /// Max |e| in the start-up interval.
    pub startup_max_error: f64,
    /// RMS error in the disturbance window.
    pub window_rms_error: f64,
    /// Max |e| in the disturbance window.
    pub window_max_error: f64,
    /// RMS of D̂ − D over the whole run (None without an estimate).
    pub estimation_rms_error: Option<f64>,
    /// RMS of D̂ − D in the disturbance window.
    pub window_estimation_rms_error: Option<f64>,
    /// Settling time after start-up, s (None: did not settle within the start-up interval).
    pub settling_time_s: Option<f64>,
    /// Time until |e| first falls to 10 % of |e(0)|, s ([`convergence_time`]; None: never in
    /// the start-up interval).
    pub convergence_time_s: Option<f64>,
    /// RMS torque over the whole run.
    pub effort_rms: f64,
    /// ∫τ² dt over the whole run.
    pub effort_integral: f64,
    /// Total variation of τ over the whole run.
    pub chattering: f64,
    /// Total variation of τ per second.
    pub chattering_per_s: f64,
}

/// Computes [`JointMetrics`] for one joint.
pub fn joint_metrics(s: &JointSignals<'_>, w: &MetricWindows) -> Result<JointMetrics> {
    let t = s.t;
    check_time(t)?;
    check_signal("tracking error", t, s.error)?;
    check_signal("torque", t, s.torque)?;
    let (est, west) = match (s.d_true, s.d_hat) {
        (Some(d), Some(h)) => (
            Some(estimation_rms_in(t, d, h, Window::ALL)?),
            Some(estimation_rms_in(t, d, h, w.disturbance)?),
        ),
        _ => (None, None),
    };
    let duration = (t[t.len() - 1] - t[0]).max(f64::MIN_POSITIVE);
    let tv = total_variation_in(t, s.torque, Window::ALL)?;
    Ok(JointMetrics {
        rms_error: rms_in(t, s.error, Window::ALL)?,
        max_error: max_abs_in(t, s.error, Window::ALL)?,
        startup_rms_error: rms_in(t, s.error, w.startup)?,
        startup_max_error: max_abs_in(t, s.error, w.startup)?,
        window_rms_error: rms_in(t, s.error, w.disturbance)?,
        window_max_error: max_abs_in(t, s.error, w.disturbance)?,
        estimation_rms_error: est,
        window_estimation_rms_error: west,
        settling_time_s: settling_time(t, s.error, w.startup, w.band)?,
        convergence_time_s: convergence_time(t, s.error, w.startup, 0.1)?,
        effort_rms: rms_in(t, s.torque, Window::ALL)?,
        effort_integral: integral_sq_in(t, s.torque, Window::ALL)?,
        chattering: tv,
        chattering_per_s: tv / duration,
    })
}

/// Wall-clock cost per control step, s: `total_s / steps` (errors on 0 steps or a negative or
/// non-finite time). The timing itself is done by the caller.
pub fn cost_per_step(total_s: f64, steps: usize) -> Result<f64> {
    if steps == 0 {
        return Err(ValidationError::BadParameter {
            name: "steps".into(),
            value: 0.0,
            allowed: ">= 1".into(),
        });
    }
    if !(total_s.is_finite() && total_s >= 0.0) {
        return Err(ValidationError::BadParameter {
            name: "total time".into(),
            value: total_s,
            allowed: "finite and >= 0".into(),
        });
    }
    Ok(total_s / steps as f64)
}

/// Root of the mean of squares of several values (used to fold per-joint RMS values into one
/// number per run: the RMS over joints of the per-joint RMS).
pub fn rms_of(values: &[f64]) -> Result<f64> {
    check_finite("values", values)?;
    Ok((values.iter().map(|v| v * v).sum::<f64>() / values.len() as f64).sqrt())
}

/// Extracts column `j` of row-major samples (`rows[k][j]`), or an error if a row is too short.
pub fn column(rows: &[Vec<f64>], j: usize) -> Result<Vec<f64>> {
    rows.iter()
        .enumerate()
        .map(|(k, r)| {
            r.get(j).copied().ok_or(ValidationError::LengthMismatch {
                what: format!("row {k}"),
                got: r.len(),
                expected: j + 1,
            })
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn grid(n: usize, dt: f64) -> Vec<f64> {
        (0..n).map(|k| k as f64 * dt).collect()
    }

    #[test]
    fn rms_and_max_of_a_sine_over_whole_periods() {
        let t = grid(1000, 1e-3);
        let x: Vec<f64> = t
            .iter()
            .map(|&s| 2.0 * (2.0 * std::f64::consts::PI * 5.0 * s).sin())
            .collect();
        let r = rms_in(&t, &x, Window::ALL).unwrap();
        assert!((r - 2.0 / 2f64.sqrt()).abs() < 1e-9, "{r}");
        let m = max_abs_in(&t, &x, Window::ALL).unwrap();
        assert!((m - 2.0).abs() < 1e-3);
    }

    #[test]
    fn window_selects_half_open_interval() {
        let t = grid(10, 1.0);
        let x: Vec<f64> = t.clone();
        let w = Window::new(2.0, 5.0).unwrap();
        assert_eq!(w.range(&t).unwrap(), 2..5);
        assert_eq!(max_abs_in(&t, &x, w).unwrap(), 4.0);
        assert_eq!(w.mask(&t).iter().filter(|b| **b).count(), 3);
        assert!(Window::new(5.0, 5.0).is_err());
        assert!(Window::new(20.0, 30.0).unwrap().range(&t).is_err());
    }

    #[test]
    fn estimation_error_and_integrals() {
        let t = grid(11, 0.1);
        let d = vec![1.0; 11];
        let h = vec![1.5; 11];
        assert!((estimation_rms_in(&t, &d, &h, Window::ALL).unwrap() - 0.5).abs() < 1e-15);
        // ∫ 1² dt over [0, 1] = 1.
        assert!((integral_sq_in(&t, &d, Window::ALL).unwrap() - 1.0).abs() < 1e-12);
        let saw: Vec<f64> = (0..11)
            .map(|k| if k % 2 == 0 { 1.0 } else { -1.0 })
            .collect();
        assert_eq!(total_variation_in(&t, &saw, Window::ALL).unwrap(), 20.0);
    }

    #[test]
    fn settling_time_of_an_exponential_matches_the_analytic_value() {
        // e = 0.05 exp(-t/τ): leaves the 2 % band for the last time at t = τ ln 50.
        let dt = 1e-4;
        let t = grid(20_000, dt);
        let tau = 0.1;
        let e: Vec<f64> = t.iter().map(|&s| 0.05 * (-s / tau).exp()).collect();
        let w = Window::new(0.0, 2.0).unwrap();
        let ts = settling_time(&t, &e, w, SettlingBand::new(0.02, 0.0).unwrap())
            .unwrap()
            .unwrap();
        let exact = tau * 50f64.ln();
        assert!((ts - exact).abs() <= 2.0 * dt, "{ts} vs {exact}");
    }

    #[test]
    fn overshoot_is_the_swing_past_zero() {
        // e = 0.05 → 0 linearly over 0.1 s, then a swing to −0.02 and back: overshoot 20 mrad
        // (not the initial 50 mrad); the mirror image gives the same; a monotone decay none.
        let t = grid(1001, 1e-3);
        let e: Vec<f64> = t
            .iter()
            .map(|&x| {
                if x <= 0.1 {
                    0.05 * (1.0 - x / 0.1)
                } else {
                    -0.02 * (std::f64::consts::PI * (x - 0.1) / 0.4).sin().max(0.0)
                }
            })
            .collect();
        let w = Window::new(0.0, 1.0).unwrap();
        let o = overshoot(&t, &e, w).unwrap();
        assert!((o - 0.02).abs() < 1e-6, "{o}");
        let neg: Vec<f64> = e.iter().map(|v| -v).collect();
        assert_eq!(overshoot(&t, &neg, w).unwrap(), o);
        let decay: Vec<f64> = t.iter().map(|x| 0.05 * (-x / 0.1).exp()).collect();
        assert_eq!(overshoot(&t, &decay, w).unwrap(), 0.0);
        // e0 = 0: any excursion.
        let mut z = e.clone();
        z[0] = 0.0;
        assert!((overshoot(&t, &z, w).unwrap() - 0.05 * 0.99).abs() < 1e-12);
        assert!(overshoot(&t, &e, Window::new(5.0, 6.0).unwrap()).is_err());
    }

    #[test]
    fn convergence_time_is_the_first_entry() {
        let t = grid(100, 0.01);
        let w = Window::new(0.0, 1.0).unwrap();
        // Linear from -0.05 through 0 to +0.05: enters |e| <= 0.005 at e = -0.005.
        let e: Vec<f64> = t.iter().map(|s| -0.05 + 0.1 * s).collect();
        let c = convergence_time(&t, &e, w, 0.1).unwrap().unwrap();
        assert!((c - 0.45).abs() < 0.011, "{c}");
        assert_eq!(convergence_time(&t, &vec![1.0; 100], w, 0.1).unwrap(), None);
        assert!(convergence_time(&t, &e, w, 0.0).is_err());
    }

    #[test]
    fn settling_time_edge_cases() {
        let t = grid(100, 0.01);
        let w = Window::new(0.0, 1.0).unwrap();
        let band = SettlingBand::new(0.02, 1e-3).unwrap();
        // Always inside the band (the band is relative to e0 = 0 → abs floor).
        let small = vec![1e-4; 100];
        assert_eq!(settling_time(&t, &small, w, band).unwrap(), Some(0.0));
        // Still outside at the end: did not settle.
        let grows: Vec<f64> = t.iter().map(|s| 0.01 + s).collect();
        assert_eq!(settling_time(&t, &grows, w, band).unwrap(), None);
        // A late excursion resets the settling time.
        let mut e: Vec<f64> = t.iter().map(|&s| 0.05 * (-s / 0.01).exp()).collect();
        e[70] = 0.01;
        let ts = settling_time(&t, &e, w, band).unwrap().unwrap();
        assert!((ts - 0.71).abs() < 1e-12, "{ts}");
    }

    #[test]
    fn bad_input_is_an_error_not_a_panic() {
        let t = grid(5, 1.0);
        assert!(rms_in(&t, &[1.0; 4], Window::ALL).is_err());
        assert!(rms_in(&t, &[1.0, 2.0, f64::NAN, 0.0, 0.0], Window::ALL).is_err());
        assert!(rms_in(&[0.0, 1.0, 1.0], &[1.0; 3], Window::ALL).is_err());
        assert!(rms_in(&[], &[], Window::ALL).is_err());
        assert!(SettlingBand::new(-0.1, 0.0).is_err());
        assert!(SettlingBand::new(0.0, 0.0).is_err());
        assert!(cost_per_step(1.0, 0).is_err());
        assert!(column(&[vec![1.0], vec![]], 0).is_err());
    }

    #[test]
    fn joint_metrics_assembles_every_field() {
        let t = grid(1000, 0.01); // 0..10 s
        let e: Vec<f64> = t
            .iter()
            .map(|&s| 0.05 * (-s / 0.2).exp() + if (6.0..8.0).contains(&s) { 0.01 } else { 0.0 })
            .collect();
        let tau: Vec<f64> = t
            .iter()
            .map(|&s| if (6.0..8.0).contains(&s) { 3.0 } else { 1.0 })
            .collect();
        let d = vec![0.0; 1000];
        let dh = vec![0.1; 1000];
        let w = MetricWindows {
            startup: Window::new(0.0, 2.0).unwrap(),
            disturbance: Window::new(6.0, 8.0).unwrap(),
            band: SettlingBand::DEFAULT,
        };
        let m = joint_metrics(
            &JointSignals {
                t: &t,
                error: &e,
                torque: &tau,
                d_true: Some(&d),
                d_hat: Some(&dh),
            },
            &w,
        )
        .unwrap();
        assert!(m.window_rms_error > 0.0099 && m.window_rms_error < 0.0101);
        assert!(m.startup_max_error == 0.05);
        assert!((m.estimation_rms_error.unwrap() - 0.1).abs() < 1e-12);
        assert_eq!(m.chattering, 4.0);
        let ts = m.settling_time_s.unwrap();
        assert!((ts - 0.2 * 50f64.ln()).abs() < 0.011, "{ts}");
    }

    #[test]
    fn a_bad_time_vector_is_named_at_its_first_offending_sample() {
        let t = grid(1000, 1e-3);
        assert!(check_time(&t).is_ok());
        assert!(check_time(&t[..1]).is_ok());
        assert!(matches!(
            check_time(&[]),
            Err(ValidationError::EmptySignal { .. })
        ));
        for (k, v) in [
            (0, f64::NAN),
            (500, f64::INFINITY),
            (999, f64::NEG_INFINITY),
        ] {
            let mut b = t.clone();
            b[k] = v;
            b[700] = b[699]; // also not increasing, later: the non-finite sample is named
            match check_time(&b) {
                Err(ValidationError::NonFinite { index, .. }) => assert_eq!(index, k),
                other => panic!("sample {k} = {v}: {other:?}"),
            }
        }
        for k in [1, 400, 999] {
            let mut b = t.clone();
            b[k] = b[k - 1]; // equal: not strictly increasing
            match check_time(&b) {
                Err(ValidationError::TimeNotIncreasing { index, .. }) => assert_eq!(index, k),
                other => panic!("repeat at {k}: {other:?}"),
            }
            let mut c = t.clone();
            c[k] = c[k - 1] - 1e-3; // decreasing
            match check_time(&c) {
                Err(ValidationError::TimeNotIncreasing { index, .. }) => assert_eq!(index, k),
                other => panic!("decrease at {k}: {other:?}"),
            }
        }
    }
}
