//! Closed-loop linear analysis of the paper-family controllers (SPEC §4 "Loops"; issue 13 item
//! 4), with **faer** (general eigensolver, complex LU solves).
//!
//! # Model (one joint, control period T, error coordinates, regulation q_d = 0)
//! The decoupled nominal plant q̈ = u + D (computed torque with the exact nominal model), with u
//! and D held over each period (zero-order hold), and the controller exactly as
//! [`crate::control::PaperController`] runs it, step k → k+1:
//!
//! ```text
//! u(k)    = −K_d ρ(k) − K_p ê(k) − D̂(k)                       (26)
//! e(k+1)  = e + T ė + T²/2 (u + D(k)),  ė(k+1) = ė + T (u + D(k))        plant, ZOH
//! α-β-γ:  a = u(k) + d̂,  θ̃ = θ̂ + Tω̂ + T²a/2,  ω̃ = ω̂ + Ta,  r = e(k+1) − θ̃
//!         θ̂ ← θ̃ + αr,  ω̂ ← ω̃ + (β/T) r,  d̂ ← d̂ + (2γ/T²) r               (44), (49)
//! loop paper:  [ê, ρ](k+1) = Φ[ê, ρ] + Ψb_e e(k+1) + Ψb_a (u(k) + D̂(k))   (27), known input, exact ZOH
//! loop direct: ê = θ̂, ρ = ω̂ (no states)
//! ```
//!
//! and the estimator (taking r(k) = d̂(k) as its input):
//! * `pd`: D̂ = 0; `raw`: D̂ = d̂;
//! * FIR estimators (`bks-smooth`, `bks-predict`, `boxcar`, `lsq-predict`) at their maximum
//!   window m without restarts: D̂(k) = Σ_i w_i r(k − m + 1 + i), the past m − 1 values of r as
//!   **delay-line states**;
//! * `bks-adaptive`, `bks-composite`, **linearised** (frozen, averaged basis): with Ŵ = D̂·1 at
//!   each restart and Z a partition of unity, the component of Ŵ that matters is D̂ = ŴᵀZ, whose
//!   update is D̂(k+1) = (1 − Tσ) D̂ + Tγ⟨|Z|²⟩(s₁(k+1) + κ(r(k+1) − D̂)), ⟨|Z|²⟩ the mean of |Z(τ)|²
//!   over the window grid (σ = 0 for projection; κ = 0 for `bks-adaptive`), s₁ = ω̂ + μ_d θ̂;
//! * `oracle`: D̂(k) = D(k − 1) (the mean of D over the last period, for D held per period).
//!
//! All of it is one state-space model x(k+1) = A x(k) + B_D D(k), y = C_e x (the tracking error
//! e), plus the D̂ output row. The α-β-γ and the window taps are built from their real
//! definitions (the same gains, the same FIR weight tables as the estimators).
//!
//! # Results
//! * poles: eigenvalues of A (faer's general eigensolver, `Mat::eigenvalues`), spectral radius,
//!   stable ⇔ radius < 1. (The delay line is a nilpotent block: its eigenvalues at 0 are
//!   ill-conditioned, and any eigensolver returns them scattered on a small circle of radius
//!   ≈ ε^{1/m}; the dominant poles are well-conditioned.)
//! * |E/D|(f) on a log grid f ∈ [0.01 Hz, Nyquist): H(z) = C_e (zI − A)⁻¹ B_D at z = e^{j2πfT}.
//!   The delay line is eliminated exactly: tap_i = z^{−i} r, so the core system (plant,
//!   α-β-γ, observer, adaptive state; ≤ 8 states) is solved with the estimator's frequency
//!   response W(z) folded into the r column — one small complex LU (faer) per frequency. The
//!   test suite checks this against the full (zI − A) solve.
//! * `dc_gain_estimate_error_to_error`: the loop with D̂ replaced by an exogenous D − ε (the
//!   estimator removed), DC gain from ε to e: 1/K_p for `direct`, (1/L_p)(1 + (K_d L_d + L_p)/K_p)
//!   for `paper` (SPEC §4). Independent of the estimator by construction.
//! * `group_delay_samples`: the DC group delay of D → D̂ in this loop, in samples, **referred to
//!   the continuous D**: τ = −H'(1)/H(1) − ½ = C(I − A)⁻²B / C(I − A)⁻¹B − ½. The model holds
//!   D(k) over [t_k, t_{k+1}), which a continuous, slowly varying D does with its value at the
//!   period's midpoint t_k + T/2, hence the −½. So referred, `raw` lags by the α-β-γ residual's
//!   ramp lag ℓ_res (2.944 samples at s = 0.55, [`crate::estimator::residual_lag_samples`]),
//!   a FIR by ℓ_res plus its first-moment lag, the predictors by 0 (tested). `None` when
//!   D̂ ≡ 0 (`pd`).

