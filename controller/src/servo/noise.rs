//! Seeded noise of the servo experiment (SPEC §4 "vibration noise", paper section 4.3).
//!
//! * [`BandLimitedNoise`]: band-limited torque noise, a random-phase multisine with
//!   [`NOISE_COMPONENTS`] components, frequencies uniform in [f_lo, f_hi], phases uniform in
//!   [0, 2π), each amplitude σ√(2/K): n(t) = Σ_k σ√(2/K) sin(2π f_k t + φ_k). Its spectrum lies
//!   exactly inside the band, its long-run RMS is σ (each sine has mean square σ²/K), and it is a
//!   smooth deterministic function of t once seeded, so RK4 stages see a consistent T_L(t).
//!   (Same construction as the manipulator's `crate::noise`, re-implemented here so that the
//!   servo module does not depend on that module.)
//! * [`EncoderNoise`]: i.i.d. Gaussian N(0, σ²) encoder noise, one draw per observer sample,
//!   from a seeded `StdRng`.

use super::{non_negative, positive, ServoError};
use rand::rngs::StdRng;
use rand::{Rng, SeedableRng};
use rand_distr::{Distribution, Normal};
use std::f64::consts::PI;

/// Number K of multisine components of [`BandLimitedNoise`].
pub const NOISE_COMPONENTS: usize = 64;

/// Band-limited multisine noise (module docs), N·m when used as torque. Allocation-free.
#[derive(Debug, Clone, PartialEq)]
pub struct BandLimitedNoise {
    omega: [f64; NOISE_COMPONENTS],
    phase: [f64; NOISE_COMPONENTS],
    amp: f64,
}

impl BandLimitedNoise {
    /// Draws the multisine: RMS `sigma` (≥ 0), band `[f_lo, f_hi]` in Hz (0 < f_lo < f_hi), `seed`.
    ///
    /// Errors: [`ServoError::InvalidParameter`] for σ < 0 or non-finite, or a bad band.
    pub fn new(sigma: f64, band: [f64; 2], seed: u64) -> Result<Self, ServoError> {
        non_negative("torque noise sigma", sigma)?;
        let [lo, hi] = band;
        positive("noise band lower edge", lo)?;
        if !(hi.is_finite() && hi > lo) {
            return Err(ServoError::InvalidParameter {
                what: "noise band upper edge",
                value: hi,
                allowed: "finite, > lower edge (Hz)",
            });
        }
        let mut rng = StdRng::seed_from_u64(seed);
        let mut omega = [0.0; NOISE_COMPONENTS];
        let mut phase = [0.0; NOISE_COMPONENTS];
        for k in 0..NOISE_COMPONENTS {
            omega[k] = 2.0 * PI * rng.random_range(lo..hi);
            phase[k] = rng.random_range(0.0..2.0 * PI);
        }
        Ok(Self {
            omega,
            phase,
            amp: sigma * (2.0 / NOISE_COMPONENTS as f64).sqrt(),
        })
    }

    /// n(t) at time `t` (s). No allocation.
    #[inline]
    pub fn value(&self, t: f64) -> f64 {
        let mut acc = 0.0;
        for k in 0..NOISE_COMPONENTS {
            acc += (self.omega[k] * t + self.phase[k]).sin();
        }
        self.amp * acc
    }

    /// The nominal RMS σ.
    pub fn sigma(&self) -> f64 {
        self.amp * (NOISE_COMPONENTS as f64 / 2.0).sqrt()
    }

    /// The component frequencies, Hz.
    pub fn frequencies_hz(&self) -> [f64; NOISE_COMPONENTS] {
        self.omega.map(|w| w / (2.0 * PI))
    }
}

/// Seeded i.i.d. Gaussian encoder noise N(0, σ²), rad. Allocation-free.
#[derive(Debug, Clone)]
pub struct EncoderNoise {
    rng: StdRng,
    normal: Normal<f64>,
}

impl EncoderNoise {
    /// Noise with standard deviation `sigma` ≥ 0 (rad) and `seed`.
    ///
    /// Errors: [`ServoError::InvalidParameter`] for σ < 0 or non-finite.
    pub fn new(sigma: f64, seed: u64) -> Result<Self, ServoError> {
        non_negative("encoder noise sigma", sigma)?;
        let normal = Normal::new(0.0, sigma).map_err(|_| ServoError::InvalidParameter {
            what: "encoder noise sigma",
            value: sigma,
            allowed: "finite, >= 0",
        })?;
        Ok(Self {
            rng: StdRng::seed_from_u64(seed),
            normal,
        })
    }

    /// The next draw, rad.
    #[inline]
    pub fn sample(&mut self) -> f64 {
        self.normal.sample(&mut self.rng)
    }
}
