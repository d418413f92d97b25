//! Shared input checks, so every public function rejects bad data the same way.

use crate::stats::{Result, StatsError};
use crate::util::finite::first_non_finite;

/// `Err` of a statistics error as the crate's error.
pub(crate) fn err<T>(e: StatsError) -> crate::Result<T> {
    Err(e.into())
}

/// Non-empty and all finite.
pub(crate) fn finite_nonempty(x: &[f64]) -> Result<()> {
    if x.is_empty() {
        return err(StatsError::Empty);
    }
    finite(x)
}

/// All finite (empty allowed).
pub(crate) fn finite(x: &[f64]) -> Result<()> {
    match first_non_finite(x) {
        Some(index) => err(StatsError::NonFinite { index }),
        None => Ok(()),
    }
}

/// Same length, non-empty, all finite.
pub(crate) fn paired(x: &[f64], y: &[f64]) -> Result<()> {
    if x.len() != y.len() {
        return err(StatsError::LengthMismatch {
            left: x.len(),
            right: y.len(),
        });
    }
    finite_nonempty(x)?;
    finite(y)
}

/// At least `need` observations.
pub(crate) fn at_least(n: usize, need: usize) -> Result<()> {
    if n < need {
        err(StatsError::TooFew { need, got: n })
    } else {
        Ok(())
    }
}

/// Confidence level strictly inside (0, 1).
pub(crate) fn level(level: f64) -> Result<()> {
    if level.is_finite() && level > 0.0 && level < 1.0 {
        Ok(())
    } else {
        err(StatsError::InvalidArgument(format!(
            "confidence level must be in (0, 1), got {level}"
        )))
    }
}
