//! The sliding window of the BKS estimators: FIR weights of an operator on the window samples
//! ([`WindowWeights`]) and the paper's two window-restart rules ([`RestartRule`], [`Restarter`]).
//!
//! # Weights (SPEC §4 reading (a))
//! The window holds the last m samples r_0 (oldest) … r_{m−1} (newest) of a signal. They are
//! placed uniformly on the operator's domain [lo, hi] = [0, 1] ∪ (span of its nodes or cells)
//! — [0, 1] for BK/KS/BKS; [0, (m+p+β)/(m+γ)] for Stancu (34), whose nodes leave [0, 1] —
//! with the newest sample at hi. f_pl is their piecewise-linear interpolant; the operator's
//! functionals of f_pl are exact linear combinations of the samples (`Samples::point_weights`,
//! `Samples::cell_weights` of `bks-operators`) and the basis values φ_k(x) come from
//! `Operator::basis_evaluator`, so
//!
//! L(f_pl; x) = Σ_k φ_k(x) F_k(f_pl) = Σ_i w_i(x) r_i.
//!
//! For a positive operator w_i ≥ 0 and Σ w_i = 1 (unit DC gain). For an operator on [0, 1] these
//! are exactly `bks_operators::SampleWeights` (tested). The weights for every window length
//! m = m_min..=m_max are tabulated at construction; a step only reads the table.
//!
//! **Lag.** For a signal linear in time over the window, f_pl is exact and the estimate equals
//! the signal at window position x̄ = Σ w_i t_i (the operator's first moment K(e₁; x) on
//! [0, 1]); the estimate lags the newest sample by (m − 1)(1 − x̄/hi) sample periods
//! ([`WindowWeights::lag_samples`]). x = 1 gives the least lag but, for Bernstein-type bases,
//! L(f; 1) only sees the newest cell (BKS/KS: a boxcar over the last 1/(n+1) of the window;
//! Stancu: the newest sample alone) — little smoothing. Smaller x smooths more and lags more;
//! the default x = (n + ½)/(n + 1) is the midpoint of the newest Kantorovich cell.
//!
//! # Restarts (paper §2.2, after (14))
//! Rule 1: the sampling window starts when the sliding variable crosses the sliding surface,
//! i.e. s₁ = ė + μ_d e changes sign. Rule 2: it starts when s₁ leaves the boundary layer
//! |s₁| ≤ φ; while s₁ stays outside, the window keeps sliding at its maximum length ("set
//! according to the application"). A restart shortens the window to its minimum length m_min
//! (the newest m_min samples are kept so the estimate stays a smoother).

use crate::control::error::{check_positive, ControlError};
use crate::robot::MAX_DOF;
use bks_operators::{Functional, Operator, Samples};

/// When the estimator's window restarts (module docs).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum RestartRule {
    /// Never: a plain sliding window of maximum length.
    Never,
    /// Paper rule 1: restart when s₁ changes sign (strictly).
    SurfaceCrossing,
    /// Paper rule 2: restart when |s₁| goes from ≤ φ to > φ (boundary-layer exit), φ > 0 rad/s.
    BoundaryLayer {
        /// Boundary-layer half-width φ, rad/s.
        phi: f64,
    },
}

impl RestartRule {
    /// Validates φ > 0 finite for [`RestartRule::BoundaryLayer`].
    ///
    /// # Errors
    /// [`ControlError::Parameter`].
    pub fn validate(&self) -> Result<(), ControlError> {
        if let RestartRule::BoundaryLayer { phi } = self {
            check_positive("boundary_layer_phi", *phi, "finite > 0 rad/s")?;
        }
        Ok(())
    }
}

/// Per-joint restart detector for a [`RestartRule`]. Allocation-free.
#[derive(Debug, Clone, Copy)]
pub struct Restarter {
    rule: RestartRule,
    prev: [f64; MAX_DOF],
    started: bool,
}

impl Restarter {
    /// A detector for `rule` (validated).
    ///
    /// # Errors
    /// As [`RestartRule::validate`].
    pub fn new(rule: RestartRule) -> Result<Self, ControlError> {
        rule.validate()?;
        Ok(Self {
            rule,
            prev: [0.0; MAX_DOF],
            started: false,
        })
    }

    /// The rule.
    pub fn rule(&self) -> RestartRule {
        self.rule
    }

    /// Forgets the previous s₁.
    pub fn reset(&mut self) {
        self.started = false;
    }

    /// Feeds s₁(k) of n joints; `restart[j]` is set to whether joint j's window restarts now.
    /// The first call never restarts.
    #[inline]
    pub fn update(&mut self, n: usize, s1: &[f64], restart: &mut [bool; MAX_DOF]) {
        for j in 0..n {
            let (p, s) = (self.prev[j], s1[j]);
            restart[j] = self.started
                && match self.rule {
                    RestartRule::Never => false,
                    RestartRule::SurfaceCrossing => (p < 0.0 && s > 0.0) || (p > 0.0 && s < 0.0),
                    RestartRule::BoundaryLayer { phi } => p.abs() <= phi && s.abs() > phi,
                };
            self.prev[j] = s;
        }
        self.started = true;
    }
}

