//! Window FIR estimators with lag handling: `bks-predict` (SPEC §4 reading (a′)) and the
//! non-BKS controls `boxcar` (for reading (a), `bks-smooth`) and `lsq-predict` (for (a′)).
//!
//! All three run on the same machinery as `bks-smooth` ([`super::BksSmooth`]): per joint, the last
//! m raw α-β-γ residual estimates r_0 (oldest) … r_{m−1} (newest), m growing from m_min to m_max
//! after a restart by the same [`RestartRule`], and D̂ = Σ_i w_i(m) r_i with weights tabulated for
//! every m at construction (a step reads a table: allocation-free, O(n·m_max)).
//!
//! # Weights
//! Positions are in samples, i = 0 … m−1 (newest at m − 1). For a signal linear in time,
//! r_i = a + b·i, an FIR with Σw = 1 returns a + b·c with c = Σ i·w_i, its **first moment**; its
//! lag behind the newest sample is (m − 1) − c samples.
//! * `boxcar`: w_i = 1/m; c = (m − 1)/2, lag (m − 1)/2 (closed form).
//! * `bks-predict`: the operator evaluated at the window's newest end x_a = `eval_x` (default 1)
//!   gives weights w^a (the BKS FIR of [`WindowWeights`]) with first moment c_a; the same
//!   operator at the oldest end x_b = 0 gives w^b, c_b. The slope of the signal from the
//!   operator's own evaluations is b̂ = (L(x_a) − L(x_b))/(c_a − c_b) (exact for a linear
//!   signal); the estimate is moved forward from the operator's position c_a to the target
//!   p = (m − 1) + ℓ_res:
//!
//!   D̂ = L(x_a) + b̂·(p − c_a),  i.e.  w = w^a + (p − c_a)/(c_a − c_b)·(w^a − w^b).
//!
//! * `lsq-predict`: the least-squares line over the window, evaluated at the same target p:
//!   w_i = 1/m + (i − ī)(p − ī)/S, ī = (m − 1)/2, S = Σ(i − ī)² = m(m² − 1)/12.
//!
//! ℓ_res is the α-β-γ residual's own steady lag behind a ramp in D, from s alone
//! ([`residual_lag_samples`]; ≈ 2.92 samples at s = 0.55): the residual behaves like
//! D(k − ℓ_res) for slowly varying D, so the target p puts the estimate at the current D(k).
//! Consequently both predictors return D̂(k) = D(k) exactly in steady state for D linear in
//! time (zero steady-state lag; tested), at the price of a larger noise gain Σw_i² than the
//! smoothers. There is no tuned constant beyond m (and the operator).

use super::traits::{DisturbanceEstimator, EstimatorInput};
use super::window::{RestartRule, RestartingRing, WindowWeights};
use crate::control::error::{check_range, ControlError};
use crate::robot::MAX_DOF;
use bks_operators::{Operator, OperatorSpec};

/// Steady-state lag ℓ_res (samples) of the α-β-γ residual-acceleration estimate behind a ramp
/// D(t) = c·t, for design parameter s ∈ (0, 1) (SPEC §3 gains (52), known-input observer).
///
/// With the error ε = x − x̂ of [θ, ω, d] and the per-period increment of a constant-jerk
/// plant g = c[T³/6, T²/2, T], the error recursion is ε(k) = (I − KH)(F ε(k−1) + g); its fixed
/// point ε* = (I − (I − KH)F)⁻¹(I − KH)g gives d̂ = D − ε*₃ = D(t − ε*₃/c), so
/// ℓ_res = ε*₃/(cT). In sample units (T = 1) the gains are K = [α, β, 2γ] and the result does not
/// depend on T.
///
/// # Errors
/// [`ControlError::Parameter`] for s ∉ (0, 1).
pub fn residual_lag_samples(s: f64) -> Result<f64, ControlError> {
    if !(s.is_finite() && s > 0.0 && s < 1.0) {
        return Err(ControlError::Parameter {
            name: "observer s",
            value: s,
            allowed: "0 < s < 1",
        });
    }
    let (a, b, g) = (
        1.0 - s * s,
        2.0 * (1.0 - s).powi(2),
        (1.0 - s).powi(3) / (1.0 + s),
    );
    let k = [a, b, 2.0 * g];
    let f = [[1.0, 1.0, 0.5], [0.0, 1.0, 1.0], [0.0, 0.0, 1.0]];
    let ikh = |x: [f64; 3]| [x[0] - k[0] * x[0], x[1] - k[1] * x[0], x[2] - k[2] * x[0]];
    let w = ikh([1.0 / 6.0, 0.5, 1.0]);
    let mut m = nalgebra::Matrix3::<f64>::identity();
    for j in 0..3 {
        let c = ikh([f[0][j], f[1][j], f[2][j]]);
        for i in 0..3 {
            m[(i, j)] -= c[i];
        }
    }
    let x = m
        .lu()
        .solve(&nalgebra::Vector3::new(w[0], w[1], w[2]))
        .ok_or(ControlError::Parameter {
            name: "observer s",
            value: s,
            allowed: "0 < s < 1 (singular lag system)",
        })?;
    Ok(x[2])
}

