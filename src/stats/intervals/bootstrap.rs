//! Percentile bootstrap confidence intervals (Efron & Tibshirani 1993, §13.3).

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde::Serialize;

use crate::stats::association::correlation::{
    pearson_unchecked, spearman_unchecked, CorrelationMethod,
};
use crate::stats::descriptive::quantile_sorted;
use crate::stats::validate;
use crate::stats::validate::err;
use crate::stats::{Result, StatsError};

/// Default number of bootstrap resamples.
pub const DEFAULT_N_RESAMPLES: usize = 2_000;

/// How to run a bootstrap.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct BootstrapConfig {
    /// Number of resamples (default [`DEFAULT_N_RESAMPLES`]; must be >= 1).
    pub n_resamples: usize,
    /// Two-sided confidence level in (0, 1), default 0.95.
    pub level: f64,
    /// Seed for `ChaCha8Rng::seed_from_u64`.
    pub seed: u64,
}

impl BootstrapConfig {
    /// 95 % interval from [`DEFAULT_N_RESAMPLES`] resamples with this seed.
    pub fn with_seed(seed: u64) -> Self {
        Self {
            n_resamples: DEFAULT_N_RESAMPLES,
            level: 0.95,
            seed,
        }
    }
}

impl Default for BootstrapConfig {
    fn default() -> Self {
        Self::with_seed(0)
    }
}

/// A percentile bootstrap interval.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct BootstrapCi {
    /// The statistic on the original sample.
    pub estimate: f64,
    /// Type-7 quantile of the replicates at (1 - level)/2.
    pub lower: f64,
    /// Type-7 quantile of the replicates at (1 + level)/2.
    pub upper: f64,
    pub level: f64,
    pub n_resamples: usize,
    /// Replicates for which the statistic was defined (finite). Resamples
    /// where it is not — e.g. a constant resample for a correlation — are
    /// dropped rather than failing the whole interval.
    pub n_valid: usize,
}

fn check_config(cfg: &BootstrapConfig) -> Result<()> {
    validate::level(cfg.level)?;
    if cfg.n_resamples == 0 {
        return err(StatsError::InvalidArgument(
            "n_resamples must be >= 1".into(),
        ));
    }
    Ok(())
}

/// Turn replicates into the percentile interval.
pub(crate) fn percentile_ci(
    estimate: f64,
    mut reps: Vec<f64>,
    cfg: &BootstrapConfig,
) -> Result<BootstrapCi> {
    reps.retain(|v| v.is_finite());
    if reps.is_empty() {
        return err(StatsError::Undefined(
            "statistic undefined on every bootstrap resample".into(),
        ));
    }
    reps.sort_by(f64::total_cmp);
    let a = (1.0 - cfg.level) / 2.0;
    Ok(BootstrapCi {
        estimate,
        lower: quantile_sorted(&reps, a),
        upper: quantile_sorted(&reps, 1.0 - a),
        level: cfg.level,
        n_resamples: cfg.n_resamples,
        n_valid: reps.len(),
    })
}

/// Percentile bootstrap CI for any statistic of one sample.
///
/// Each of `cfg.n_resamples` resamples draws n indices uniformly with
/// replacement (`Rng::random_range(0..n)` on one `ChaCha8Rng` seeded with
/// `cfg.seed`, in order) and evaluates `stat`. `stat` returning a non-finite
/// value marks that replicate undefined (dropped, counted in `n_valid`). The
/// statistic on the original sample must be finite.
pub fn bootstrap_ci<F>(x: &[f64], stat: F, cfg: &BootstrapConfig) -> Result<BootstrapCi>
where
    F: Fn(&[f64]) -> f64,
{
    validate::finite_nonempty(x)?;
    check_config(cfg)?;
    let mut buf = vec![0.0; x.len()];
    resampled_ci(x.len(), stat(x), cfg, |idx| {
        for (b, &i) in buf.iter_mut().zip(idx) {
            *b = x[i];
        }
        stat(&buf)
    })
}

/// The percentile CI around `estimate` (the statistic on the original sample, which must be
/// finite) from `cfg.n_resamples` replicates: each draws n indices with replacement from one
/// `ChaCha8Rng` seeded with `cfg.seed` and evaluates `stat_of` on them.
fn resampled_ci(
    n: usize,
    estimate: f64,
    cfg: &BootstrapConfig,
    mut stat_of: impl FnMut(&[usize]) -> f64,
) -> Result<BootstrapCi> {
    if !estimate.is_finite() {
        return err(StatsError::Undefined(
            "statistic is not finite on the sample".into(),
        ));
    }
    let mut rng = ChaCha8Rng::seed_from_u64(cfg.seed);
    let mut idx = vec![0; n];
    let reps = (0..cfg.n_resamples)
        .map(|_| {
            for i in idx.iter_mut() {
                *i = rng.random_range(0..n);
            }
            stat_of(&idx)
        })
        .collect();
    percentile_ci(estimate, reps, cfg)
}

/// Percentile bootstrap CI for the mean.
pub fn bootstrap_ci_mean(x: &[f64], cfg: &BootstrapConfig) -> Result<BootstrapCi> {
    bootstrap_ci(x, |s| s.iter().sum::<f64>() / s.len() as f64, cfg)
}

/// Percentile bootstrap CI for any statistic of paired data: the pairs
/// (xᵢ, yᵢ) are resampled together (same index for both), with the same
/// index stream as [`bootstrap_ci`].
pub fn bootstrap_ci_pairs<F>(
    x: &[f64],
    y: &[f64],
    stat: F,
    cfg: &BootstrapConfig,
) -> Result<BootstrapCi>
where
    F: Fn(&[f64], &[f64]) -> f64,
{
    validate::paired(x, y)?;
    check_config(cfg)?;
    let (mut bx, mut by) = (vec![0.0; x.len()], vec![0.0; x.len()]);
    resampled_ci(x.len(), stat(x, y), cfg, |idx| {
        for ((a, b), &i) in bx.iter_mut().zip(by.iter_mut()).zip(idx) {
            *a = x[i];
            *b = y[i];
        }
        stat(&bx, &by)
    })
}

/// Percentile bootstrap CI for a Pearson or Spearman correlation, pairs
/// resampled together. Needs n >= 2 and a defined correlation on the sample;
/// constant resamples are dropped (see [`BootstrapCi::n_valid`]).
pub fn bootstrap_ci_correlation(
    x: &[f64],
    y: &[f64],
    method: CorrelationMethod,
    cfg: &BootstrapConfig,
) -> Result<BootstrapCi> {
    validate::paired(x, y)?;
    validate::at_least(x.len(), 2)?;
    // Surface "constant input" as Undefined with the precise message.
    method.compute(x, y)?;
    let stat = |a: &[f64], b: &[f64]| {
        let r = match method {
            CorrelationMethod::Pearson => pearson_unchecked(a, b),
            CorrelationMethod::Spearman => spearman_unchecked(a, b),
        };
        r.unwrap_or(f64::NAN)
    };
    bootstrap_ci_pairs(x, y, stat, cfg)
}
