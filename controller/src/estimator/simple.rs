//! The two estimators without BKS: `none` (D̂ = 0) and `raw` (D̂ = α-β-γ residual).

use super::traits::{DisturbanceEstimator, EstimatorInput};

/// D̂ = 0 (SPEC §4 "D̂ = 0, also reported"; the `pd` controller).
#[derive(Debug, Clone, Copy)]
pub struct NoEstimate {
    n: usize,
}

impl NoEstimate {
    /// For n joints.
    pub fn new(n: usize) -> Self {
        Self { n }
    }
}

impl DisturbanceEstimator for NoEstimate {
    fn name(&self) -> &'static str {
        "none"
    }
    fn dof(&self) -> usize {
        self.n
    }
    fn reset(&mut self) {}
    fn update(&mut self, _input: &EstimatorInput<'_>, d_hat: &mut [f64]) {
        d_hat[..self.n].iter_mut().for_each(|v| *v = 0.0);
    }
}

/// D̂ = d̂, the α-β-γ residual acceleration, unfiltered (SPEC §4 "without BKS").
#[derive(Debug, Clone, Copy)]
pub struct RawEstimate {
    n: usize,
}

impl RawEstimate {
    /// For n joints.
    pub fn new(n: usize) -> Self {
        Self { n }
    }
}

impl DisturbanceEstimator for RawEstimate {
    fn name(&self) -> &'static str {
        "raw"
    }
    fn dof(&self) -> usize {
        self.n
    }
    fn reset(&mut self) {}
    fn update(&mut self, input: &EstimatorInput<'_>, d_hat: &mut [f64]) {
        d_hat[..self.n].copy_from_slice(&input.raw[..self.n]);
    }
}
