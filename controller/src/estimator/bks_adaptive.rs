//! `bks-adaptive` and `bks-composite`: SPEC §4 readings (b) and (b′) — function approximation D̂ = Ŵᵀ Z(τ) (40)–(41) with a
//! Lyapunov-based weight law driven by the sliding variable s₁ = ė + μ_d e (30).
//!
//! # Model and law
//! Per joint, over one window [t_r, t_r + T_w): τ = (t − t_r)/T_w ∈ [0, 1), Z(τ) ∈ R^{N} the
//! basis values of the chosen operator (BKS with the paper's λ, or Stancu–Pólya (34)) from
//! `bks-operators`, and (40) D(t) = Wᵀ Z(τ) + ε with an ideal constant W per window and a
//! bounded approximation error |ε| ≤ ε̄. The estimate (41) is D̂ = Ŵᵀ Z(τ), W̃ = W − Ŵ.
//!
//! # Derivation
//! With computed torque the plant is q̈ = u + D; with u = q̈_d − K_d ė − K_p e − D̂ (26) (state
//! form) the error obeys ë = −K_d ė − K_p e + W̃ᵀZ + ε. If K_p = μ(K_d − μ) for the surface
//! slope μ (= μ_d), then ṡ₁ = ë + μ ė = −k s₁ + W̃ᵀZ + ε with k = K_d − μ > 0. Take
//!
//! V = ½ s₁² + ½ W̃ᵀ Γ⁻¹ W̃,   Γ = γ I, γ > 0.
//!
//! Then V̇ = −k s₁² + s₁ε + W̃ᵀ(Z s₁ − Γ⁻¹ dŴ/dt) (W constant in the window, dW̃/dt = −dŴ/dt).
//! * **Leakage (σ-modification):** dŴ/dt = Γ(Z s₁ − σ Ŵ), σ > 0. Then
//!   V̇ = −k s₁² + s₁ε + σ W̃ᵀŴ ≤ −(k/2) s₁² − (σ/2)|W̃|² + ε̄²/(2k) + (σ/2)|W|²,
//!   so s₁ and W̃ are uniformly ultimately bounded, with V ≤ max(V(0), c/a), a = min(k, σγ),
//!   c = ε̄²/(2k) + σ|W|²/2; the price is a bias of order σ|W|/|Z|² in Ŵ.
//! * **Projection:** dŴ/dt = Proj(ΓZ s₁) onto the box |Ŵ_i| ≤ W_max (componentwise: the update
//!   is zeroed when it would push a component at the bound outward). Projection only removes
//!   components with W̃_i·(update)_i ≤ 0 (for |W_i| ≤ W_max), so V̇ ≤ −k s₁² + s₁ε; Ŵ stays bounded
//!   by construction and s₁ converges to the ε-neighbourhood |s₁| ≤ ε̄/k.
//!
//! For gains with K_p ≠ μ(K_d − μ) (Table 2: K_p = 14, K_d = 10, μ_d = 5) the extra term
//! (μ(K_d − μ) − K_p)·e enters ṡ₁; since ė = −μ e + s₁ is input-to-state stable, it is a bounded
//! perturbation and the bounds above hold with ε̄ enlarged. In the controller s₁ is formed from
//! the observer's estimates ρ + μ_d ê (27), the only information available from position.
//!
//! # Composite adaptation (`bks-composite`, SPEC §4 reading (b′))
//! The law is also driven by the prediction error against the raw α-β-γ estimate r (the signal
//! actually available; r = D + η with η the residual's estimation error, bounded for bounded
//! Ḋ since the residual's error dynamics are the stable (I − KH)F of SPEC §3):
//!
//! dŴ/dt = Γ(Z s₁ + κ Z (r − ŴᵀZ) − σŴ),  κ > 0.
//!
//! With the same V = ½ s₁² + ½ W̃ᵀΓ⁻¹W̃ and r − ŴᵀZ = W̃ᵀZ + ε + η:
//! V̇ = −k s₁² + s₁ε − κ(W̃ᵀZ)² − κ W̃ᵀZ (ε + η) + σ W̃ᵀŴ
//!    ≤ −(k/2) s₁² − (κ/2)(W̃ᵀZ)² − (σ/2)|W̃|² + ε̄²/(2k) + κ(ε̄ + η̄)²/2 + (σ/2)|W|²,
//! so s₁ and W̃ are again uniformly ultimately bounded; the new term −(κ/2)(W̃ᵀZ)² makes the
//! estimate D̂ = ŴᵀZ converge to r (hence to D up to ε + η) even where s₁ carries little
//! information, e.g. for a constant D (tested: `bks_composite_converges_on_a_constant`). As in
//! (b), s₁ is formed from the α-β-γ estimates, and for gains with K_p ≠ μ(K_d − μ) the mismatch
//! term enters as a bounded perturbation. Discretised like (b): the prediction error uses the
//! weights before the step's update.
//!
//! # Discretisation and windows
//! Explicit Euler at the control period T: Ŵ ← Ŵ + T·(law), then D̂(k) = Ŵᵀ Z(τ_k); Z(τ) on the
//! window's grid τ_c = c/T_w is tabulated at construction (`BasisEvaluator`), a step only reads it. The window
//! restarts by the [`super::window::RestartRule`] or when τ reaches 1 (window length T_w =
//! `window` samples). At a restart Ŵ ← D̂·1: since Z is a partition of unity, D̂ is continuous
//! across the restart and the new window starts from a constant.

