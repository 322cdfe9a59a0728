//! The banded map from functional values F (length `cols`) to Bernstein (or q-/Pólya-basis)
//! coefficients G (length `rows`): G_j = lower_j F_{j−1} + diag_j F_j + upper_j F_{j+1}
//! (SPEC §2.2 item 6; every operator of Table 1 has bandwidth ≤ 1).

use crate::error::{Error, Result};

/// Tridiagonal (rectangular) coefficient transform T, G = T F.
#[derive(Debug, Clone, PartialEq)]
pub struct Banded {
    /// T_{j, j−1}, j = 0..rows (entry 0 unused).
    pub lower: Vec<f64>,
    /// T_{j, j}.
    pub diag: Vec<f64>,
    /// T_{j, j+1}.
    pub upper: Vec<f64>,
    /// Number of functional values.
    pub cols: usize,
}

impl Banded {
    /// The identity on `n` values.
    pub fn identity(n: usize) -> Self {
        Self {
            lower: vec![0.0; n],
            diag: vec![1.0; n],
            upper: vec![0.0; n],
            cols: n,
        }
    }

    /// A zero transform with `rows` rows and `cols` columns (filled by the basis modules).
    pub fn zeros(rows: usize, cols: usize) -> Self {
        Self {
            lower: vec![0.0; rows],
            diag: vec![0.0; rows],
            upper: vec![0.0; rows],
            cols,
        }
    }

    /// Number of coefficients.
    pub fn rows(&self) -> usize {
        self.diag.len()
    }

    /// Adds `v` to T_{j,k} (|j − k| ≤ 1 and both in range, else ignored: entries outside the
    /// matrix multiply functionals that do not exist).
    pub fn add(&mut self, j: usize, k: usize, v: f64) {
        if j >= self.rows() || k >= self.cols {
            return;
        }
        if k + 1 == j {
            self.lower[j] += v;
        } else if k == j {
            self.diag[j] += v;
        } else if k == j + 1 {
            self.upper[j] += v;
        } else {
            debug_assert!(false, "entry outside the band");
        }
    }

    /// G = T F.
    pub fn apply(&self, f: &[f64], g: &mut [f64]) -> Result<()> {
        if f.len() != self.cols {
            return Err(Error::BufferLength {
                name: "functional values",
                expected: self.cols,
                got: f.len(),
            });
        }
        if g.len() != self.rows() {
            return Err(Error::BufferLength {
                name: "coefficients",
                expected: self.rows(),
                got: g.len(),
            });
        }
        let c = self.cols;
        for (j, gj) in g.iter_mut().enumerate() {
            let mut s = 0.0;
            if j >= 1 && j - 1 < c {
                s += self.lower[j] * f[j - 1];
            }
            if j < c {
                s += self.diag[j] * f[j];
            }
            if j + 1 < c {
                s += self.upper[j] * f[j + 1];
            }
            *gj = s;
        }
        Ok(())
    }

    /// φ = Tᵀ b: basis values from Bernstein values (`b` length rows, `phi` length cols).
    pub fn apply_transpose(&self, b: &[f64], phi: &mut [f64]) {
        for (k, p) in phi.iter_mut().enumerate() {
            let mut s = 0.0;
            if k < self.rows() {
                s += self.diag[k] * b[k];
            }
            if k + 1 < self.rows() {
                s += self.lower[k + 1] * b[k + 1];
            }
            if k >= 1 && k - 1 < self.rows() {
                s += self.upper[k - 1] * b[k - 1];
            }
            *p = s;
        }
    }
}
