//! The servo-joint experiment for claims C4 (figures 10–11) and C5 (figures 12–13) (SPEC §5).
//!
//! One run simulates the two-mass joint ([`super::plant`]) from rest and feeds the **same**
//! encoder samples and torques to both observers, which run as passive estimators (neither is in
//! the control loop, so both see the identical trajectory):
//!
//! * the proposed chain (44)–(48) ([`super::ObserverChain`], knob s, default 0.55);
//! * the baseline ESO ([`super::Eso`], Gao bandwidth tuning). By default its bandwidth is
//!   *pole-matched*: ω_o = −ln(ρ)/T with ρ the chain's dominant pole modulus (√s = 0.742 at
//!   s = 0.55, T = 1 ms → ω_o = 299 rad/s), so both have the same slowest error mode; this is
//!   within Gao's rule ω_o ≈ 3–10 × the control bandwidth (31 rad/s here).
//!
//! **Timing.** Observer/controller period T (default 1 ms); the plant is integrated by RK4 with
//! h = T/`plant_substeps` (default 0.1 ms). At sample k the encoder gives y(k) = θ_m(kT) (+ noise);
//! both observers step with y(k) and T_e(k−1) (held over the last interval); then the controller
//! sets T_e(k), held over [kT, (k+1)T).
//!
//! **Start-up from rest.** Plant at rest at zero, observers started at rest at the first reading
//! y(0). Motor reference (SPEC §4 reference run, joint 1, motor-referred):
//! r(t) = A(1 − cos 2πft)/2, A = 50 rad (0.5 rad at the output of a 100:1 drive), f = 0.2 Hz, so
//! the demanded acceleration jumps to A·2π²f² = 39.5 rad/s² at t = 0 (the start-up transient).
//! Controller: computed-torque feed-forward plus PD on the **measured** θ_m,
//! T_e = J r̈ + b ṙ + K_p (r − y) + K_d (ṙ − ω_f), J = J₁ + J₂, b = b₁ + b₂, K_p = J ω_c²,
//! K_d = 2 J ω_c (ω_c = 2π·5 rad/s, below the 30 Hz resonance), with ω_f the dirty derivative
//! ω_f(k) = a ω_f(k−1) + (1 − a)(y(k) − y(k−1))/T, a = e^{−ω_v T}, ω_v = 2π·100 rad/s.
//!
//! Optionally (`static_load_torque` T_L0 ≠ 0) a constant load such as gravity is present from
//! t = 0: the plant starts at its deflected equilibrium, the controller feeds T_L0 forward and
//! the observers start with zero torque estimates.
//!
//! **Disturbance** (SPEC §4 Case 2 shape): T_L(t) = A_L·h(t; 6, 8) with 0.1 s raised-cosine
//! edges ([`pulse`]), A_L = 0.3 N·m motor-referred (30 N·m at the output, Case 2 joint 1).
//! **Vibration noise** (C5, `noise = true`): band-limited torque noise 80–200 Hz with
//! σ = 0.02 N·m motor-referred (SPEC's 2 N·m at the output) added to T_L over the whole run
//! ([`super::BandLimitedNoise`]), and encoder noise σ = 1e-4 rad on θ_m (SPEC's position-noise σ,
//! applied at the motor encoder), both seeded. The reference T_L for the disturbance error is
//! the **total** load torque (pulse + vibration): the paper asks the observers to estimate the
//! combination (figure 13).
//!
//! **Summaries** ([`RmsErrors`]): RMS of estimate − truth over the samples with t in the whole
//! run [0, duration], the start-up interval [0, `startup_interval`] (default 0.5 s) and the
//! disturbance window [t0, t1] = [6, 8] s. **Each observer is scored on what it estimates**
//! (issue 20): the rigid-model baselines (the ESO and the labelled stand-in for \[14\],
//! [`super::TvgDob`]) estimate the motor side and T_L only, so their load side is derived
//! through the model by **static compliance**, θ̂_l = θ̂_m − (T̂_L + b₂ω̂_m)/K_s (the shaft
//! deflection under the estimated load, with the stiffness the chain uses), ω̂_l = ω̂_m; their
//! motor-side errors are reported as estimated. Further observers (the Kalman filter, retuned
//! baselines) are evaluated offline on the recorded samples ([`super::compare`]).

