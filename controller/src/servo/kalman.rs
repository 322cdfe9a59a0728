//! The optimal linear baseline of issue 20: a steady-state Kalman filter on the two-mass model
//! of [`super::plant`] with the load torque as a random walk.
//!
//! # Model (continuous, motor-referred, rad, s, N·m)
//!
//! State x = [θ_m, ω_m, θ_l, ω_l, T_L], input u = T_e (zero-order hold), measurement y = θ_m:
//!
//! ```text
//! θ̇_m = ω_m,   J₁ω̇_m = u − K_s(θ_m − θ_l) − c_s(ω_m − ω_l) − b₁ω_m,
//! θ̇_l = ω_l,   J₂ω̇_l = K_s(θ_m − θ_l) + c_s(ω_m − ω_l) − b₂ω_l − T_L,
//! Ṫ_L = w,     E[w(t)w(τ)] = q δ(t − τ)   (random walk, intensity q in N²·m²/s),
//! y(k) = θ_m(kT) + v(k),   E[v²] = r      (encoder noise variance, rad²).
//! ```
//!
//! # Discretisation and filter
//!
//! F = e^{A T}, G = ∫₀ᵀ e^{Aτ} dτ B (exact zero-order hold, both from one matrix exponential of
//! the augmented [[A, B], [0, 0]] T), Q_d = ∫₀ᵀ e^{Aτ} B_w q B_wᵀ e^{Aᵀτ} dτ (Van Loan: the
//! exponential of [[−A, B_w q B_wᵀ], [0, Aᵀ]] T has upper-right block F⁻¹Q_d). The prior
//! covariance P is the stabilising solution of the filter DARE
//!
//! ```text
//! P = F P Fᵀ − F P Hᵀ (H P Hᵀ + r)⁻¹ H P Fᵀ + Q_d,     H = [1, 0, 0, 0, 0],
//! ```
//!
//! solved by [`dare`] (structured doubling). The filter is the *current* estimator (as the ESO):
//! x̃(k) = F x̂(k−1) + G u(k−1), x̂(k) = x̃(k) + K (y(k) − H x̃(k)), K = P Hᵀ (H P Hᵀ + r)⁻¹.
//! Allocation-free per step (fixed-size matrices).

use super::plant::TwoMassParams;
use super::{positive, ServoError};
use nalgebra::{DMatrix, SMatrix, SVector};

/// Settings of [`KalmanFilter`] (module docs): the two noise intensities it is designed for.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct KalmanConfig {
    /// Random-walk intensity q of T_L, N²·m²/s (default 1.0).
    pub load_torque_intensity: f64,
    /// Measurement noise variance r, rad² (default 1e-8 = (1e-4 rad)², the C5 encoder noise).
    pub measurement_variance: f64,
}

impl Default for KalmanConfig {
    fn default() -> Self {
        Self {
            load_torque_intensity: 1.0,
            measurement_variance: 1e-8,
        }
    }
}

/// Why [`dare`] failed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum DareFailure {
    /// Mismatched dimensions.
    Dimensions,
    /// A matrix I + G H (or H P Hᵀ + R) was singular.
    Singular,
    /// No convergence in the iteration budget.
    NoConvergence,
}

/// The stabilising solution P of the filter DARE
/// P = F P Fᵀ − F P Hᵀ (H P Hᵀ + R)⁻¹ H P Fᵀ + Q (module docs) by the structured doubling
/// algorithm (Chu, Fan, Lin 2005): with A₀ = Fᵀ, G₀ = Hᵀ R⁻¹ H, H₀ = Q,
/// W = (I + G_k H_k)⁻¹: A_{k+1} = A_k W A_k, G_{k+1} = G_k + A_k W G_k A_kᵀ,
/// H_{k+1} = H_k + A_kᵀ H_k W A_k; H_k → P quadratically. n states, m measurements.
///
/// Errors: [`DareFailure`].
pub fn dare(
    f: &DMatrix<f64>,
    h: &DMatrix<f64>,
    q: &DMatrix<f64>,
    r: &DMatrix<f64>,
) -> Result<DMatrix<f64>, DareFailure> {
    let n = f.nrows();
    let m = h.nrows();
    if f.ncols() != n || h.ncols() != n || q.shape() != (n, n) || r.shape() != (m, m) {
        return Err(DareFailure::Dimensions);
    }
    let rinv = r.clone().try_inverse().ok_or(DareFailure::Singular)?;
    let mut a = f.transpose();
    let mut g = h.transpose() * rinv * h;
    let mut hk = q.clone();
    let eye = DMatrix::<f64>::identity(n, n);
    for _ in 0..200 {
        let w = (&eye + &g * &hk)
            .try_inverse()
            .ok_or(DareFailure::Singular)?;
        let aw = &a * &w;
        let g_next = &g + &aw * &g * a.transpose();
        let h_next = &hk + a.transpose() * &hk * &w * &a;
        let a_next = &aw * &a;
        let change = (&h_next - &hk).norm();
        let scale = h_next.norm().max(f64::MIN_POSITIVE);
        a = a_next;
        g = g_next;
        hk = h_next;
        if !hk.iter().all(|v| v.is_finite()) {
            return Err(DareFailure::NoConvergence);
        }
        if change <= 1e-14 * scale {
            // Symmetrise the rounding.
            return Ok(0.5 * (&hk + hk.transpose()));
        }
    }
    Err(DareFailure::NoConvergence)
}

