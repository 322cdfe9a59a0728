//! External disturbance torque τ_d(t) of the plant (1): SPEC §4 cases 1–4 (this project's
//! parametrisation of the paper's Figure 4, which is not in the text).
//!
//! h(t; t0, t1) is a unit pulse with raised-cosine edges of width w (default 0.1 s) lying
//! **inside** [t0, t1]: h = ½(1 − cos(π(t − t0)/w)) on [t0, t0 + w], 1 on [t0 + w, t1 − w],
//! ½(1 − cos(π(t1 − t)/w)) on [t1 − w, t1], 0 outside. All torques in N·m on joints 1–3
//! (indices 0–2; the amplitude vector sets how many joints, at most the robot's DOF).
//!
//! - Case 1: [15, 25, 8]·h(t; 6, 8). Case 2: [30, −50, 16]·h(t; 6, 8).
//! - Case 3: h(t; 5, 9)·Σ_{f∈{3,7,13} Hz} (A_j/3) sin(2πft + φ_{j,f}), A = [10, 15, 5].
//! - Case 4: h(t; 5, 9)·[Σ_{f∈{11,23,41} Hz} (A_j/4) sin(2πft + φ_{j,f}) + (A_j/4) chirp(t)],
//!   A = [15, 25, 8], chirp(t) = sin(2π(f0 τ + (f1 − f0) τ²/(2T))), τ = t − t0, T = t1 − t0,
//!   f0 = 5 Hz → f1 = 60 Hz (linear sweep across the window).
//!
//! Phases φ_{j,f} come from the scenario (`phases`, rows = joints, columns = the three
//! frequencies); the default is φ_{j,k} = π(j+1)(k+1)/7 (j, k 0-based), fixed and documented.

use crate::robot::MAX_DOF;
use crate::Error;
use serde::{Deserialize, Serialize};
use std::f64::consts::PI;

/// Disturbance case as scenario data (TOML `[disturbance]`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DisturbanceSpec {
    /// 0 = no external disturbance, 1..=4 = SPEC §4 cases.
    #[serde(default)]
    pub case: u8,
    /// Override of the per-joint amplitude A (N·m), one entry per disturbed joint.
    #[serde(default)]
    pub amplitude: Option<Vec<f64>>,
    /// Override of the window [t0, t1], s.
    #[serde(default)]
    pub window: Option<[f64; 2]>,
    /// Raised-cosine edge width w, s (default 0.1; 0 < w ≤ (t1 − t0)/2).
    #[serde(default = "default_edge")]
    pub edge: f64,
    /// φ_{j,f} for cases 3–4, rad: rows = disturbed joints, 3 columns.
    #[serde(default)]
    pub phases: Option<Vec<[f64; 3]>>,
}

fn default_edge() -> f64 {
    0.1
}

impl Default for DisturbanceSpec {
    fn default() -> Self {
        DisturbanceSpec {
            case: 0,
            amplitude: None,
            window: None,
            edge: 0.1,
            phases: None,
        }
    }
}

impl DisturbanceSpec {
    /// The SPEC §4 case `case` (0..=4) with default phases.
    pub fn case(case: u8) -> Self {
        DisturbanceSpec {
            case,
            ..Default::default()
        }
    }
}

/// Raised-cosine pulse h(t; t0, t1) with edge width w (see module docs).
#[inline]
pub fn pulse(t: f64, t0: f64, t1: f64, w: f64) -> f64 {
    if t <= t0 || t >= t1 {
        0.0
    } else if t < t0 + w {
        0.5 * (1.0 - (PI * (t - t0) / w).cos())
    } else if t > t1 - w {
        0.5 * (1.0 - (PI * (t1 - t) / w).cos())
    } else {
        1.0
    }
}

/// A validated disturbance τ_d(t); [`Disturbance::add_torque`] is allocation-free.
#[derive(Debug, Clone, PartialEq)]
pub struct Disturbance {
    case: u8,
    joints: usize,
    amp: [f64; MAX_DOF],
    t0: f64,
    t1: f64,
    edge: f64,
    freqs: [f64; 3],
    phases: [[f64; 3]; MAX_DOF],
    chirp: (f64, f64),
}

