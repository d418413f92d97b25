//! Two independent samples: the rank-biserial correlation r = P(A > B) − P(A < B) (Cliff's δ;
//! = 2·U_A/(n_A n_B) − 1), with a stratified percentile bootstrap CI and the Mann–Whitney
//! two-sided p-value (normal approximation with tie and continuity corrections).

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

use crate::stats::association::ranks::rank_average;
use crate::stats::intervals::bootstrap::{percentile_ci, BootstrapCi, BootstrapConfig};
use crate::stats::special::normal_sf;
use crate::stats::validate;
use crate::stats::Result;

/// Mann–Whitney U of sample `a` (pairs a > b plus half the ties) from the joint ranks.
fn u_statistic(a: &[f64], b: &[f64]) -> Result<(f64, Vec<f64>)> {
    let joint: Vec<f64> = a.iter().chain(b).copied().collect();
    let ranks = rank_average(&joint)?;
    let na = a.len() as f64;
    let ra: f64 = ranks[..a.len()].iter().sum();
    Ok((ra - na * (na + 1.0) / 2.0, ranks))
}

/// Rank-biserial correlation of `a` versus `b`: +1 when every a exceeds every b.
pub fn rank_biserial(a: &[f64], b: &[f64]) -> Result<f64> {
    validate::finite_nonempty(a)?;
    validate::finite_nonempty(b)?;
    let (u, _) = u_statistic(a, b)?;
    Ok(2.0 * u / (a.len() * b.len()) as f64 - 1.0)
}

/// Two-sided Mann–Whitney p-value, normal approximation with the tie-corrected variance and a
/// continuity correction (scipy `mannwhitneyu(method="asymptotic")`). All values tied: p = 1.
pub fn mann_whitney_p(a: &[f64], b: &[f64]) -> Result<f64> {
    validate::finite_nonempty(a)?;
    validate::finite_nonempty(b)?;
    let (u, ranks) = u_statistic(a, b)?;
    let (na, nb) = (a.len() as f64, b.len() as f64);
    let n = na + nb;
    let mut sorted = ranks;
    sorted.sort_by(f64::total_cmp);
    let mut tie_term = 0.0;
    let mut i = 0;
    while i < sorted.len() {
        let j = sorted[i..].iter().take_while(|r| **r == sorted[i]).count();
        let t = j as f64;
        tie_term += t * t * t - t;
        i += j;
    }
    let var = na * nb / 12.0 * ((n + 1.0) - tie_term / (n * (n - 1.0)).max(1.0));
    if var <= 0.0 {
        return Ok(1.0);
    }
    let z = ((u - na * nb / 2.0).abs() - 0.5).max(0.0) / var.sqrt();
    Ok((2.0 * normal_sf(z)).min(1.0))
}

/// Rank-biserial effect with its CI (each sample resampled with replacement on its own, one
/// `ChaCha8Rng` seeded with `cfg.seed`) and the Mann–Whitney p-value.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TwoSampleEffect {
    pub rank_biserial: BootstrapCi,
    pub p_value: f64,
}

pub fn rank_biserial_test(a: &[f64], b: &[f64], cfg: &BootstrapConfig) -> Result<TwoSampleEffect> {
    let estimate = rank_biserial(a, b)?;
    let p_value = mann_whitney_p(a, b)?;
    let mut rng = ChaCha8Rng::seed_from_u64(cfg.seed);
    let (mut ba, mut bb) = (vec![0.0; a.len()], vec![0.0; b.len()]);
    let reps = (0..cfg.n_resamples)
        .map(|_| {
            ba.iter_mut()
                .for_each(|v| *v = a[rng.random_range(0..a.len())]);
            bb.iter_mut()
                .for_each(|v| *v = b[rng.random_range(0..b.len())]);
            rank_biserial(&ba, &bb).unwrap_or(f64::NAN)
        })
        .collect();
    Ok(TwoSampleEffect {
        rank_biserial: percentile_ci(estimate, reps, cfg)?,
        p_value,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::stats::tests::normals;

    /// Brute force over all pairs: P(a > b) − P(a < b).
    #[test]
    fn rank_biserial_counts_pairs() {
        let a = [3.0, 1.0, 4.0, 1.5, 9.0];
        let b = [2.0, 6.0, 1.0, 4.0];
        let mut s = 0.0;
        for x in a {
            for y in b {
                s += (x > y) as u8 as f64 - (x < y) as u8 as f64;
            }
        }
        let r = rank_biserial(&a, &b).unwrap();
        assert!((r - s / 20.0).abs() < 1e-12, "{r}");
        assert_eq!(rank_biserial(&[5.0, 6.0], &[1.0, 2.0]).unwrap(), 1.0);
    }

    /// By hand: a = 1..5, b = 6..10: U = 0, mean 12.5, σ = √(25·11/12) = 4.7871,
    /// z = (12.5 − 0.5)/σ = 2.50672, p = 2·(1 − Φ(z)) = 0.012186.
    #[test]
    fn mann_whitney_matches_the_normal_approximation_by_hand() {
        let a = [1.0, 2.0, 3.0, 4.0, 5.0];
        let b = [6.0, 7.0, 8.0, 9.0, 10.0];
        let p = mann_whitney_p(&a, &b).unwrap();
        assert!((p - 0.012186).abs() < 2e-5, "{p}");
        assert_eq!(mann_whitney_p(&[1.0, 1.0], &[1.0]).unwrap(), 1.0);
        assert!(mann_whitney_p(&[], &b).is_err());
    }

    #[test]
    fn a_planted_shift_is_detected_and_no_shift_is_not() {
        let cfg = BootstrapConfig {
            n_resamples: 500,
            level: 0.95,
            seed: 4,
        };
        let a = normals(150, 1);
        let shifted: Vec<f64> = normals(100, 2).iter().map(|v| v + 0.8).collect();
        let hit = rank_biserial_test(&shifted, &a, &cfg).unwrap();
        assert!(
            hit.rank_biserial.lower > 0.2 && hit.p_value < 1e-4,
            "{hit:?}"
        );
        let same = rank_biserial_test(&normals(100, 3), &a, &cfg).unwrap();
        assert!(
            same.rank_biserial.lower < 0.0 && same.rank_biserial.upper > 0.0,
            "{same:?}"
        );
    }
}
