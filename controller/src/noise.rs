//! Vibration and measurement noise of SPEC §4 (section 4.3 of the paper), seeded.
//!
//! - **Vibration**: band-limited torque noise on the first `vibration_joints` joints (default
//!   3), band [80, 200] Hz, standard deviation σ = 2 N·m. Realised as a random-phase,
//!   random-frequency multisine with K = 64 components per joint (frequencies uniform in the
//!   band, phases uniform in [0, 2π), each amplitude σ√(2/K), so the long-run RMS is σ and the
//!   spectrum is exactly inside the band). It is a deterministic function of time once seeded,
//!   so the RK4 stages see a consistent τ_d(t). The simulator tabulates it on the grid of RK4
//!   stage times (half the plant step) at construction; off-grid times are interpolated
//!   linearly and times beyond the table are summed directly.
//! - **Measurement**: i.i.d. Gaussian position noise, σ = 1e-4 rad, on every joint, drawn once
//!   per control step from a seeded `StdRng`.

use crate::robot::MAX_DOF;
use crate::Error;
use rand::{Rng, SeedableRng};
use rand_distr::{Distribution, Normal};
use serde::{Deserialize, Serialize};
use std::f64::consts::PI;
use std::sync::Arc;

/// Number of multisine components per joint of the vibration noise.
pub const VIBRATION_COMPONENTS: usize = 64;

/// Noise switches and parameters as scenario data (TOML `[noise]`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct NoiseSpec {
    /// Band-limited torque noise on (default off).
    #[serde(default)]
    pub vibration: bool,
    /// Position measurement noise on (default off).
    #[serde(default)]
    pub measurement: bool,
    /// Seed of the vibration noise.
    #[serde(default = "one")]
    pub vibration_seed: u64,
    /// Seed of the measurement noise.
    #[serde(default = "two")]
    pub measurement_seed: u64,
    /// Vibration σ, N·m (default 2).
    #[serde(default = "two_f")]
    pub vibration_sigma: f64,
    /// Vibration band [f_lo, f_hi], Hz (default [80, 200]).
    #[serde(default = "band")]
    pub vibration_band: [f64; 2],
    /// Number of disturbed joints, from joint 1 (default 3, at most the DOF).
    #[serde(default = "three")]
    pub vibration_joints: usize,
    /// Measurement σ, rad (default 1e-4).
    #[serde(default = "meas_sigma")]
    pub measurement_sigma: f64,
}

fn one() -> u64 {
    1
}
fn two() -> u64 {
    2
}
fn two_f() -> f64 {
    2.0
}
fn band() -> [f64; 2] {
    [80.0, 200.0]
}
fn three() -> usize {
    3
}
fn meas_sigma() -> f64 {
    1e-4
}

impl Default for NoiseSpec {
    fn default() -> Self {
        NoiseSpec {
            vibration: false,
            measurement: false,
            vibration_seed: 1,
            measurement_seed: 2,
            vibration_sigma: 2.0,
            vibration_band: band(),
            vibration_joints: 3,
            measurement_sigma: 1e-4,
        }
    }
}

/// The multisine Σ_k amp·sin(w_k·i + φ_k) on samples i = 0, 1, …, written to
/// `out[i·stride]` for every i with i·stride < out.len() (w_k = ω_k·Δ: the angle per sample).
/// Each component follows the phasor recurrence z_{i+1} = z_i·e^{i·w_k}, re-synchronised
/// exactly every 1024 samples; samples outside, components inside, so the K recurrences are
/// independent and vectorise, and each entry sums its terms over k = 0, 1, … in order. The
/// tables of [`VibrationNoise`] and of the servo's `BandLimitedNoise::tabulate` (SPEC §4).
pub(crate) fn tabulate_multisine<const K: usize>(
    w: &[f64; K],
    phase: &[f64; K],
    amp: f64,
    out: &mut [f64],
    stride: usize,
) {
    let sc = w.map(f64::sin_cos);
    let (sw, cw) = (sc.map(|x| x.0), sc.map(|x| x.1));
    let (mut s, mut c) = ([0.0; K], [0.0; K]);
    for (i, v) in out.iter_mut().step_by(stride).enumerate() {
        if i % 1024 == 0 {
            for k in 0..K {
                (s[k], c[k]) = (w[k] * i as f64 + phase[k]).sin_cos();
            }
        }
        let mut acc = 0.0;
        for k in 0..K {
            acc += amp * s[k];
            (s[k], c[k]) = (s[k] * cw[k] + c[k] * sw[k], c[k] * cw[k] - s[k] * sw[k]);
        }
        *v = acc;
    }
}

