//! Transfer functions of the α-β-γ observer from the measured position (SPEC §3, paper (55)).
//!
//! With w = z − 1 and the dimensionless state [θ, Tω, T²a/2], Sherman–Morrison on
//! (zI − F + K·[1 1 1]) gives (derivation in the crate docs)
//!
//! ```text
//! D(z)   = w³ + (α+β+γ)w² + (β+3γ)w + 2γ  = det(zI − (I−KH)F)
//! θ̂/θ  = z·[αz² + (β+γ−2α)z + (α−β+γ)] / D            (filtered, = (55))
//! ω̂/θ  = z(z−1)·[βz + 2γ − β] / (T·D)
//! â/θ  = 2γ·z(z−1)² / (T²·D)
//! θ̃/θ  = 1 − (z−1)³/D                                  (predicted, x̃(k) = F x̂(k−1))
//! ω̃/θ  = (z−1)·[(β+2γ)z − β] / (T·D)
//! ã/θ  = 2γ(z−1)² / (T²·D)
//! 1 − θ̂/θ = (1−α)(z−1)³ / D = s²(z−1)³ / D               (zero steady error for constant a)
//! ```

use crate::gains::Gains;
use crate::poles::{cubic_roots, C64};

/// A discrete-time transfer function N(z)/D(z) of degree ≤ 3 with real coefficients in
/// **descending** powers of z (`num[0]` multiplies z³), and its sampling period T (s).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TransferFunction {
    num: [f64; 4],
    den: [f64; 4],
    dt: f64,
}

fn horner(c: &[f64; 4], z: C64) -> C64 {
    ((z * c[0] + c[1]) * z + c[2]) * z + c[3]
}

fn monic_den(g: &Gains) -> [f64; 4] {
    let (a, b, c) = (g.alpha(), g.beta(), g.gamma());
    [1.0, a + b + c - 3.0, 3.0 - 2.0 * a - b + c, a - 1.0]
}

impl TransferFunction {
    /// A transfer function from coefficient vectors (descending powers) and period T.
    pub fn new(num: [f64; 4], den: [f64; 4], dt: f64) -> Self {
        Self { num, den, dt }
    }

    /// θ̂/θ, filtered position (55): z[αz² + (β+γ−2α)z + (α−β+γ)] / D(z).
    pub fn position(g: &Gains) -> Self {
        let (a, b, c) = (g.alpha(), g.beta(), g.gamma());
        Self::new([a, b + c - 2.0 * a, a - b + c, 0.0], monic_den(g), g.dt())
    }

    /// ω̂/θ, filtered velocity: z(z−1)(βz + 2γ − β) / (T·D(z)), units s⁻¹.
    pub fn velocity(g: &Gains) -> Self {
        let (b, c, t) = (g.beta(), g.gamma(), g.dt());
        // z(z−1)(βz + e) = βz³ + (e − β)z² − e z, e = 2γ − β
        let e = 2.0 * c - b;
        Self::new([b / t, (e - b) / t, -e / t, 0.0], monic_den(g), t)
    }

    /// â/θ, filtered acceleration: 2γ·z(z−1)² / (T²·D(z)), units s⁻².
    pub fn acceleration(g: &Gains) -> Self {
        let (c, t) = (g.gamma(), g.dt());
        let k = 2.0 * c / (t * t);
        Self::new([k, -2.0 * k, k, 0.0], monic_den(g), t)
    }

    /// θ̃/θ, predicted position x̃(k) = [F x̂(k−1)]₁: 1 − (z−1)³/D(z).
    pub fn predicted_position(g: &Gains) -> Self {
        let d = monic_den(g);
        // D − (z−1)³ = D − (z³ − 3z² + 3z − 1)
        Self::new([0.0, d[1] + 3.0, d[2] - 3.0, d[3] + 1.0], d, g.dt())
    }

    /// ω̃/θ, predicted velocity: (z−1)[(β+2γ)z − β] / (T·D(z)), units s⁻¹.
    pub fn predicted_velocity(g: &Gains) -> Self {
        let (b, c, t) = (g.beta(), g.gamma(), g.dt());
        let p = b + 2.0 * c;
        // (z−1)(p z − β) = p z² − (p + β) z + β
        Self::new([0.0, p / t, -(p + b) / t, b / t], monic_den(g), t)
    }

    /// ã/θ, predicted acceleration: 2γ(z−1)² / (T²·D(z)), units s⁻².
    pub fn predicted_acceleration(g: &Gains) -> Self {
        let (c, t) = (g.gamma(), g.dt());
        let k = 2.0 * c / (t * t);
        Self::new([0.0, k, -2.0 * k, k], monic_den(g), t)
    }

