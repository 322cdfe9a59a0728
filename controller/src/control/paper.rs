//! The paper's controller (26)–(28) on the nominal model, with the observer (27), the α-β-γ
//! bank and a pluggable disturbance estimate D̂.
//!
//! # Control law (one step, period T, step k)
//! 1. α-β-γ bank ([`AbgBank`], s = 0.55 by default): measurement q_m(k), known input u(k−1) →
//!    θ̂, ω̂ and the raw disturbance estimate d̂ (rad/s²).
//! 2. Error observer (27) ([`ErrorObserver`]) on e(k) = q_m(k) − q_d(k) with the model
//!    acceleration a(k−1) = u(k−1) + D̂(k−1) − q̈_d(k−1) → ê (rad), ρ (rad/s).
//! 3. s₁ = (ω̂ − q̇_d) + μ_d(θ̂ − q_d), (30) from the α-β-γ estimates (see below).
//! 4. D̂(k) from the estimator (`none`, `raw`, `bks-smooth`, `bks-adaptive`, `bks-predict`,
//!    `bks-composite`, `boxcar`, `lsq-predict`), or — `oracle`
//!    only — the true D from the simulator's ground truth (see below).
//! 5. (26): u = q̈_d − K_d ρ − K_p ê − D̂ (rad/s²).
//! 6. Computed torque on the nominal model: τ = M0(θ̂)u + C0(θ̂, ω̂)ω̂ + G0(θ̂) (RNEA, N·m), so
//!    that the plant gives q̈ = u + D (SPEC §4, D of `crate::sim::plant`).
//!
//! With D̂ = D the error obeys ë = −K_d ρ − K_p ê, with (27) in known-input form the poles are
//! those of s² + K_d s + K_p and s² + L_d s + L_p (see [`crate::observer::output_feedback`]).
//!
//! # Loops (SPEC §4 "Loops", [`LoopKind`])
//! * `paper` (default): steps 1–6 as above; the DC gain from the estimator error D − D̂ to the
//!   tracking error is (1/L_p)(1 + (K_d L_d + L_p)/K_p) ≈ 1.586 s² with Table 2.
//! * `direct`: the same law with ê = θ̂ − q_d and ρ = ω̂ − q̇_d from the α-β-γ states; the
//!   observer (27) is not run. DC gain 1/K_p ≈ 0.071 s² (both in [`crate::analysis`]).
//!
//! # Gains (28) and Table 2
//! (28) prints K_p = μ_d K_d, K_d = (k_d + γ)I, L_p = μ_d l_d I, L_d = (l_d + μ_d)I; Table 2
//! gives K_p = 14I, K_d = 10I, μ_d = 5, k_d = 10, l_d = 2/3, inconsistent with K_p = μ_d K_d
//! (= 50I). SPEC §4: K_p, K_d, L_p, L_d are independent; the `table2` preset is K_p = 14,
//! K_d = 10 (i.e. γ = 0 with k_d = 10), μ_d = 5 for s₁, and through (28) L_p = μ_d l_d = 10/3,
//! L_d = l_d + μ_d = 17/3.
//!
//! # Oracle
//! The `oracle` source feeds in the true D as the ideal estimator would know it: the exact mean
//! of D over the last period, D̂(k) = (q̇(t_k) − q̇(t_{k−1}))/T − u(k−1) from the true velocity
//! (at k = 0 the instantaneous D(t_0) for the computed torque of v), and applies the computed
//! torque at the true state, τ = M0(q)u + C0(q, q̇)q̇ + G0(q). Using the mean of the last period
//! rather than the instantaneous D(t_k) keeps the oracle exact in the presence of the plant's
//! discontinuous Coulomb friction (at q̇ = 0 the instantaneous D is blind to stiction, and a
//! joint starting at rest sticks). The remaining tracking error is the one-period hold of τ and
//! D̂, first order in T (tested by halving T).
//!
//! # s₁ for the estimators
//! The estimators' sliding variable is s₁ = (ω̂ − q̇_d) + μ_d(θ̂ − q_d) from the α-β-γ states:
//! the error observer (27) with the Table 2 gains responds to D − D̂ with a 1.5 s time constant
//! (pole −l_d = −2/3 s⁻¹), too slow for the restart rules and the adaptive law; the α-β-γ
//! estimates of e, ė converge within a few periods.

use crate::control::error::{check_positive, ControlError};
use crate::control::settings::LoopKind;
use crate::controller::{ControlInput, Controller};
use crate::dynamics::rnea;
use crate::estimator::{DisturbanceEstimator, Estimator, EstimatorInput, EstimatorSpec, FirConfig};
use crate::observer::{AbgBank, ErrorObserver, ObserverGains, ObserverInput};
use crate::robot::{Data, Model, MAX_DOF};
use crate::sim::plant::PlantWorkspace;
use crate::Error;