use crate::control::error::ControlError;
use crate::control::paper::{DhatSource, PaperConfig};
use crate::control::settings::LoopKind;
use crate::estimator::{
    BksAdaptiveConfig, EstimatorSpec, FirConfig, FirTable, WeightLaw, WindowWeights,
};
use crate::robot::MAX_DOF;
use bks_operators::Operator;
use faer::prelude::*;
use faer::{c64, Mat};

/// How D̂ is formed in the linear model.
#[derive(Debug, Clone, PartialEq)]
enum DhatModel {
    Zero,
    Raw,
    /// FIR weights w_0 (oldest) … w_{m−1} (newest).
    Fir(Vec<f64>),
    /// Linearised adaptive law: (γ⟨|Z|²⟩, σ, κ).
    Adaptive {
        g: f64,
        sigma: f64,
        kappa: f64,
    },
    Oracle,
    /// D̂ is an input (for the estimate-error DC gain).
    Exogenous,
}

/// The closed loop of one joint as a state-space model (module docs).
#[derive(Debug, Clone)]
pub struct LinearLoop {
    dt: f64,
    loop_kind: LoopKind,
    dim: usize,
    /// Number of core (non-tap) states; taps follow.
    core: usize,
    /// A, row-major dim × dim.
    a: Vec<f64>,
    /// B_D.
    b: Vec<f64>,
    /// B for the exogenous D̂ (zero unless built for it).
    b_dhat: Vec<f64>,
    /// D̂(k) as a linear form of x(k) (and `dhat_d` of D(k)).
    c_dhat: Vec<f64>,
    dhat: DhatModel,
}

/// Results of [`LinearLoop::analyse`].
#[derive(Debug, Clone, PartialEq)]
pub struct LoopAnalysis {
    /// State dimension.
    pub dim: usize,
    /// z-plane poles (re, im), sorted by decreasing modulus.
    pub poles: Vec<[f64; 2]>,
    /// max |pole|.
    pub spectral_radius: f64,
    /// spectral_radius < 1.
    pub stable: bool,
    /// DC gain from the estimator error D − D̂ to the tracking error e, s² (rad per rad/s²).
    pub dc_gain_estimate_error_to_error: f64,
    /// DC group delay of D → D̂, samples (`None` if D̂ ≡ 0).
    pub group_delay_samples: Option<f64>,
    /// Frequencies of the response, Hz.
    pub freq_hz: Vec<f64>,
    /// |E/D|(f), s² (rad per rad/s²).
    pub magnitude: Vec<f64>,
}

// Core state indices.
const E: usize = 0;
const ED: usize = 1;
const TH: usize = 2;
const OM: usize = 3;
const DH: usize = 4;
const EH: usize = 5;
const RHO: usize = 6;

/// A linear form over [x; D; D̂_ext].
#[derive(Debug, Clone)]
struct Form {
    x: Vec<f64>,
    d: f64,
    dh: f64,
}

impl Form {
    fn zero(dim: usize) -> Self {
        Form {
            x: vec![0.0; dim],
            d: 0.0,
            dh: 0.0,
        }
    }
    fn state(dim: usize, i: usize) -> Self {
        let mut f = Self::zero(dim);
        f.x[i] = 1.0;
        f
    }
    /// self + c·other
    fn axpy(mut self, c: f64, o: &Form) -> Self {
        self.x.iter_mut().zip(&o.x).for_each(|(a, b)| *a += c * b);
        self.d += c * o.d;
        self.dh += c * o.dh;
        self
    }
}

