//! Fair comparison of the servo observers (issue 20): offline replay of a recorded run, the
//! encoder-noise gain to T̂_L, the natural frequency, and a one-knob tuning sweep.
//!
//! Every observer is passive (it is not in the loop), so running it on the recorded encoder
//! samples y(k) and torques T_e(k) of a [`super::ServoRun`] gives bit for bit what it would
//! have estimated online. [`ObserverSpec`] names an observer and its one knob:
//!
//! | observer | knob | estimates |
//! |---|---|---|
//! | chain (44)–(48) | s | θ_m, ω_m, θ_l, ω_l, T_L (two-mass model) |
//! | Kalman ([`super::KalmanFilter`]) | q (T_L random-walk intensity) | θ_m, ω_m, θ_l, ω_l, T_L (two-mass model) |
//! | ESO ([`super::Eso`]) | ω_o | θ_m, ω_m, T_L (rigid model) |
//! | \[14\] stand-in ([`super::TvgDob`]) | L_∞ | θ_m, ω_m, T_L (rigid model) |
//!
//! **Scoring on what is estimated.** The rigid-model observers estimate the motor side only;
//! their load side is derived **through the model by static compliance**:
//! θ̂_l = θ̂_m − (T̂_L + b₂ω̂_m)/K_s (the static shaft deflection under the estimated load),
//! ω̂_l = ω̂_m (a static deflection has no rate). [`ObserverSpec::load_side`] says which.
//!
//! **Noise gain** ([`noise_gain`]): the RMS of T̂_L per unit RMS of white encoder noise,
//! √(Σₖ hₖ²) with hₖ the response of T̂_L to a unit impulse on y (u = 0), after a warm-up of
//! [`WARMUP_S`] s so the stand-in's time-varying gain has reached L_∞.
//!
//! **Natural frequency** ([`ObserverSpec::natural_frequency`]): the radius of the continuous
//! poles the knob places. Chain: the α-β-γ poles s, √s e^{±jφ} are a third-order Butterworth
//! pattern of radius ω_n = −ln(s)/T (the real pole s = e^{−ω_n T}); ESO: ω_o (triple pole);
//! stand-in: L_∞ with its α-β-γ filter at the chain's s. The Kalman filter's poles are not
//! placed by a radius, so it has none (`None`).
//!
//! **Tuning** ([`tune_log`]): minimise a cost over a log-spaced grid of the knob, then refine by
//! golden-section search in log-knob on the bracket around the grid minimum.

use super::eso::Eso;
use super::experiment::{EstimateTrace, ObserverErrors, ServoExperiment, ServoRun};
use super::kalman::{KalmanConfig, KalmanFilter};
use super::observer_chain::ObserverChain;
use super::plant::TwoMassParams;
use super::tvg_dob::{TvgDob, TvgDobConfig};
use super::ServoError;
use serde::Serialize;

/// Warm-up before the impulse of [`noise_gain`], s (10 stand-in gain time constants τ_L = 0.3 s).
pub const WARMUP_S: f64 = 3.0;
/// Length of the impulse response summed by [`noise_gain`], s.
pub const IMPULSE_S: f64 = 2.0;
/// Bisection steps of [`match_noise_gain`]: over a range of ≤ 32 nepers the knob is then fixed
/// to 32·2⁻⁴⁰ ≈ 3e-11 relative.
pub const BISECTIONS: usize = 40;

/// An observer and the value of its knob (module docs).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[serde(tag = "observer", rename_all = "snake_case")]
pub enum ObserverSpec {
    /// The chain (44)–(48) with design parameter s ∈ (0, 1).
    Chain {
        /// s.
        s: f64,
    },
    /// The steady-state Kalman filter.
    Kalman(KalmanConfig),
    /// Gao's ESO with bandwidth ω_o, rad/s.
    Eso {
        /// ω_o, rad/s.
        bandwidth: f64,
    },
    /// The \[14\] stand-in.
    TvgDob(TvgDobConfig),
}

