//! The two-mass servo joint of the paper's sections 3.3 and 4.3 (SPEC §3 last bullet, §4, §5 C4/C5).
//!
//! * [`plant`] — the two-mass plant (motor J₁, b₁; load J₂, b₂; shaft K_s, c_s), integrated with
//!   RK4 at a step finer than the observer step: [`TwoMassParams`], [`TwoMassPlant`].
//! * [`observer_chain`] — the paper's observer chain (44)–(48): motor-side α-β-γ with known input,
//!   T̂_s from (45), the shaft equation (48) by exact (ZOH) discretisation, load-side α-β-γ with
//!   known input, T̂_L from (47): [`ObserverChain`].
//! * [`eso`] — the baseline: Gao's bandwidth-tuned linear extended-state observer, discretised as a
//!   current estimator with the continuous poles −ω_o mapped to z = e^{−ω_o T}: [`Eso`].
//! * [`tvg_dob`] — a second baseline, a labelled **stand-in** for \[14\]: a time-varying-gain
//!   disturbance observer on the rigid model: [`TvgDob`].
//! * [`kalman`] — the optimal linear baseline (issue 20): a steady-state Kalman filter on the
//!   two-mass model with T_L a random walk, its Riccati equation solved by [`kalman::dare`]:
//!   [`KalmanFilter`].
//! * [`compare`] — fair comparison (issue 20): offline replay of a recorded run, each observer
//!   scored on what it estimates, the encoder-noise gain to T̂_L, natural frequency, and a
//!   one-knob tuning sweep: [`ObserverSpec`], [`noise_gain`], [`tune_log`].
//! * [`noise`] — seeded band-limited torque noise (multisine) and encoder noise.
//! * [`experiment`] — the C4/C5 experiment: start-up from rest, a load-torque pulse, optional
//!   vibration noise; [`run`] returns time series and RMS summaries of both observers.
//!
//! Entry points for claims C4/C5: `run(&ServoExperiment::c4())` and
//! `run(&ServoExperiment::c5())` → [`ServoRun`] (time series of truth and of both observers, and
//! an [`ErrorSummary`] of RMS errors over the whole run, the start-up interval and the
//! disturbance window). A [`ServoRun`] also records the encoder samples and torques the
//! observers saw, so further estimators can be evaluated offline on the same data.
//!
//! All torques are **motor-referred** (N·m at the motor shaft), all angles are motor-side radians
//! (load angle × gear ratio), see [`TwoMassParams`]. Errors are [`ServoError`].

pub mod compare;
pub mod eso;
pub mod experiment;
pub mod kalman;
pub mod noise;
pub mod observer_chain;
pub mod plant;
pub mod tvg_dob;

pub use compare::{match_noise_gain, noise_gain, tune_log, ObserverSpec, Tuned};
pub use eso::Eso;
pub use experiment::{
    pulse, run, ErrorSummary, EstimateTrace, ObserverErrors, RmsErrors, ServoExperiment, ServoRun,
    TruthTrace,
};
pub use kalman::{KalmanConfig, KalmanFilter};
pub use noise::{
    BandLimitedNoise, BandLimitedTable, EncoderNoise, MAX_TABLE_SAMPLES, NOISE_COMPONENTS,
};
pub use observer_chain::{ChainEstimate, ObserverChain};
pub use plant::{TwoMassParams, TwoMassPlant, TwoMassState};
pub use tvg_dob::{TvgDob, TvgDobConfig};

/// Every failure of the servo-joint module (DESIGN §4: typed, numeric payloads).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum ServoError {
    /// A parameter is outside its allowed range (validated at construction, never clamped).
    #[error("servo parameter {what} = {value}; allowed: {allowed}")]
    InvalidParameter {
        /// Which parameter.
        what: &'static str,
        /// The rejected value.
        value: f64,
        /// The allowed range, in words.
        allowed: &'static str,
    },
    /// The α-β-γ gains could not be built (s outside (0, 1) or a bad sampling period).
    #[error("observer gains: {0}")]
    Gains(#[from] bks_observer_tuning::Error),
    /// The simulated plant state became non-finite.
    #[error("servo simulation diverged at t = {t} s")]
    Diverged {
        /// Simulation time of the failed check, s.
        t: f64,
    },
}

/// Checks `value` is finite and strictly positive.
pub(crate) fn positive(what: &'static str, value: f64) -> Result<f64, ServoError> {
    if value.is_finite() && value > 0.0 {
        Ok(value)
    } else {
        Err(ServoError::InvalidParameter {
            what,
            value,
            allowed: "finite, > 0",
        })
    }
}

/// Checks `value` is finite and ≥ 0.
pub(crate) fn non_negative(what: &'static str, value: f64) -> Result<f64, ServoError> {
    if value.is_finite() && value >= 0.0 {
        Ok(value)
    } else {
        Err(ServoError::InvalidParameter {
            what,
            value,
            allowed: "finite, >= 0",
        })
    }
}