/// Number of points of the frequency grid.
pub const FREQ_POINTS: usize = 60;
/// Lowest grid frequency, Hz.
pub const FREQ_MIN_HZ: f64 = 0.01;

impl LinearLoop {
    /// The linear model of joint `joint` of the paper-family controller `cfg` at control period
    /// `dt` (s). The estimator's restart rule is not modelled (windows at full length).
    ///
    /// # Errors
    /// [`ControlError::Parameter`] for dt, joint or s out of range; the estimators' own
    /// construction errors (window, operator, x).
    pub fn new(cfg: &PaperConfig, dt: f64, joint: usize) -> Result<Self, ControlError> {
        let dhat = dhat_model(cfg, dt)?;
        Self::build(cfg, dt, joint, dhat)
    }

    fn build(
        cfg: &PaperConfig,
        dt: f64,
        joint: usize,
        dhat: DhatModel,
    ) -> Result<Self, ControlError> {
        crate::control::error::check_positive("control dt", dt, "finite > 0 s")?;
        if joint >= cfg.gains.dof() || joint >= MAX_DOF {
            return Err(ControlError::Parameter {
                name: "joint",
                value: joint as f64,
                allowed: "0..dof",
            });
        }
        let gains =
            bks_observer_tuning::Gains::from_s(cfg.s, dt).map_err(|_| ControlError::Parameter {
                name: "observer s",
                value: cfg.s,
                allowed: "0 < s < 1",
            })?;
        let k = gains.gain();
        let (kp, kd, mu) = (cfg.gains.kp(joint), cfg.gains.kd(joint), cfg.gains.mu_d());
        let paper = cfg.loop_kind == LoopKind::Paper;
        let mut core = if paper { 7 } else { 5 };
        let extra = match &dhat {
            DhatModel::Adaptive { .. } | DhatModel::Oracle => 1,
            _ => 0,
        };
        let xi = core; // index of the adaptive/oracle state
        core += extra;
        let taps = match &dhat {
            DhatModel::Fir(w) => w.len() - 1,
            _ => 0,
        };
        let dim = core + taps;
        let t = dt;
        let st = |i| Form::state(dim, i);
        // D̂(k) as a form of the current state.
        let dh_form = match &dhat {
            DhatModel::Zero => Form::zero(dim),
            DhatModel::Raw => st(DH),
            DhatModel::Fir(w) => {
                let m = w.len();
                let mut f = Form::zero(dim);
                f.x[DH] = w[m - 1];
                for j in 1..m {
                    f.x[core + j - 1] = w[m - 1 - j];
                }
                f
            }
            DhatModel::Adaptive { .. } | DhatModel::Oracle => st(xi),
            DhatModel::Exogenous => {
                let mut f = Form::zero(dim);
                f.dh = 1.0;
                f
            }
        };
        let (eh, rho) = if paper {
            (st(EH), st(RHO))
        } else {
            (st(TH), st(OM))
        };
        // u = −K_d ρ − K_p ê − D̂
        let u = Form::zero(dim)
            .axpy(-kd, &rho)
            .axpy(-kp, &eh)
            .axpy(-1.0, &dh_form);
        let mut acc = u.clone();
        acc.d += 1.0; // u + D
        let mut next: Vec<Form> = vec![Form::zero(dim); dim];
        next[E] = st(E).axpy(t, &st(ED)).axpy(0.5 * t * t, &acc);
        next[ED] = st(ED).axpy(t, &acc);
        // α-β-γ with known input u(k).
        let a = u.clone().axpy(1.0, &st(DH));
        let th_p = st(TH).axpy(t, &st(OM)).axpy(0.5 * t * t, &a);
        let om_p = st(OM).axpy(t, &a);
        let r = next[E].clone().axpy(-1.0, &th_p);
        next[TH] = th_p.axpy(k[0], &r);
        next[OM] = om_p.axpy(k[1], &r);
        next[DH] = st(DH).axpy(k[2], &r);
        if paper {
            let obs = crate::observer::ErrorObserver::new(&cfg.observer, dt, cfg.observer_input)?;
            let (phi, ge, ga) = obs.zoh_matrices(joint);
            // a(k) of (27): u + D̂ − q̈_d = −K_d ρ − K_p ê (known input; as printed: 0).
            let a27 = u.clone().axpy(1.0, &dh_form);
            let a27 = if cfg.observer_input == crate::observer::ObserverInput::KnownInput {
                a27
            } else {
                Form::zero(dim)
            };
            next[EH] = Form::zero(dim)
                .axpy(phi[0][0], &st(EH))
                .axpy(phi[0][1], &st(RHO))
                .axpy(ge[0], &next[E])
                .axpy(ga[0], &a27);
            next[RHO] = Form::zero(dim)
                .axpy(phi[1][0], &st(EH))
                .axpy(phi[1][1], &st(RHO))
                .axpy(ge[1], &next[E])
                .axpy(ga[1], &a27);
        }
        match &dhat {
            DhatModel::Adaptive { g, sigma, kappa } => {
                let s1 = next[OM].clone().axpy(mu, &next[TH]);
                let drive = s1.axpy(*kappa, &next[DH]).axpy(-kappa, &st(xi));
                next[xi] = st(xi).axpy(-t * sigma, &st(xi)).axpy(t * g, &drive);
            }
            DhatModel::Oracle => {
                let mut f = Form::zero(dim);
                f.d = 1.0;
                next[xi] = f;
            }
            _ => {}
        }
        for j in 1..=taps {
            next[core + j - 1] = if j == 1 { st(DH) } else { st(core + j - 2) };
        }
        let mut am = vec![0.0; dim * dim];
        let (mut b, mut b_dhat) = (vec![0.0; dim], vec![0.0; dim]);
        for (i, f) in next.iter().enumerate() {
            am[i * dim..(i + 1) * dim].copy_from_slice(&f.x);
            b[i] = f.d;
            b_dhat[i] = f.dh;
        }
        Ok(Self {
            dt,
            loop_kind: cfg.loop_kind,
            dim,
            core,
            a: am,
            b,
            b_dhat,
            c_dhat: dh_form.x,
            dhat,
        })
    }

