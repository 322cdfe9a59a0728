//! A bank of per-joint α-β-γ observers with known input (SPEC §3 last bullet, paper (44)).

use crate::robot::MAX_DOF;
use crate::Error;
use bks_observer_tuning::{AbgObserver, Gains};

/// One [`AbgObserver`] per joint, all with the gains of one design parameter s (52) and the
/// control period T (49).
///
/// Per joint j and control step k (measurement y_j(k), known input u_j(k−1), the commanded
/// acceleration of the computed-torque law that acted over the last period):
/// predict with a = u_j(k−1) + d̂_j(k−1), correct with K = [α, β/T, 2γ/T²] (see
/// [`AbgObserver`]). With the plant q̈ = u + D the third state d̂_j is the **raw estimate of the
/// lumped disturbance D_j** (rad/s²); for a constant D its error decays like ρ(s)^k with
/// ρ(s) = max(s, √s) = √s for s > 7 − 4√3 (SPEC §3 poles).
///
/// Initialisation ([`AbgBank::start`]): position = first measurement, velocity = the
/// reference velocity q̇_d(0) (the best prior: the run starts on the reference velocity),
/// residual = 0. Allocation-free.
#[derive(Debug, Clone)]
pub struct AbgBank {
    n: usize,
    obs: [AbgObserver; MAX_DOF],
    started: bool,
}

impl AbgBank {
    /// A bank for `n` joints with design parameter `s` ∈ (0, 1) (default 0.55, SPEC §3) and
    /// control period `dt` (s).
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] for n ∉ 1..=MAX_DOF, s ∉ (0, 1) or dt not finite > 0.
    pub fn new(n: usize, s: f64, dt: f64) -> Result<Self, Error> {
        if n == 0 || n > MAX_DOF {
            return Err(Error::InvalidParameter {
                what: "dof",
                index: 0,
                value: n as f64,
                allowed: "1..=MAX_DOF (8)",
            });
        }
        let gains = Gains::from_s(s, dt).map_err(|e| match e {
            bks_observer_tuning::Error::S { value } => Error::InvalidParameter {
                what: "observer s",
                index: 0,
                value,
                allowed: "0 < s < 1",
            },
            _ => Error::InvalidParameter {
                what: "control dt",
                index: 0,
                value: dt,
                allowed: "finite > 0 s",
            },
        })?;
        Ok(Self {
            n,
            obs: [AbgObserver::new(gains); MAX_DOF],
            started: false,
        })
    }

    /// Number of joints.
    pub fn dof(&self) -> usize {
        self.n
    }

    /// The shared gains.
    pub fn gains(&self) -> &Gains {
        self.obs[0].gains()
    }

    /// Whether [`AbgBank::start`] (or the first [`AbgBank::step`]) has run.
    pub fn is_started(&self) -> bool {
        self.started
    }

    /// Initialises every joint: θ̂ = `q_measured`, ω̂ = `qd_prior`, d̂ = 0.
    pub fn start(&mut self, q_measured: &[f64], qd_prior: &[f64]) {
        for j in 0..self.n {
            self.obs[j].reset(q_measured[j], qd_prior[j], 0.0);
        }
        self.started = true;
    }

    /// One predict–correct step on every joint with measurement `q_measured` (rad) and the known
    /// input acceleration `known_accel` = u(k−1) (rad/s²). Slices must have ≥ n entries
    /// (checked by the caller once per run). Allocation-free.
    #[inline]
    pub fn step(&mut self, q_measured: &[f64], known_accel: &[f64]) {
        for j in 0..self.n {
            self.obs[j].step(q_measured[j], known_accel[j]);
        }
    }

    /// θ̂_j, rad.
    #[inline]
    pub fn position(&self, j: usize) -> f64 {
        self.obs[j].position()
    }

    /// ω̂_j, rad/s.
    #[inline]
    pub fn velocity(&self, j: usize) -> f64 {
        self.obs[j].velocity()
    }

    /// d̂_j, rad/s²: the raw disturbance estimate.
    #[inline]
    pub fn residual(&self, j: usize) -> f64 {
        self.obs[j].residual_acceleration()
    }

    /// One control period of a controller that owns the bank: the first call starts every
    /// joint at `q_measured` with velocity prior `qd_prior` ([`AbgBank::start`]), later calls
    /// step with the known input u(k−1) = `known_accel` ([`AbgBank::step`]); returns
    /// (θ̂, ω̂, residual acceleration) per joint ([`AbgBank::states_into`]).
    #[inline]
    pub fn advance(
        &mut self,
        q_measured: &[f64],
        qd_prior: &[f64],
        known_accel: &[f64],
    ) -> ([f64; MAX_DOF], [f64; MAX_DOF], [f64; MAX_DOF]) {
        if self.started {
            self.step(q_measured, known_accel);
        } else {
            self.start(q_measured, qd_prior);
        }
        let (mut q, mut qd, mut d) = ([0.0; MAX_DOF], [0.0; MAX_DOF], [0.0; MAX_DOF]);
        self.states_into(&mut q, &mut qd, &mut d);
        (q, qd, d)
    }

    /// Writes θ̂, ω̂ and d̂ of all joints into the first n entries of the three slices.
    #[inline]
    pub fn states_into(&self, q: &mut [f64], qd: &mut [f64], d: &mut [f64]) {
        for j in 0..self.n {
            q[j] = self.obs[j].position();
            qd[j] = self.obs[j].velocity();
            d[j] = self.obs[j].residual_acceleration();
        }
    }
}
