//! [`Basis`]: which basis an operator uses, with its parameters; dispatches the literal
//! (oracle) basis values φ_{n,k}(x).

use super::{alpha, bernstein, extended, lambda, polya, q};

/// A basis of SPEC §2.2 with its parameters (already validated by the operator constructor).
#[derive(Debug, Clone, PartialEq)]
pub enum Basis {
    /// b_{n,k}, k = 0..n.
    Bernstein {
        /// Degree.
        n: usize,
    },
    /// α-Bernstein p_{n,i}, i = 0..n.
    Alpha {
        /// Degree.
        n: usize,
        /// Shape α.
        alpha: f64,
    },
    /// λ-Bernstein b̃_{n,k}, k = 0..n (polynomials of degree n+1).
    Lambda {
        /// n.
        n: usize,
        /// Shape λ.
        lambda: f64,
    },
    /// Extended BKS basis b̃_{i,n}, i = 0..n.
    Extended {
        /// Degree.
        n: usize,
        /// λ_0..λ_{n−2}.
        lambdas: Vec<f64>,
    },
    /// q-Bernstein p_{n,k}(q; ·).
    Q {
        /// Degree.
        n: usize,
        /// q.
        q: f64,
    },
    /// Pólya basis of degree d = m + p.
    Polya {
        /// Degree d.
        d: usize,
        /// Increment a.
        a: f64,
    },
}

impl Basis {
    /// Number of basis functions.
    pub fn len(&self) -> usize {
        match self {
            Basis::Bernstein { n }
            | Basis::Alpha { n, .. }
            | Basis::Lambda { n, .. }
            | Basis::Extended { n, .. }
            | Basis::Q { n, .. } => n + 1,
            Basis::Polya { d, .. } => d + 1,
        }
    }

    /// Always false (a basis has at least one function).
    pub fn is_empty(&self) -> bool {
        false
    }

    /// φ_k(x) from the literal definition (test oracle; moderate n).
    pub fn value_direct(&self, k: usize, x: f64) -> f64 {
        match self {
            Basis::Bernstein { n } => bernstein::value_direct(*n, k, x),
            Basis::Alpha { n, alpha } => alpha::value_direct(*n, *alpha, k, x),
            Basis::Lambda { n, lambda } => lambda::value_direct(*n, *lambda, k, x),
            Basis::Extended { n, lambdas } => extended::value_direct(*n, lambdas, k, x),
            Basis::Q { n, q } => q::value_direct(*n, *q, k, x),
            Basis::Polya { d, a } => polya::value_direct(*d, *a, k, x),
        }
    }

    /// All φ_k(x) from the literal definition (allocating; oracle).
    pub fn values_direct(&self, x: f64) -> Vec<f64> {
        (0..self.len()).map(|k| self.value_direct(k, x)).collect()
    }
}

impl crate::open::BasisDef for Basis {
    fn len(&self) -> usize {
        Basis::len(self)
    }
    fn values_into(&self, x: f64, out: &mut [f64]) {
        for (k, o) in out.iter_mut().enumerate() {
            *o = self.value_direct(k, x);
        }
    }
    fn value_direct(&self, k: usize, x: f64) -> f64 {
        Basis::value_direct(self, k, x)
    }
    fn values_direct(&self, x: f64) -> Vec<f64> {
        Basis::values_direct(self, x)
    }
    /// The banded transforms of SPEC §2.2 item 6: identity for Bernstein, q-Bernstein and
    /// Pólya (in their own polynomial basis; q = 1 and a = 0 are Bernstein), the α-, λ- and
    /// BKS transforms otherwise.
    fn coefficient_form(&self) -> Option<crate::open::CoefficientForm> {
        use crate::open::{CoefficientForm, PolyBasis};
        let (transform, poly) = match self {
            Basis::Bernstein { n } => (super::Banded::identity(n + 1), PolyBasis::Bernstein),
            Basis::Q { n, q } => (
                super::Banded::identity(n + 1),
                if *q == 1.0 {
                    PolyBasis::Bernstein
                } else {
                    PolyBasis::Q(*q)
                },
            ),
            Basis::Polya { d, a } => (
                super::Banded::identity(d + 1),
                if *a == 0.0 {
                    PolyBasis::Bernstein
                } else {
                    PolyBasis::Polya(*a)
                },
            ),
            Basis::Alpha { n, alpha } => (alpha::transform(*n, *alpha), PolyBasis::Bernstein),
            Basis::Lambda { n, lambda } => (lambda::transform(*n, *lambda), PolyBasis::Bernstein),
            Basis::Extended { n, lambdas } => {
                (extended::transform(*n, lambdas), PolyBasis::Bernstein)
            }
        };
        Some(CoefficientForm { transform, poly })
    }
    /// The positivity ranges of SPEC §2.2: α ∈ [0, 1], λ ∈ [−n, 1], the BKS boxes; the other
    /// bases are nonnegative for every valid parameter.
    fn known_positive(&self) -> Option<bool> {
        Some(match self {
            Basis::Alpha { alpha: a, .. } => alpha::ALPHA_RANGE.contains(*a),
            Basis::Lambda { n, lambda: l } => lambda::lambda_range(*n).contains(*l),
            Basis::Extended { n, lambdas } => lambdas
                .iter()
                .enumerate()
                .all(|(j, l)| extended::in_box(*n, j, *l)),
            _ => true,
        })
    }
}