use super::eso::Eso;
use super::noise::{BandLimitedNoise, EncoderNoise};
use super::observer_chain::ObserverChain;
use super::plant::{TwoMassParams, TwoMassPlant, TwoMassState};
use super::tvg_dob::{TvgDob, TvgDobConfig};
use super::{non_negative, positive, ServoError};
use serde::{Deserialize, Serialize};
use std::f64::consts::PI;

/// Raised-cosine pulse h(t; t0, t1) of SPEC §4 — the one the manipulator disturbance cases use.
pub use crate::disturbance::pulse;

/// The experiment's settings (module docs), as scenario data; `Default` is the C4 run.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ServoExperiment {
    /// The plant (also the observers' nominal model).
    pub plant: TwoMassParams,
    /// Observer/controller period T, s (default 1e-3).
    pub dt: f64,
    /// RK4 steps per observer period (default 10 → h = 0.1 ms).
    pub plant_substeps: usize,
    /// Run length, s (default 10).
    pub duration: f64,
    /// The chain's design parameter s ∈ (0, 1) (default 0.55, SPEC §3).
    pub s: f64,
    /// ESO bandwidth ω_o, rad/s; `None` (default) = pole-matched to the chain (module docs).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub eso_bandwidth: Option<f64>,
    /// Reference amplitude A (motor side), rad (default 50).
    pub reference_amplitude: f64,
    /// Reference frequency f, Hz (default 0.2).
    pub reference_frequency: f64,
    /// PD bandwidth ω_c, rad/s (default 2π·5).
    pub controller_bandwidth: f64,
    /// Dirty-derivative bandwidth ω_v, rad/s (default 2π·100).
    pub velocity_filter_bandwidth: f64,
    /// Load-torque pulse amplitude A_L (motor-referred), N·m (default 0.3).
    pub load_torque_amplitude: f64,
    /// A constant load torque T_L0 present from t = 0 (e.g. gravity), N·m (default 0). The plant
    /// then starts at rest at its equilibrium (shaft deflected by T_L0/K_s), the controller adds
    /// T_L0 as a known feed-forward (gravity compensation), and the observers start with zero
    /// torque estimates: the start-up interval then measures their convergence.
    pub static_load_torque: f64,
    /// Pulse window [t0, t1], s (default [6, 8]).
    pub disturbance_window: [f64; 2],
    /// Pulse edge width w, s (default 0.1).
    pub disturbance_edge: f64,
    /// Length of the start-up interval [0, ·] of the summaries, s (default 0.5).
    pub startup_interval: f64,
    /// Vibration and encoder noise on (default false; the C5 run sets true).
    pub noise: bool,
    /// Vibration torque-noise RMS (motor-referred), N·m (default 0.02).
    pub torque_noise_sigma: f64,
    /// Vibration band [f_lo, f_hi], Hz (default [80, 200]).
    pub torque_noise_band: [f64; 2],
    /// Encoder noise σ, rad (default 1e-4).
    pub encoder_noise_sigma: f64,
    /// Seed of the vibration noise (default 1).
    pub torque_noise_seed: u64,
    /// Seed of the encoder noise (default 2).
    pub encoder_noise_seed: u64,
    /// The \[14\] stand-in's settings ([`super::TvgDob`]).
    pub tvg_dob: TvgDobConfig,
}

impl Default for ServoExperiment {
    fn default() -> Self {
        Self {
            plant: TwoMassParams::harmonic_drive(),
            dt: 1e-3,
            plant_substeps: 10,
            duration: 10.0,
            s: 0.55,
            eso_bandwidth: None,
            reference_amplitude: 50.0,
            reference_frequency: 0.2,
            controller_bandwidth: 2.0 * PI * 5.0,
            velocity_filter_bandwidth: 2.0 * PI * 100.0,
            load_torque_amplitude: 0.3,
            static_load_torque: 0.0,
            disturbance_window: [6.0, 8.0],
            disturbance_edge: 0.1,
            startup_interval: 0.5,
            noise: false,
            torque_noise_sigma: 0.02,
            torque_noise_band: [80.0, 200.0],
            encoder_noise_sigma: 1e-4,
            torque_noise_seed: 1,
            encoder_noise_seed: 2,
            tvg_dob: TvgDobConfig::default(),
        }
    }
}