/// Which FIR (module docs).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FirKind {
    /// `bks-predict`.
    BksPredict,
    /// `boxcar`.
    Boxcar,
    /// `lsq-predict`.
    LsqPredict,
}

impl FirKind {
    /// The CLI name.
    pub fn name(self) -> &'static str {
        match self {
            FirKind::BksPredict => "bks-predict",
            FirKind::Boxcar => "boxcar",
            FirKind::LsqPredict => "lsq-predict",
        }
    }
}

/// Parameters of [`FirEstimator`].
#[derive(Debug, Clone, PartialEq)]
pub struct FirConfig {
    /// Which FIR.
    pub kind: FirKind,
    /// The operator of `bks-predict` (default BKS with the paper's λ; unused by the controls).
    pub operator: OperatorSpec,
    /// m_max, samples (default 42, as `bks-smooth`).
    pub window: usize,
    /// m_min ≥ 2 (default 7, as `bks-smooth`).
    pub min_window: usize,
    /// `bks-predict`: x_a ∈ (0, 1] (default 1, the window's newest end).
    pub eval_x: Option<f64>,
    /// Restart rule (default surface crossing, as `bks-smooth`).
    pub rule: RestartRule,
    /// The α-β-γ s whose residual lag ℓ_res the predictors compensate (set by the controller;
    /// default 0.55). Unused by `boxcar`.
    pub s: f64,
}

impl FirConfig {
    /// The defaults for `kind` (module docs; windows and restarts as `bks-smooth`).
    pub fn new(kind: FirKind) -> Self {
        Self {
            kind,
            operator: OperatorSpec::bks_paper(),
            window: 42,
            min_window: 7,
            eval_x: None,
            rule: RestartRule::SurfaceCrossing,
            s: 0.55,
        }
    }
}

/// Tabulated FIR weights for m = m_min..=m_max (module docs).
#[derive(Debug, Clone)]
pub struct FirTable {
    m_min: usize,
    m_max: usize,
    table: Vec<f64>,
    offsets: Vec<usize>,
}

impl FirTable {
    /// The weights of `cfg` (module docs).
    ///
    /// # Errors
    /// [`ControlError::Parameter`] for m_min < 2, m_max < m_min or > 100 000, x ∉ (0, 1], s ∉ (0, 1);
    /// [`ControlError::Operator`].
    pub fn new(cfg: &FirConfig) -> Result<Self, ControlError> {
        if cfg.min_window < 2 {
            return Err(ControlError::Parameter {
                name: "min_window",
                value: cfg.min_window as f64,
                allowed: ">= 2 samples",
            });
        }
        if cfg.window < cfg.min_window || cfg.window > 100_000 {
            return Err(ControlError::Parameter {
                name: "window",
                value: cfg.window as f64,
                allowed: "min_window..=100000 samples",
            });
        }
        let lag = match cfg.kind {
            FirKind::Boxcar => 0.0,
            _ => residual_lag_samples(cfg.s)?,
        };
        let (m_min, m_max) = (cfg.min_window, cfg.window);
        let mut table = Vec::new();
        let mut offsets = Vec::new();
        let bks = if cfg.kind == FirKind::BksPredict {
            let x = cfg.eval_x.unwrap_or(1.0);
            if !(x.is_finite() && x > 0.0 && x <= 1.0) {
                return Err(ControlError::Parameter {
                    name: "eval_x",
                    value: x,
                    allowed: "0 < x <= 1 (bks-predict)",
                });
            }
            let op = Operator::new(cfg.operator.clone())?;
            Some((
                WindowWeights::new(&op, m_min, m_max, x)?,
                WindowWeights::new(&op, m_min, m_max, 0.0)?,
            ))
        } else {
            if let Some(x) = cfg.eval_x {
                check_range("eval_x", x, 0.0, 1.0, "0 <= x <= 1")?;
            }
            None
        };
        for m in m_min..=m_max {
            offsets.push(table.len());
            let mf = m as f64;
            let p = (mf - 1.0) + lag;
            match cfg.kind {
                FirKind::Boxcar => table.extend(std::iter::repeat_n(1.0 / mf, m)),
                FirKind::LsqPredict => {
                    let mean = 0.5 * (mf - 1.0);
                    let ss = mf * (mf * mf - 1.0) / 12.0;
                    table.extend((0..m).map(|i| 1.0 / mf + (i as f64 - mean) * (p - mean) / ss));
                }
                FirKind::BksPredict => {
                    let (wa, wb) = bks.as_ref().expect("built above for bks-predict");
                    let (wa, wb) = (wa.weights(m), wb.weights(m));
                    let moment = |w: &[f64]| {
                        let s: f64 = w.iter().sum();
                        w.iter().enumerate().map(|(i, v)| v * i as f64).sum::<f64>() / s
                    };
                    let (ca, cb) = (moment(wa), moment(wb));
                    if !(ca - cb).is_finite() || (ca - cb).abs() < 1e-9 * mf {
                        return Err(ControlError::Parameter {
                            name: "eval_x",
                            value: cfg.eval_x.unwrap_or(1.0),
                            allowed: "an x whose first moment differs from x = 0's",
                        });
                    }
                    let f = (p - ca) / (ca - cb);
                    table.extend(wa.iter().zip(wb).map(|(a, b)| a + f * (a - b)));
                }
            }
        }
        Ok(Self {
            m_min,
            m_max,
            table,
            offsets,
        })
    }

