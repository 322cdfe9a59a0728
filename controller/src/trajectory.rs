//! Reference trajectories q_d(t), q̇_d(t), q̈_d(t) (SPEC §4 "reference run"; quintic
//! point-to-point; sinusoids). A [`TrajectorySpec`] is scenario data; [`Trajectory`] is its
//! validated, allocation-free evaluator.

use crate::error::check_vec;
use crate::robot::presets::PUMA560_QN;
use crate::robot::MAX_DOF;
use crate::Error;
use serde::{Deserialize, Serialize};
use std::f64::consts::PI;

/// SPEC §4 reference-run amplitudes A, rad.
pub const REFERENCE_AMPLITUDE: [f64; 6] = [0.5, 0.4, 0.4, 0.3, 0.3, 0.3];
/// SPEC §4 reference-run frequencies f, Hz.
pub const REFERENCE_FREQUENCY: [f64; 6] = [0.2, 0.25, 0.3, 0.35, 0.4, 0.45];

/// A reference trajectory as written in a scenario (TOML: `[reference]` with `kind = ...`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum TrajectorySpec {
    /// SPEC §4 reference run: q_d,j(t) = c_j + A_j (1 − cos 2π f_j t)/2.
    /// Defaults: c = PUMA 560 qn for 6 joints (0 otherwise), A and f the SPEC values (first n).
    ReferenceRun {
        /// Centre c (q_d(0)), rad.
        #[serde(default)]
        center: Option<Vec<f64>>,
        /// Amplitude A, rad.
        #[serde(default)]
        amplitude: Option<Vec<f64>>,
        /// Frequency f, Hz.
        #[serde(default)]
        frequency: Option<Vec<f64>>,
    },
    /// Quintic point-to-point: q_d = q0 + (q1 − q0) s(τ), s = 10τ³ − 15τ⁴ + 6τ⁵,
    /// τ = (t − t0)/(t1 − t0); the trajectory rests at q0 before t0 and at q1 after t1
    /// (zero velocity and acceleration at both ends).
    Quintic {
        /// Start position q0, rad.
        start: Vec<f64>,
        /// End position q1, rad.
        end: Vec<f64>,
        /// Start time t0, s.
        t0: f64,
        /// End time t1 > t0, s.
        t1: f64,
    },
    /// Sinusoids: q_d,j = o_j + A_j sin(2π f_j t + φ_j).
    Sinusoid {
        /// Offset o, rad.
        offset: Vec<f64>,
        /// Amplitude A, rad.
        amplitude: Vec<f64>,
        /// Frequency f ≥ 0, Hz.
        frequency: Vec<f64>,
        /// Phase φ, rad (default 0).
        #[serde(default)]
        phase: Option<Vec<f64>>,
    },
}

impl Default for TrajectorySpec {
    fn default() -> Self {
        TrajectorySpec::ReferenceRun {
            center: None,
            amplitude: None,
            frequency: None,
        }
    }
}

#[derive(Debug, Clone, Copy, PartialEq)]
enum Kind {
    Cosine,
    Quintic { t0: f64, t1: f64 },
    Sine,
}

/// A validated reference trajectory for n joints; [`Trajectory::eval`] is allocation-free.
#[derive(Debug, Clone, PartialEq)]
pub struct Trajectory {
    n: usize,
    kind: Kind,
    a: [f64; MAX_DOF],
    b: [f64; MAX_DOF],
    w: [f64; MAX_DOF],
    phase: [f64; MAX_DOF],
}

fn fill(what: &'static str, v: &[f64], n: usize) -> Result<[f64; MAX_DOF], Error> {
    check_vec(what, v, n)?;
    let mut out = [0.0; MAX_DOF];
    out[..n].copy_from_slice(v);
    Ok(out)
}

fn default_prefix(what: &'static str, v: &[f64], n: usize) -> Result<Vec<f64>, Error> {
    if n > v.len() {
        return Err(Error::WrongLength {
            what,
            expected: v.len(),
            got: n,
        });
    }
    Ok(v[..n].to_vec())
}