/// Upper limit on the number of samples of one run (memory guard).
const MAX_SAMPLES: f64 = 1e8;

impl ServoExperiment {
    /// The C4 run (figures 10–11): defaults, no noise.
    pub fn c4() -> Self {
        Self::default()
    }

    /// The C5 run (figures 12–13): defaults with vibration and encoder noise.
    pub fn c5() -> Self {
        Self {
            noise: true,
            ..Self::default()
        }
    }

    /// Checks every field (ranges in the field docs; s and T are checked again by the gains).
    ///
    /// Errors: [`ServoError::InvalidParameter`] naming the first bad field.
    pub fn validate(&self) -> Result<(), ServoError> {
        self.plant.validate()?;
        positive("dt", self.dt)?;
        if self.plant_substeps == 0 {
            return Err(ServoError::InvalidParameter {
                what: "plant_substeps",
                value: 0.0,
                allowed: ">= 1",
            });
        }
        positive("duration", self.duration)?;
        if self.duration / self.dt > MAX_SAMPLES {
            return Err(ServoError::InvalidParameter {
                what: "duration / dt",
                value: self.duration / self.dt,
                allowed: "<= 1e8 samples",
            });
        }
        if !(self.s > 0.0 && self.s < 1.0) {
            return Err(ServoError::InvalidParameter {
                what: "s",
                value: self.s,
                allowed: "0 < s < 1",
            });
        }
        if let Some(w) = self.eso_bandwidth {
            positive("eso_bandwidth", w)?;
        }
        non_negative("reference_amplitude", self.reference_amplitude)?;
        non_negative("reference_frequency", self.reference_frequency)?;
        positive("controller_bandwidth", self.controller_bandwidth)?;
        positive("velocity_filter_bandwidth", self.velocity_filter_bandwidth)?;
        if !self.static_load_torque.is_finite() {
            return Err(ServoError::InvalidParameter {
                what: "static_load_torque",
                value: self.static_load_torque,
                allowed: "finite",
            });
        }
        if !self.load_torque_amplitude.is_finite() {
            return Err(ServoError::InvalidParameter {
                what: "load_torque_amplitude",
                value: self.load_torque_amplitude,
                allowed: "finite",
            });
        }
        let [t0, t1] = self.disturbance_window;
        non_negative("disturbance_window start", t0)?;
        if !(t1.is_finite() && t1 > t0) {
            return Err(ServoError::InvalidParameter {
                what: "disturbance_window end",
                value: t1,
                allowed: "finite, > start",
            });
        }
        if !(self.disturbance_edge > 0.0 && self.disturbance_edge <= 0.5 * (t1 - t0)) {
            return Err(ServoError::InvalidParameter {
                what: "disturbance_edge",
                value: self.disturbance_edge,
                allowed: "0 < edge <= (t1 - t0)/2",
            });
        }
        positive("startup_interval", self.startup_interval)?;
        BandLimitedNoise::new(self.torque_noise_sigma, self.torque_noise_band, 0)?;
        non_negative("encoder_noise_sigma", self.encoder_noise_sigma)?;
        Ok(())
    }

    /// The ESO bandwidth used: the explicit one, or the pole-matched ω_o = −ln(ρ)/T (module docs).
    ///
    /// Errors: [`ServoError::Gains`] / [`ServoError::InvalidParameter`] for a bad s, T or model.
    pub fn eso_bandwidth_used(&self) -> Result<f64, ServoError> {
        match self.eso_bandwidth {
            Some(w) => positive("eso_bandwidth", w),
            None => {
                let chain = ObserverChain::new(&self.plant, self.s, self.dt)?;
                Eso::bandwidth_for_pole(chain.dominant_pole_modulus(), self.dt)
            }
        }
    }
}

