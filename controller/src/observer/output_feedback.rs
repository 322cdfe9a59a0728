//! The output-feedback error observer (27) of the paper's controller (26)–(28).
//!
//! Per joint, with the tracking error e = q − q_d (rad, from the position measurement — the only
//! measurement) the observer states are ê (rad) and ρ (rad/s, the velocity-error estimate):
//!
//! ```text
//! (27)   dê/dt = ρ + L_d (e − ê)
//!        dρ/dt = L_p (e − ê) + a          a = 0 as printed; a = model of ë (known input)
//! ```
//!
//! **Known input.** The paper prints (27) without an input term. Closed with (26) and the
//! Table 2 gains (K_p = 14, K_d = 10, L_p = 10/3, L_d = 17/3) the printed form gives, per joint,
//! the characteristic polynomial s⁴ + L_d s³ + L_p s² + (K_d L_p + K_p L_d) s + K_p L_p
//! = s⁴ + 5.667 s³ + 3.333 s² + 112.7 s + 46.7, whose Routh array has a negative entry
//! (L_d L_p − K_d L_p − K_p L_d < 0): **the printed observer with the Table 2 gains is unstable
//! in closed loop**. With the known input a = u + D̂ − q̈_d (= −K_d ρ − K_p ê under (26)) the
//! observer error obeys the separated dynamics s² + L_d s + L_p driven only by D − D̂, and the
//! loop's poles are those of s² + K_d s + K_p and s² + L_d s + L_p. [`ObserverInput::KnownInput`]
//! is therefore the default; [`ObserverInput::AsPrinted`] is kept for the record.
//!
//! **Discretisation.** Exact zero-order-hold discretisation over the control period T:
//! z(k) = Φ z(k−1) + Ψ (b_e e(k) + b_a a(k−1)), Φ = e^{AT}, Ψ = ∫₀ᵀ e^{Aσ} dσ,
//! A = [[−L_d, 1], [−L_p, 0]], b_e = [L_d, L_p]ᵀ, b_a = [0, 1]ᵀ, with e(k) the newest sample
//! held over the period (no extra sample of delay) and a(k−1) the model acceleration of the last
//! period. Φ and Ψ come from a Taylor series with scaling and squaring (at construction).

use crate::robot::MAX_DOF;
use crate::Error;

/// Whether (27) runs as printed or with the model acceleration as known input (module docs).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum ObserverInput {
    /// dρ/dt = L_p(e − ê) + (u + D̂ − q̈_d): separation holds (default).
    #[default]
    KnownInput,
    /// dρ/dt = L_p(e − ê), literally (27); unstable in closed loop with the Table 2 gains.
    AsPrinted,
}

/// Validated observer gains L_p (s⁻²) and L_d (s⁻¹) of (27), per joint.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ObserverGains {
    n: usize,
    lp: [f64; MAX_DOF],
    ld: [f64; MAX_DOF],
}

impl ObserverGains {
    /// Per-joint gains; both must be finite and > 0 (the observer polynomial s² + L_d s + L_p is
    /// then Hurwitz).
    ///
    /// # Errors
    /// [`Error::WrongLength`] if the lengths differ or exceed MAX_DOF; [`Error::InvalidParameter`]
    /// for a non-finite or non-positive gain.
    pub fn new(lp: &[f64], ld: &[f64]) -> Result<Self, Error> {
        let n = lp.len();
        if n == 0 || n > MAX_DOF {
            return Err(Error::WrongLength {
                what: "observer gain L_p",
                expected: MAX_DOF.min(n.max(1)),
                got: n,
            });
        }
        if ld.len() != n {
            return Err(Error::WrongLength {
                what: "observer gain L_d",
                expected: n,
                got: ld.len(),
            });
        }
        let (mut p, mut d) = ([0.0; MAX_DOF], [0.0; MAX_DOF]);
        for j in 0..n {
            if !(lp[j].is_finite() && lp[j] > 0.0) {
                return Err(Error::InvalidParameter {
                    what: "L_p",
                    index: j,
                    value: lp[j],
                    allowed: "finite > 0 s^-2",
                });
            }
            if !(ld[j].is_finite() && ld[j] > 0.0) {
                return Err(Error::InvalidParameter {
                    what: "L_d",
                    index: j,
                    value: ld[j],
                    allowed: "finite > 0 s^-1",
                });
            }
            p[j] = lp[j];
            d[j] = ld[j];
        }
        Ok(Self { n, lp: p, ld: d })
    }

