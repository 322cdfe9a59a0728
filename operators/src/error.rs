//! The one error type of the crate (DESIGN §4: one `#[non_exhaustive]` thiserror enum with
//! numeric payloads). Every constructor validates its parameters and returns one of these
//! instead of panicking or clamping.

use std::fmt;

/// An interval of allowed values, used in error messages ("allowed range").
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Interval {
    /// Lower end (may be `-inf`).
    pub lo: f64,
    /// Upper end (may be `+inf`).
    pub hi: f64,
    /// `true` when `lo` itself is excluded.
    pub lo_open: bool,
    /// `true` when `hi` itself is excluded.
    pub hi_open: bool,
}

impl Interval {
    /// The closed interval `[lo, hi]`.
    pub const fn closed(lo: f64, hi: f64) -> Self {
        Self {
            lo,
            hi,
            lo_open: false,
            hi_open: false,
        }
    }
    /// The half-open interval `(lo, hi]`.
    pub const fn left_open(lo: f64, hi: f64) -> Self {
        Self {
            lo,
            hi,
            lo_open: true,
            hi_open: false,
        }
    }
    /// `[lo, +inf)`.
    pub const fn at_least(lo: f64) -> Self {
        Self {
            lo,
            hi: f64::INFINITY,
            lo_open: false,
            hi_open: true,
        }
    }
    /// `(lo, +inf)`.
    pub const fn greater_than(lo: f64) -> Self {
        Self {
            lo,
            hi: f64::INFINITY,
            lo_open: true,
            hi_open: true,
        }
    }
    /// Whether `v` lies in the interval (NaN never does).
    pub fn contains(&self, v: f64) -> bool {
        let lo_ok = if self.lo_open {
            v > self.lo
        } else {
            v >= self.lo
        };
        let hi_ok = if self.hi_open {
            v < self.hi
        } else {
            v <= self.hi
        };
        lo_ok && hi_ok
    }
    /// Returns `Err(Error::OutOfRange{..})` unless `value` is inside.
    pub(crate) fn check(&self, name: &'static str, value: f64) -> std::result::Result<f64, Error> {
        if self.contains(value) {
            Ok(value)
        } else {
            Err(Error::OutOfRange {
                name,
                value,
                allowed: *self,
            })
        }
    }
}

impl fmt::Display for Interval {
    /// `[lo, hi]` with readable ends ([`Num`]): ±f64::MAX, the bound of "any finite value",
    /// prints as `±max finite (1.797...e308)` instead of a 309-digit integer (issue 16 item 7).
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let l = if self.lo_open { '(' } else { '[' };
        let r = if self.hi_open { ')' } else { ']' };
        write!(f, "{l}{}, {}{r}", Num(self.lo), Num(self.hi))
    }
}

/// A number as printed in error messages: Rust's shortest round-trip form, in scientific
/// notation when it would otherwise be long (|v| ≥ 1e16 or 0 < |v| < 1e-5), so that huge
/// binomial box ends and f64::MAX stay readable; ±f64::MAX is named as the largest finite
/// value. Exact (round-trip) in every case.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Num(pub f64);

impl fmt::Display for Num {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let v = self.0;
        if v == f64::MAX {
            write!(f, "max finite ({v:e})")
        } else if v == f64::MIN {
            write!(f, "-max finite ({v:e})")
        } else if v.is_finite() && v != 0.0 && !(1e-5..1e16).contains(&v.abs()) {
            write!(f, "{v:e}")
        } else {
            write!(f, "{v}")
        }
    }
}