/// True plant signals, one entry per observer sample (motor-referred units).
#[derive(Debug, Clone, PartialEq, Default, Serialize)]
pub struct TruthTrace {
    /// θ_m, rad.
    pub motor_position: Vec<f64>,
    /// ω_m, rad/s.
    pub motor_velocity: Vec<f64>,
    /// θ_l, rad.
    pub load_position: Vec<f64>,
    /// ω_l, rad/s.
    pub load_velocity: Vec<f64>,
    /// T_s, N·m.
    pub shaft_torque: Vec<f64>,
    /// T_L (pulse + vibration), N·m.
    pub load_torque: Vec<f64>,
}

/// One observer's estimates, one entry per sample.
#[derive(Debug, Clone, PartialEq, Default, Serialize)]
pub struct EstimateTrace {
    /// θ̂_m, rad.
    pub motor_position: Vec<f64>,
    /// ω̂_m, rad/s.
    pub motor_velocity: Vec<f64>,
    /// θ̂_l, rad.
    pub load_position: Vec<f64>,
    /// ω̂_l, rad/s.
    pub load_velocity: Vec<f64>,
    /// T̂_L, N·m.
    pub load_torque: Vec<f64>,
}

/// RMS estimation errors over one interval (rad, rad/s, N·m).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize)]
pub struct RmsErrors {
    /// RMS(θ̂_l − θ_l), rad.
    pub load_position: f64,
    /// RMS(ω̂_l − ω_l), rad/s.
    pub load_velocity: f64,
    /// RMS(T̂_L − T_L), N·m.
    pub load_torque: f64,
    /// RMS(θ̂_m − θ_m), rad.
    pub motor_position: f64,
    /// RMS(ω̂_m − ω_m), rad/s.
    pub motor_velocity: f64,
    /// Number of samples in the interval.
    pub samples: usize,
}

/// One observer's RMS errors over the three intervals of the module docs.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize)]
pub struct ObserverErrors {
    /// Over [0, duration].
    pub whole: RmsErrors,
    /// Over [0, startup_interval].
    pub startup: RmsErrors,
    /// Over the disturbance window [t0, t1].
    pub disturbance_window: RmsErrors,
}

/// The run's summary: both observers' errors and the settings that define them.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize)]
pub struct ErrorSummary {
    /// The proposed chain (44)–(48).
    pub proposed: ObserverErrors,
    /// The ESO baseline (load side by static compliance, module docs).
    pub eso: ObserverErrors,
    /// The \[14\] stand-in (time-varying-gain DOB; load side by static compliance).
    pub tvg_dob: ObserverErrors,
    /// The chain's s.
    pub s: f64,
    /// The ESO bandwidth used, rad/s.
    pub eso_bandwidth: f64,
    /// The start-up interval [0, t], s.
    pub startup_interval: [f64; 2],
    /// The disturbance window [t0, t1], s.
    pub disturbance_window: [f64; 2],
}

/// A finished run: time series and summary.
#[derive(Debug, Clone, PartialEq, Default, Serialize)]
pub struct ServoRun {
    /// Sample times kT, s.
    pub time: Vec<f64>,
    /// Encoder readings y(k), rad.
    pub measured_position: Vec<f64>,
    /// T_e(k) set at sample k, N·m.
    pub electromagnetic_torque: Vec<f64>,
    /// The truth.
    pub truth: TruthTrace,
    /// The proposed chain's estimates.
    pub proposed: EstimateTrace,
    /// The ESO's estimates (load side by static compliance, module docs).
    pub eso: EstimateTrace,
    /// The \[14\] stand-in's estimates (load side by static compliance).
    pub tvg_dob: EstimateTrace,
    /// RMS errors.
    pub summary: ErrorSummary,
}

impl EstimateTrace {
    /// Empty traces with room for `n` samples.
    pub fn with_capacity(n: usize) -> Self {
        Self {
            motor_position: Vec::with_capacity(n),
            motor_velocity: Vec::with_capacity(n),
            load_position: Vec::with_capacity(n),
            load_velocity: Vec::with_capacity(n),
            load_torque: Vec::with_capacity(n),
        }
    }

