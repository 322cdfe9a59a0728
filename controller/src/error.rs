//! The crate's single error type (DESIGN §4: one typed error enum per library crate).

/// Every failure of `bks-controller`: bad parameters found at construction, bad inputs to the
/// dynamics kernels, and simulation failures. Numeric payloads name the offending item.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// A slice or list has the wrong number of entries.
    #[error("{what}: expected {expected} entries, got {got}")]
    WrongLength {
        /// Which argument or field.
        what: &'static str,
        /// The required length.
        expected: usize,
        /// The length supplied.
        got: usize,
    },
    /// An input entry is NaN or infinite.
    #[error("{what}: entry {index} is not finite")]
    NonFinite {
        /// Which argument or field.
        what: &'static str,
        /// Index of the first non-finite entry.
        index: usize,
    },
    /// A parameter is outside its allowed range (validated at construction, never clamped).
    #[error("{what}[{index}] = {value}; allowed: {allowed}")]
    InvalidParameter {
        /// Which parameter.
        what: &'static str,
        /// Index (link, joint or list position; 0 for scalars).
        index: usize,
        /// The rejected value.
        value: f64,
        /// The allowed range, in words.
        allowed: &'static str,
    },
    /// A matrix that must be symmetric positive definite has a non-positive Cholesky pivot.
    #[error("{what} is not positive definite (pivot {index} = {pivot})")]
    NotPositiveDefinite {
        /// Which matrix.
        what: &'static str,
        /// Index of the failing pivot.
        index: usize,
        /// The pivot value.
        pivot: f64,
    },
    /// The simulated state became non-finite or ran away (|q| or |q̇| above the scenario's limit).
    #[error("simulation diverged at t = {t} s on joint {joint}")]
    Diverged {
        /// Simulation time of the failed check, in s.
        t: f64,
        /// Joint index (0-based) of the first offending coordinate.
        joint: usize,
    },
    /// The adaptive integrator's step size fell below its minimum.
    #[error("adaptive integrator step {step} s below the minimum {min_step} s at t = {t} s")]
    StepTooSmall {
        /// Simulation time, in s.
        t: f64,
        /// The rejected step, in s.
        step: f64,
        /// The minimum allowed step, in s.
        min_step: f64,
    },
    /// A robot preset name that does not exist.
    #[error("unknown robot `{name}`; allowed: puma560, planar2")]
    UnknownRobot {
        /// The name given.
        name: String,
    },
    /// A model or scenario file could not be parsed.
    #[error("parsing {what}: {message}")]
    Parse {
        /// What was being parsed.
        what: &'static str,
        /// The parser's message.
        message: String,
    },
    /// A controller reported a failure.
    #[error("controller `{name}`: {message}")]
    Controller {
        /// The controller's name.
        name: &'static str,
        /// Its message.
        message: &'static str,
    },
}

/// Checks that `x` has `expected` entries, all finite.
///
/// # Errors
/// [`Error::WrongLength`] or [`Error::NonFinite`] naming `what`.
#[inline]
pub(crate) fn check_vec(what: &'static str, x: &[f64], expected: usize) -> Result<(), Error> {
    if x.len() != expected {
        return Err(Error::WrongLength {
            what,
            expected,
            got: x.len(),
        });
    }
    for (index, v) in x.iter().enumerate() {
        if !v.is_finite() {
            return Err(Error::NonFinite { what, index });
        }
    }
    Ok(())
}

/// Checks only the length of an output slice.
#[inline]
pub(crate) fn check_len(what: &'static str, x: &[f64], expected: usize) -> Result<(), Error> {
    if x.len() != expected {
        return Err(Error::WrongLength {
            what,
            expected,
            got: x.len(),
        });
    }
    Ok(())
}