    /// State dimension.
    pub fn dim(&self) -> usize {
        self.dim
    }
    /// The loop.
    pub fn loop_kind(&self) -> LoopKind {
        self.loop_kind
    }
    /// A (row-major, dim × dim).
    pub fn a(&self) -> &[f64] {
        &self.a
    }
    /// B_D.
    pub fn b(&self) -> &[f64] {
        &self.b
    }
    /// The output row of the tracking error e (the unit vector of state 0).
    pub fn c_error(&self) -> Vec<f64> {
        let mut c = vec![0.0; self.dim];
        c[E] = 1.0;
        c
    }
    /// The output row of D̂ (for the oracle D̂ also has no direct D term: D(k−1) is a state).
    pub fn c_dhat(&self) -> &[f64] {
        &self.c_dhat
    }

    /// A as a faer matrix.
    pub fn a_faer(&self) -> Mat<f64> {
        Mat::from_fn(self.dim, self.dim, |i, j| self.a[i * self.dim + j])
    }

    /// Eigenvalues of A (faer's general eigensolver), as (re, im), sorted by decreasing modulus.
    ///
    /// # Errors
    /// [`ControlError::Parameter`] if the eigensolver does not converge.
    pub fn poles(&self) -> Result<Vec<[f64; 2]>, ControlError> {
        let ev = self
            .a_faer()
            .eigenvalues()
            .map_err(|_| ControlError::Parameter {
                name: "closed-loop matrix",
                value: self.dim as f64,
                allowed: "an A on which faer's eigensolver converges",
            })?;
        let mut p: Vec<[f64; 2]> = ev.iter().map(|z| [z.re, z.im]).collect();
        p.sort_by(|x, y| {
            let (mx, my) = (x[0].hypot(x[1]), y[0].hypot(y[1]));
            my.total_cmp(&mx)
                .then(y[0].total_cmp(&x[0]))
                .then(y[1].total_cmp(&x[1]))
        });
        Ok(p)
    }

