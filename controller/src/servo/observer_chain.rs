//! The two-mass observer chain (44)–(48) of the paper, in the reading of SPEC §3 (last bullet):
//! motor side → T̂_s (45) → shaft equation (48) → load side → T̂_L (47).
//!
//! # The equations implemented (one call of [`ObserverChain::step`] at sample k, period T)
//!
//! Inputs: the encoder reading y_m(k) = θ_m(k) and the electromagnetic torque T_e(k−1) that acted
//! over the last interval (zero-order hold). Model parameters J₁, b₁, J₂, b₂, K_s, c_s.
//!
//! 1. **Motor side (44).** Known input acceleration
//!    u_m = (T_e(k−1) − T̂_s(k−1) − b₁ω̂_m(k−1))/J₁; one step of the α-β-γ observer
//!    [`bks_observer_tuning::AbgObserver`] with gains (49)/(52) from the one knob s, whose third
//!    state is the **residual** acceleration d̂_m (prediction with u_m + d̂_m, correction with K).
//! 2. **Shaft torque (45).** With the total motor acceleration â_m(k) = u_m + d̂_m(k) over the
//!    interval, T̂_s(k) = T_e(k−1) − b₁ω̂_m(k−1) − J₁â_m(k), i.e. **T̂_s(k) = T̂_s(k−1) − J₁ d̂_m(k)**.
//!    The residual is then *absorbed*: d̂_m ← 0 (re-basing), because from now on it is carried by
//!    T̂_s inside u_m. Without the re-basing the same information would enter the next prediction
//!    twice (once through T̂_s, once through d̂_m): that extra integrator makes the chain unstable
//!    for s ≳ 0.3235 (b₁ = 0), including the design point s = 0.55 — a gap of the paper, tested in
//!    `tests/servo_chain.rs`. With re-basing the motor-side error dynamics are exactly those of
//!    the plain α-β-γ filter (poles s and √s·e^{±jφ}, SPEC §3) up to the O(b₁T/J₁) feedback of
//!    ω̂_m; equivalently, the chain equals an α-β-γ with known input (T_e − b₁ω̂_m)/J₁ whose
//!    residual state is −T_s/J₁ (tested to rounding).
//! 3. **Shaft equation (48)**, Δθ̇ + (K_s/c_s)Δθ = T̂_s/c_s, Δθ = θ_m − θ_l, solved exactly for
//!    T̂_s(k) held over the interval (zero-order hold): with φ = e^{−T K_s/c_s},
//!    Δθ(k) = φ Δθ(k−1) + (1 − φ) T̂_s(k)/K_s (c_s = 0 gives φ = 0, the static shaft).
//! 4. **Load-side "measurement"**: y_l(k) = y_m(k) − Δθ(k) (the encoder reading, as the paper).
//! 5. **Load side (46).** Known input u_l = (T̂_s(k) − T̂_L(k−1) − b₂ω̂_l(k−1))/J₂; one α-β-γ step
//!    (same gains) on y_l with residual third state d̂_l.
//! 6. **Load torque (47)**, T̂_L(k) = T̂_s(k) − b₂ω̂_l(k−1) − J₂â_l(k) with â_l = u_l + d̂_l, i.e.
//!    **T̂_L(k) = T̂_L(k−1) − J₂ d̂_l(k)**, and d̂_l ← 0 (re-basing, as in step 2).
//!
//! For a constant T_L on a plant at rest every error decays like k^m·ρ^k with
//! ρ = max(√s, φ) (√s = 0.742 per step at s = 0.55), m ≤ 2 from the cascade of equal poles.
//!
//! # Three readings of (44)–(47), measured
//!
//! * **Implemented** (residual third state, re-based; SPEC §3): stable for every s ∈ (0, 1).
//! * **Double counting** (residual kept *and* T̂_s(k−1) in the known input): an extra
//!   integrator, unstable for s ≳ 0.3235 — the design point s = 0.55 diverges (tested).
//! * **Paper literal** (third state = *total* acceleration â, not added in the prediction,
//!   ã = â(k−1), T̂_s from (45) with that â): then u_m(k) = â(k−1) + (T_e(k−1) − T_e(k−2))/J₁,
//!   i.e. the plain α-β-γ filter plus a one-step kick of the torque increment. It is stable
//!   (SPEC's "pole at z = 1" needs a model acceleration independent of â; (45) ties them), but
//!   the known input hardly helps: on the C4 run its start-up T̂_L error is 15× that of the
//!   implemented reading, its disturbance-window error 0.44× (`tests/servo_experiment.rs`,
//!   `paper_literal_reading_on_c4_c5`).
//!
//! Units: rad, rad/s, rad/s², N·m (motor-referred, see [`super::plant`]). Allocation-free;
//! non-finite inputs propagate into the state (no panic), [`ObserverChain::reset`] recovers.

use super::plant::TwoMassParams;
use super::ServoError;
use bks_observer_tuning::{AbgObserver, Gains};

/// The estimates of the chain at one sample (module docs), motor-referred units.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ChainEstimate {
    /// θ̂_m, rad.
    pub motor_position: f64,
    /// ω̂_m, rad/s.
    pub motor_velocity: f64,
    /// â_m = u_m + d̂_m (total motor acceleration over the last interval), rad/s².
    pub motor_acceleration: f64,
    /// T̂_s (45), N·m.
    pub shaft_torque: f64,
    /// Δθ = θ_m − θ_l from (48), rad.
    pub deflection: f64,
    /// θ̂_l, rad.
    pub load_position: f64,
    /// ω̂_l, rad/s.
    pub load_velocity: f64,
    /// â_l = u_l + d̂_l, rad/s².
    pub load_acceleration: f64,
    /// T̂_L (47), N·m.
    pub load_torque: f64,
}

