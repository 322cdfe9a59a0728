//! The runtime α-β-γ observer with a known input acceleration (SPEC §3, last bullet; paper (44)).

use crate::gains::Gains;

/// Allocation-free α-β-γ observer of one axis, with an optional known input acceleration.
///
/// State x̂ = [θ̂, ω̂, d̂]: position, velocity and **residual** acceleration d̂, the part of the
/// acceleration not explained by the known input. For a joint driven by computed torque,
/// q̈ = u + D with u the commanded acceleration, d̂ is the raw estimate of the lumped disturbance
/// D = q̈ − u (SPEC §4). One call of [`AbgObserver::step`] with measurement y(k) and the known
/// acceleration u(k−1) that acted over the last interval (zero-order hold) does, with T = `dt`
/// and K = [α, β/T, 2γ/T²] (49):
///
/// ```text
/// predict (44):  a  = u(k−1) + d̂(k−1)
///                θ̃ = θ̂(k−1) + T·ω̂(k−1) + (T²/2)·a
///                ω̃ = ω̂(k−1) + T·a
///                d̃ = d̂(k−1)
/// correct:       r  = y(k) − θ̃                      (innovation)
///                θ̂(k) = θ̃ + α·r
///                ω̂(k) = ω̃ + (β/T)·r
///                d̂(k) = d̃ + (2γ/T²)·r
/// ```
///
/// The estimation error e = x − x̂ of a plant with θ̈ = u + D, D constant, obeys
/// e(k) = (I − KH)F·e(k−1) whatever u is, so its poles are those of [`crate::poles`]; all are
/// inside the unit circle for 0 < s < 1 and d̂ → D. If instead the model acceleration *replaced*
/// the third state (prediction with u only, and a third state that never enters the prediction),
/// (I − KH)F would get an eigenvalue at z = 1 and the estimate would drift; that design is tested
/// and rejected in `tests/observer.rs`.
///
/// With `known_accel = 0` this is exactly the plain α-β-γ filter whose transfer functions are in
/// [`crate::transfer`]. Non-finite inputs propagate into the state (no panic, no check in the hot
/// path); [`AbgObserver::reset`] recovers.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AbgObserver {
    gains: Gains,
    k: [f64; 3],
    position: f64,
    velocity: f64,
    residual_acceleration: f64,
    innovation: f64,
}

impl AbgObserver {
    /// An observer with the given gains, at rest at zero.
    pub fn new(gains: Gains) -> Self {
        Self {
            gains,
            k: gains.gain(),
            position: 0.0,
            velocity: 0.0,
            residual_acceleration: 0.0,
            innovation: 0.0,
        }
    }

    /// Sets the state x̂ = [θ̂, ω̂, d̂] (units of position, position/s, position/s²).
    pub fn reset(&mut self, position: f64, velocity: f64, residual_acceleration: f64) {
        self.position = position;
        self.velocity = velocity;
        self.residual_acceleration = residual_acceleration;
        self.innovation = 0.0;
    }

    /// One predict–correct step (see the type's docs for the exact equations): `measured_position`
    /// is y(k); `known_accel` is the known input acceleration u(k−1) over the last interval
    /// (0 for the plain α-β-γ filter). No allocation.
    #[inline]
    pub fn step(&mut self, measured_position: f64, known_accel: f64) {
        let t = self.gains.dt();
        let a = known_accel + self.residual_acceleration;
        let theta_pred = self.position + t * self.velocity + 0.5 * t * t * a;
        let omega_pred = self.velocity + t * a;
        let r = measured_position - theta_pred;
        self.innovation = r;
        self.position = theta_pred + self.k[0] * r;
        self.velocity = omega_pred + self.k[1] * r;
        self.residual_acceleration += self.k[2] * r;
    }

    /// θ̂(k), the filtered position.
    pub fn position(&self) -> f64 {
        self.position
    }

    /// ω̂(k), the filtered velocity.
    pub fn velocity(&self) -> f64 {
        self.velocity
    }

    /// d̂(k), the filtered residual acceleration (raw disturbance estimate of D = q̈ − u).
    pub fn residual_acceleration(&self) -> f64 {
        self.residual_acceleration
    }

    /// The last innovation r = y(k) − θ̃(k) (0 after `new` or `reset`).
    pub fn innovation(&self) -> f64 {
        self.innovation
    }

    /// The gains this observer runs with.
    pub fn gains(&self) -> &Gains {
        &self.gains
    }
}