/// The operator's domain [lo, hi]: [0, 1] joined with the span of its nodes or cells.
pub(crate) fn operator_domain(op: &Operator) -> (f64, f64) {
    let (mut lo, mut hi) = (0.0_f64, 1.0_f64);
    match op.functional() {
        Functional::Points(p) => p.iter().for_each(|&t| {
            lo = lo.min(t);
            hi = hi.max(t);
        }),
        Functional::Cells(c) => c.iter().for_each(|&(a, b)| {
            lo = lo.min(a);
            hi = hi.max(b);
        }),
    }
    (lo, hi)
}

/// Tabulated FIR weights w_i(x) of an operator on m = m_min..=m_max window samples (module
/// docs). Built once; [`WindowWeights::weights`] is a slice lookup.
#[derive(Debug, Clone)]
pub struct WindowWeights {
    m_min: usize,
    m_max: usize,
    x: f64,
    /// Concatenated tables; table m starts at offsets[m − m_min].
    table: Vec<f64>,
    offsets: Vec<usize>,
    domain: (f64, f64),
}

impl WindowWeights {
    /// Weights of `op` at basis argument `x` ∈ [0, 1] for window lengths 2 ≤ m_min ≤ m ≤ m_max.
    ///
    /// # Errors
    /// [`ControlError::Parameter`] for m_min < 2, m_max < m_min, m_max > 100 000 or x ∉ [0, 1];
    /// [`ControlError::Operator`] from the operators crate.
    pub fn new(op: &Operator, m_min: usize, m_max: usize, x: f64) -> Result<Self, ControlError> {
        if m_min < 2 {
            return Err(ControlError::Parameter {
                name: "min_window",
                value: m_min as f64,
                allowed: ">= 2 samples",
            });
        }
        if m_max < m_min || m_max > 100_000 {
            return Err(ControlError::Parameter {
                name: "window",
                value: m_max as f64,
                allowed: "min_window..=100000 samples",
            });
        }
        crate::control::error::check_range("eval_x", x, 0.0, 1.0, "0 <= x <= 1")?;
        let domain = operator_domain(op);
        let mut be = op.basis_evaluator();
        let mut phi = vec![0.0; op.len()];
        be.values_into(x, &mut phi)?;
        let mut table = Vec::new();
        let mut offsets = Vec::new();
        for m in m_min..=m_max {
            offsets.push(table.len());
            let w = Self::weights_for(op, &phi, domain, m)?;
            table.extend_from_slice(&w);
        }
        Ok(Self {
            m_min,
            m_max,
            x,
            table,
            offsets,
            domain,
        })
    }

    fn weights_for(
        op: &Operator,
        phi: &[f64],
        (lo, hi): (f64, f64),
        m: usize,
    ) -> Result<Vec<f64>, ControlError> {
        let mut t: Vec<f64> = (0..m)
            .map(|i| lo + (hi - lo) * i as f64 / (m - 1) as f64)
            .collect();
        t[0] = lo;
        t[m - 1] = hi;
        let grid = Samples::new(t, vec![0.0; m])?;
        let mut w = vec![0.0; m];
        match op.functional() {
            Functional::Points(p) => {
                for (k, &tk) in p.iter().enumerate() {
                    grid.point_weights(tk, |i, c| w[i] += phi[k] * c)?;
                }
            }
            Functional::Cells(c) => {
                for (k, &(a, b)) in c.iter().enumerate() {
                    grid.cell_weights(a, b, |i, c| w[i] += phi[k] * c)?;
                }
            }
        }
        Ok(w)
    }

    /// Smallest tabulated window length.
    pub fn min_len(&self) -> usize {
        self.m_min
    }
    /// Largest tabulated window length.
    pub fn max_len(&self) -> usize {
        self.m_max
    }
    /// The basis argument x.
    pub fn eval_x(&self) -> f64 {
        self.x
    }
    /// The window's span [lo, hi] in operator coordinates.
    pub fn domain(&self) -> (f64, f64) {
        self.domain
    }

    /// w_0 (oldest) … w_{m−1} (newest) for m ∈ [min_len, max_len] (m is clamped into the table
    /// range by the caller; out-of-range m returns the nearest table — callers never pass one).
    #[inline]
    pub fn weights(&self, m: usize) -> &[f64] {
        let m = m.clamp(self.m_min, self.m_max);
        let o = self.offsets[m - self.m_min];
        &self.table[o..o + m]
    }

    /// Σ w_i (the DC gain; 1 for every operator whose basis is a partition of unity).
    pub fn dc_gain(&self, m: usize) -> f64 {
        self.weights(m).iter().sum()
    }

