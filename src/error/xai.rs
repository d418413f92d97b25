//! Input-validation errors of the attribution methods (`crate::xai`).

/// Input-validation errors of the attribution methods; callers receive them as
/// [`crate::Error::Xai`] and can match on the precise case.
#[derive(Debug, thiserror::Error, Clone, PartialEq)]
pub enum XaiError {
    #[error("{what}: expected {expected} values, got {got}")]
    Length {
        what: &'static str,
        expected: usize,
        got: usize,
    },
    #[error("{what}: length {len} is not a multiple of the row width {width}")]
    Ragged {
        what: &'static str,
        len: usize,
        width: usize,
    },
    #[error("{0} is empty")]
    Empty(&'static str),
    #[error("{what} contains a non-finite value at index {index}")]
    NonFinite { what: &'static str, index: usize },
    #[error("model output is not finite at row {row}, output {output}")]
    NonFiniteOutput { row: usize, output: usize },
    /// A count parameter (grid size, repeats, steps, …) is zero.
    #[error("invalid argument: {0} must be >= 1")]
    AtLeastOne(&'static str),
    /// The method's cost grows as 2^d; d is above its limit.
    #[error("invalid argument: {method} supports at most {max} features, got {got}")]
    TooManyFeatures {
        method: &'static str,
        max: usize,
        got: usize,
    },
    /// Inputs whose shapes (dimensions, matrix sizes, array lengths) do not fit together.
    #[error("invalid argument: {0}")]
    Shape(String),
    /// Magnitudes that are all zero cannot be normalised into shares.
    #[error("invalid argument: {0}")]
    AllZero(String),
    #[error("invalid argument: {0}")]
    Invalid(String),
}