    /// The paper's preset through (28): L_p = μ_d l_d, L_d = l_d + μ_d with Table 2's μ_d = 5,
    /// l_d = 2/3, i.e. L_p = 10/3 s⁻², L_d = 17/3 s⁻¹ (observer poles −μ_d and −l_d), on n joints.
    ///
    /// # Errors
    /// As [`ObserverGains::new`] (n ∉ 1..=MAX_DOF).
    pub fn table2(n: usize) -> Result<Self, Error> {
        let (mu, l) = (5.0, 2.0 / 3.0);
        Self::new(&vec![mu * l; n], &vec![l + mu; n])
    }

    /// Number of joints.
    pub fn dof(&self) -> usize {
        self.n
    }
    /// L_p of joint j, s⁻².
    pub fn lp(&self, j: usize) -> f64 {
        self.lp[j]
    }
    /// L_d of joint j, s⁻¹.
    pub fn ld(&self, j: usize) -> f64 {
        self.ld[j]
    }
}

type M2 = [[f64; 2]; 2];

fn mul(a: &M2, b: &M2) -> M2 {
    let mut c = [[0.0; 2]; 2];
    for i in 0..2 {
        for j in 0..2 {
            c[i][j] = a[i][0] * b[0][j] + a[i][1] * b[1][j];
        }
    }
    c
}

/// (Φ, Ψ) = (e^{AT}, ∫₀ᵀ e^{Aσ}dσ) by Taylor series on T/2^m (‖A‖T/2^m ≤ 1/2) and squaring.
fn zoh(a: &M2, t: f64) -> (M2, M2) {
    let norm = a.iter().flatten().map(|v| v.abs()).fold(0.0, f64::max) * 2.0 * t;
    let mut m = 0;
    while norm / f64::powi(2.0, m) > 0.5 && m < 60 {
        m += 1;
    }
    let h = t / f64::powi(2.0, m);
    let ah = [[a[0][0] * h, a[0][1] * h], [a[1][0] * h, a[1][1] * h]];
    // Φ = Σ (Ah)^k/k!, Ψ = h Σ (Ah)^k/(k+1)!
    let mut phi = [[1.0, 0.0], [0.0, 1.0]];
    let mut psi = [[h, 0.0], [0.0, h]];
    let mut term = [[1.0, 0.0], [0.0, 1.0]];
    for k in 1..30 {
        term = mul(&term, &ah);
        let f = 1.0 / k as f64;
        term.iter_mut().flatten().for_each(|v| *v *= f);
        let g = h / (k + 1) as f64;
        for i in 0..2 {
            for j in 0..2 {
                phi[i][j] += term[i][j];
                psi[i][j] += term[i][j] * g;
            }
        }
    }
    for _ in 0..m {
        // Ψ(2h) = (I + Φ(h)) Ψ(h), Φ(2h) = Φ(h)²
        let ip = [[1.0 + phi[0][0], phi[0][1]], [phi[1][0], 1.0 + phi[1][1]]];
        psi = mul(&ip, &psi);
        phi = mul(&phi, &phi);
    }
    (phi, psi)
}

/// The error observer (27) for n joints, exact ZOH discretisation (module docs). Allocation-free.
#[derive(Debug, Clone)]
pub struct ErrorObserver {
    n: usize,
    input: ObserverInput,
    phi: [M2; MAX_DOF],
    /// Ψ b_e and Ψ b_a per joint.
    ge: [[f64; 2]; MAX_DOF],
    ga: [[f64; 2]; MAX_DOF],
    e_hat: [f64; MAX_DOF],
    rho: [f64; MAX_DOF],
}

