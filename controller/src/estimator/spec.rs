//! [`EstimatorSpec`] (what to build) and [`Estimator`] (the built estimator, static dispatch).

use super::bks_adaptive::{BksAdaptive, BksAdaptiveConfig};
use super::bks_smooth::{BksSmooth, BksSmoothConfig};
use super::fir::{FirConfig, FirEstimator};
use super::simple::{NoEstimate, RawEstimate};
use super::traits::{DisturbanceEstimator, EstimatorInput};
use crate::control::error::ControlError;
use bks_operators::OperatorSpec;

/// The Stancu–Pólya operator (34) with the paper's parameters: m = n = 6, p = 0, polya = 0.5,
/// node_beta = 0.7, node_gamma = 0.1 (section 4.1: "α = 0.5, β = 0.7, γ = 0.1").
pub fn stancu_paper() -> OperatorSpec {
    OperatorSpec::Stancu {
        n: 6,
        schurer_p: 0,
        polya: 0.5,
        node_beta: 0.7,
        node_gamma: 0.1,
    }
}

/// Which disturbance estimator to build.
#[derive(Debug, Clone, PartialEq)]
pub enum EstimatorSpec {
    /// D̂ = 0.
    None,
    /// D̂ = α-β-γ residual.
    Raw,
    /// Reading (a).
    BksSmooth(BksSmoothConfig),
    /// Reading (b), or (b′) when `composite` is set.
    BksAdaptive(BksAdaptiveConfig),
    /// Reading (a′) (`bks-predict`) or the non-BKS controls `boxcar`, `lsq-predict`.
    Fir(FirConfig),
}

impl EstimatorSpec {
    /// The CLI name of the estimator this spec builds (`none` for D̂ = 0).
    pub fn name(&self) -> &'static str {
        match self {
            EstimatorSpec::None => "none",
            EstimatorSpec::Raw => "raw",
            EstimatorSpec::BksSmooth(_) => "bks-smooth",
            EstimatorSpec::BksAdaptive(c) if c.composite.is_some() => "bks-composite",
            EstimatorSpec::BksAdaptive(_) => "bks-adaptive",
            EstimatorSpec::Fir(c) => c.kind.name(),
        }
    }
}

/// A built estimator (enum dispatch, no heap indirection per step).
#[derive(Debug, Clone)]
pub enum Estimator {
    /// See [`NoEstimate`].
    None(NoEstimate),
    /// See [`RawEstimate`].
    Raw(RawEstimate),
    /// See [`BksSmooth`].
    BksSmooth(Box<BksSmooth>),
    /// See [`BksAdaptive`].
    BksAdaptive(Box<BksAdaptive>),
    /// See [`FirEstimator`].
    Fir(Box<FirEstimator>),
}

impl Estimator {
    /// Builds `spec` for n joints at control period `dt` (s; overrides the adaptive config's dt).
    ///
    /// # Errors
    /// As the individual constructors.
    pub fn new(spec: &EstimatorSpec, n: usize, dt: f64) -> Result<Self, ControlError> {
        Ok(match spec {
            EstimatorSpec::None => Estimator::None(NoEstimate::new(n)),
            EstimatorSpec::Raw => Estimator::Raw(RawEstimate::new(n)),
            EstimatorSpec::BksSmooth(c) => Estimator::BksSmooth(Box::new(BksSmooth::new(c, n)?)),
            EstimatorSpec::BksAdaptive(c) => {
                let c = BksAdaptiveConfig { dt, ..c.clone() };
                Estimator::BksAdaptive(Box::new(BksAdaptive::new(&c, n)?))
            }
            EstimatorSpec::Fir(c) => Estimator::Fir(Box::new(FirEstimator::new(c, n)?)),
        })
    }
}

impl DisturbanceEstimator for Estimator {
    fn name(&self) -> &'static str {
        match self {
            Estimator::None(e) => e.name(),
            Estimator::Raw(e) => e.name(),
            Estimator::BksSmooth(e) => e.name(),
            Estimator::BksAdaptive(e) => e.name(),
            Estimator::Fir(e) => e.name(),
        }
    }
    fn dof(&self) -> usize {
        match self {
            Estimator::None(e) => e.dof(),
            Estimator::Raw(e) => e.dof(),
            Estimator::BksSmooth(e) => e.dof(),
            Estimator::BksAdaptive(e) => e.dof(),
            Estimator::Fir(e) => e.dof(),
        }
    }
    fn reset(&mut self) {
        match self {
            Estimator::None(e) => e.reset(),
            Estimator::Raw(e) => e.reset(),
            Estimator::BksSmooth(e) => e.reset(),
            Estimator::BksAdaptive(e) => e.reset(),
            Estimator::Fir(e) => e.reset(),
        }
    }
    #[inline]
    fn update(&mut self, input: &EstimatorInput<'_>, d_hat: &mut [f64]) {
        match self {
            Estimator::None(e) => e.update(input, d_hat),
            Estimator::Raw(e) => e.update(input, d_hat),
            Estimator::BksSmooth(e) => e.update(input, d_hat),
            Estimator::BksAdaptive(e) => e.update(input, d_hat),
            Estimator::Fir(e) => e.update(input, d_hat),
        }
    }
}