impl Disturbance {
    /// Validates `spec` for an n-joint robot.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] for a case outside 0..=4, a bad window or edge;
    /// [`Error::WrongLength`] if the amplitude has more joints than the robot or the phases do
    /// not match the amplitude; [`Error::NonFinite`].
    pub fn new(spec: &DisturbanceSpec, n: usize) -> Result<Self, Error> {
        let (amp, win, freqs, chirp): (&[f64], [f64; 2], [f64; 3], (f64, f64)) = match spec.case {
            0 => (&[], [0.0, 0.0], [0.0; 3], (0.0, 0.0)),
            1 => (&[15.0, 25.0, 8.0], [6.0, 8.0], [0.0; 3], (0.0, 0.0)),
            2 => (&[30.0, -50.0, 16.0], [6.0, 8.0], [0.0; 3], (0.0, 0.0)),
            3 => (&[10.0, 15.0, 5.0], [5.0, 9.0], [3.0, 7.0, 13.0], (0.0, 0.0)),
            4 => (
                &[15.0, 25.0, 8.0],
                [5.0, 9.0],
                [11.0, 23.0, 41.0],
                (5.0, 60.0),
            ),
            c => {
                return Err(Error::InvalidParameter {
                    what: "disturbance case",
                    index: 0,
                    value: c as f64,
                    allowed: "0..=4",
                })
            }
        };
        let amp = spec.amplitude.clone().unwrap_or_else(|| amp.to_vec());
        if spec.case != 0 && (amp.is_empty() || amp.len() > n) {
            return Err(Error::WrongLength {
                what: "disturbance amplitude (joints, at most the DOF)",
                expected: n.min(3),
                got: amp.len(),
            });
        }
        crate::error::check_vec("disturbance amplitude", &amp, amp.len())?;
        let [t0, t1] = spec.window.unwrap_or(win);
        let w = spec.edge;
        if spec.case != 0 {
            if !(t0.is_finite() && t1.is_finite() && t1 > t0) {
                return Err(Error::InvalidParameter {
                    what: "disturbance window end",
                    index: 1,
                    value: t1,
                    allowed: "finite, > start",
                });
            }
            if !(w > 0.0 && w <= 0.5 * (t1 - t0)) {
                return Err(Error::InvalidParameter {
                    what: "disturbance edge",
                    index: 0,
                    value: w,
                    allowed: "0 < edge <= (t1 - t0)/2",
                });
            }
        }
        let mut d = Disturbance {
            case: spec.case,
            joints: amp.len(),
            amp: [0.0; MAX_DOF],
            t0,
            t1,
            edge: w,
            freqs,
            phases: [[0.0; 3]; MAX_DOF],
            chirp,
        };
        d.amp[..amp.len()].copy_from_slice(&amp);
        for j in 0..amp.len() {
            for k in 0..3 {
                d.phases[j][k] = PI * ((j + 1) * (k + 1)) as f64 / 7.0;
            }
        }
        if let Some(p) = &spec.phases {
            if p.len() != amp.len() {
                return Err(Error::WrongLength {
                    what: "disturbance phases (rows = joints)",
                    expected: amp.len(),
                    got: p.len(),
                });
            }
            for (j, row) in p.iter().enumerate() {
                if let Some(k) = row.iter().position(|v| !v.is_finite()) {
                    return Err(Error::NonFinite {
                        what: "disturbance phases",
                        index: 3 * j + k,
                    });
                }
                d.phases[j] = *row;
            }
        }
        Ok(d)
    }

    /// The case number (0 = none).
    pub fn case(&self) -> u8 {
        self.case
    }

    /// Number of disturbed joints (the first ones; 0 for case 0).
    pub fn joints(&self) -> usize {
        self.joints
    }

    /// The window [t0, t1] in s where the disturbance can be nonzero (empty for case 0).
    pub fn window(&self) -> [f64; 2] {
        [self.t0, self.t1]
    }

    /// Adds τ_d(t) (N·m) to the first joints of `out`. Allocation-free.
    #[inline]
    pub fn add_torque(&self, t: f64, out: &mut [f64]) {
        if self.case == 0 || t <= self.t0 || t >= self.t1 {
            return;
        }
        let h = pulse(t, self.t0, self.t1, self.edge);
        match self.case {
            1 | 2 => {
                for j in 0..self.joints {
                    out[j] += self.amp[j] * h;
                }
            }
            _ => {
                let (div, chirp) = if self.case == 3 {
                    (3.0, 0.0)
                } else {
                    (4.0, 1.0)
                };
                let tau = t - self.t0;
                let big_t = self.t1 - self.t0;
                let (f0, f1) = self.chirp;
                let ch =
                    chirp * (2.0 * PI * (f0 * tau + (f1 - f0) * tau * tau / (2.0 * big_t))).sin();
                for j in 0..self.joints {
                    let mut s = ch;
                    for k in 0..3 {
                        s += (2.0 * PI * self.freqs[k] * t + self.phases[j][k]).sin();
                    }
                    out[j] += h * self.amp[j] / div * s;
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pulse_is_a_smooth_unit_pulse_inside_its_window() {
        assert_eq!(pulse(6.0, 6.0, 8.0, 0.1), 0.0);
        assert_eq!(pulse(7.0, 6.0, 8.0, 0.1), 1.0);
        // t − t0 carries a rounding error ε·t ≈ 1.3e-15, amplified by π/(2w) ≈ 16.
        let tol = 16.0 * 8.0 * f64::EPSILON * 1.5;
        assert!((pulse(6.05, 6.0, 8.0, 0.1) - 0.5).abs() < tol);
        assert!((pulse(7.95, 6.0, 8.0, 0.1) - 0.5).abs() < tol);
        assert_eq!(pulse(8.0, 6.0, 8.0, 0.1), 0.0);
    }

    #[test]
    fn case_amplitudes_match_spec() {
        let mut out = [0.0; 6];
        Disturbance::new(&DisturbanceSpec::case(2), 6)
            .unwrap()
            .add_torque(7.0, &mut out);
        assert_eq!(out, [30.0, -50.0, 16.0, 0.0, 0.0, 0.0]);
        let d4 = Disturbance::new(&DisturbanceSpec::case(4), 6).unwrap();
        let mut peak = [0.0f64; 3];
        for i in 0..40000 {
            let mut o = [0.0; 6];
            d4.add_torque(5.0 + 4.0 * i as f64 / 40000.0, &mut o);
            for j in 0..3 {
                peak[j] = peak[j].max(o[j].abs());
            }
        }
        // four unit sines scaled by A/4: peak ≤ A, and > A/2 somewhere in a 4 s window
        for (j, a) in [15.0, 25.0, 8.0].iter().enumerate() {
            assert!(peak[j] <= *a && peak[j] > 0.5 * a, "joint {j}: {}", peak[j]);
        }
        assert!(Disturbance::new(&DisturbanceSpec::case(5), 6).is_err());
        assert!(Disturbance::new(&DisturbanceSpec::case(1), 2).is_err());
        let spec = DisturbanceSpec {
            amplitude: Some(vec![1.0, 2.0]),
            ..DisturbanceSpec::case(1)
        };
        assert!(Disturbance::new(&spec, 2).is_ok());
    }
}