enum Live {
    Chain(ObserverChain),
    Kalman(Box<KalmanFilter>),
    Eso(Eso),
    TvgDob(TvgDob),
}

impl Live {
    fn reset(&mut self, y: f64) {
        match self {
            Live::Chain(o) => o.reset(y),
            Live::Kalman(o) => o.reset(y),
            Live::Eso(o) => o.reset(y, 0.0, 0.0),
            Live::TvgDob(o) => o.reset(y),
        }
    }
    fn step(&mut self, y: f64, u: f64) {
        match self {
            Live::Chain(o) => o.step(y, u),
            Live::Kalman(o) => o.step(y, u),
            Live::Eso(o) => o.step(y, u),
            Live::TvgDob(o) => o.step(y, u),
        }
    }
    /// [θ̂_m, ω̂_m, θ̂_l, ω̂_l, T̂_L] with the load side of the module docs.
    fn estimate(&self, p: &TwoMassParams) -> [f64; 5] {
        let rigid = |q: f64, w: f64, tl: f64| [q, w, q - (tl + p.b2 * w) / p.ks, w, tl];
        match self {
            Live::Chain(o) => {
                let e = o.estimate();
                [
                    e.motor_position,
                    e.motor_velocity,
                    e.load_position,
                    e.load_velocity,
                    e.load_torque,
                ]
            }
            Live::Kalman(o) => o.state(),
            Live::Eso(o) => rigid(o.position(), o.velocity(), o.load_torque()),
            Live::TvgDob(o) => rigid(o.position(), o.velocity(), o.load_torque()),
        }
    }
}

impl ObserverSpec {
    /// A short name: `chain`, `kalman`, `eso`, `tvg-dob`.
    pub fn name(&self) -> &'static str {
        match self {
            ObserverSpec::Chain { .. } => "chain",
            ObserverSpec::Kalman(_) => "kalman",
            ObserverSpec::Eso { .. } => "eso",
            ObserverSpec::TvgDob(_) => "tvg-dob",
        }
    }

    /// How the load side is obtained: `"two-mass model"` or `"static compliance"` (module docs).
    pub fn load_side(&self) -> &'static str {
        match self {
            ObserverSpec::Chain { .. } | ObserverSpec::Kalman(_) => "two-mass model",
            _ => "static compliance",
        }
    }

    /// The knob's value (s, q, ω_o or L_∞).
    pub fn knob(&self) -> f64 {
        match self {
            ObserverSpec::Chain { s } => *s,
            ObserverSpec::Kalman(c) => c.load_torque_intensity,
            ObserverSpec::Eso { bandwidth } => *bandwidth,
            ObserverSpec::TvgDob(c) => c.l_inf,
        }
    }

    /// The same observer with the knob set to `v`.
    pub fn with_knob(&self, v: f64) -> Self {
        match *self {
            ObserverSpec::Chain { .. } => ObserverSpec::Chain { s: v },
            ObserverSpec::Kalman(c) => ObserverSpec::Kalman(KalmanConfig {
                load_torque_intensity: v,
                ..c
            }),
            ObserverSpec::Eso { .. } => ObserverSpec::Eso { bandwidth: v },
            ObserverSpec::TvgDob(c) => ObserverSpec::TvgDob(TvgDobConfig { l_inf: v, ..c }),
        }
    }

    /// The knob's name and unit, for reports.
    pub fn knob_name(&self) -> &'static str {
        match self {
            ObserverSpec::Chain { .. } => "s",
            ObserverSpec::Kalman(_) => "q [N^2 m^2/s]",
            ObserverSpec::Eso { .. } => "omega_o [rad/s]",
            ObserverSpec::TvgDob(_) => "L_inf [1/s]",
        }
    }

    /// The natural frequency of the module docs, rad/s (`None` for the Kalman filter).
    pub fn natural_frequency(&self, dt: f64) -> Option<f64> {
        match self {
            ObserverSpec::Chain { s } => Some(-s.ln() / dt),
            ObserverSpec::Eso { bandwidth } => Some(*bandwidth),
            ObserverSpec::TvgDob(c) => Some(c.l_inf),
            ObserverSpec::Kalman(_) => None,
        }
    }

    fn build(&self, p: &TwoMassParams, dt: f64) -> Result<Live, ServoError> {
        Ok(match *self {
            ObserverSpec::Chain { s } => Live::Chain(ObserverChain::new(p, s, dt)?),
            ObserverSpec::Kalman(c) => Live::Kalman(Box::new(KalmanFilter::new(p, c, dt)?)),
            ObserverSpec::Eso { bandwidth } => Live::Eso(Eso::for_plant(p, bandwidth, dt)?),
            ObserverSpec::TvgDob(c) => Live::TvgDob(TvgDob::new(p, c, dt)?),
        })
    }

    /// Replays the observer on a recorded run (module docs): reset at y(0), then step k with
    /// y(k) and T_e(k−1). `p` is the nominal model, `dt` the period.
    ///
    /// Errors: [`ServoError`] from the observer's construction.
    pub fn replay(
        &self,
        run: &ServoRun,
        p: &TwoMassParams,
        dt: f64,
    ) -> Result<EstimateTrace, ServoError> {
        let mut o = self.build(p, dt)?;
        let n = run.time.len();
        let mut tr = EstimateTrace::with_capacity(n);
        for k in 0..n {
            let y = run.measured_position[k];
            if k == 0 {
                o.reset(y);
            } else {
                o.step(y, run.electromagnetic_torque[k - 1]);
            }
            let [a, b, c, d, e] = o.estimate(p);
            tr.push(a, b, c, d, e);
        }
        Ok(tr)
    }

    /// Replay and RMS errors over the intervals of `exp` ([`EstimateTrace::summary`]).
    ///
    /// Errors: as [`ObserverSpec::replay`].
    pub fn errors(
        &self,
        run: &ServoRun,
        exp: &ServoExperiment,
    ) -> Result<ObserverErrors, ServoError> {
        Ok(self
            .replay(run, &exp.plant, exp.dt)?
            .summary(&run.truth, &run.time, exp))
    }
}

