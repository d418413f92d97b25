//! Mean with a Student-t confidence interval.

use serde::Serialize;

use crate::stats::descriptive::{mean, sample_std};
use crate::stats::special::t_quantile;
use crate::stats::validate;
use crate::stats::Result;

/// A mean and its t interval.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct MeanCi {
    pub n: usize,
    pub mean: f64,
    /// Sample standard deviation (n - 1 denominator).
    pub std: f64,
    /// t_{n-1, (1+level)/2} · s / √n.
    pub half_width: f64,
    pub lower: f64,
    pub upper: f64,
    pub level: f64,
}

/// x̄ ± t_{n-1,(1+level)/2} · s/√n. Needs n >= 2; a constant sample gives a
/// zero-width interval (not an error).
pub fn mean_ci_t(x: &[f64], level: f64) -> Result<MeanCi> {
    validate::level(level)?;
    let m = mean(x)?;
    let s = sample_std(x)?;
    let n = x.len();
    let t = t_quantile(0.5 + level / 2.0, (n - 1) as f64)?;
    let half = t * s / (n as f64).sqrt();
    Ok(MeanCi {
        n,
        mean: m,
        std: s,
        half_width: half,
        lower: m - half,
        upper: m + half,
        level,
    })
}
