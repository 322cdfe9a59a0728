//! User-supplied samples of f (SPEC §2.1, last item): a strictly increasing abscissa list t_i
//! with values f_i, read as the piecewise-linear interpolant f_pl. Cell means of f_pl are exact
//! (trapezoids on the clipped segments), and they are *linear* in the f_i; [`Samples::cell_weights`]
//! exposes those weights (used by [`crate::SampleWeights`] for the controller's FIR smoother).

use crate::error::{Error, Result};

/// Samples (t_i, f_i), i = 0..M−1, M ≥ 2, t strictly increasing, all finite.
#[derive(Debug, Clone, PartialEq)]
pub struct Samples {
    t: Vec<f64>,
    f: Vec<f64>,
}

impl Samples {
    /// Validates and stores samples. Errors: fewer than 2 points, lengths differ, a non-finite
    /// value, or t not strictly increasing (line numbers are 1-based sample indices).
    pub fn new(t: Vec<f64>, f: Vec<f64>) -> Result<Self> {
        if t.len() != f.len() {
            return Err(Error::WrongCount {
                name: "samples f",
                expected: t.len(),
                got: f.len(),
            });
        }
        if t.len() < 2 {
            return Err(Error::Samples {
                line: 0,
                message: format!("{} point(s); at least 2 are needed", t.len()),
            });
        }
        for i in 0..t.len() {
            if !t[i].is_finite() || !f[i].is_finite() {
                return Err(Error::Samples {
                    line: i + 1,
                    message: format!("non-finite value ({}, {})", t[i], f[i]),
                });
            }
            if i > 0 && t[i] <= t[i - 1] {
                return Err(Error::Samples {
                    line: i + 1,
                    message: format!(
                        "t = {} is not greater than the previous t = {}",
                        t[i],
                        t[i - 1]
                    ),
                });
            }
        }
        Ok(Self { t, f })
    }

    /// M uniform samples t_i = i/(M−1) on [0, 1] (the controller's sliding window).
    pub fn uniform(f: Vec<f64>) -> Result<Self> {
        let m = f.len();
        let den = m.saturating_sub(1).max(1) as f64;
        let t = (0..m).map(|i| i as f64 / den).collect();
        Self::new(t, f)
    }

    /// Parses a CSV text of `t,f` rows. Blank lines and lines starting with `#` are skipped; the
    /// first data line may be a header if *none* of its fields is a number. Errors carry the
    /// 1-based line number: wrong field count, non-numeric field, NaN/inf, t not strictly
    /// increasing, fewer than 2 points.
    pub fn from_csv_str(text: &str) -> Result<Self> {
        let (mut t, mut f) = (Vec::new(), Vec::new());
        let mut last_t: Option<(f64, usize)> = None;
        let mut seen_data_line = false;
        for (i, raw) in text.lines().enumerate() {
            let line = i + 1;
            let s = raw.trim();
            if s.is_empty() || s.starts_with('#') {
                continue;
            }
            let fields: Vec<&str> = s.split(',').map(str::trim).collect();
            let parsed: Vec<Option<f64>> = fields.iter().map(|x| x.parse::<f64>().ok()).collect();
            if !seen_data_line && parsed.iter().all(Option::is_none) {
                seen_data_line = true; // header
                continue;
            }
            seen_data_line = true;
            if fields.len() != 2 {
                return Err(Error::Samples {
                    line,
                    message: format!("expected 2 fields `t,f`, found {}", fields.len()),
                });
            }
            let mut v = [0.0; 2];
            for k in 0..2 {
                match parsed[k] {
                    None => {
                        return Err(Error::Samples {
                            line,
                            message: format!("`{}` is not a number", fields[k]),
                        })
                    }
                    Some(x) if !x.is_finite() => {
                        return Err(Error::Samples {
                            line,
                            message: format!("`{}` is not a finite number", fields[k]),
                        })
                    }
                    Some(x) => v[k] = x,
                }
            }
            if let Some((prev, _)) = last_t {
                if v[0] <= prev {
                    return Err(Error::Samples {
                        line,
                        message: format!(
                            "t = {} is not greater than the previous t = {prev}",
                            v[0]
                        ),
                    });
                }
            }
            last_t = Some((v[0], line));
            t.push(v[0]);
            f.push(v[1]);
        }
        if t.len() < 2 {
            return Err(Error::Samples {
                line: last_t.map_or(0, |(_, l)| l),
                message: format!("{} data point(s); at least 2 are needed", t.len()),
            });
        }
        Self::new(t, f)
    }

    /// Abscissae.
    pub fn t(&self) -> &[f64] {
        &self.t
    }
    /// Values.
    pub fn f(&self) -> &[f64] {
        &self.f
    }

    fn range_check(&self, t: f64) -> Result<()> {
        let (lo, hi) = (self.t[0], self.t[self.t.len() - 1]);
        if t >= lo && t <= hi {
            Ok(())
        } else {
            Err(Error::OutsideSamples { t, lo, hi })
        }
    }

    /// Segment index i with t_i ≤ s ≤ t_{i+1} and the local coordinate u ∈ [0,1].
    fn locate(&self, s: f64) -> (usize, f64) {
        let n = self.t.len();
        let i = match self.t.partition_point(|&v| v <= s) {
            0 => 0,
            p => (p - 1).min(n - 2),
        };
        let u = ((s - self.t[i]) / (self.t[i + 1] - self.t[i])).clamp(0.0, 1.0);
        (i, u)
    }

    /// Linear weights of the point value f_pl(s): calls `sink(i, w)` (at most twice).
    pub fn point_weights(&self, s: f64, mut sink: impl FnMut(usize, f64)) -> Result<()> {
        self.range_check(s)?;
        let (i, u) = self.locate(s);
        sink(i, 1.0 - u);
        sink(i + 1, u);
        Ok(())
    }

    /// Linear weights of the cell mean (1/(hi−lo))∫_lo^hi f_pl: calls `sink(i, w)` for every
    /// sample that contributes (exact for the piecewise-linear interpolant).
    pub fn cell_weights(&self, lo: f64, hi: f64, mut sink: impl FnMut(usize, f64)) -> Result<()> {
        self.range_check(lo)?;
        self.range_check(hi)?;
        let width = hi - lo;
        if width <= 0.0 {
            return self.point_weights(lo, sink);
        }
        let (mut i, _) = self.locate(lo);
        let mut c = lo;
        while c < hi && i + 1 < self.t.len() {
            let d = hi.min(self.t[i + 1]);
            if d > c {
                let h = self.t[i + 1] - self.t[i];
                let uc = (c - self.t[i]) / h;
                let ud = (d - self.t[i]) / h;
                let s = (d - c) / (2.0 * width);
                sink(i, s * ((1.0 - uc) + (1.0 - ud)));
                sink(i + 1, s * (uc + ud));
            }
            c = d;
            i += 1;
        }
        Ok(())
    }

    /// f_pl(s).
    pub fn value(&self, s: f64) -> Result<f64> {
        let mut acc = 0.0;
        self.point_weights(s, |i, w| acc += w * self.f[i])?;
        Ok(acc)
    }

    /// Exact mean of f_pl over [lo, hi].
    pub fn cell_mean(&self, lo: f64, hi: f64) -> Result<f64> {
        let mut acc = 0.0;
        self.cell_weights(lo, hi, |i, w| acc += w * self.f[i])?;
        Ok(acc)
    }
}