/// Validated feedback gains of (26) and the surface slope μ_d of (30), per joint.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PaperGains {
    n: usize,
    kp: [f64; MAX_DOF],
    kd: [f64; MAX_DOF],
    mu_d: f64,
}

impl PaperGains {
    /// K_p (s⁻²), K_d (s⁻¹) per joint (finite, > 0) and μ_d (s⁻¹, finite, > 0).
    ///
    /// # Errors
    /// [`ControlError::Model`] (`WrongLength`, `InvalidParameter`), [`ControlError::Parameter`].
    pub fn new(kp: &[f64], kd: &[f64], mu_d: f64) -> Result<Self, ControlError> {
        let n = kp.len();
        if n == 0 || n > MAX_DOF {
            return Err(Error::WrongLength {
                what: "K_p",
                expected: n.clamp(1, MAX_DOF),
                got: n,
            }
            .into());
        }
        if kd.len() != n {
            return Err(Error::WrongLength {
                what: "K_d",
                expected: n,
                got: kd.len(),
            }
            .into());
        }
        let (mut p, mut d) = ([0.0; MAX_DOF], [0.0; MAX_DOF]);
        for j in 0..n {
            if !(kp[j].is_finite() && kp[j] > 0.0) {
                return Err(Error::InvalidParameter {
                    what: "K_p",
                    index: j,
                    value: kp[j],
                    allowed: "finite > 0 s^-2",
                }
                .into());
            }
            if !(kd[j].is_finite() && kd[j] > 0.0) {
                return Err(Error::InvalidParameter {
                    what: "K_d",
                    index: j,
                    value: kd[j],
                    allowed: "finite > 0 s^-1",
                }
                .into());
            }
            p[j] = kp[j];
            d[j] = kd[j];
        }
        let mu_d = check_positive("mu_d", mu_d, "finite > 0 s^-1")?;
        Ok(Self {
            n,
            kp: p,
            kd: d,
            mu_d,
        })
    }

    /// Table 2: K_p = 14, K_d = 10, μ_d = 5 on n joints.
    ///
    /// # Errors
    /// As [`PaperGains::new`] (n ∉ 1..=8).
    pub fn table2(n: usize) -> Result<Self, ControlError> {
        Self::new(&vec![14.0; n], &vec![10.0; n], 5.0)
    }

    /// Number of joints.
    pub fn dof(&self) -> usize {
        self.n
    }
    /// K_p of joint j.
    pub fn kp(&self, j: usize) -> f64 {
        self.kp[j]
    }
    /// K_d of joint j.
    pub fn kd(&self, j: usize) -> f64 {
        self.kd[j]
    }
    /// μ_d.
    pub fn mu_d(&self) -> f64 {
        self.mu_d
    }
}

/// Where D̂ comes from.
#[derive(Debug, Clone, PartialEq)]
pub enum DhatSource {
    /// A disturbance estimator.
    Estimator(EstimatorSpec),
    /// The true D (simulation only; module docs).
    Oracle,
}

/// Everything that defines a [`PaperController`].
#[derive(Debug, Clone, PartialEq)]
pub struct PaperConfig {
    /// K_p, K_d, μ_d.
    pub gains: PaperGains,
    /// L_p, L_d of (27).
    pub observer: ObserverGains,
    /// (27) as printed or with known input (default known input).
    pub observer_input: ObserverInput,
    /// α-β-γ design parameter s ∈ (0, 1) (default 0.55).
    pub s: f64,
    /// The D̂ source.
    pub dhat: DhatSource,
    /// The loop (SPEC §4 "Loops"; default [`LoopKind::Paper`]).
    pub loop_kind: LoopKind,
}

impl PaperConfig {
    /// Table 2 preset (K_p = 14, K_d = 10, μ_d = 5, L_p = 10/3, L_d = 17/3), known-input (27),
    /// s = 0.55, with the given D̂ source.
    ///
    /// # Errors
    /// n ∉ 1..=8.
    pub fn table2(n: usize, dhat: DhatSource) -> Result<Self, ControlError> {
        Ok(Self {
            gains: PaperGains::table2(n)?,
            observer: ObserverGains::table2(n)?,
            observer_input: ObserverInput::KnownInput,
            s: 0.55,
            dhat,
            loop_kind: LoopKind::Paper,
        })
    }
}

#[derive(Debug, Clone)]
enum Source {
    Est(Estimator),
    Oracle(Box<OracleState>),
}

#[derive(Debug, Clone)]
struct OracleState {
    ws: Option<PlantWorkspace>,
    qd_prev: [f64; MAX_DOF],
}