    /// H(z) = c (zI − A)⁻¹ B_D by the full dense complex solve (faer LU), for checking
    /// [`LinearLoop::response`].
    pub fn response_full(&self, c: &[f64], z: c64) -> c64 {
        let n = self.dim;
        let m = Mat::<c64>::from_fn(n, n, |i, j| {
            let d = if i == j { z } else { c64::new(0.0, 0.0) };
            d - c64::new(self.a[i * n + j], 0.0)
        });
        let rhs = Mat::<c64>::from_fn(n, 1, |i, _| c64::new(self.b[i], 0.0));
        let x = m.partial_piv_lu().solve(&rhs);
        (0..n).map(|i| x[(i, 0)] * c[i]).sum()
    }

    /// H(z) = c (zI − A)⁻¹ B_D with the delay line eliminated (module docs): a core-size complex
    /// LU (faer) plus O(m) for the taps. `c` must vanish on the tap states.
    pub fn response(&self, c: &[f64], z: c64) -> c64 {
        let (n, nc) = (self.dim, self.core);
        // tap_j = z^{−j} r, j = 1..taps: fold Σ_j A[:, core + j − 1] z^{−j} into column DH.
        let zi = z.inv();
        let mut fold = vec![c64::new(0.0, 0.0); nc];
        if n > nc {
            let mut p = zi;
            for j in 1..=(n - nc) {
                let col = nc + j - 1;
                for (i, f) in fold.iter_mut().enumerate() {
                    *f += p * self.a[i * n + col];
                }
                p *= zi;
            }
        }
        let m = Mat::<c64>::from_fn(nc, nc, |i, j| {
            let mut v = -c64::new(self.a[i * n + j], 0.0);
            if i == j {
                v += z;
            }
            if j == DH {
                v -= fold[i];
            }
            v
        });
        let rhs = Mat::<c64>::from_fn(nc, 1, |i, _| c64::new(self.b[i], 0.0));
        let x = m.partial_piv_lu().solve(&rhs);
        let mut h: c64 = (0..nc).map(|i| x[(i, 0)] * c[i]).sum();
        if n > nc {
            // taps in c (D̂ output): tap_j = z^{−j} x_DH
            let mut p = zi;
            for j in 1..=(n - nc) {
                h += p * x[(DH, 0)] * c[nc + j - 1];
                p *= zi;
            }
        }
        h
    }

    /// DC gain and DC group delay of c (I − A)⁻¹ B_D (real solves), as (H(1), −H'(1)/H(1)).
    fn dc(&self, c: &[f64], b: &[f64]) -> (f64, f64) {
        let n = self.dim;
        let m = Mat::<f64>::from_fn(n, n, |i, j| {
            (if i == j { 1.0 } else { 0.0 }) - self.a[i * n + j]
        });
        let lu = m.partial_piv_lu();
        let x1 = lu.solve(Mat::<f64>::from_fn(n, 1, |i, _| b[i]));
        let x2 = lu.solve(&x1);
        let h: f64 = (0..n).map(|i| c[i] * x1[(i, 0)]).sum();
        let h2: f64 = (0..n).map(|i| c[i] * x2[(i, 0)]).sum();
        (h, h2 / h)
    }

