//! The estimator interface.

/// What an estimator sees at control step k (all per joint, first n entries used).
#[derive(Debug, Clone, Copy)]
pub struct EstimatorInput<'a> {
    /// The raw disturbance estimate: the α-β-γ residual acceleration d̂(k), rad/s².
    pub raw: &'a [f64],
    /// The sliding variable s₁ = ė + μ_d e of (30), from the observer's estimates, rad/s.
    pub s1: &'a [f64],
}

/// A disturbance estimator: one call per control step, allocation-free, infallible (all
/// parameters were validated at construction).
pub trait DisturbanceEstimator {
    /// Its CLI name (`none`, `raw`, `bks-smooth`, `bks-adaptive`).
    fn name(&self) -> &'static str;
    /// Number of joints.
    fn dof(&self) -> usize;
    /// Forgets all history (as freshly built).
    fn reset(&mut self);
    /// Consumes step k's input and writes D̂(k) (rad/s², first n entries of `d_hat`).
    fn update(&mut self, input: &EstimatorInput<'_>, d_hat: &mut [f64]);
}
