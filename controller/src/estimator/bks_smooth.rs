//! `bks-smooth`: SPEC §4 reading (a) — the BKS operator as a positive, unit-DC-gain FIR smoother
//! of the raw α-β-γ estimate over a window that restarts by the paper's rules.

use super::traits::{DisturbanceEstimator, EstimatorInput};
use super::window::{RestartRule, RestartingRing, WindowWeights};
use crate::control::error::ControlError;
use crate::robot::MAX_DOF;
use bks_operators::{Operator, OperatorSpec};

/// Parameters of [`BksSmooth`].
#[derive(Debug, Clone, PartialEq)]
pub struct BksSmoothConfig {
    /// The operator (default: BKS with the paper's λ = (−2, 4, 5.5, 4, −2), n = 6,
    /// `OperatorSpec::bks_paper()`); any positive operator of `bks-operators` works.
    pub operator: OperatorSpec,
    /// Maximum window length m_max in samples (default 7·n = 42, i.e. 42 ms at 1 kHz).
    pub window: usize,
    /// Window length right after a restart, m_min ≥ 2 (default n + 1 = 7).
    pub min_window: usize,
    /// Basis argument x ∈ [0, 1] (None: (n + ½)/(n + 1), the newest Kantorovich cell's
    /// midpoint; see [`super::window`] for the lag/smoothing trade-off).
    pub eval_x: Option<f64>,
    /// Window restart rule (default: paper rule 1, sliding-surface crossings).
    pub rule: RestartRule,
}

impl Default for BksSmoothConfig {
    fn default() -> Self {
        Self {
            operator: OperatorSpec::bks_paper(),
            window: 42,
            min_window: 7,
            eval_x: None,
            rule: RestartRule::SurfaceCrossing,
        }
    }
}

/// D̂_j(k) = Σ_{i<m_j} w_i(x; m_j) r_j(k − m_j + 1 + i): the operator applied to the
/// piecewise-linear interpolant of joint j's last m_j raw estimates r_j, m_j = samples since its
/// last restart, kept in [m_min, m_max] (fewer only before that many samples exist; with one
/// sample D̂ = r). Weights from [`WindowWeights`]; ring buffer allocated at construction, so
/// a step is allocation-free and O(n·m_max).
#[derive(Debug, Clone)]
pub struct BksSmooth {
    n: usize,
    weights: WindowWeights,
    ring: RestartingRing,
}

impl BksSmooth {
    /// Builds the smoother for n joints.
    ///
    /// # Errors
    /// [`ControlError::Operator`] for an invalid operator (or one with a node outside its own
    /// window), [`ControlError::Parameter`] for window lengths, x or φ out of range.
    pub fn new(cfg: &BksSmoothConfig, n: usize) -> Result<Self, ControlError> {
        if n == 0 || n > MAX_DOF {
            return Err(ControlError::Parameter {
                name: "dof",
                value: n as f64,
                allowed: "1..=8",
            });
        }
        let op = Operator::new(cfg.operator.clone())?;
        let deg = cfg.operator.n() as f64;
        let x = cfg.eval_x.unwrap_or((deg + 0.5) / (deg + 1.0));
        let weights = WindowWeights::new(&op, cfg.min_window, cfg.window, x)?;
        Ok(Self {
            n,
            weights,
            ring: RestartingRing::new(n, cfg.window, cfg.rule)?,
        })
    }

    /// The FIR tables (lag, noise gain, DC gain per window length).
    pub fn weights(&self) -> &WindowWeights {
        &self.weights
    }

    /// Current window length of joint j, samples.
    pub fn window_len(&self, j: usize) -> usize {
        self.ring.len(j)
    }

    /// Number of restarts of joint j so far.
    pub fn restarts(&self, j: usize) -> usize {
        self.ring.restarts(j)
    }
}

impl DisturbanceEstimator for BksSmooth {
    fn name(&self) -> &'static str {
        "bks-smooth"
    }
    fn dof(&self) -> usize {
        self.n
    }
    fn reset(&mut self) {
        self.ring.reset();
    }

    fn update(&mut self, input: &EstimatorInput<'_>, d_hat: &mut [f64]) {
        let table = &self.weights;
        self.ring.fir_step(
            self.n,
            input.raw,
            input.s1,
            table.min_len(),
            |m| table.weights(m),
            d_hat,
        );
    }
}
