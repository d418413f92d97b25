//! One-call correlation summary for reports.

use serde::Serialize;

use crate::stats::association::correlation::{pearson, spearman, CorrelationMethod};
use crate::stats::hypothesis::permutation::permutation_test;
use crate::stats::intervals::bootstrap::{bootstrap_ci_correlation, BootstrapConfig};
use crate::stats::Result;
use crate::util::seed::{derive, Stream};

/// Confidence level used by [`correlation_summary`].
pub const SUMMARY_LEVEL: f64 = 0.95;

/// Pearson and Spearman correlations with bootstrap CIs and permutation p-values.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct CorrelationSummary {
    pub n: usize,
    pub pearson_r: f64,
    /// 95 % percentile-bootstrap interval [lower, upper] for Pearson r.
    pub pearson_ci: [f64; 2],
    pub spearman_rho: f64,
    /// 95 % percentile-bootstrap interval [lower, upper] for Spearman rho.
    pub spearman_ci: [f64; 2],
    /// Two-sided permutation p-value for rho, (count + 1)/(n_perm + 1).
    pub p_perm_spearman: f64,
    /// Two-sided permutation p-value for r, (count + 1)/(n_perm + 1).
    pub p_perm_pearson: f64,
    pub level: f64,
    pub n_boot: usize,
    /// Bootstrap resamples on which Pearson / Spearman were defined.
    pub n_boot_valid_pearson: usize,
    pub n_boot_valid_spearman: usize,
    pub n_perm: usize,
    pub seed: u64,
}

/// Derive an independent sub-seed per procedure (output `stream` of a
/// SplitMix64 generator started at `seed`), so the bootstrap and the
/// permutation test do not share a random stream.
fn sub_seed(seed: u64, stream: u64) -> u64 {
    derive(seed, Stream::Output(stream))
}

/// Pearson r and Spearman rho of paired samples, each with a 95 %
/// percentile-bootstrap CI from `n_boot` pair resamples and a two-sided
/// permutation p-value from `n_perm` shuffles.
///
/// Seeding: both bootstraps use sub-seed 1 of `seed` — the *same* resampled
/// index sets, so the two intervals are directly comparable; the Spearman
/// and Pearson permutation tests use sub-seeds 2 and 3. Everything is a pure
/// function of the inputs. Errors as the component functions do (n < 3,
/// constant vector, non-finite values, n_boot or n_perm = 0).
pub fn correlation_summary(
    x: &[f64],
    y: &[f64],
    n_boot: usize,
    n_perm: usize,
    seed: u64,
) -> Result<CorrelationSummary> {
    let pearson_r = pearson(x, y)?;
    let spearman_rho = spearman(x, y)?;
    let cfg = BootstrapConfig {
        n_resamples: n_boot,
        level: SUMMARY_LEVEL,
        seed: sub_seed(seed, 1),
    };
    let pci = bootstrap_ci_correlation(x, y, CorrelationMethod::Pearson, &cfg)?;
    let sci = bootstrap_ci_correlation(x, y, CorrelationMethod::Spearman, &cfg)?;
    let ps = permutation_test(x, y, CorrelationMethod::Spearman, n_perm, sub_seed(seed, 2))?;
    let pp = permutation_test(x, y, CorrelationMethod::Pearson, n_perm, sub_seed(seed, 3))?;
    Ok(CorrelationSummary {
        n: x.len(),
        pearson_r,
        pearson_ci: [pci.lower, pci.upper],
        spearman_rho,
        spearman_ci: [sci.lower, sci.upper],
        p_perm_spearman: ps.p_value,
        p_perm_pearson: pp.p_value,
        level: SUMMARY_LEVEL,
        n_boot,
        n_boot_valid_pearson: pci.n_valid,
        n_boot_valid_spearman: sci.n_valid,
        n_perm,
        seed,
    })
}