use super::traits::{DisturbanceEstimator, EstimatorInput};
use super::window::{RestartRule, Restarter};
use crate::control::error::{check_positive, ControlError};
use crate::robot::MAX_DOF;
use bks_operators::{BasisEvaluator, Operator, OperatorSpec};

/// The weight law (module docs).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum WeightLaw {
    /// dŴ/dt = Γ(Z s₁ − σŴ), σ > 0 (s⁻¹).
    Leakage {
        /// Leakage rate σ, s⁻¹.
        sigma: f64,
    },
    /// dŴ/dt = Proj(Γ Z s₁) onto |Ŵ_i| ≤ bound (rad/s²).
    Projection {
        /// Box half-width W_max, rad/s².
        bound: f64,
    },
}

/// Parameters of [`BksAdaptive`].
#[derive(Debug, Clone, PartialEq)]
pub struct BksAdaptiveConfig {
    /// The basis' operator (default `OperatorSpec::bks_paper()`).
    pub operator: OperatorSpec,
    /// Adaptation gain γ (Γ = γI), s⁻² per unit of s₁·Z (default 2000).
    pub gamma: f64,
    /// Weight law (default leakage σ = 0.05 s⁻¹).
    pub law: WeightLaw,
    /// Window length T_w in samples (default 250, i.e. 0.25 s at 1 kHz).
    pub window: usize,
    /// Restart rule (default: paper rule 2, boundary-layer exit with φ = 0.05 rad/s).
    pub rule: RestartRule,
    /// Control period T, s (set by the controller).
    pub dt: f64,
    /// Composite adaptation (reading (b′), `bks-composite`): the prediction-error weight κ > 0
    /// (s⁻¹); `None` is the plain law of reading (b) (`bks-adaptive`). See the module docs.
    pub composite: Option<f64>,
}

impl Default for BksAdaptiveConfig {
    fn default() -> Self {
        Self {
            operator: OperatorSpec::bks_paper(),
            gamma: 2000.0,
            law: WeightLaw::Leakage { sigma: 0.05 },
            window: 250,
            rule: RestartRule::BoundaryLayer { phi: 0.05 },
            dt: 1e-3,
            composite: None,
        }
    }
}

impl BksAdaptiveConfig {
    /// `bks-composite` defaults: the basis, γ = 2000, window and restart rule of `bks-adaptive`,
    /// with κ = [`COMPOSITE_KAPPA`] and the **projection** law (bound [`COMPOSITE_BOUND`])
    /// instead of leakage: the σŴ term has no equilibrium at Ŵ = D·1, so with leakage the
    /// estimate of a constant D settles biased — measured in the ideal loop of
    /// `tests/estimators_predict.rs` (`bks_composite_converges_on_a_constant`): D̂ = 3.2218 for
    /// D = 3 with σ = 0.05 s⁻¹ (+7.4 %), against D to 1e-15 with projection, which keeps the
    /// exact equilibrium Ŵ = D·1 (Z is a partition of unity). The leakage law stays available
    /// (`law = "leakage"`, `sigma`); the Lyapunov argument above covers both (for projection,
    /// drop the σ terms: projection only removes components with W̃ᵢ·(update)ᵢ ≤ 0).
    pub fn composite() -> Self {
        Self {
            composite: Some(COMPOSITE_KAPPA),
            law: WeightLaw::Projection {
                bound: COMPOSITE_BOUND,
            },
            ..Self::default()
        }
    }
}

/// Default prediction-error weight κ of `bks-composite`, s⁻¹: with γ = 2000 the prediction-error
/// loop d(ŴᵀZ)/dt ≈ −γκ|Z|²(ŴᵀZ − r) has rate γκ|Z|² ∈ [100, 500] s⁻¹ for the BKS basis
/// (|Z|² ∈ [0.2, 1] over the window) — slower than the α-β-γ residual, so its noise is averaged —
/// and its explicit-Euler factor Tγκ|Z|² ≤ 0.5 at T = 1 ms stays well inside the stability
/// limit 2.
pub const COMPOSITE_KAPPA: f64 = 0.25;

/// Default projection bound of `bks-composite`, rad/s² (above every |D| of the four SPEC §4
/// cases on the PUMA 560 in acceleration form).
pub const COMPOSITE_BOUND: f64 = 1000.0;

