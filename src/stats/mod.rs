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

pub mod binary;
pub mod bootstrap;
pub mod clustered;
pub mod correlation;
pub mod descriptive;

pub mod fixed_effects;
mod linalg;
pub mod linefit;
pub mod logistic;
pub mod multiplicity;
pub mod paired;
pub mod partial;
pub mod permutation;
pub mod power;
pub mod proportion;
pub mod ranks;
pub mod special;
pub mod summary;
pub mod tinterval;
pub mod two_sample;
mod validate;

pub use binary::point_biserial;
pub use bootstrap::{
    bootstrap_ci, bootstrap_ci_correlation, bootstrap_ci_mean, bootstrap_ci_pairs, BootstrapCi,
    BootstrapConfig, DEFAULT_N_RESAMPLES,
};
pub use clustered::{cluster_bootstrap_ci, within_cluster_permutation_p};
pub use correlation::{pearson, spearman, CorrelationMethod};
pub use descriptive::{mean, median, p5, p95, quantile, sample_std};
pub use crate::error::StatsError;
pub use fixed_effects::{within_fit, within_study, WithinFit, WithinStudy};
pub use linefit::{fit_line, fit_line_with_band, BandPoint, LineFit, LineFitBand};
pub use logistic::{logistic_regression, LogisticConfig, LogisticFit};
pub use multiplicity::bh_adjust;
pub use paired::{holm_adjust, mcnemar_exact, Discordant};
pub use partial::{partial_pearson, partial_spearman};
pub use permutation::{permutation_test, PermutationTest};
pub use power::min_detectable_rho;
pub use proportion::{wilson_ci, wilson_ci_z, WilsonCi};
pub use ranks::rank_average;
pub use special::{normal_cdf, normal_quantile, t_cdf, t_quantile};
pub use summary::{correlate, CorrelationSummary};
pub use tinterval::{mean_ci_t, MeanCi};
pub use two_sample::{mann_whitney_p, rank_biserial, rank_biserial_test, TwoSampleEffect};

/// Convenience alias used throughout the module.
pub type Result<T> = crate::Result<T>;

#[cfg(test)]
mod tests;