    /// Appends one sample (θ̂_m, ω̂_m, θ̂_l, ω̂_l, T̂_L).
    pub fn push(&mut self, tm: f64, wm: f64, tl: f64, wl: f64, torque: f64) {
        self.motor_position.push(tm);
        self.motor_velocity.push(wm);
        self.load_position.push(tl);
        self.load_velocity.push(wl);
        self.load_torque.push(torque);
    }

    /// RMS errors against `truth` over the samples with `time` in [a, b].
    fn errors(&self, truth: &TruthTrace, time: &[f64], a: f64, b: f64) -> RmsErrors {
        let mut sq = [0.0; 5];
        let mut n = 0usize;
        for (i, &t) in time.iter().enumerate() {
            if t < a || t > b {
                continue;
            }
            n += 1;
            let e = [
                self.load_position[i] - truth.load_position[i],
                self.load_velocity[i] - truth.load_velocity[i],
                self.load_torque[i] - truth.load_torque[i],
                self.motor_position[i] - truth.motor_position[i],
                self.motor_velocity[i] - truth.motor_velocity[i],
            ];
            for j in 0..5 {
                sq[j] += e[j] * e[j];
            }
        }
        let r = |v: f64| if n == 0 { 0.0 } else { (v / n as f64).sqrt() };
        RmsErrors {
            load_position: r(sq[0]),
            load_velocity: r(sq[1]),
            load_torque: r(sq[2]),
            motor_position: r(sq[3]),
            motor_velocity: r(sq[4]),
            samples: n,
        }
    }

    /// RMS errors against `truth` over the three intervals of `exp` (module docs).
    pub fn summary(
        &self,
        truth: &TruthTrace,
        time: &[f64],
        exp: &ServoExperiment,
    ) -> ObserverErrors {
        let [t0, t1] = exp.disturbance_window;
        ObserverErrors {
            whole: self.errors(truth, time, 0.0, exp.duration),
            startup: self.errors(truth, time, 0.0, exp.startup_interval),
            disturbance_window: self.errors(truth, time, t0, t1),
        }
    }
}