/// The encoder-noise gain to T̂_L of the module docs (N·m per rad of white encoder noise).
///
/// Errors: [`ServoError`] from the observer's construction.
pub fn noise_gain(spec: &ObserverSpec, p: &TwoMassParams, dt: f64) -> Result<f64, ServoError> {
    let mut o = spec.build(p, dt)?;
    o.reset(0.0);
    let warm = (WARMUP_S / dt).round() as usize;
    for _ in 0..warm {
        o.step(0.0, 0.0);
    }
    let base = o.estimate(p)[4];
    o.step(1.0, 0.0);
    let mut sum = (o.estimate(p)[4] - base).powi(2);
    for _ in 1..(IMPULSE_S / dt).round() as usize {
        o.step(0.0, 0.0);
        sum += (o.estimate(p)[4] - base).powi(2);
    }
    if sum.is_finite() {
        Ok(sum.sqrt())
    } else {
        Err(ServoError::Diverged { t: WARMUP_S })
    }
}

/// The knob value in [lo, hi] at which `spec`'s [`noise_gain`] equals `target`, by
/// bisection in log-knob (the gain increases with the knob for ESO, stand-in and Kalman, and
/// decreases with s for the chain; the direction is detected from the ends).
///
/// Errors: [`ServoError::InvalidParameter`] (`what` = "noise-gain target") when `target` is not
/// bracketed by the gains at the ends; errors of [`noise_gain`].
pub fn match_noise_gain(
    spec: &ObserverSpec,
    p: &TwoMassParams,
    dt: f64,
    target: f64,
    lo: f64,
    hi: f64,
) -> Result<f64, ServoError> {
    let g = |v: f64| noise_gain(&spec.with_knob(v), p, dt);
    let (glo, ghi) = (g(lo)?, g(hi)?);
    let increasing = ghi > glo;
    let bracketed = (glo - target) * (ghi - target) <= 0.0;
    if !bracketed {
        return Err(ServoError::InvalidParameter {
            what: "noise-gain target",
            value: target,
            allowed: "between the noise gains at the knob range's ends",
        });
    }
    let (mut a, mut b) = (lo.ln(), hi.ln());
    for _ in 0..BISECTIONS {
        let m = 0.5 * (a + b);
        let above = g(m.exp())? > target;
        if above == increasing {
            b = m;
        } else {
            a = m;
        }
    }
    Ok((0.5 * (a + b)).exp())
}

