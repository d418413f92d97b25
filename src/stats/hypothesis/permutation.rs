//! Permutation test for a correlation.

use rand::seq::SliceRandom;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use serde::Serialize;

use crate::stats::association::correlation::CorrelationMethod;
use crate::stats::association::ranks::rank_average;
use crate::stats::validate;
use crate::stats::validate::err;
use crate::stats::{Result, StatsError};

/// Result of a permutation test.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct PermutationTest {
    /// Correlation on the unpermuted data.
    pub observed: f64,
    /// Two-sided p-value (count + 1) / (n_perm + 1).
    pub p_value: f64,
    /// Permutations with |r_perm| >= |r_observed| (up to rounding).
    pub n_extreme: usize,
    pub n_perm: usize,
}

/// Two-sided permutation p-value for H0: x and y are independent.
///
/// `y` is shuffled `n_perm` times (Fisher–Yates via `SliceRandom::shuffle`
/// on a `ChaCha8Rng` seeded with `seed`), and the p-value is
/// (#{|r_perm| >= |r_obs|} + 1) / (n_perm + 1) — the +1 counts the observed
/// arrangement itself, so the p-value is never 0 (Phipson & Smyth 2010).
/// A relative tolerance of 1e-12 on the comparison makes permutations that
/// reproduce |r_obs| up to rounding count as "as extreme".
///
/// Errors: bad input, n < 3 (fewer gives no meaningful permutation
/// distribution), n_perm = 0, or an undefined correlation (constant vector).
pub fn permutation_test(
    x: &[f64],
    y: &[f64],
    method: CorrelationMethod,
    n_perm: usize,
    seed: u64,
) -> Result<PermutationTest> {
    validate::paired(x, y)?;
    validate::at_least(x.len(), 3)?;
    if n_perm == 0 {
        return err(StatsError::InvalidArgument("n_perm must be >= 1".into()));
    }
    let observed = method.compute(x, y)?;
    // Spearman is Pearson on ranks; permuting y's ranks is permuting y.
    let (a, b) = match method {
        CorrelationMethod::Pearson => (x.to_vec(), y.to_vec()),
        CorrelationMethod::Spearman => (rank_average(x)?, rank_average(y)?),
    };
    // Centre once: a permutation leaves means and sums of squares unchanged,
    // so only the cross product has to be recomputed.
    let n = a.len() as f64;
    let ma = a.iter().sum::<f64>() / n;
    let mb = b.iter().sum::<f64>() / n;
    let da: Vec<f64> = a.iter().map(|v| v - ma).collect();
    let mut db: Vec<f64> = b.iter().map(|v| v - mb).collect();
    let norm =
        (da.iter().map(|v| v * v).sum::<f64>() * db.iter().map(|v| v * v).sum::<f64>()).sqrt();
    let threshold = observed.abs() * (1.0 - 1e-12);
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut n_extreme = 0;
    for _ in 0..n_perm {
        db.shuffle(&mut rng);
        let r = da.iter().zip(&db).map(|(p, q)| p * q).sum::<f64>() / norm;
        if r.abs() >= threshold {
            n_extreme += 1;
        }
    }
    Ok(PermutationTest {
        observed,
        p_value: (n_extreme + 1) as f64 / (n_perm + 1) as f64,
        n_extreme,
        n_perm,
    })
}
