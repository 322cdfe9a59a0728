//! `bks-smooth`: SPEC §4 reading (a) — the BKS operator as a positive, unit-DC-gain FIR smoother
//! of the raw α-β-γ estimate over a window that restarts by the paper's rules.

use super::traits::{DisturbanceEstimator, EstimatorInput};
use super::window::{RestartRule, Restarter, WindowWeights};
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
    cap: usize,
    ring: Vec<f64>,
    head: usize,
    total: usize,
    len: [usize; MAX_DOF],
    restarter: Restarter,
    restart: [bool; MAX_DOF],
    restarts: [usize; MAX_DOF],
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
        let restarter = Restarter::new(cfg.rule)?;
        let cap = cfg.window;
        Ok(Self {
            n,
            weights,
            cap,
            ring: vec![0.0; n * cap],
            head: 0,
            total: 0,
            len: [0; MAX_DOF],
            restarter,
            restart: [false; MAX_DOF],
            restarts: [0; MAX_DOF],
        })
    }

    /// The FIR tables (lag, noise gain, DC gain per window length).
    pub fn weights(&self) -> &WindowWeights {
        &self.weights
    }

    /// Current window length of joint j, samples.
    pub fn window_len(&self, j: usize) -> usize {
        self.len[j]
    }

    /// Number of restarts of joint j so far.
    pub fn restarts(&self, j: usize) -> usize {
        self.restarts[j]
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
        self.ring.iter_mut().for_each(|v| *v = 0.0);
        self.head = 0;
        self.total = 0;
        self.len = [0; MAX_DOF];
        self.restarts = [0; MAX_DOF];
        self.restarter.reset();
    }

    fn update(&mut self, input: &EstimatorInput<'_>, d_hat: &mut [f64]) {
        let (n, cap) = (self.n, self.cap);
        for j in 0..n {
            self.ring[j * cap + self.head] = input.raw[j];
        }
        self.head = (self.head + 1) % cap;
        self.total += 1;
        self.restarter.update(n, input.s1, &mut self.restart);
        let m_min = self.weights.min_len();
        for j in 0..n {
            if self.restart[j] {
                self.restarts[j] += 1;
                self.len[j] = m_min.min(self.total);
            } else {
                self.len[j] = (self.len[j] + 1).min(cap);
            }
            let m = self.len[j];
            if m < m_min {
                // Before m_min samples exist: the newest sample (no smoothing yet).
                d_hat[j] = input.raw[j];
                continue;
            }
            let w = self.weights.weights(m);
            let row = &self.ring[j * cap..(j + 1) * cap];
            // oldest of the m samples sits at head − m (mod cap)
            let start = (self.head + cap - m) % cap;
            let mut acc = 0.0;
            let first = (cap - start).min(m);
            for (wi, r) in w[..first].iter().zip(&row[start..start + first]) {
                acc += wi * r;
            }
            for (wi, r) in w[first..].iter().zip(&row[..m - first]) {
                acc += wi * r;
            }
            d_hat[j] = acc;
        }
    }
}