    /// Everything of the module docs on the default grid ([`FREQ_POINTS`] log-spaced points
    /// from [`FREQ_MIN_HZ`] to 0.95 × Nyquist).
    ///
    /// # Errors
    /// As [`LinearLoop::poles`]; [`ControlError::Parameter`] if the estimate-error model cannot be
    /// built.
    pub fn analyse(&self, cfg: &PaperConfig) -> Result<LoopAnalysis, ControlError> {
        let poles = self.poles()?;
        let spectral_radius = poles.iter().map(|p| p[0].hypot(p[1])).fold(0.0, f64::max);
        let ce = self.c_error();
        let f_hi = 0.95 * 0.5 / self.dt;
        let (l0, l1) = (FREQ_MIN_HZ.ln(), f_hi.ln());
        let freq_hz: Vec<f64> = (0..FREQ_POINTS)
            .map(|i| (l0 + (l1 - l0) * i as f64 / (FREQ_POINTS - 1) as f64).exp())
            .collect();
        let magnitude = freq_hz
            .iter()
            .map(|f| {
                let w = 2.0 * std::f64::consts::PI * f * self.dt;
                self.response(&ce, c64::new(w.cos(), w.sin())).norm()
            })
            .collect();
        let group_delay_samples = if self.dhat == DhatModel::Zero {
            None
        } else {
            Some(self.dc(&self.c_dhat, &self.b).1 - 0.5)
        };
        let exo = Self::build(cfg, self.dt, 0, DhatModel::Exogenous)?;
        // D̂ = D − ε with D = 0: the input ε enters as D̂ = −ε.
        let b_eps: Vec<f64> = exo.b_dhat.iter().map(|v| -v).collect();
        let dc_gain = exo.dc(&exo.c_error(), &b_eps).0;
        Ok(LoopAnalysis {
            dim: self.dim,
            poles,
            spectral_radius,
            stable: spectral_radius < 1.0,
            dc_gain_estimate_error_to_error: dc_gain,
            group_delay_samples,
            freq_hz,
            magnitude,
        })
    }
}

/// The estimator's linear model (module docs).
fn dhat_model(cfg: &PaperConfig, dt: f64) -> Result<DhatModel, ControlError> {
    Ok(match &cfg.dhat {
        DhatSource::Oracle => DhatModel::Oracle,
        DhatSource::Estimator(spec) => match spec {
            EstimatorSpec::None => DhatModel::Zero,
            EstimatorSpec::Raw => DhatModel::Raw,
            EstimatorSpec::BksSmooth(c) => {
                let op = Operator::new(c.operator.clone())?;
                let deg = c.operator.n() as f64;
                let x = c.eval_x.unwrap_or((deg + 0.5) / (deg + 1.0));
                let ww = WindowWeights::new(&op, c.min_window, c.window, x)?;
                DhatModel::Fir(ww.weights(c.window).to_vec())
            }
            EstimatorSpec::Fir(c) => {
                let t = FirTable::new(&FirConfig {
                    s: cfg.s,
                    ..c.clone()
                })?;
                DhatModel::Fir(t.weights(c.window).to_vec())
            }
            EstimatorSpec::BksAdaptive(c) => adaptive_model(c, dt)?,
        },
    })
}

fn adaptive_model(c: &BksAdaptiveConfig, dt: f64) -> Result<DhatModel, ControlError> {
    // Validate exactly as the estimator does.
    let c = BksAdaptiveConfig { dt, ..c.clone() };
    crate::estimator::BksAdaptive::new(&c, 1)?;
    let op = Operator::new(c.operator.clone())?;
    let mut be = op.basis_evaluator();
    let mut z = vec![0.0; be.len()];
    let mut acc = 0.0;
    for i in 0..c.window {
        be.values_into(i as f64 / c.window as f64, &mut z)?;
        acc += z.iter().map(|v| v * v).sum::<f64>();
    }
    let z2 = acc / c.window as f64;
    let sigma = match c.law {
        WeightLaw::Leakage { sigma } => sigma,
        WeightLaw::Projection { .. } => 0.0,
    };
    Ok(DhatModel::Adaptive {
        g: c.gamma * z2,
        sigma,
        kappa: c.composite.unwrap_or(0.0),
    })
}

/// The closed-form DC gain from estimator error to tracking error (SPEC §4): 1/K_p for `direct`,
/// (1/L_p)(1 + (K_d L_d + L_p)/K_p) for `paper`, s².
pub fn dc_gain_closed_form(loop_kind: LoopKind, kp: f64, kd: f64, lp: f64, ld: f64) -> f64 {
    match loop_kind {
        LoopKind::Direct => 1.0 / kp,
        LoopKind::Paper => (1.0 + (kd * ld + lp) / kp) / lp,
    }
}
