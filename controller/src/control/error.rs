//! [`ControlError`]: construction errors of the observers, estimators and controllers of this
//! crate's `observer`, `estimator` and `control` modules (a local enum that wraps the crate's
//! [`crate::Error`] and the operators crate's error, so that neither needs a new variant).

/// Why a controller, estimator or observer could not be built. Runtime steps never fail except
/// through the dynamics kernels ([`crate::Error`]).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum ControlError {
    /// A parameter error of the crate (gains, lengths, DOF, dt).
    #[error(transparent)]
    Model(#[from] crate::Error),
    /// The operator (basis, functional, window weights) was rejected by `bks-operators`.
    #[error("operator: {0}")]
    Operator(#[from] bks_operators::Error),
    /// A scalar parameter of an estimator or controller is outside its range.
    #[error("{name} = {value}; allowed: {allowed}")]
    Parameter {
        /// Parameter name (CLI/scenario spelling).
        name: &'static str,
        /// The rejected value.
        value: f64,
        /// The allowed range, in words.
        allowed: &'static str,
    },
    /// `--controller NAME` is not one of [`crate::control::CONTROLLER_NAMES`].
    #[error("unknown controller `{name}`; allowed: pd, raw, bks-smooth, bks-adaptive, tdo-smc, ndob, oracle, bks-predict, bks-composite, boxcar, lsq-predict")]
    UnknownController {
        /// The name given.
        name: String,
    },
    /// `--loop NAME` is not `paper` or `direct`.
    #[error("unknown loop `{name}`; allowed: paper, direct")]
    UnknownLoop {
        /// The name given.
        name: String,
    },
    /// The linear analysis has no model for this controller.
    #[error("controller `{name}` has no linear model; allowed: pd, raw, bks-smooth, bks-adaptive, oracle, bks-predict, bks-composite, boxcar, lsq-predict")]
    NoLinearModel {
        /// The name given.
        name: String,
    },
}

/// Checks a finite scalar in [lo, hi] (closed) and returns it.
pub(crate) fn check_range(
    name: &'static str,
    value: f64,
    lo: f64,
    hi: f64,
    allowed: &'static str,
) -> Result<f64, ControlError> {
    if value.is_finite() && value >= lo && value <= hi {
        Ok(value)
    } else {
        Err(ControlError::Parameter {
            name,
            value,
            allowed,
        })
    }
}

/// Checks a finite scalar > 0.
pub(crate) fn check_positive(
    name: &'static str,
    value: f64,
    allowed: &'static str,
) -> Result<f64, ControlError> {
    if value.is_finite() && value > 0.0 {
        Ok(value)
    } else {
        Err(ControlError::Parameter {
            name,
            value,
            allowed,
        })
    }
}
