//! Power of a correlation test: the smallest |ρ| a two-sided test at level α detects with the
//! given power for n pairs, by Fisher's z (atanh ρ ≈ Normal(atanh ρ, 1/(n − 3))):
//! ρ_min = tanh((z_{1−α/2} + z_power) / √(n − 3)). It tells "no evidence" from "no power".

use crate::stats::special::normal_quantile;
use crate::stats::validate::err;
use crate::stats::{Result, StatsError};

pub fn min_detectable_rho(n: usize, alpha: f64, power: f64) -> Result<f64> {
    if n < 4 {
        return err(StatsError::TooFew { need: 4, got: n });
    }
    if !(alpha > 0.0 && alpha < 1.0 && power > 0.0 && power < 1.0) {
        return err(StatsError::InvalidArgument(format!(
            "alpha {alpha} and power {power} must lie in (0, 1)"
        )));
    }
    let z = normal_quantile(1.0 - alpha / 2.0)? + normal_quantile(power)?;
    Ok((z / ((n - 3) as f64).sqrt()).tanh())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Cohen (1988), Table 3.4.1: ρ = 0.3 needs n = 85 and ρ = 0.1 needs n = 783 at α = 0.05
    /// two-sided, 80% power; ρ = 0.5 needs 29 by Fisher z (Cohen's own approximation lists 28).
    #[test]
    fn matches_cohens_sample_size_table() {
        for (n, rho) in [(85, 0.3), (29, 0.5), (783, 0.1)] {
            let r = min_detectable_rho(n, 0.05, 0.8).unwrap();
            assert!((r - rho).abs() < 0.006, "n {n}: {r} vs {rho}");
        }
        // Fewer points detect only larger effects.
        assert!(min_detectable_rho(12, 0.05, 0.8).unwrap() > 0.7);
    }

    #[test]
    fn bad_arguments_are_errors() {
        assert!(min_detectable_rho(3, 0.05, 0.8).is_err());
        assert!(min_detectable_rho(30, 0.0, 0.8).is_err());
        assert!(min_detectable_rho(30, 0.05, 1.0).is_err());
    }
}
