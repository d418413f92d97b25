//! Point-biserial correlation between a binary outcome and a continuous variable.

use crate::stats::association::correlation::pearson;
use crate::stats::validate::err;
use crate::stats::{Result, StatsError};

/// Point-biserial correlation r_pb: the Pearson correlation between the 0/1
/// coding of `outcome` and `x`; equivalently
/// (M₁ - M₀)/s_n · sqrt(p₁p₀) with s_n the population std of x.
/// Positive when `true` goes with larger x. Errors if lengths differ, x has
/// non-finite values, n < 2, or either the outcome or x is constant.
pub fn point_biserial(outcome: &[bool], x: &[f64]) -> Result<f64> {
    if outcome.iter().all(|&b| b) || outcome.iter().all(|&b| !b) {
        if outcome.is_empty() {
            return err(StatsError::Empty);
        }
        return err(StatsError::Undefined(
            "point-biserial correlation with an all-true or all-false outcome".into(),
        ));
    }
    let coded: Vec<f64> = outcome.iter().map(|&b| if b { 1.0 } else { 0.0 }).collect();
    pearson(&coded, x)
}
