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
//!
//! **Evaluation in w = z − 1.** Each transfer function built from gains also keeps its
//! coefficients in powers of w, where they are sums of positive terms (no cancellation):
//! D = w³ + (α+β+γ)w² + (β+3γ)w + 2γ, θ̂/θ = [αw³ + (α+β+γ)w² + (β+3γ)w + 2γ]/D, ….
//! [`TransferFunction::eval`], [`TransferFunction::frequency_response`] and
//! [`TransferFunction::dc_gain`] use them. Near z = 1 — where all three poles sit as λ → 0
//! (s → 1) — the z-coefficients are O(1) numbers whose sums cancel down to O(γ) = O(λ): the old
//! ΣN/ΣD gave |G_θ(1) − 1| = 7.3e-8 at λ = 3.7e-9 and 2e-4 at λ = 1e-12; in w, G_θ(1) =
//! 2γ/2γ = 1 exactly for every λ.

use crate::gains::Gains;
use crate::poles::{cubic_roots, C64};

/// A discrete-time transfer function N(z)/D(z) of degree ≤ 3 with real coefficients in
/// **descending** powers of z (`num[0]` multiplies z³), and its sampling period T (s).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TransferFunction {
    num: [f64; 4],
    den: [f64; 4],
    /// The same numerator in descending powers of w = z − 1.
    num_w: [f64; 4],
    /// The same denominator in descending powers of w = z − 1.
    den_w: [f64; 4],
    dt: f64,
}

fn horner(c: &[f64; 4], z: C64) -> C64 {
    ((z * c[0] + c[1]) * z + c[2]) * z + c[3]
}

fn monic_den(g: &Gains) -> [f64; 4] {
    let (a, b, c) = (g.alpha(), g.beta(), g.gamma());
    [1.0, a + b + c - 3.0, 3.0 - 2.0 * a - b + c, a - 1.0]
}

/// D(w) = w³ + (α+β+γ)w² + (β+3γ)w + 2γ, descending powers of w = z − 1 (crate docs).
fn monic_den_w(g: &Gains) -> [f64; 4] {
    let (a, b, c) = (g.alpha(), g.beta(), g.gamma());
    [1.0, a + b + c, b + 3.0 * c, 2.0 * c]
}

/// c₀z³ + c₁z² + c₂z + c₃ at z = 1 + w, in descending powers of w (Taylor shift).
fn shift_to_w(c: &[f64; 4]) -> [f64; 4] {
    [
        c[0],
        3.0 * c[0] + c[1],
        3.0 * c[0] + 2.0 * c[1] + c[2],
        c.iter().sum::<f64>(),
    ]
}

impl TransferFunction {
    /// A transfer function from coefficient vectors (descending powers of z) and period T. Its
    /// coefficients in w = z − 1 come from the Taylor shift of these (so for a polynomial given
    /// only in z, near z = 1 it is as accurate as those coefficients allow).
    pub fn new(num: [f64; 4], den: [f64; 4], dt: f64) -> Self {
        Self::with_w(num, den, shift_to_w(&num), shift_to_w(&den), dt)
    }

    /// Both representations given (the constructors from gains, whose w-coefficients are
    /// computed directly from α, β, γ).
    fn with_w(num: [f64; 4], den: [f64; 4], num_w: [f64; 4], den_w: [f64; 4], dt: f64) -> Self {
        Self {
            num,
            den,
            num_w,
            den_w,
            dt,
        }
    }

    /// θ̂/θ, filtered position (55): z[αz² + (β+γ−2α)z + (α−β+γ)] / D(z).
    pub fn position(g: &Gains) -> Self {
        let (a, b, c) = (g.alpha(), g.beta(), g.gamma());
        let dw = monic_den_w(g);
        // z·v₁(w) = (1+w)(αw² + (β+γ)w + 2γ) = αw³ + (α+β+γ)w² + (β+3γ)w + 2γ
        Self::with_w(
            [a, b + c - 2.0 * a, a - b + c, 0.0],
            monic_den(g),
            [a, dw[1], dw[2], dw[3]],
            dw,
            g.dt(),
        )
    }

    /// ω̂/θ, filtered velocity: z(z−1)(βz + 2γ − β) / (T·D(z)), units s⁻¹.
    pub fn velocity(g: &Gains) -> Self {
        let (b, c, t) = (g.beta(), g.gamma(), g.dt());
        // z(z−1)(βz + e) = βz³ + (e − β)z² − e z, e = 2γ − β
        let e = 2.0 * c - b;
        // in w: (1+w)·w·(βw + 2γ) = βw³ + (β+2γ)w² + 2γw
        Self::with_w(
            [b / t, (e - b) / t, -e / t, 0.0],
            monic_den(g),
            [b / t, (b + 2.0 * c) / t, 2.0 * c / t, 0.0],
            monic_den_w(g),
            t,
        )
    }

