//! Wilson score interval for a binomial proportion.

use serde::Serialize;

use crate::stats::special::normal_quantile;
use crate::stats::validate::err;
use crate::stats::{Result, StatsError};

/// A proportion with its Wilson score interval.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct WilsonCi {
    pub successes: u64,
    pub trials: u64,
    /// k / n.
    pub proportion: f64,
    pub lower: f64,
    pub upper: f64,
    /// Normal critical value used.
    pub z: f64,
}

/// 95 % Wilson score interval (z = Φ⁻¹(0.975) ≈ 1.959964).
pub fn wilson_ci(successes: u64, trials: u64) -> Result<WilsonCi> {
    wilson_ci_z(successes, trials, normal_quantile(0.975)?)
}

/// Wilson score interval with critical value `z` (> 0):
/// centre = (p̂ + z²/2n) / (1 + z²/n),
/// half-width = z/(1 + z²/n) · sqrt(p̂(1-p̂)/n + z²/4n²).
/// Unlike the Wald interval it stays inside [0, 1] and is sensible at k = 0 or n.
pub fn wilson_ci_z(successes: u64, trials: u64, z: f64) -> Result<WilsonCi> {
    if trials == 0 {
        return err(StatsError::Empty);
    }
    if successes > trials {
        return err(StatsError::InvalidArgument(format!(
            "successes ({successes}) exceed trials ({trials})"
        )));
    }
    if !(z.is_finite() && z > 0.0) {
        return err(StatsError::InvalidArgument(format!(
            "z must be finite and > 0, got {z}"
        )));
    }
    let n = trials as f64;
    let p = successes as f64 / n;
    let z2 = z * z;
    let denom = 1.0 + z2 / n;
    let centre = (p + z2 / (2.0 * n)) / denom;
    let half = z / denom * (p * (1.0 - p) / n + z2 / (4.0 * n * n)).sqrt();
    Ok(WilsonCi {
        successes,
        trials,
        proportion: p,
        // Clamp only against rounding: mathematically the bounds are in [0, 1].
        lower: (centre - half).max(0.0),
        upper: (centre + half).min(1.0),
        z,
    })
}
