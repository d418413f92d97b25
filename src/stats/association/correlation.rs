//! Pearson and Spearman correlation coefficients.

use serde::Serialize;

use crate::stats::association::ranks::rank_average;
use crate::stats::validate;
use crate::stats::{Result, StatsError};

/// Which correlation coefficient to compute.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub enum CorrelationMethod {
    /// Pearson product-moment correlation.
    Pearson,
    /// Spearman rank correlation (Pearson on average-tie ranks).
    Spearman,
}

impl CorrelationMethod {
    /// Compute this coefficient for paired samples.
    pub fn compute(self, x: &[f64], y: &[f64]) -> Result<f64> {
        match self {
            CorrelationMethod::Pearson => pearson(x, y),
            CorrelationMethod::Spearman => spearman(x, y),
        }
    }
}

/// Pearson correlation r = Σ(x-x̄)(y-ȳ) / sqrt(Σ(x-x̄)² Σ(y-ȳ)²), clamped to
/// [-1, 1] against rounding. Needs n >= 2; errors with
/// [`StatsError::Undefined`] if either vector is constant.
pub fn pearson(x: &[f64], y: &[f64]) -> Result<f64> {
    validate::paired(x, y)?;
    validate::at_least(x.len(), 2)?;
    pearson_unchecked(x, y)
        .ok_or_else(|| StatsError::Undefined("Pearson r of a constant vector".into()).into())
}

/// Spearman's rho: Pearson r of the average-tie ranks (scipy `spearmanr`).
/// Needs n >= 2 and neither vector constant.
pub fn spearman(x: &[f64], y: &[f64]) -> Result<f64> {
    validate::paired(x, y)?;
    validate::at_least(x.len(), 2)?;
    let rx = rank_average(x)?;
    let ry = rank_average(y)?;
    pearson_unchecked(&rx, &ry)
        .ok_or_else(|| StatsError::Undefined("Spearman rho of a constant vector".into()).into())
}

/// Pearson r on validated input; `None` when a vector has zero variance.
/// Used directly by the resampling code, where a resample can be constant.
pub(crate) fn pearson_unchecked(x: &[f64], y: &[f64]) -> Option<f64> {
    // Exact constancy test first: for e.g. [0.1, 0.1, 0.1] the computed mean
    // is not exactly 0.1, so Σ(x-x̄)² would be a tiny positive number and r
    // rounding noise instead of undefined.
    if is_constant(x) || is_constant(y) {
        return None;
    }
    let n = x.len() as f64;
    let mx = x.iter().sum::<f64>() / n;
    let my = y.iter().sum::<f64>() / n;
    let (mut sxy, mut sxx, mut syy) = (0.0, 0.0, 0.0);
    for (a, b) in x.iter().zip(y) {
        let dx = a - mx;
        let dy = b - my;
        sxy += dx * dy;
        sxx += dx * dx;
        syy += dy * dy;
    }
    if sxx <= 0.0 || syy <= 0.0 {
        return None;
    }
    Some((sxy / (sxx * syy).sqrt()).clamp(-1.0, 1.0))
}

/// Spearman on validated input; `None` when undefined.
pub(crate) fn spearman_unchecked(x: &[f64], y: &[f64]) -> Option<f64> {
    let rx = rank_average(x).ok()?;
    let ry = rank_average(y).ok()?;
    pearson_unchecked(&rx, &ry)
}

fn is_constant(x: &[f64]) -> bool {
    x.iter().all(|v| *v == x[0])
}