/// The vibration torque noise (module docs): a seeded multisine, tabulated for speed.
#[derive(Debug, Clone, PartialEq)]
pub struct VibrationNoise {
    joints: usize,
    freq: Vec<[f64; VIBRATION_COMPONENTS]>,
    phase: Vec<[f64; VIBRATION_COMPONENTS]>,
    amp: f64,
    grid_dt: f64,
    /// table[i * joints + j] = noise of joint j at t = i·grid_dt; shared, not copied, by
    /// clones (a paired run's forks).
    table: Arc<[f64]>,
}

impl VibrationNoise {
    /// Draws the multisine for an n-joint robot and tabulates it on t = i·grid_dt,
    /// i = 0..=⌈horizon/grid_dt⌉ + 1 (grid_dt > 0, s; horizon ≥ 0, s).
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] for σ < 0, a band not within (0, ∞) with lo < hi, more joints
    /// than the DOF, or a bad grid/horizon.
    pub fn new(spec: &NoiseSpec, n: usize, grid_dt: f64, horizon: f64) -> Result<Self, Error> {
        let bad = |what, value, allowed| {
            Err(Error::InvalidParameter {
                what,
                index: 0,
                value,
                allowed,
            })
        };
        if !(spec.vibration_sigma >= 0.0 && spec.vibration_sigma.is_finite()) {
            return bad("vibration_sigma", spec.vibration_sigma, "finite, >= 0 N m");
        }
        let [lo, hi] = spec.vibration_band;
        if !(lo > 0.0 && hi > lo && hi.is_finite()) {
            return bad("vibration_band upper", hi, "0 < lo < hi < inf Hz");
        }
        if spec.vibration_joints == 0 || spec.vibration_joints > n.min(MAX_DOF) {
            return bad("vibration_joints", spec.vibration_joints as f64, "1..=DOF");
        }
        if !(grid_dt > 0.0 && grid_dt.is_finite()) {
            return bad("vibration grid step", grid_dt, "finite, > 0 s");
        }
        if !(horizon >= 0.0 && horizon.is_finite()) {
            return bad("vibration horizon", horizon, "finite, >= 0 s");
        }
        let joints = spec.vibration_joints;
        let mut rng = rand::rngs::StdRng::seed_from_u64(spec.vibration_seed);
        let mut freq = vec![[0.0; VIBRATION_COMPONENTS]; joints];
        let mut phase = vec![[0.0; VIBRATION_COMPONENTS]; joints];
        for j in 0..joints {
            for k in 0..VIBRATION_COMPONENTS {
                freq[j][k] = rng.random_range(lo..hi);
                phase[j][k] = rng.random_range(0.0..2.0 * PI);
            }
        }
        let amp = spec.vibration_sigma * (2.0 / VIBRATION_COMPONENTS as f64).sqrt();
        let len = (horizon / grid_dt).ceil() as usize + 2;
        let mut table = vec![0.0; len * joints];
        for j in 0..joints {
            let w = freq[j].map(|f| 2.0 * PI * f * grid_dt);
            tabulate_multisine(&w, &phase[j], amp, &mut table[j..], joints);
        }
        Ok(VibrationNoise {
            joints,
            freq,
            phase,
            amp,
            grid_dt,
            table: table.into(),
        })
    }

    /// Number of disturbed joints.
    pub fn joints(&self) -> usize {
        self.joints
    }

    /// The exact multisine value of joint j at time t (N·m), without the table.
    pub fn exact(&self, t: f64, j: usize) -> f64 {
        (0..VIBRATION_COMPONENTS)
            .map(|k| self.amp * (2.0 * PI * self.freq[j][k] * t + self.phase[j][k]).sin())
            .sum()
    }

    /// Adds the noise torque at t (N·m) to the first [`Self::joints`] entries of `out`.
    /// Allocation-free.
    #[inline]
    pub fn add_torque(&self, t: f64, out: &mut [f64]) {
        let x = t / self.grid_dt;
        let len = self.table.len() / self.joints;
        if x.is_nan() || x < 0.0 || x > (len - 2) as f64 {
            for (j, o) in out.iter_mut().enumerate().take(self.joints) {
                *o += self.exact(t, j);
            }
            return;
        }
        let i = x.floor() as usize;
        let f = x - i as f64;
        let j0 = i * self.joints;
        if f < 1e-9 {
            for j in 0..self.joints {
                out[j] += self.table[j0 + j];
            }
        } else if f > 1.0 - 1e-9 {
            for j in 0..self.joints {
                out[j] += self.table[j0 + self.joints + j];
            }
        } else {
            for j in 0..self.joints {
                out[j] += (1.0 - f) * self.table[j0 + j] + f * self.table[j0 + self.joints + j];
            }
        }
    }
}