    /// â/θ, filtered acceleration: 2γ·z(z−1)² / (T²·D(z)), units s⁻².
    pub fn acceleration(g: &Gains) -> Self {
        let (c, t) = (g.gamma(), g.dt());
        let k = 2.0 * c / (t * t);
        // in w: k(1+w)w² = kw³ + kw²
        Self::with_w(
            [k, -2.0 * k, k, 0.0],
            monic_den(g),
            [k, k, 0.0, 0.0],
            monic_den_w(g),
            t,
        )
    }

    /// θ̃/θ, predicted position x̃(k) = [F x̂(k−1)]₁: 1 − (z−1)³/D(z).
    pub fn predicted_position(g: &Gains) -> Self {
        let d = monic_den(g);
        let dw = monic_den_w(g);
        // D − (z−1)³ = D − (z³ − 3z² + 3z − 1); in w: D − w³
        Self::with_w(
            [0.0, d[1] + 3.0, d[2] - 3.0, d[3] + 1.0],
            d,
            [0.0, dw[1], dw[2], dw[3]],
            dw,
            g.dt(),
        )
    }

    /// ω̃/θ, predicted velocity: (z−1)[(β+2γ)z − β] / (T·D(z)), units s⁻¹.
    pub fn predicted_velocity(g: &Gains) -> Self {
        let (b, c, t) = (g.beta(), g.gamma(), g.dt());
        let p = b + 2.0 * c;
        // (z−1)(p z − β) = p z² − (p + β) z + β; in w: w(pw + 2γ)
        Self::with_w(
            [0.0, p / t, -(p + b) / t, b / t],
            monic_den(g),
            [0.0, p / t, 2.0 * c / t, 0.0],
            monic_den_w(g),
            t,
        )
    }

    /// ã/θ, predicted acceleration: 2γ(z−1)² / (T²·D(z)), units s⁻².
    pub fn predicted_acceleration(g: &Gains) -> Self {
        let (c, t) = (g.gamma(), g.dt());
        let k = 2.0 * c / (t * t);
        Self::with_w(
            [0.0, k, -2.0 * k, k],
            monic_den(g),
            [0.0, k, 0.0, 0.0],
            monic_den_w(g),
            t,
        )
    }

    /// 1 − θ̂/θ = (1−α)(z−1)³ / D(z) = s²(z−1)³/D(z): the position tracking error; its (z−1)³
    /// factor means zero steady-state error for constant acceleration (SPEC §3). The factor is
    /// formed as s·s, not 1 − α (which cancels as s → 0).
    pub fn tracking_error(g: &Gains) -> Self {
        let k = g.s() * g.s();
        Self::with_w(
            [k, -3.0 * k, 3.0 * k, -k],
            monic_den(g),
            [k, 0.0, 0.0, 0.0],
            monic_den_w(g),
            g.dt(),
        )
    }

    /// Numerator coefficients, descending powers of z.
    pub fn num(&self) -> [f64; 4] {
        self.num
    }

    /// Denominator coefficients, descending powers of z.
    pub fn den(&self) -> [f64; 4] {
        self.den
    }

    /// Numerator coefficients in descending powers of w = z − 1.
    pub fn num_w(&self) -> [f64; 4] {
        self.num_w
    }

    /// Denominator coefficients in descending powers of w = z − 1.
    pub fn den_w(&self) -> [f64; 4] {
        self.den_w
    }

    /// Sampling period T (s).
    pub fn dt(&self) -> f64 {
        self.dt
    }

    /// G(z) at a complex z, evaluated in w = z − 1 (see the module docs).
    pub fn eval(&self, z: C64) -> C64 {
        self.eval_w(z - 1.0)
    }

    /// G at z = 1 + w, from the w-coefficients.
    fn eval_w(&self, w: C64) -> C64 {
        horner(&self.num_w, w) / horner(&self.den_w, w)
    }

    /// DC gain G(1) = N(w = 0)/D(w = 0): the ratio of the constant w-coefficients (for
    /// θ̂/θ and θ̃/θ, 2γ/2γ = 1 exactly; for the differentiating outputs 0 exactly).
    pub fn dc_gain(&self) -> f64 {
        self.num_w[3] / self.den_w[3]
    }

    /// Frequency response G(e^{jωT}) at angular frequency ω (rad/s), with
    /// w = e^{jωT} − 1 = −2sin²(ωT/2) + j·sin(ωT) formed without cancellation.
    pub fn frequency_response(&self, omega: f64) -> C64 {
        let th = omega * self.dt;
        let h = (0.5 * th).sin();
        self.eval_w(C64::new(-2.0 * h * h, th.sin()))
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
