//! Small statistics toolkit used by the benchmark reports.
//!
//! Conventions shared by every function here:
//! * all arithmetic is `f64`;
//! * inputs containing NaN or ±∞, empty inputs, mismatched lengths and
//!   degenerate inputs (e.g. a constant vector where a correlation is
//!   undefined) yield a [`StatsError`] — no function in this module panics on
//!   bad data;
//! * every random procedure takes an explicit `u64` seed and draws from
//!   `rand_chacha::ChaCha8Rng::seed_from_u64`, so results are reproducible bit
//!   for bit.

pub mod association;
pub mod descriptive;
pub mod hypothesis;
pub mod intervals;
pub mod regression;

pub mod special;
mod validate;

pub use crate::error::StatsError;
pub use association::binary::point_biserial;
pub use association::correlation::{pearson, spearman, CorrelationMethod};
pub use association::partial::{partial_pearson, partial_spearman};
pub use association::power::min_detectable_rho;
pub use association::ranks::rank_average;
pub use association::summary::{correlation_summary, CorrelationSummary};
pub use descriptive::{mean, median, p5, p95, quantile, sample_std};
pub use hypothesis::multiplicity::bh_adjust;
pub use hypothesis::paired::{holm_adjust, mcnemar_exact, Discordant};
pub use hypothesis::permutation::{permutation_test, PermutationTest};
pub use hypothesis::two_sample::{
    mann_whitney_p, rank_biserial, rank_biserial_test, TwoSampleEffect,
};
pub use intervals::bootstrap::{
    bootstrap_ci, bootstrap_ci_correlation, bootstrap_ci_mean, bootstrap_ci_pairs, BootstrapCi,
    BootstrapConfig, DEFAULT_N_RESAMPLES,
};
pub use intervals::clustered::{cluster_bootstrap_ci, within_cluster_permutation_p};
pub use intervals::proportion::{wilson_ci, wilson_ci_z, WilsonCi};
pub use intervals::tinterval::{mean_ci_t, MeanCi};
pub use regression::fixed_effects::{within_fit, within_study, WithinFit, WithinStudy};
pub use regression::linefit::{fit_line, fit_line_with_band, BandPoint, LineFit, LineFitBand};
pub use regression::logistic::{logistic_regression, LogisticConfig, LogisticFit};
pub use special::{normal_cdf, normal_quantile, t_cdf, t_quantile};

/// Convenience alias used throughout the module.
pub type Result<T> = crate::Result<T>;

#[cfg(test)]
mod tests;
