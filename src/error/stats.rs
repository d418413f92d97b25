//! Why a statistic (`crate::stats`) could not be computed.

use thiserror::Error;

/// Why a statistic could not be computed.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum StatsError {
    /// The input slice was empty.
    #[error("empty input")]
    Empty,
    /// Two inputs that must be paired have different lengths.
    #[error("length mismatch: {left} vs {right}")]
    LengthMismatch { left: usize, right: usize },
    /// A value was NaN or infinite.
    #[error("non-finite value (NaN or infinity) at index {index}")]
    NonFinite { index: usize },
    /// Fewer observations than the statistic needs.
    #[error("too few observations: need at least {need}, got {got}")]
    TooFew { need: usize, got: usize },
    /// The statistic is mathematically undefined for this input
    /// (constant vector for a correlation, all-zero outcome for a logistic fit, ...).
    #[error("undefined: {0}")]
    Undefined(String),
    /// The logistic-regression MLE does not exist because the outcome is
    /// (quasi-)perfectly separated by the predictors.
    #[error("perfect separation detected after {iterations} iterations: {detail}")]
    PerfectSeparation { iterations: usize, detail: String },
    /// An iterative fit did not converge.
    #[error("did not converge within {iterations} iterations")]
    NotConverged { iterations: usize },
    /// A parameter (level, df, z, probability, ...) is outside its domain.
    #[error("invalid argument: {0}")]
    InvalidArgument(String),
}