/// Errors of `bks-operators`.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// A scalar parameter (or an evaluation point `x`) is outside its allowed range.
    #[error("{name} = {} is outside its allowed range {allowed}", Num(*.value))]
    OutOfRange {
        /// Parameter name as in SPEC §1 (`n`, `q`, `shape_alpha`, `x`, ...).
        name: &'static str,
        /// The rejected value.
        value: f64,
        /// The allowed range.
        allowed: Interval,
    },
    /// A list parameter has the wrong number of entries.
    #[error("{name}: expected {expected} values, got {got}")]
    WrongCount {
        /// Parameter name (e.g. `lambdas`).
        name: &'static str,
        /// Required length.
        expected: usize,
        /// Supplied length.
        got: usize,
    },
    /// The Stancu shifts violate `0 <= stancu_a <= stancu_b` (SPEC §2.1).
    #[error("stancu_a = {a} must not exceed stancu_b = {b} (allowed: 0 <= stancu_a <= stancu_b)")]
    StancuOrder {
        /// `stancu_a`.
        a: f64,
        /// `stancu_b`.
        b: f64,
    },
    /// One BKS shape parameter is outside the positivity box of SPEC §2.2 item 6.
    #[error(
        "{name}[{index}] = {} is outside its positivity box {allowed} \
         (nonpositive shapes need the explicit opt-in: ShapePolicy::AllowNonpositive, CLI --allow-nonpositive)",
        Num(*.value)
    )]
    ShapeOutsideBox {
        /// Parameter name (`lambdas`).
        name: &'static str,
        /// Index j of λ_j.
        index: usize,
        /// The rejected value.
        value: f64,
        /// The box for this index.
        allowed: Interval,
    },
    /// The user function returned a non-finite value.
    #[error("f({t}) = {value} is not finite")]
    NonFiniteFunction {
        /// Argument.
        t: f64,
        /// Returned value.
        value: f64,
    },
    /// A functional needs f outside the range covered by the samples.
    #[error("t = {t} is outside the sampled range [{lo}, {hi}]")]
    OutsideSamples {
        /// Requested argument.
        t: f64,
        /// First sample abscissa.
        lo: f64,
        /// Last sample abscissa.
        hi: f64,
    },
    /// Malformed samples (CSV line number is 1-based; 0 means "the data as a whole").
    #[error("samples line {line}: {message}")]
    Samples {
        /// 1-based line number.
        line: usize,
        /// What is wrong.
        message: String,
    },
    /// Adaptive quadrature did not reach its tolerance within its subdivision budget.
    #[error("quadrature on [{lo}, {hi}] did not converge (error estimate {estimate})")]
    Quadrature {
        /// Cell start.
        lo: f64,
        /// Cell end.
        hi: f64,
        /// Remaining error estimate.
        estimate: f64,
    },
    /// A result that holds only for positive operators was asked of a non-positive one
    /// (shapes outside their positivity ranges, [`crate::ShapePolicy::AllowNonpositive`]).
    #[error("{what} needs a positive operator (shape parameters inside their positivity ranges)")]
    NotPositive {
        /// What was asked.
        what: &'static str,
    },
    /// A functional reads the target outside the interval it is defined on (issue 18): F_k
    /// needs f on [lo, hi], f is defined on [domain_lo, domain_hi] (k = usize::MAX: a direct
    /// evaluation at t = lo = hi).
    #[error(
        "functional F_{k} needs f on [{}, {}], outside the target's domain [{}, {}]",
        Num(*.lo), Num(*.hi), Num(*.domain_lo), Num(*.domain_hi)
    )]
    OutsideDomain {
        /// Index k of the functional.
        k: usize,
        /// Support start.
        lo: f64,
        /// Support end.
        hi: f64,
        /// Domain start.
        domain_lo: f64,
        /// Domain end.
        domain_hi: f64,
    },
    /// An operation that this operator or part does not provide.
    #[error("{what} is not available")]
    Unsupported {
        /// What was asked.
        what: &'static str,
    },
    /// Basis and functional of a user operator do not have the same length.
    #[error("basis has {basis} functions but the functional has {functional} values")]
    PartsMismatch {
        /// Basis length.
        basis: usize,
        /// Functional length.
        functional: usize,
    },
    /// The least-squares projection of a basis onto Bernstein polynomials is not exact to
    /// the stated tolerance (issue 18 item 4).
    #[error(
        "projection onto degree-{degree} Bernstein polynomials is not exact: max residual {} > tolerance {} (condition number {})",
        Num(*.residual), Num(*.tolerance), Num(*.condition)
    )]
    ProjectionNotExact {
        /// Bernstein degree tried.
        degree: usize,
        /// Largest |φ_k(x) − projected φ_k(x)| on the check grid.
        residual: f64,
        /// The tolerance.
        tolerance: f64,
        /// 2-norm condition number of the collocation matrix.
        condition: f64,
    },
    /// A caller-supplied buffer has the wrong length.
    #[error("{name}: buffer length {got}, expected {expected}")]
    BufferLength {
        /// Buffer name.
        name: &'static str,
        /// Required length.
        expected: usize,
        /// Supplied length.
        got: usize,
    },
}

/// Result alias of the crate.
pub type Result<T> = std::result::Result<T, Error>;

/// Checks that `x` is a finite point of [0, 1] (the domain of every operator, SPEC §2).
pub(crate) fn check_x(x: f64) -> Result<f64> {
    Interval::closed(0.0, 1.0).check("x", x)
}