/// The continuous model matrices (A, B_u, B_w) of the module docs, 5 states.
pub fn continuous_model(p: &TwoMassParams) -> (DMatrix<f64>, DMatrix<f64>, DMatrix<f64>) {
    let mut a = DMatrix::<f64>::zeros(5, 5);
    a[(0, 1)] = 1.0;
    a[(1, 0)] = -p.ks / p.j1;
    a[(1, 1)] = -(p.cs + p.b1) / p.j1;
    a[(1, 2)] = p.ks / p.j1;
    a[(1, 3)] = p.cs / p.j1;
    a[(2, 3)] = 1.0;
    a[(3, 0)] = p.ks / p.j2;
    a[(3, 1)] = p.cs / p.j2;
    a[(3, 2)] = -p.ks / p.j2;
    a[(3, 3)] = -(p.cs + p.b2) / p.j2;
    a[(3, 4)] = -1.0 / p.j2;
    let mut bu = DMatrix::<f64>::zeros(5, 1);
    bu[(1, 0)] = 1.0 / p.j1;
    let mut bw = DMatrix::<f64>::zeros(5, 1);
    bw[(4, 0)] = 1.0;
    (a, bu, bw)
}

/// The discrete model (F, G, Q_d) of the module docs for period `dt` and intensity `q`.
pub fn discrete_model(
    p: &TwoMassParams,
    dt: f64,
    q: f64,
) -> (DMatrix<f64>, DMatrix<f64>, DMatrix<f64>) {
    let (a, bu, bw) = continuous_model(p);
    let mut aug = DMatrix::<f64>::zeros(6, 6);
    aug.view_mut((0, 0), (5, 5)).copy_from(&(&a * dt));
    aug.view_mut((0, 5), (5, 1)).copy_from(&(&bu * dt));
    let e = aug.exp();
    let f = e.view((0, 0), (5, 5)).into_owned();
    let g = e.view((0, 5), (5, 1)).into_owned();
    let mut vl = DMatrix::<f64>::zeros(10, 10);
    vl.view_mut((0, 0), (5, 5)).copy_from(&(-&a * dt));
    vl.view_mut((0, 5), (5, 5))
        .copy_from(&(&bw * bw.transpose() * (q * dt)));
    vl.view_mut((5, 5), (5, 5)).copy_from(&(a.transpose() * dt));
    let ev = vl.exp();
    let qd = &f * ev.view((0, 5), (5, 5));
    let qd = 0.5 * (&qd + qd.transpose());
    (f, g, qd)
}

/// The steady-state Kalman filter of the module docs.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct KalmanFilter {
    f: SMatrix<f64, 5, 5>,
    g: SVector<f64, 5>,
    k: SVector<f64, 5>,
    x: SVector<f64, 5>,
    cfg: KalmanConfig,
}

impl KalmanFilter {
    /// The filter for `model`, period `dt` (s) and the noise intensities of `cfg`.
    ///
    /// Errors: [`ServoError::InvalidParameter`] for a bad model, `dt`, or an intensity not finite
    /// and > 0, or if the Riccati equation has no stabilising solution (`what` = "kalman dare").
    pub fn new(model: &TwoMassParams, cfg: KalmanConfig, dt: f64) -> Result<Self, ServoError> {
        model.validate()?;
        positive("kalman sample time", dt)?;
        positive("kalman load_torque_intensity", cfg.load_torque_intensity)?;
        positive("kalman measurement_variance", cfg.measurement_variance)?;
        let (f, g, qd) = discrete_model(model, dt, cfg.load_torque_intensity);
        let mut h = DMatrix::<f64>::zeros(1, 5);
        h[(0, 0)] = 1.0;
        let r = DMatrix::from_element(1, 1, cfg.measurement_variance);
        let bad = |v: f64| ServoError::InvalidParameter {
            what: "kalman dare",
            value: v,
            allowed: "intensities for which the Riccati equation has a stabilising solution",
        };
        let p = dare(&f, &h, &qd, &r).map_err(|_| bad(cfg.load_torque_intensity))?;
        let s = p[(0, 0)] + cfg.measurement_variance;
        let k: Vec<f64> = (0..5).map(|i| p[(i, 0)] / s).collect();
        if !k.iter().all(|v| v.is_finite()) {
            return Err(bad(cfg.load_torque_intensity));
        }
        Ok(Self {
            f: SMatrix::from_iterator(f.iter().copied()),
            g: SVector::from_iterator(g.iter().copied()),
            k: SVector::from_iterator(k),
            x: SVector::zeros(),
            cfg,
        })
    }

    /// The steady-state gain K (module docs), units [1, 1/s, 1, 1/s, N·m/rad].
    pub fn gain(&self) -> [f64; 5] {
        self.k.into()
    }

    /// The settings.
    pub fn config(&self) -> KalmanConfig {
        self.cfg
    }

    /// Restarts at rest at the encoder reading `position` (rad): x̂ = [y, 0, y, 0, 0].
    pub fn reset(&mut self, position: f64) {
        self.x = SVector::from([position, 0.0, position, 0.0, 0.0]);
    }

    /// One step with y(k) (rad) and T_e(k−1) (N·m) held over the last interval. No allocation.
    #[inline]
    pub fn step(&mut self, measured_position: f64, electromagnetic_torque: f64) {
        let pred = self.f * self.x + self.g * electromagnetic_torque;
        self.x = pred + self.k * (measured_position - pred[0]);
    }

    /// x̂ = [θ̂_m, ω̂_m, θ̂_l, ω̂_l, T̂_L].
    pub fn state(&self) -> [f64; 5] {
        self.x.into()
    }
}