/// Result of [`tune_log`].
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Tuned {
    /// The minimising knob value.
    pub knob: f64,
    /// The cost there.
    pub cost: f64,
    /// True if the grid minimum was at an end of the range (the optimum may lie outside).
    pub at_edge: bool,
    /// Cost evaluations made.
    pub evaluations: usize,
}

/// Minimises `cost` over the knob range [lo, hi] (> 0): `grid` log-spaced points, then
/// golden-section search in ln(knob) on the two grid cells around the grid minimum, `refine`
/// iterations (each shrinks the bracket by 0.618). Non-finite costs count as +∞.
///
/// Errors: the first error of `cost`; [`ServoError::InvalidParameter`] for `lo`, `hi` not
/// 0 < lo < hi finite or `grid` < 3.
pub fn tune_log<F: FnMut(f64) -> Result<f64, ServoError>>(
    lo: f64,
    hi: f64,
    grid: usize,
    refine: usize,
    mut cost: F,
) -> Result<Tuned, ServoError> {
    if !(lo > 0.0 && hi > lo && hi.is_finite()) {
        return Err(ServoError::InvalidParameter {
            what: "tuning range",
            value: lo,
            allowed: "0 < lo < hi, finite",
        });
    }
    if grid < 3 {
        return Err(ServoError::InvalidParameter {
            what: "tuning grid",
            value: grid as f64,
            allowed: ">= 3 points",
        });
    }
    let mut evals = 0usize;
    let mut c = |x: f64| -> Result<f64, ServoError> {
        evals += 1;
        let v = cost(x.exp())?;
        Ok(if v.is_finite() { v } else { f64::INFINITY })
    };
    let (la, lb) = (lo.ln(), hi.ln());
    let step = (lb - la) / (grid - 1) as f64;
    let xs: Vec<f64> = (0..grid).map(|i| la + step * i as f64).collect();
    let mut best = (0usize, f64::INFINITY);
    for (i, &x) in xs.iter().enumerate() {
        let v = c(x)?;
        if v < best.1 {
            best = (i, v);
        }
    }
    let i = best.0;
    let at_edge = i == 0 || i == grid - 1;
    let (mut a, mut b) = (xs[i.saturating_sub(1)], xs[(i + 1).min(grid - 1)]);
    let (mut bx, mut bv) = (xs[i], best.1);
    let gr = 0.5 * (5f64.sqrt() - 1.0);
    let mut x1 = b - gr * (b - a);
    let mut x2 = a + gr * (b - a);
    let mut f1 = c(x1)?;
    let mut f2 = c(x2)?;
    for _ in 0..refine {
        if f1 < f2 {
            b = x2;
            x2 = x1;
            f2 = f1;
            x1 = b - gr * (b - a);
            f1 = c(x1)?;
        } else {
            a = x1;
            x1 = x2;
            f1 = f2;
            x2 = a + gr * (b - a);
            f2 = c(x2)?;
        }
    }
    for (x, v) in [(x1, f1), (x2, f2)] {
        if v < bv {
            (bx, bv) = (x, v);
        }
    }
    Ok(Tuned {
        knob: bx.exp(),
        cost: bv,
        at_edge,
        evaluations: evals,
    })
}