impl Trajectory {
    /// Validates `spec` for an n-joint robot.
    ///
    /// # Errors
    /// [`Error::WrongLength`] / [`Error::NonFinite`] for vectors; [`Error::InvalidParameter`]
    /// for t1 ≤ t0 or a negative frequency. For the reference run with n > 6 the amplitude
    /// and frequency must be given.
    pub fn new(spec: &TrajectorySpec, n: usize) -> Result<Self, Error> {
        let mut t = Trajectory {
            n,
            kind: Kind::Cosine,
            a: [0.0; MAX_DOF],
            b: [0.0; MAX_DOF],
            w: [0.0; MAX_DOF],
            phase: [0.0; MAX_DOF],
        };
        let nonneg = |what: &'static str, f: &[f64; MAX_DOF]| {
            for (i, v) in f[..n].iter().enumerate() {
                if *v < 0.0 {
                    return Err(Error::InvalidParameter {
                        what,
                        index: i,
                        value: *v,
                        allowed: ">= 0 Hz",
                    });
                }
            }
            Ok(())
        };
        match spec {
            TrajectorySpec::ReferenceRun {
                center,
                amplitude,
                frequency,
            } => {
                let c = match center {
                    Some(c) => c.clone(),
                    None if n == 6 => PUMA560_QN.to_vec(),
                    None => vec![0.0; n],
                };
                let a = match amplitude {
                    Some(a) => a.clone(),
                    None => default_prefix(
                        "reference amplitude (default has 6)",
                        &REFERENCE_AMPLITUDE,
                        n,
                    )?,
                };
                let f = match frequency {
                    Some(f) => f.clone(),
                    None => default_prefix(
                        "reference frequency (default has 6)",
                        &REFERENCE_FREQUENCY,
                        n,
                    )?,
                };
                t.a = fill("reference center", &c, n)?;
                t.b = fill("reference amplitude", &a, n)?;
                let f = fill("reference frequency", &f, n)?;
                nonneg("reference frequency", &f)?;
                for i in 0..n {
                    t.w[i] = 2.0 * PI * f[i];
                }
            }
            TrajectorySpec::Quintic { start, end, t0, t1 } => {
                if !t0.is_finite() || !t1.is_finite() || t1 <= t0 {
                    return Err(Error::InvalidParameter {
                        what: "quintic t1",
                        index: 0,
                        value: *t1,
                        allowed: "finite, > t0",
                    });
                }
                t.kind = Kind::Quintic { t0: *t0, t1: *t1 };
                t.a = fill("quintic start", start, n)?;
                t.b = fill("quintic end", end, n)?;
            }
            TrajectorySpec::Sinusoid {
                offset,
                amplitude,
                frequency,
                phase,
            } => {
                t.kind = Kind::Sine;
                t.a = fill("sinusoid offset", offset, n)?;
                t.b = fill("sinusoid amplitude", amplitude, n)?;
                let f = fill("sinusoid frequency", frequency, n)?;
                nonneg("sinusoid frequency", &f)?;
                for i in 0..n {
                    t.w[i] = 2.0 * PI * f[i];
                }
                if let Some(p) = phase {
                    t.phase = fill("sinusoid phase", p, n)?;
                }
            }
        }
        Ok(t)
    }

    /// Number of joints.
    pub fn dof(&self) -> usize {
        self.n
    }

    /// Writes q_d(t) (rad), q̇_d(t) (rad/s), q̈_d(t) (rad/s²) into the first n entries of the
    /// outputs (each must hold at least n). t in s. Allocation-free; never fails for finite t.
    pub fn eval(&self, t: f64, q: &mut [f64], qd: &mut [f64], qdd: &mut [f64]) {
        let n = self.n;
        match self.kind {
            Kind::Cosine => {
                for i in 0..n {
                    let (s, c) = (self.w[i] * t).sin_cos();
                    let a = self.b[i];
                    let w = self.w[i];
                    q[i] = self.a[i] + 0.5 * a * (1.0 - c);
                    qd[i] = 0.5 * a * w * s;
                    qdd[i] = 0.5 * a * w * w * c;
                }
            }
            Kind::Sine => {
                for i in 0..n {
                    let (s, c) = (self.w[i] * t + self.phase[i]).sin_cos();
                    let (a, w) = (self.b[i], self.w[i]);
                    q[i] = self.a[i] + a * s;
                    qd[i] = a * w * c;
                    qdd[i] = -a * w * w * s;
                }
            }
            Kind::Quintic { t0, t1 } => {
                let big_t = t1 - t0;
                let tau = ((t - t0) / big_t).clamp(0.0, 1.0);
                let (t2, t3) = (tau * tau, tau * tau * tau);
                let s = t3 * (10.0 - 15.0 * tau + 6.0 * t2);
                let ds = 30.0 * t2 * (1.0 - 2.0 * tau + t2) / big_t;
                let dds = 60.0 * tau * (1.0 - 3.0 * tau + 2.0 * t2) / (big_t * big_t);
                for i in 0..n {
                    let dq = self.b[i] - self.a[i];
                    q[i] = self.a[i] + dq * s;
                    qd[i] = dq * ds;
                    qdd[i] = dq * dds;
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// q̇_d and q̈_d are the derivatives of q_d: central differences with h = 1e-5 have
    /// truncation h²/6·|q'''| ≤ 1e-10·(2π·0.45)³ and rounding ε/h ≈ 2e-11, so 1e-7 is safe.
    #[test]
    fn derivatives_match_central_differences() {
        let specs = [
            TrajectorySpec::default(),
            TrajectorySpec::Quintic {
                start: vec![0.0; 6],
                end: vec![1.0, -1.0, 0.5, 0.2, 0.0, 3.0],
                t0: 0.5,
                t1: 2.5,
            },
            TrajectorySpec::Sinusoid {
                offset: vec![0.1; 6],
                amplitude: vec![0.3; 6],
                frequency: vec![0.5, 1.0, 0.1, 0.0, 2.0, 0.3],
                phase: Some(vec![0.0, 1.0, 2.0, 3.0, 4.0, 5.0]),
            },
        ];
        let h = 1e-5;
        for spec in &specs {
            let tr = Trajectory::new(spec, 6).unwrap();
            for &t in &[0.3, 1.0, 1.7, 2.2] {
                let (mut q, mut qd, mut qdd) = ([0.0; 6], [0.0; 6], [0.0; 6]);
                let (mut qp, mut qdp, mut x) = ([0.0; 6], [0.0; 6], [0.0; 6]);
                let (mut qm, mut qdm) = ([0.0; 6], [0.0; 6]);
                tr.eval(t, &mut q, &mut qd, &mut qdd);
                tr.eval(t + h, &mut qp, &mut qdp, &mut x);
                tr.eval(t - h, &mut qm, &mut qdm, &mut x);
                for i in 0..6 {
                    assert!(
                        ((qp[i] - qm[i]) / (2.0 * h) - qd[i]).abs() < 1e-7,
                        "{spec:?} qd {i}"
                    );
                    assert!(
                        ((qdp[i] - qdm[i]) / (2.0 * h) - qdd[i]).abs() < 1e-6,
                        "{spec:?} qdd {i}"
                    );
                }
            }
        }
    }

    #[test]
    fn reference_run_starts_at_qn_with_zero_velocity() {
        let tr = Trajectory::new(&TrajectorySpec::default(), 6).unwrap();
        let (mut q, mut qd, mut qdd) = ([0.0; 6], [0.0; 6], [0.0; 6]);
        tr.eval(0.0, &mut q, &mut qd, &mut qdd);
        assert_eq!(q, PUMA560_QN);
        assert_eq!(qd, [0.0; 6]);
        assert!(Trajectory::new(&TrajectorySpec::default(), 7).is_err());
        assert!(Trajectory::new(
            &TrajectorySpec::Quintic {
                start: vec![0.0],
                end: vec![1.0],
                t0: 1.0,
                t1: 1.0
            },
            1
        )
        .is_err());
    }
}
