//! The shape-parameter families of Table 1 (SPEC §2.2 items 4–6), their positivity boxes and
//! the paper's (and "paper-like") parameter choices.

use super::OptimizeError;
use crate::basis::{alpha, extended, lambda};
use crate::error::Interval;
use crate::operator::OperatorSpec;

/// An operator family that is affine in its shape parameters θ (SPEC §2.4).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
#[non_exhaustive]
pub enum ShapeFamily {
    /// α-BK (SPEC §2.2 item 4): one parameter α, box [0, 1].
    AlphaBk,
    /// λ-BK (item 5): one parameter λ, box [−n, 1] (or the literature's [−1, 1]).
    LambdaBk,
    /// BKS (item 6): n−1 parameters λ_0..λ_{n−2}, box = the corrected (12).
    Bks,
}

impl ShapeFamily {
    /// CLI operator name (DESIGN §3): `alpha-bk`, `lambda-bk`, `bks`.
    pub fn name(&self) -> &'static str {
        match self {
            ShapeFamily::AlphaBk => "alpha-bk",
            ShapeFamily::LambdaBk => "lambda-bk",
            ShapeFamily::Bks => "bks",
        }
    }

    /// Parameter name (SPEC §1): `shape_alpha`, `shape_lambda`, `lambdas`.
    pub fn param_name(&self) -> &'static str {
        match self {
            ShapeFamily::AlphaBk => "shape_alpha",
            ShapeFamily::LambdaBk => "shape_lambda",
            ShapeFamily::Bks => "lambdas",
        }
    }
}

/// Which range λ of λ-BK may take (SPEC §2.2 item 5).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum LambdaRange {
    /// [−n, 1]: the whole range where the λ-Bernstein basis is nonnegative (default).
    #[default]
    Positivity,
    /// [−1, 1]: the range used in the literature (Cai–Lian–Zhou 2018).
    Literature,
}

/// How the BKS shape vector is chosen at n ≠ 6, where the paper gives none ("paper-like").
/// At n = 6 every choice is the paper's Table 2 vector (−2, 4, 5.5, 4, −2).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum BksPaperLike {
    /// The paper's n = 6 vector transported by its relative position in the box: at n = 6,
    /// π_j = (λ_j − lo_j)/(hi_j − lo_j) = (0.5, 14/15, 0.55, 14/15, 0.5); at degree n,
    /// λ_j = lo_j + π(j/(n−2))·(hi_j − lo_j) with π piecewise linear in r = j/(n−2) through
    /// the points (k/4, π_k) (r = ½ for n = 2). Symmetric and inside the box (default).
    #[default]
    BoxFraction,
    /// λ = 0: BKS is then the degree-elevated B_{n−1}-Kantorovich operator (SPEC §2.2 item 6).
    Zero,
}

/// The relative positions π_k of the paper's n = 6 vector in its boxes
/// ([−5,1], [−10,5], [0,10], [−10,5], [−5,1]).
const PAPER_FRACTIONS: [f64; 5] = [0.5, 14.0 / 15.0, 0.55, 14.0 / 15.0, 0.5];

/// The BKS vector of [`BksPaperLike`] at degree n ≥ 2 (the paper's exactly at n = 6).
pub fn bks_paper_like(n: usize, choice: BksPaperLike) -> Vec<f64> {
    if n == 6 {
        return extended::PAPER_LAMBDAS_N6.to_vec();
    }
    let count = n.saturating_sub(1);
    match choice {
        BksPaperLike::Zero => vec![0.0; count],
        BksPaperLike::BoxFraction => (0..count)
            .map(|j| {
                let r = if n == 2 {
                    0.5
                } else {
                    j as f64 / (n - 2) as f64
                };
                let s = (r * 4.0).min(4.0);
                let k = (s.floor() as usize).min(3);
                let w = s - k as f64;
                let p = PAPER_FRACTIONS[k] * (1.0 - w) + PAPER_FRACTIONS[k + 1] * w;
                let b = extended::positivity_box(n, j);
                (b.lo + p * (b.hi - b.lo)).clamp(b.lo, b.hi)
            })
            .collect(),
    }
}

/// One optimisation problem: a family at degree n with Stancu shifts and a parameter box.
#[derive(Debug, Clone, PartialEq)]
pub struct ShapeProblem {
    family: ShapeFamily,
    n: usize,
    stancu_a: f64,
    stancu_b: f64,
    bounds: Vec<Interval>,
}

impl ShapeProblem {
    /// `family` at degree `n` with classical cells (a = b = 0) and the full positivity box
    /// (α ∈ [0,1]; λ ∈ [−n,1]; BKS λ_j in the corrected (12) box). Errors: n < 2.
    pub fn new(family: ShapeFamily, n: usize) -> Result<Self, OptimizeError> {
        if n < 2 {
            return Err(crate::Error::OutOfRange {
                name: "n",
                value: n as f64,
                allowed: Interval::at_least(2.0),
            }
            .into());
        }
        let bounds = positivity_bounds(family, n, LambdaRange::Positivity);
        Ok(Self {
            family,
            n,
            stancu_a: 0.0,
            stancu_b: 0.0,
            bounds,
        })
    }