    /// Lag of the FIR in sample periods for window length m: (m − 1) − Σ_i w_i·i / Σ_i w_i.
    pub fn lag_samples(&self, m: usize) -> f64 {
        let w = self.weights(m);
        let s: f64 = w.iter().sum();
        let c: f64 = w.iter().enumerate().map(|(i, v)| v * i as f64).sum();
        (m - 1) as f64 - c / s
    }

    /// Noise gain Σ w_i² (variance factor for white input) for window length m.
    pub fn noise_gain(&self, m: usize) -> f64 {
        self.weights(m).iter().map(|v| v * v).sum()
    }
}

/// The per-joint ring of raw estimates r_j behind a window that restarts (SPEC §4 reading (a)
/// and the FIR controls of issue 13): the newest `cap` samples of each joint, and per joint the
/// window length m_j = samples since its last restart, kept in [m_min, cap] (fewer only before
/// that many samples exist). Shared by [`super::BksSmooth`] and [`super::FirEstimator`];
/// allocated once, allocation-free per step.
#[derive(Debug, Clone)]
pub(crate) struct RestartingRing {
    cap: usize,
    ring: Vec<f64>,
    head: usize,
    total: usize,
    len: [usize; MAX_DOF],
    restarter: Restarter,
    restart: [bool; MAX_DOF],
    restarts: [usize; MAX_DOF],
}

impl RestartingRing {
    /// A ring of `cap` samples for n joints with the restart `rule`.
    pub(crate) fn new(n: usize, cap: usize, rule: RestartRule) -> Result<Self, ControlError> {
        Ok(Self {
            cap,
            ring: vec![0.0; n * cap],
            head: 0,
            total: 0,
            len: [0; MAX_DOF],
            restarter: Restarter::new(rule)?,
            restart: [false; MAX_DOF],
            restarts: [0; MAX_DOF],
        })
    }

    /// Back to the state after construction.
    pub(crate) fn reset(&mut self) {
        self.ring.iter_mut().for_each(|v| *v = 0.0);
        self.head = 0;
        self.total = 0;
        self.len = [0; MAX_DOF];
        self.restarts = [0; MAX_DOF];
        self.restarter.reset();
    }

    /// Appends the newest raw values of the first n joints and advances each window: a restart
    /// (from the sliding surfaces s1) sets m_j = min(m_min, samples so far), otherwise m_j grows
    /// by one up to `cap`.
    #[inline]
    pub(crate) fn push(&mut self, n: usize, raw: &[f64], s1: &[f64], m_min: usize) {
        let cap = self.cap;
        for j in 0..n {
            self.ring[j * cap + self.head] = raw[j];
        }
        self.head = (self.head + 1) % cap;
        self.total += 1;
        self.restarter.update(n, s1, &mut self.restart);
        for j in 0..n {
            if self.restart[j] {
                self.restarts[j] += 1;
                self.len[j] = m_min.min(self.total);
            } else {
                self.len[j] = (self.len[j] + 1).min(cap);
            }
        }
    }

    /// One estimator step of a window FIR (SPEC §4 reading (a) and its controls): push the
    /// newest raw values, then D̂_j = Σ_i w_i(m_j) r_j over the window, with `weights(m)` the
    /// table row for length m; before m_min samples exist, D̂_j = the newest sample.
    #[inline]
    pub(crate) fn fir_step<'w>(
        &mut self,
        n: usize,
        raw: &[f64],
        s1: &[f64],
        m_min: usize,
        weights: impl Fn(usize) -> &'w [f64],
        d_hat: &mut [f64],
    ) {
        self.push(n, raw, s1, m_min);
        for j in 0..n {
            let m = self.len[j];
            d_hat[j] = if m < m_min {
                raw[j]
            } else {
                self.dot(j, weights(m))
            };
        }
    }

    /// Current window length m_j of joint j, samples.
    #[inline]
    pub(crate) fn len(&self, j: usize) -> usize {
        self.len[j]
    }

    /// Restarts of joint j so far.
    pub(crate) fn restarts(&self, j: usize) -> usize {
        self.restarts[j]
    }

    /// Σ_i w_i r_j(k − m + 1 + i) over the newest m = w.len() ≤ cap samples of joint j, oldest
    /// first (the FIR output for the weights w).
    #[inline]
    pub(crate) fn dot(&self, j: usize, w: &[f64]) -> f64 {
        let (cap, m) = (self.cap, w.len());
        let row = &self.ring[j * cap..(j + 1) * cap];
        // oldest of the m samples sits at head − m (mod cap)
        let start = (self.head + cap - m) % cap;
        let first = (cap - start).min(m);
        let mut acc = 0.0;
        for (wi, r) in w[..first].iter().zip(&row[start..start + first]) {
            acc += wi * r;
        }
        for (wi, r) in w[first..].iter().zip(&row[..m - first]) {
            acc += wi * r;
        }
        acc
    }
}