/// The paper's controller (module docs). Allocation-free per step.
#[derive(Debug, Clone)]
pub struct PaperController {
    name: &'static str,
    n: usize,
    gains: PaperGains,
    abg: AbgBank,
    obs: ErrorObserver,
    source: Source,
    loop_kind: LoopKind,
    data: Data,
    started: bool,
    started_oracle: bool,
    u_prev: [f64; MAX_DOF],
    a_prev: [f64; MAX_DOF],
    d_hat: [f64; MAX_DOF],
    raw: [f64; MAX_DOF],
    s1: [f64; MAX_DOF],
}

impl PaperController {
    /// Builds the controller for the nominal model `nominal` at control period `dt` (s).
    ///
    /// # Errors
    /// DOF mismatches between `nominal` and the gains, and every parameter error of the parts.
    pub fn new(cfg: &PaperConfig, nominal: &Model, dt: f64) -> Result<Self, ControlError> {
        let n = nominal.dof();
        if cfg.gains.dof() != n {
            return Err(Error::WrongLength {
                what: "controller gains",
                expected: n,
                got: cfg.gains.dof(),
            }
            .into());
        }
        if cfg.observer.dof() != n {
            return Err(Error::WrongLength {
                what: "observer gains",
                expected: n,
                got: cfg.observer.dof(),
            }
            .into());
        }
        let abg = AbgBank::new(n, cfg.s, dt)?;
        let obs = ErrorObserver::new(&cfg.observer, dt, cfg.observer_input)?;
        let (name, source) = match &cfg.dhat {
            DhatSource::Oracle => (
                "oracle",
                Source::Oracle(Box::new(OracleState {
                    ws: None,
                    qd_prev: [0.0; MAX_DOF],
                })),
            ),
            DhatSource::Estimator(spec) => {
                let spec = match spec {
                    // The predictors compensate the lag of this controller's α-β-γ residual.
                    EstimatorSpec::Fir(c) => EstimatorSpec::Fir(FirConfig {
                        s: cfg.s,
                        ..c.clone()
                    }),
                    other => other.clone(),
                };
                let e = Estimator::new(&spec, n, dt)?;
                let name = match spec {
                    EstimatorSpec::None => "pd",
                    ref other => other.name(),
                };
                (name, Source::Est(e))
            }
        };
        Ok(Self {
            name,
            n,
            gains: cfg.gains,
            abg,
            obs,
            source,
            loop_kind: cfg.loop_kind,
            data: Data::new(nominal),
            started: false,
            started_oracle: false,
            u_prev: [0.0; MAX_DOF],
            a_prev: [0.0; MAX_DOF],
            d_hat: [0.0; MAX_DOF],
            raw: [0.0; MAX_DOF],
            s1: [0.0; MAX_DOF],
        })
    }

    /// The α-β-γ bank (θ̂, ω̂, raw d̂).
    pub fn abg(&self) -> &AbgBank {
        &self.abg
    }
    /// The error observer (ê, ρ).
    pub fn observer(&self) -> &ErrorObserver {
        &self.obs
    }
    /// The last raw estimate d̂ (rad/s²).
    pub fn raw_estimate(&self) -> &[f64] {
        &self.raw[..self.n]
    }
    /// The last s₁ = ρ + μ_d ê (rad/s).
    pub fn sliding_variable(&self) -> &[f64] {
        &self.s1[..self.n]
    }
    /// The loop this controller runs in.
    pub fn loop_kind(&self) -> LoopKind {
        self.loop_kind
    }
    /// The estimator, if D̂ is not the oracle.
    pub fn estimator(&self) -> Option<&Estimator> {
        match &self.source {
            Source::Est(e) => Some(e),
            Source::Oracle(_) => None,
        }
    }
}

pub(crate) fn check_input(n: usize, x: &ControlInput<'_>, tau: &[f64]) -> Result<(), Error> {
    for (what, v) in [
        ("q_measured", x.q_measured),
        ("q_d", x.q_d),
        ("qd_d", x.qd_d),
        ("qdd_d", x.qdd_d),
    ] {
        crate::error::check_vec(what, v, n)?;
    }
    crate::error::check_len("tau", tau, n)
}