/// The observer chain (44)–(48) (module docs for the exact equations).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ObserverChain {
    model: TwoMassParams,
    motor: AbgObserver,
    load: AbgObserver,
    /// φ = e^{−T K_s/c_s} of the ZOH solution of (48).
    phi: f64,
    est: ChainEstimate,
}

impl ObserverChain {
    /// A chain for the nominal `model`, design parameter s ∈ (0, 1) (default 0.55, SPEC §3) and
    /// observer period `dt` = T in s; both sides use [`Gains::from_s`]`(s, dt)`. At rest at zero.
    ///
    /// Errors: [`ServoError::InvalidParameter`] for a bad model; [`ServoError::Gains`] for s or T
    /// out of range.
    pub fn new(model: &TwoMassParams, s: f64, dt: f64) -> Result<Self, ServoError> {
        model.validate()?;
        let gains = Gains::from_s(s, dt)?;
        let phi = (-dt * model.ks / model.cs).exp();
        let mut chain = Self {
            model: *model,
            motor: AbgObserver::new(gains),
            load: AbgObserver::new(gains),
            phi,
            est: ChainEstimate::default(),
        };
        chain.reset(0.0);
        Ok(chain)
    }

    /// Restarts at rest at the encoder reading `motor_position` (rad): θ̂_m = θ̂_l = y, all
    /// velocities, accelerations, torques and Δθ zero.
    pub fn reset(&mut self, motor_position: f64) {
        self.motor.reset(motor_position, 0.0, 0.0);
        self.load.reset(motor_position, 0.0, 0.0);
        self.est = ChainEstimate {
            motor_position,
            load_position: motor_position,
            ..ChainEstimate::default()
        };
    }

    /// One sample (module docs, steps 1–6): `measured_motor_position` = y_m(k) in rad,
    /// `electromagnetic_torque` = T_e(k−1) in N·m, held over the interval just ended. No
    /// allocation.
    #[inline]
    pub fn step(&mut self, measured_motor_position: f64, electromagnetic_torque: f64) {
        let p = &self.model;
        let e = &mut self.est;
        // 1. motor side (44)
        let w_m_prev = e.motor_velocity;
        let u_m = (electromagnetic_torque - e.shaft_torque - p.b1 * w_m_prev) / p.j1;
        self.motor.step(measured_motor_position, u_m);
        let d_m = self.motor.residual_acceleration();
        // 2. (45): T̂_s(k) = T_e − b₁ω̂_m(k−1) − J₁(u_m + d̂_m) = T̂_s(k−1) − J₁ d̂_m, then re-base.
        e.motor_acceleration = u_m + d_m;
        e.shaft_torque -= p.j1 * d_m;
        e.motor_position = self.motor.position();
        e.motor_velocity = self.motor.velocity();
        self.motor.reset(e.motor_position, e.motor_velocity, 0.0);
        // 3. (48), exact ZOH solution
        e.deflection = self.phi * e.deflection + (1.0 - self.phi) * e.shaft_torque / p.ks;
        // 4. load-side measurement
        let y_l = measured_motor_position - e.deflection;
        // 5. load side (46)
        let w_l_prev = e.load_velocity;
        let u_l = (e.shaft_torque - e.load_torque - p.b2 * w_l_prev) / p.j2;
        self.load.step(y_l, u_l);
        let d_l = self.load.residual_acceleration();
        // 6. (47): T̂_L(k) = T̂_L(k−1) − J₂ d̂_l, then re-base.
        e.load_acceleration = u_l + d_l;
        e.load_torque -= p.j2 * d_l;
        e.load_position = self.load.position();
        e.load_velocity = self.load.velocity();
        self.load.reset(e.load_position, e.load_velocity, 0.0);
    }

    /// All estimates after the last step.
    pub fn estimate(&self) -> &ChainEstimate {
        &self.est
    }

    /// The nominal model the chain runs with.
    pub fn model(&self) -> &TwoMassParams {
        &self.model
    }

    /// The gains of both α-β-γ observers ((49), (52)).
    pub fn gains(&self) -> &Gains {
        self.motor.gains()
    }

    /// φ = e^{−T K_s/c_s}, the pole of the discretised shaft equation (48).
    pub fn shaft_pole(&self) -> f64 {
        self.phi
    }

    /// The dominant pole modulus ρ = max(|z_i|, φ) of the chain's error dynamics for
    /// b₁ = b₂ = 0 (module docs), z_i the α-β-γ poles (SPEC §3, closed form; √s for
    /// 7 − 4√3 < s < 1): errors decay like k^m ρ^k, m ≤ 2.
    pub fn dominant_pole_modulus(&self) -> f64 {
        let s = self.gains().s();
        // s is validated in (0, 1), so the closed form cannot fail; fall back to √s regardless.
        let abg = bks_observer_tuning::closed_form_poles(s)
            .map(|z| z.iter().map(|z| z.norm()).fold(0.0, f64::max))
            .unwrap_or_else(|_| s.sqrt());
        abg.max(self.phi)
    }
}