    /// 1 − θ̂/θ = (1−α)(z−1)³ / D(z): the position tracking error; its (z−1)³ factor means zero
    /// steady-state error for constant acceleration (SPEC §3).
    pub fn tracking_error(g: &Gains) -> Self {
        let k = 1.0 - g.alpha();
        Self::new([k, -3.0 * k, 3.0 * k, -k], monic_den(g), g.dt())
    }

    /// Numerator coefficients, descending powers of z.
    pub fn num(&self) -> [f64; 4] {
        self.num
    }

    /// Denominator coefficients, descending powers of z.
    pub fn den(&self) -> [f64; 4] {
        self.den
    }

    /// Sampling period T (s).
    pub fn dt(&self) -> f64 {
        self.dt
    }

    /// G(z) at a complex z.
    pub fn eval(&self, z: C64) -> C64 {
        horner(&self.num, z) / horner(&self.den, z)
    }

    /// DC gain G(1) = ΣN/ΣD.
    pub fn dc_gain(&self) -> f64 {
        self.num.iter().sum::<f64>() / self.den.iter().sum::<f64>()
    }

    /// Frequency response G(e^{jωT}) at angular frequency ω (rad/s).
    pub fn frequency_response(&self, omega: f64) -> C64 {
        self.eval(C64::from_polar(1.0, omega * self.dt))
    }

    /// Finite zeros of G: roots of the numerator after dropping exactly-zero leading
    /// coefficients (degree 0 → none).
    pub fn zeros(&self) -> Vec<C64> {
        let first = self.num.iter().position(|&c| c != 0.0);
        let Some(first) = first else {
            return Vec::new();
        };
        let c = &self.num[first..];
        match c.len() {
            4 => cubic_roots(&[c[0], c[1], c[2], c[3]])
                .map(|r| r.to_vec())
                .unwrap_or_default(),
            3 => {
                // a z² + b z + c, cancellation-free
                let (a, b, cc) = (c[0], c[1], c[2]);
                let disc = b * b - 4.0 * a * cc;
                if disc >= 0.0 {
                    let q = -0.5 * (b + b.signum() * disc.sqrt());
                    let z1 = q / a;
                    let z2 = if q != 0.0 { cc / q } else { 0.0 };
                    vec![C64::new(z1, 0.0), C64::new(z2, 0.0)]
                } else {
                    let re = -b / (2.0 * a);
                    let im = (-disc).sqrt() / (2.0 * a.abs());
                    vec![C64::new(re, im), C64::new(re, -im)]
                }
            }
            2 => vec![C64::new(-c[1] / c[0], 0.0)],
            _ => Vec::new(),
        }
    }

    /// Runs the difference equation D(q)y = N(q)u on `input` from rest (direct form II
    /// transposed), writing `output` (same length; extra entries untouched). No allocation.
    pub fn filter(&self, input: &[f64], output: &mut [f64]) {
        let a0 = self.den[0];
        let b = [
            self.num[0] / a0,
            self.num[1] / a0,
            self.num[2] / a0,
            self.num[3] / a0,
        ];
        let a = [self.den[1] / a0, self.den[2] / a0, self.den[3] / a0];
        let mut st = [0.0f64; 3];
        for (u, y) in input.iter().zip(output.iter_mut()) {
            let out = b[0] * u + st[0];
            st[0] = b[1] * u - a[0] * out + st[1];
            st[1] = b[2] * u - a[1] * out + st[2];
            st[2] = b[3] * u - a[2] * out;
            *y = out;
        }
    }
}

/// The paper's (55) with the corrected denominator (54): numerator
/// (s³+s²−s−1)z³ + (−3s³−3s²+7s−1)z² + 4(s³−s²)z over R(z). Any finite s ≠ −1; `dt` only labels
/// the frequency axis.
pub fn paper_position_transfer_55(s: f64, dt: f64) -> TransferFunction {
    TransferFunction::new(
        paper_55_numerator(s),
        crate::poles::characteristic_polynomial_54(s).unwrap_or([f64::NAN; 4]),
        dt,
    )
}

/// The paper's (55) over (54) **as printed** (constant term s³+s³): documents the erratum —
/// its DC gain is not 1.
pub fn paper_position_transfer_55_as_printed(s: f64, dt: f64) -> TransferFunction {
    TransferFunction::new(
        paper_55_numerator(s),
        crate::poles::characteristic_polynomial_54_as_printed(s).unwrap_or([f64::NAN; 4]),
        dt,
    )
}

fn paper_55_numerator(s: f64) -> [f64; 4] {
    let (s2, s3) = (s * s, s * s * s);
    [
        s3 + s2 - s - 1.0,
        -3.0 * s3 - 3.0 * s2 + 7.0 * s - 1.0,
        4.0 * (s3 - s2),
        0.0,
    ]
}