impl ErrorObserver {
    /// An observer with `gains` at control period `dt` (s).
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] if dt is not finite and > 0.
    pub fn new(gains: &ObserverGains, dt: f64, input: ObserverInput) -> Result<Self, Error> {
        if !(dt.is_finite() && dt > 0.0) {
            return Err(Error::InvalidParameter {
                what: "control dt",
                index: 0,
                value: dt,
                allowed: "finite > 0 s",
            });
        }
        let n = gains.dof();
        let mut phi = [[[0.0; 2]; 2]; MAX_DOF];
        let (mut ge, mut ga) = ([[0.0; 2]; MAX_DOF], [[0.0; 2]; MAX_DOF]);
        for j in 0..n {
            let (lp, ld) = (gains.lp(j), gains.ld(j));
            let a = [[-ld, 1.0], [-lp, 0.0]];
            let (p, s) = zoh(&a, dt);
            phi[j] = p;
            ge[j] = [s[0][0] * ld + s[0][1] * lp, s[1][0] * ld + s[1][1] * lp];
            ga[j] = [s[0][1], s[1][1]];
        }
        Ok(Self {
            n,
            input,
            phi,
            ge,
            ga,
            e_hat: [0.0; MAX_DOF],
            rho: [0.0; MAX_DOF],
        })
    }

    /// The exact ZOH discretisation of joint j (module docs): (Φ, Ψ b_e, Ψ b_a), so that one
    /// step is [ê, ρ] ← Φ[ê, ρ] + Ψb_e e + Ψb_a a. Used by the linear analysis
    /// (`crate::analysis`).
    pub fn zoh_matrices(&self, j: usize) -> ([[f64; 2]; 2], [f64; 2], [f64; 2]) {
        (self.phi[j], self.ge[j], self.ga[j])
    }

    /// Which form of (27) runs.
    pub fn input_mode(&self) -> ObserverInput {
        self.input
    }

    /// Sets ê = `e0` and ρ = `rho0` (rad, rad/s) for every joint.
    pub fn reset(&mut self, e0: &[f64], rho0: &[f64]) {
        self.e_hat[..self.n].copy_from_slice(&e0[..self.n]);
        self.rho[..self.n].copy_from_slice(&rho0[..self.n]);
    }

    /// Advances one period with the newest measured error `e` (rad) and the model acceleration
    /// `a` of ë over the last period (rad/s², ignored for [`ObserverInput::AsPrinted`]).
    #[inline]
    pub fn step(&mut self, e: &[f64], a: &[f64]) {
        let known = self.input == ObserverInput::KnownInput;
        for j in 0..self.n {
            let (x, r) = (self.e_hat[j], self.rho[j]);
            let p = &self.phi[j];
            let aj = if known { a[j] } else { 0.0 };
            self.e_hat[j] = p[0][0] * x + p[0][1] * r + self.ge[j][0] * e[j] + self.ga[j][0] * aj;
            self.rho[j] = p[1][0] * x + p[1][1] * r + self.ge[j][1] * e[j] + self.ga[j][1] * aj;
        }
    }

    /// ê_j, rad.
    #[inline]
    pub fn e_hat(&self, j: usize) -> f64 {
        self.e_hat[j]
    }

    /// ρ_j (velocity-error estimate), rad/s.
    #[inline]
    pub fn rho(&self, j: usize) -> f64 {
        self.rho[j]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn zoh_matches_closed_form_for_distinct_real_poles() {
        // A with poles −5 and −2/3 (the Table 2 observer): e^{At} by the spectral formula.
        let (lp, ld) = (10.0 / 3.0, 17.0 / 3.0);
        let a = [[-ld, 1.0], [-lp, 0.0]];
        let t = 0.37;
        let (phi, _) = zoh(&a, t);
        let (l1, l2) = (-5.0_f64, -2.0 / 3.0);
        // e^{At} = (e^{l1 t}(A − l2 I) − e^{l2 t}(A − l1 I))/(l1 − l2)
        let (x1, x2) = ((l1 * t).exp(), (l2 * t).exp());
        for i in 0..2 {
            for j in 0..2 {
                let id = if i == j { 1.0 } else { 0.0 };
                let exact = (x1 * (a[i][j] - l2 * id) - x2 * (a[i][j] - l1 * id)) / (l1 - l2);
                assert!(
                    (phi[i][j] - exact).abs() < 1e-14,
                    "{i}{j}: {} vs {exact}",
                    phi[i][j]
                );
            }
        }
    }
}