    /// With Kantorovich–Stancu shifts 0 ≤ a ≤ b (SPEC §2.1; validated when the operator is
    /// built).
    pub fn with_stancu(mut self, stancu_a: f64, stancu_b: f64) -> Self {
        self.stancu_a = stancu_a;
        self.stancu_b = stancu_b;
        self
    }

    /// With the λ-BK range of [`LambdaRange`] (no effect on the other families).
    pub fn with_lambda_range(mut self, range: LambdaRange) -> Self {
        self.bounds = positivity_bounds(self.family, self.n, range);
        self
    }

    /// With a user box, one closed interval per parameter, each a finite subset of the
    /// positivity box (an empty interval lo > hi is accepted here and makes the program
    /// infeasible: [`OptimizeError::Infeasible`]).
    pub fn with_bounds(mut self, bounds: Vec<Interval>) -> Result<Self, OptimizeError> {
        let full = positivity_bounds(self.family, self.n, LambdaRange::Positivity);
        if bounds.len() != full.len() {
            return Err(crate::Error::WrongCount {
                name: "bounds",
                expected: full.len(),
                got: bounds.len(),
            }
            .into());
        }
        for (index, (b, f)) in bounds.iter().zip(&full).enumerate() {
            let ok = b.lo.is_finite()
                && b.hi.is_finite()
                && !b.lo_open
                && !b.hi_open
                && b.lo >= f.lo
                && b.hi <= f.hi;
            if !ok {
                return Err(OptimizeError::BoundsOutsideBox {
                    index,
                    lo: b.lo,
                    hi: b.hi,
                    box_lo: f.lo,
                    box_hi: f.hi,
                });
            }
        }
        self.bounds = bounds;
        Ok(self)
    }

    /// The family.
    pub fn family(&self) -> ShapeFamily {
        self.family
    }
    /// The degree n.
    pub fn n(&self) -> usize {
        self.n
    }
    /// Stancu shift a.
    pub fn stancu_a(&self) -> f64 {
        self.stancu_a
    }
    /// Stancu shift b.
    pub fn stancu_b(&self) -> f64 {
        self.stancu_b
    }
    /// Number of shape parameters (1, 1, n−1).
    pub fn dim(&self) -> usize {
        self.bounds.len()
    }
    /// The parameter box, one closed interval per parameter.
    pub fn bounds(&self) -> &[Interval] {
        &self.bounds
    }

    /// The operator specification at shape θ (`theta.len()` = [`Self::dim`]; not validated
    /// here — [`crate::Operator::new`] does).
    pub fn spec(&self, theta: &[f64]) -> OperatorSpec {
        let (n, stancu_a, stancu_b) = (self.n, self.stancu_a, self.stancu_b);
        match self.family {
            ShapeFamily::AlphaBk => OperatorSpec::AlphaBk {
                n,
                shape_alpha: theta.first().copied().unwrap_or(f64::NAN),
                stancu_a,
                stancu_b,
            },
            ShapeFamily::LambdaBk => OperatorSpec::LambdaBk {
                n,
                shape_lambda: theta.first().copied().unwrap_or(f64::NAN),
                stancu_a,
                stancu_b,
            },
            ShapeFamily::Bks => OperatorSpec::Bks {
                n,
                lambdas: theta.to_vec(),
                stancu_a,
                stancu_b,
            },
        }
    }

    /// The paper's parameters (α = 0.5; λ = −0.3; BKS: [`bks_paper_like`]).
    pub fn paper_params(&self, bks: BksPaperLike) -> Vec<f64> {
        match self.family {
            ShapeFamily::AlphaBk => vec![0.5],
            ShapeFamily::LambdaBk => vec![-0.3],
            ShapeFamily::Bks => bks_paper_like(self.n, bks),
        }
    }

    /// Whether θ lies in the problem's box.
    pub fn contains(&self, theta: &[f64]) -> bool {
        theta.len() == self.dim() && theta.iter().zip(&self.bounds).all(|(t, b)| b.contains(*t))
    }
}

/// The positivity box from the operators crate's own ranges ([`alpha::ALPHA_RANGE`],
/// [`lambda::lambda_range`], [`extended::positivity_box`]).
pub fn positivity_bounds(family: ShapeFamily, n: usize, range: LambdaRange) -> Vec<Interval> {
    match family {
        ShapeFamily::AlphaBk => vec![alpha::ALPHA_RANGE],
        ShapeFamily::LambdaBk => vec![match range {
            LambdaRange::Positivity => lambda::lambda_range(n),
            LambdaRange::Literature => Interval::closed(-1.0, 1.0),
        }],
        ShapeFamily::Bks => (0..n.saturating_sub(1))
            .map(|j| extended::positivity_box(n, j))
            .collect(),
    }
}
