//! Descriptive statistics: mean, sample standard deviation and quantiles.

use crate::stats::validate;
use crate::stats::validate::err;
use crate::stats::{Result, StatsError};

/// Arithmetic mean Σx / n. Errors on empty or non-finite input.
pub fn mean(x: &[f64]) -> Result<f64> {
    validate::finite_nonempty(x)?;
    Ok(x.iter().sum::<f64>() / x.len() as f64)
}

/// Sample standard deviation with Bessel's correction,
/// sqrt(Σ(x - x̄)² / (n - 1)) (numpy `ddof=1`, R `sd`). Needs n >= 2.
/// Two-pass to avoid the cancellation of the Σx² formula.
pub fn sample_std(x: &[f64]) -> Result<f64> {
    validate::finite_nonempty(x)?;
    validate::at_least(x.len(), 2)?;
    let m = mean(x)?;
    let ss: f64 = x.iter().map(|v| (v - m) * (v - m)).sum();
    Ok((ss / (x.len() - 1) as f64).sqrt())
}

/// Quantile by linear interpolation between order statistics — Hyndman &
/// Fan type 7, the default of numpy (`method="linear"`) and R: with the
/// sorted sample x₍₀₎..x₍ₙ₋₁₎ and h = (n-1)q, returns
/// x₍⌊h⌋₎ + (h - ⌊h⌋)(x₍⌊h⌋+1₎ - x₍⌊h⌋₎). `q` must lie in [0, 1].
pub fn quantile(x: &[f64], q: f64) -> Result<f64> {
    validate::finite_nonempty(x)?;
    check_q(q)?;
    let mut sorted = x.to_vec();
    sorted.sort_by(f64::total_cmp);
    Ok(quantile_sorted(&sorted, q))
}

/// Median (type-7 quantile at 0.5, i.e. the usual middle / mean of the two middles).
pub fn median(x: &[f64]) -> Result<f64> {
    quantile(x, 0.5)
}

/// 5th percentile (type 7).
pub fn p5(x: &[f64]) -> Result<f64> {
    quantile(x, 0.05)
}

/// 95th percentile (type 7).
pub fn p95(x: &[f64]) -> Result<f64> {
    quantile(x, 0.95)
}

fn check_q(q: f64) -> Result<()> {
    if (0.0..=1.0).contains(&q) {
        Ok(())
    } else {
        err(StatsError::InvalidArgument(format!(
            "quantile level must be in [0, 1], got {q}"
        )))
    }
}

/// Type-7 quantile of an already sorted, non-empty, finite slice.
pub(crate) fn quantile_sorted(sorted: &[f64], q: f64) -> f64 {
    let n = sorted.len();
    let h = (n - 1) as f64 * q;
    let lo = h.floor() as usize;
    if lo + 1 >= n {
        return sorted[n - 1];
    }
    let frac = h - lo as f64;
    sorted[lo] + frac * (sorted[lo + 1] - sorted[lo])
}
