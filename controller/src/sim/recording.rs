//! The simulator's record of every signal at the chosen decimation.

use std::io::Write;

/// A recorded signal; each is an n-vector per sample.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
#[non_exhaustive]
pub enum Signal {
    /// True position q, rad.
    Q,
    /// True velocity q̇, rad/s.
    Qd,
    /// Measured position given to the controller (q plus noise when on), rad.
    QMeasured,
    /// Reference position q_d, rad.
    QDesired,
    /// Reference velocity q̇_d, rad/s.
    QdDesired,
    /// Reference acceleration q̈_d, rad/s².
    QddDesired,
    /// Applied (ZOH) controller torque τ, N·m.
    Tau,
    /// External torque τ_d(t) (case + vibration), N·m.
    TauD,
    /// Equivalent computed-torque input u = M0⁻¹(τ − C0q̇ − G0), rad/s².
    U,
    /// True lumped disturbance D of (5), acceleration form, rad/s² (see [`crate::sim::plant`]).
    D,
    /// Controller's disturbance estimate D̂, rad/s² (NaN when the controller gives none).
    DHat,
}

impl Signal {
    /// All signals, in CSV column order.
    pub const ALL: [Signal; 11] = [
        Signal::Q,
        Signal::Qd,
        Signal::QMeasured,
        Signal::QDesired,
        Signal::QdDesired,
        Signal::QddDesired,
        Signal::Tau,
        Signal::TauD,
        Signal::U,
        Signal::D,
        Signal::DHat,
    ];

    /// Column-name stem used in CSV headers (`q`, `qd`, `q_meas`, `q_d`, `qd_d`, `qdd_d`, `tau`,
    /// `tau_d`, `u`, `d`, `d_hat`).
    pub fn name(self) -> &'static str {
        match self {
            Signal::Q => "q",
            Signal::Qd => "qd",
            Signal::QMeasured => "q_meas",
            Signal::QDesired => "q_d",
            Signal::QdDesired => "qd_d",
            Signal::QddDesired => "qdd_d",
            Signal::Tau => "tau",
            Signal::TauD => "tau_d",
            Signal::U => "u",
            Signal::D => "d",
            Signal::DHat => "d_hat",
        }
    }

    fn index(self) -> usize {
        Signal::ALL.iter().position(|s| *s == self).unwrap_or(0)
    }
}

/// Time vector and per-signal sample matrices (row-major: sample k, joint j at k·n + j).
/// Capacity is reserved up front, so recording never allocates during a run; a clone keeps
/// the reserved capacity, so a clone that continues the run (a paired run's fork) does not
/// allocate either.
#[derive(Debug, PartialEq)]
pub struct Recording {
    n: usize,
    t: Vec<f64>,
    data: [Vec<f64>; 11],
    has_estimate: bool,
}

impl Clone for Recording {
    fn clone(&self) -> Self {
        let copy = |v: &Vec<f64>| {
            let mut c = Vec::with_capacity(v.capacity());
            c.extend_from_slice(v);
            c
        };
        Recording {
            n: self.n,
            t: copy(&self.t),
            data: std::array::from_fn(|s| copy(&self.data[s])),
            has_estimate: self.has_estimate,
        }
    }
}

impl Recording {
    /// An empty recording for n joints with room for `samples` samples.
    pub fn with_capacity(n: usize, samples: usize) -> Self {
        Recording {
            n,
            t: Vec::with_capacity(samples),
            data: std::array::from_fn(|_| Vec::with_capacity(samples * n)),
            has_estimate: false,
        }
    }

    /// Appends one sample; `values[s]` is the n-vector of `Signal::ALL[s]`; `d_hat` `None`
    /// records NaN.
    pub(crate) fn push(&mut self, t: f64, values: [&[f64]; 10], d_hat: Option<&[f64]>) {
        self.t.push(t);
        for (s, v) in values.iter().enumerate() {
            self.data[s].extend_from_slice(&v[..self.n]);
        }
        let dh = &mut self.data[10];
        match d_hat {
            Some(e) => {
                self.has_estimate = true;
                dh.extend_from_slice(&e[..self.n]);
            }
            None => dh.extend(std::iter::repeat_n(f64::NAN, self.n)),
        }
    }

    /// Number of samples.
    pub fn len(&self) -> usize {
        self.t.len()
    }

    /// True if nothing was recorded.
    pub fn is_empty(&self) -> bool {
        self.t.is_empty()
    }

    /// Number of joints.
    pub fn dof(&self) -> usize {
        self.n
    }

    /// Sample times, s.
    pub fn times(&self) -> &[f64] {
        &self.t
    }

    /// Whether the controller provided a D̂ at least once.
    pub fn has_estimate(&self) -> bool {
        self.has_estimate
    }

    /// The whole matrix of a signal, row-major len × n.
    pub fn signal(&self, s: Signal) -> &[f64] {
        &self.data[s.index()]
    }

    /// The n-vector of signal `s` at sample k (panics if k ≥ len, like slice indexing).
    pub fn at(&self, s: Signal, k: usize) -> &[f64] {
        &self.data[s.index()][k * self.n..(k + 1) * self.n]
    }

    /// The time series of signal `s` on joint j.
    pub fn joint(&self, s: Signal, j: usize) -> impl Iterator<Item = f64> + '_ {
        self.data[s.index()]
            .iter()
            .skip(j)
            .step_by(self.n.max(1))
            .copied()
    }

    /// Writes a CSV: header `t,q_0,…,q_{n−1},qd_0,…,d_hat_{n−1}`, one row per sample, `{:e}`
    /// formatting (round-trips f64 exactly).
    ///
    /// # Errors
    /// I/O errors of `w`.
    pub fn write_csv<W: Write>(&self, mut w: W) -> std::io::Result<()> {
        write!(w, "t")?;
        for s in Signal::ALL {
            for j in 0..self.n {
                write!(w, ",{}_{j}", s.name())?;
            }
        }
        writeln!(w)?;
        for k in 0..self.len() {
            write!(w, "{:e}", self.t[k])?;
            for s in Signal::ALL {
                for v in self.at(s, k) {
                    write!(w, ",{v:e}")?;
                }
            }
            writeln!(w)?;
        }
        Ok(())
    }
}