impl PaperController {
    /// Steps 1–3 and v = q̈_d − K_d ρ − K_p ê of the module docs; returns (θ̂, ω̂, v).
    #[inline]
    fn front(
        &mut self,
        qm: &[f64],
        q_d: &[f64],
        qd_d: &[f64],
        qdd_d: &[f64],
    ) -> ([f64; MAX_DOF], [f64; MAX_DOF], [f64; MAX_DOF]) {
        let n = self.n;
        let mut e = [0.0; MAX_DOF];
        for j in 0..n {
            e[j] = qm[j] - q_d[j];
        }
        let paper = self.loop_kind == LoopKind::Paper;
        if self.started {
            self.abg.step(qm, &self.u_prev);
            if paper {
                self.obs.step(&e, &self.a_prev);
            }
        } else {
            self.abg.start(qm, qd_d);
            self.obs.reset(&e, &[0.0; MAX_DOF]);
            self.started = true;
        }
        let (mut qh, mut vh, mut v) = ([0.0; MAX_DOF], [0.0; MAX_DOF], [0.0; MAX_DOF]);
        self.abg.states_into(&mut qh, &mut vh, &mut self.raw);
        let g = &self.gains;
        for j in 0..n {
            let (eh, rho) = if paper {
                (self.obs.e_hat(j), self.obs.rho(j))
            } else {
                // Loop `direct`: ê, ė̂ from the α-β-γ position/velocity states.
                (qh[j] - q_d[j], vh[j] - qd_d[j])
            };
            self.s1[j] = (vh[j] - qd_d[j]) + g.mu_d * (qh[j] - q_d[j]);
            v[j] = qdd_d[j] - g.kd[j] * rho - g.kp[j] * eh;
        }
        (qh, vh, v)
    }

    #[inline]
    fn back(&mut self, u: &[f64; MAX_DOF], v: &[f64; MAX_DOF], qdd_d: &[f64]) {
        for j in 0..self.n {
            self.u_prev[j] = u[j];
            self.a_prev[j] = v[j] - qdd_d[j];
        }
    }

    /// One control step from the measurement alone (no simulator, no ground truth): the same
    /// law as [`Controller::control`] for every estimator source; q_m, q_d in rad, q̇_d in rad/s,
    /// q̈_d in rad/s², τ in N·m, `nominal` the model given at construction. Allocation-free.
    ///
    /// # Errors
    /// [`Error::WrongLength`] / [`Error::NonFinite`] for bad slices; [`Error::Controller`] for the
    /// `oracle` source (it needs the simulator's ground truth).
    pub fn control_measured(
        &mut self,
        nominal: &Model,
        q_measured: &[f64],
        q_d: &[f64],
        qd_d: &[f64],
        qdd_d: &[f64],
        tau: &mut [f64],
    ) -> Result<(), Error> {
        let n = self.n;
        for (what, x) in [
            ("q_measured", q_measured),
            ("q_d", q_d),
            ("qd_d", qd_d),
            ("qdd_d", qdd_d),
        ] {
            crate::error::check_vec(what, x, n)?;
        }
        crate::error::check_len("tau", tau, n)?;
        if matches!(self.source, Source::Oracle(_)) {
            return Err(Error::Controller {
                name: "oracle",
                message: "needs the simulator's ground truth",
            });
        }
        let (qh, vh, v) = self.front(q_measured, q_d, qd_d, qdd_d);
        let mut u = [0.0; MAX_DOF];
        if let Source::Est(est) = &mut self.source {
            est.update(
                &EstimatorInput {
                    raw: &self.raw[..n],
                    s1: &self.s1[..n],
                },
                &mut self.d_hat,
            );
        }
        for j in 0..n {
            u[j] = v[j] - self.d_hat[j];
        }
        rnea(nominal, &mut self.data, &qh[..n], &vh[..n], &u[..n], tau)?;
        self.back(&u, &v, qdd_d);
        Ok(())
    }
}

impl Controller for PaperController {
    fn name(&self) -> &'static str {
        self.name
    }

    fn control(&mut self, x: &ControlInput<'_>, tau: &mut [f64]) -> Result<(), Error> {
        if !matches!(self.source, Source::Oracle(_)) {
            return self.control_measured(x.nominal, x.q_measured, x.q_d, x.qd_d, x.qdd_d, tau);
        }
        let n = self.n;
        check_input(n, x, tau)?;
        let (_, _, v) = self.front(x.q_measured, x.q_d, x.qd_d, x.qdd_d);
        let mut u = [0.0; MAX_DOF];
        if let Source::Oracle(o) = &mut self.source {
            let ws =
                o.ws.get_or_insert_with(|| PlantWorkspace::new(x.truth.plant()));
            if self.started_oracle {
                for j in 0..n {
                    self.d_hat[j] = (x.truth.qd[j] - o.qd_prev[j]) / x.dt - self.u_prev[j];
                }
            } else {
                x.truth
                    .disturbance_for_u(ws, &v[..n], &mut self.d_hat[..n])?;
                self.started_oracle = true;
            }
            o.qd_prev[..n].copy_from_slice(x.truth.qd);
        }
        for j in 0..n {
            u[j] = v[j] - self.d_hat[j];
        }
        rnea(
            x.nominal,
            &mut self.data,
            x.truth.q,
            x.truth.qd,
            &u[..n],
            tau,
        )?;
        self.back(&u, &v, x.qdd_d);
        Ok(())
    }

    fn estimate(&self) -> Option<&[f64]> {
        Some(&self.d_hat[..self.n])
    }
}