/// Seeded Gaussian position measurement noise (module docs).
#[derive(Debug, Clone)]
pub struct MeasurementNoise {
    rng: rand::rngs::StdRng,
    normal: Normal<f64>,
}

impl MeasurementNoise {
    /// Noise with standard deviation `sigma` (rad, ≥ 0) from `seed`.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] for a negative or non-finite σ.
    pub fn new(sigma: f64, seed: u64) -> Result<Self, Error> {
        let normal = Normal::new(0.0, sigma).map_err(|_| Error::InvalidParameter {
            what: "measurement_sigma",
            index: 0,
            value: sigma,
            allowed: "finite, >= 0 rad",
        })?;
        if !(sigma.is_finite() && sigma >= 0.0) {
            return Err(Error::InvalidParameter {
                what: "measurement_sigma",
                index: 0,
                value: sigma,
                allowed: "finite, >= 0 rad",
            });
        }
        Ok(MeasurementNoise {
            rng: rand::rngs::StdRng::seed_from_u64(seed),
            normal,
        })
    }

    /// Adds one draw per entry of `q`. Allocation-free.
    #[inline]
    pub fn add(&mut self, q: &mut [f64]) {
        for v in q {
            *v += self.normal.sample(&mut self.rng);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn vibration_has_the_requested_rms_and_the_table_matches_the_sum() {
        let spec = NoiseSpec {
            vibration: true,
            ..Default::default()
        };
        let v = VibrationNoise::new(&spec, 6, 2.5e-4, 10.0).unwrap();
        let (mut ss, mut m) = (0.0, 0usize);
        for i in 0..40000 {
            let t = i as f64 * 2.5e-4;
            let mut o = [0.0; 6];
            v.add_torque(t, &mut o);
            if i % 997 == 0 {
                assert!((o[0] - v.exact(t, 0)).abs() < 1e-9, "table vs sum at {t}");
            }
            ss += o[1] * o[1];
            m += 1;
            assert_eq!(o[3], 0.0);
        }
        let rms = (ss / m as f64).sqrt();
        // Random-frequency multisine: the 10-s RMS differs from σ by cross terms of size
        // ~ σ/√K·(1/(T·Δf)) — a few percent; 10% is a coarse, derived-order bound.
        assert!((rms - 2.0).abs() < 0.2, "rms {rms}");
    }

    #[test]
    fn noise_is_reproducible_from_its_seed() {
        let mut a = MeasurementNoise::new(1e-4, 5).unwrap();
        let mut b = MeasurementNoise::new(1e-4, 5).unwrap();
        let (mut x, mut y) = ([0.0; 3], [0.0; 3]);
        a.add(&mut x);
        b.add(&mut y);
        assert_eq!(x, y);
        assert!(x.iter().all(|v| v.abs() < 1e-3 && *v != 0.0));
        assert!(MeasurementNoise::new(-1.0, 0).is_err());
    }
}