/// The adaptive estimator (module docs). Allocation-free per step (buffers sized at
/// construction).
#[derive(Debug, Clone)]
pub struct BksAdaptive {
    n: usize,
    nb: usize,
    gamma: f64,
    law: WeightLaw,
    window: usize,
    dt: f64,
    /// Z(τ_c), τ_c = c/window, c = 0..window−1, tabulated at construction (row-major).
    ztab: Vec<f64>,
    w: Vec<f64>,
    count: [usize; MAX_DOF],
    d: [f64; MAX_DOF],
    restarter: Restarter,
    restart: [bool; MAX_DOF],
    kappa: f64,
}

impl BksAdaptive {
    /// Builds the estimator for n joints.
    ///
    /// # Errors
    /// [`ControlError::Operator`]; [`ControlError::Parameter`] for γ, σ, bound, dt not finite > 0,
    /// window ∉ 2..=10⁶, φ invalid.
    pub fn new(cfg: &BksAdaptiveConfig, n: usize) -> Result<Self, ControlError> {
        if n == 0 || n > MAX_DOF {
            return Err(ControlError::Parameter {
                name: "dof",
                value: n as f64,
                allowed: "1..=8",
            });
        }
        let op = Operator::new(cfg.operator.clone())?;
        let gamma = check_positive("adaptation_gamma", cfg.gamma, "finite > 0")?;
        let dt = check_positive("control dt", cfg.dt, "finite > 0 s")?;
        match cfg.law {
            WeightLaw::Leakage { sigma } => {
                check_positive("leakage_sigma", sigma, "finite > 0 s^-1")?;
            }
            WeightLaw::Projection { bound } => {
                check_positive("projection_bound", bound, "finite > 0 rad/s^2")?;
            }
        }
        let kappa = match cfg.composite {
            Some(k) => check_positive("kappa", k, "finite > 0 s^-1")?,
            None => 0.0,
        };
        if cfg.window < 2 {
            return Err(ControlError::Parameter {
                name: "adaptive window",
                value: cfg.window as f64,
                allowed: ">= 2 samples",
            });
        }
        let mut basis: BasisEvaluator = op.basis_evaluator();
        let nb = basis.len();
        let mut ztab = vec![0.0; cfg.window * nb];
        for (c, row) in ztab.chunks_mut(nb).enumerate() {
            basis.values_into(c as f64 / cfg.window as f64, row)?;
        }
        Ok(Self {
            n,
            nb,
            gamma,
            law: cfg.law,
            window: cfg.window,
            dt,
            ztab,
            w: vec![0.0; n * nb],
            count: [0; MAX_DOF],
            d: [0.0; MAX_DOF],
            restarter: Restarter::new(cfg.rule)?,
            restart: [false; MAX_DOF],
            kappa,
        })
    }

    /// Ŵ of joint j (N basis weights, rad/s²).
    pub fn weights(&self, j: usize) -> &[f64] {
        &self.w[j * self.nb..(j + 1) * self.nb]
    }
}

impl DisturbanceEstimator for BksAdaptive {
    fn name(&self) -> &'static str {
        if self.kappa > 0.0 {
            "bks-composite"
        } else {
            "bks-adaptive"
        }
    }
    fn dof(&self) -> usize {
        self.n
    }
    fn reset(&mut self) {
        self.w.iter_mut().for_each(|v| *v = 0.0);
        self.count = [0; MAX_DOF];
        self.d = [0.0; MAX_DOF];
        self.restarter.reset();
    }

    fn update(&mut self, input: &EstimatorInput<'_>, d_hat: &mut [f64]) {
        let (n, nb) = (self.n, self.nb);
        self.restarter.update(n, input.s1, &mut self.restart);
        for j in 0..n {
            let wj = &mut self.w[j * nb..(j + 1) * nb];
            if self.restart[j] || self.count[j] >= self.window {
                wj.iter_mut().for_each(|v| *v = self.d[j]);
                self.count[j] = 0;
            }
            let c = self.count[j];
            let z = &self.ztab[c * nb..(c + 1) * nb];
            // Composite drive: s₁ + κ(r − ŴᵀZ), the prediction error against the raw estimate
            // r with the weights before this step's update (κ = 0: reading (b)).
            let s = if self.kappa > 0.0 {
                let pred: f64 = wj.iter().zip(z).map(|(w, z)| w * z).sum();
                input.s1[j] + self.kappa * (input.raw[j] - pred)
            } else {
                input.s1[j]
            };
            let g = self.dt * self.gamma;
            match self.law {
                WeightLaw::Leakage { sigma } => {
                    for (w, z) in wj.iter_mut().zip(z) {
                        *w += g * (z * s - sigma * *w);
                    }
                }
                WeightLaw::Projection { bound } => {
                    for (w, z) in wj.iter_mut().zip(z) {
                        let step = g * z * s;
                        let next = *w + step;
                        if next.abs() <= bound {
                            *w = next;
                        } else if w.abs() < bound {
                            // move to the face of the box and stop there (projection)
                            *w = bound.copysign(next);
                        }
                    }
                }
            }
            let est: f64 = wj.iter().zip(z).map(|(w, z)| w * z).sum();
            self.d[j] = est;
            d_hat[j] = est;
            self.count[j] += 1;
        }
    }
}