/// Runs the experiment of the module docs (C4 with `noise = false`, C5 with `noise = true`).
///
/// Deterministic for given settings (seeded noise). Errors: [`ServoError::InvalidParameter`] /
/// [`ServoError::Gains`] for bad settings (see [`ServoExperiment::validate`]);
/// [`ServoError::Diverged`] if the plant state becomes non-finite.
pub fn run(exp: &ServoExperiment) -> Result<ServoRun, ServoError> {
    exp.validate()?;
    let dt = exp.dt;
    let p = exp.plant;
    let h = dt / exp.plant_substeps as f64;
    let plant = TwoMassPlant::new(p, h)?;
    let mut chain = ObserverChain::new(&p, exp.s, dt)?;
    let omega_o = exp.eso_bandwidth_used()?;
    let mut eso = Eso::for_plant(&p, omega_o, dt)?;
    let mut dob = TvgDob::new(&p, exp.tvg_dob, dt)?;
    let vibration = BandLimitedNoise::new(
        exp.torque_noise_sigma,
        exp.torque_noise_band,
        exp.torque_noise_seed,
    )?;
    let mut encoder = EncoderNoise::new(exp.encoder_noise_sigma, exp.encoder_noise_seed)?;
    let noise = exp.noise;
    // RK4 stage times and samples are multiples of h/2: tabulated there (rounding-level equal
    // to the exact multisine, BandLimitedTable)
    let vibration = if noise {
        Some(vibration.tabulate(0.5 * h, exp.duration + dt)?)
    } else {
        None
    };
    let [t0, t1] = exp.disturbance_window;
    let (amp_l, edge) = (exp.load_torque_amplitude, exp.disturbance_edge);
    let static_l = exp.static_load_torque;
    let load_torque = |t: f64| {
        let v = vibration.as_ref().map_or(0.0, |tb| tb.value(t));
        static_l + amp_l * pulse(t, t0, t1, edge) + v
    };
    // Controller (module docs).
    let (j, b) = (p.total_inertia(), p.total_damping());
    let wc = exp.controller_bandwidth;
    let (kp, kd) = (j * wc * wc, 2.0 * j * wc);
    let a_v = (-exp.velocity_filter_bandwidth * dt).exp();
    let (ra, w_ref) = (exp.reference_amplitude, 2.0 * PI * exp.reference_frequency);
    let reference = |t: f64| {
        let (sn, cs) = (w_ref * t).sin_cos();
        (
            0.5 * ra * (1.0 - cs),
            0.5 * ra * w_ref * sn,
            0.5 * ra * w_ref * w_ref * cs,
        )
    };

    let n = (exp.duration / dt).round() as usize;
    let cap = n + 1;
    let mut out = ServoRun {
        time: Vec::with_capacity(cap),
        measured_position: Vec::with_capacity(cap),
        electromagnetic_torque: Vec::with_capacity(cap),
        truth: TruthTrace {
            motor_position: Vec::with_capacity(cap),
            motor_velocity: Vec::with_capacity(cap),
            load_position: Vec::with_capacity(cap),
            load_velocity: Vec::with_capacity(cap),
            shaft_torque: Vec::with_capacity(cap),
            load_torque: Vec::with_capacity(cap),
        },
        proposed: EstimateTrace::with_capacity(cap),
        eso: EstimateTrace::with_capacity(cap),
        tvg_dob: EstimateTrace::with_capacity(cap),
        summary: ErrorSummary::default(),
    };

    let mut x = TwoMassState::equilibrium(&p, 0.0, static_l);
    let mut y_prev = 0.0;
    let mut w_f = 0.0;
    let mut t_e = 0.0;
    for k in 0..=n {
        let t = k as f64 * dt;
        if k > 0 {
            let t_prev = (k - 1) as f64 * dt;
            for i in 0..exp.plant_substeps {
                plant.step(&mut x, t_prev + i as f64 * h, t_e, load_torque);
            }
            if !x.is_finite() {
                return Err(ServoError::Diverged { t });
            }
        }
        let y = x.theta_m + if noise { encoder.sample() } else { 0.0 };
        if k == 0 {
            chain.reset(y);
            eso.reset(y, 0.0, 0.0);
            dob.reset(y);
            y_prev = y;
        } else {
            chain.step(y, t_e);
            eso.step(y, t_e);
            dob.step(y, t_e);
        }
        // Controller: T_e(k), held over [kT, (k+1)T).
        w_f = a_v * w_f + (1.0 - a_v) * (y - y_prev) / dt;
        y_prev = y;
        let (r, rd, rdd) = reference(t);
        t_e = j * rdd + b * rd + kp * (r - y) + kd * (rd - w_f) + static_l;

        out.time.push(t);
        out.measured_position.push(y);
        out.electromagnetic_torque.push(t_e);
        let tr = &mut out.truth;
        tr.motor_position.push(x.theta_m);
        tr.motor_velocity.push(x.omega_m);
        tr.load_position.push(x.theta_l);
        tr.load_velocity.push(x.omega_l);
        tr.shaft_torque.push(p.shaft_torque(&x));
        tr.load_torque.push(load_torque(t));
        let c = chain.estimate();
        out.proposed.push(
            c.motor_position,
            c.motor_velocity,
            c.load_position,
            c.load_velocity,
            c.load_torque,
        );
        // Rigid-model baselines: load side by static compliance (module docs).
        let compliant = |q: f64, w: f64, tl: f64| q - (tl + p.b2 * w) / p.ks;
        let (z1, z2, tl_hat) = (eso.position(), eso.velocity(), eso.load_torque());
        out.eso.push(z1, z2, compliant(z1, z2, tl_hat), z2, tl_hat);
        let (q, w, tl_dob) = (dob.position(), dob.velocity(), dob.load_torque());
        out.tvg_dob.push(q, w, compliant(q, w, tl_dob), w, tl_dob);
    }
    out.summary = ErrorSummary {
        proposed: out.proposed.summary(&out.truth, &out.time, exp),
        eso: out.eso.summary(&out.truth, &out.time, exp),
        tvg_dob: out.tvg_dob.summary(&out.truth, &out.time, exp),
        s: exp.s,
        eso_bandwidth: omega_o,
        startup_interval: [0.0, exp.startup_interval],
        disturbance_window: exp.disturbance_window,
    };
    Ok(out)
}