    /// Smallest tabulated m.
    pub fn min_len(&self) -> usize {
        self.m_min
    }
    /// Largest tabulated m.
    pub fn max_len(&self) -> usize {
        self.m_max
    }
    /// w_0 (oldest) … w_{m−1} (newest), m clamped into [min_len, max_len].
    #[inline]
    pub fn weights(&self, m: usize) -> &[f64] {
        let m = m.clamp(self.m_min, self.m_max);
        let o = self.offsets[m - self.m_min];
        &self.table[o..o + m]
    }
    /// Lag behind the newest sample for window m, samples: (m − 1) − Σ i·w_i / Σ w_i (negative:
    /// the estimate leads).
    pub fn lag_samples(&self, m: usize) -> f64 {
        let w = self.weights(m);
        let s: f64 = w.iter().sum();
        let c: f64 = w.iter().enumerate().map(|(i, v)| v * i as f64).sum();
        (w.len() - 1) as f64 - c / s
    }
    /// Noise gain Σ w_i² for window m.
    pub fn noise_gain(&self, m: usize) -> f64 {
        self.weights(m).iter().map(|v| v * v).sum()
    }
}

/// A window FIR estimator (module docs). Allocation-free per step.
#[derive(Debug, Clone)]
pub struct FirEstimator {
    kind: FirKind,
    n: usize,
    table: FirTable,
    ring: RestartingRing,
}

impl FirEstimator {
    /// Builds the estimator for n joints.
    ///
    /// # Errors
    /// As [`FirTable::new`], φ invalid, n ∉ 1..=8.
    pub fn new(cfg: &FirConfig, n: usize) -> Result<Self, ControlError> {
        if n == 0 || n > MAX_DOF {
            return Err(ControlError::Parameter {
                name: "dof",
                value: n as f64,
                allowed: "1..=8",
            });
        }
        let table = FirTable::new(cfg)?;
        Ok(Self {
            kind: cfg.kind,
            n,
            table,
            ring: RestartingRing::new(n, cfg.window, cfg.rule)?,
        })
    }

    /// The weight tables.
    pub fn table(&self) -> &FirTable {
        &self.table
    }
    /// Which FIR.
    pub fn kind(&self) -> FirKind {
        self.kind
    }
    /// Number of restarts of joint j so far.
    pub fn restarts(&self, j: usize) -> usize {
        self.ring.restarts(j)
    }
}

impl DisturbanceEstimator for FirEstimator {
    fn name(&self) -> &'static str {
        self.kind.name()
    }
    fn dof(&self) -> usize {
        self.n
    }
    fn reset(&mut self) {
        self.ring.reset();
    }

    fn update(&mut self, input: &EstimatorInput<'_>, d_hat: &mut [f64]) {
        let table = &self.table;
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
