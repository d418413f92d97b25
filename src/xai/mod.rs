//! Explainable-AI toolkit for batched black-box models f: R^d -> R^m.
//!
//! Implements the analyses of "Explainable Neural Inverse Kinematics ... IKNet variants"
//! (§3.2.1–3.2.6, §3.4.1) exactly, deterministically (explicit `u64` seeds, ChaCha8) and
//! with as few model calls as possible (every method builds large row batches and calls
//! [`BatchModel::predict`] once per test point, per feature/pair, or per whole method).
//!
//! Layout conventions (all row-major `Vec<f64>`):
//! * per-feature results (`phi`, permutation importance) are `[d × m]`: index `i * m + j`
//!   for feature `i`, output `j`;
//! * [`importance::ImportanceMatrix`] is `[m × d]` (joints × features), as in the paper's
//!   heatmaps (eq. 13).

pub mod balance;
pub mod importance;
pub mod integrated_gradients;
pub mod interaction;
pub mod kernel_shap;
pub mod model;
pub mod pdp;
pub mod permutation;
pub mod rows;
pub mod run;
pub mod shapley_exact;
pub mod solver_model;
pub(crate) mod util;

pub use balance::{balance, balance_matrix, balance_with_split, shares, Balance, MatrixBalance};
pub use importance::{mean_abs_shap, normalise_importance, ImportanceMatrix, Normalisation};
pub use integrated_gradients::{integrated_gradients, integrated_gradients_with_rule, IgRule};
pub use interaction::{
    h_statistic, interaction_analysis, pair_interaction, top_features, InteractionAnalysis,
    InteractionConfig, PairInteraction,
};
pub use kernel_shap::{kernel_shap, kernel_shap_many, KernelShapConfig, KernelShapExplanation};
pub use model::{BatchFnModel, BatchModel, CountingModel, FnModel};
pub use pdp::{linspace, partial_dependence, PartialDependence};
pub use permutation::{permutation_importance, PermutationConfig, PermutationImportance};
pub use shapley_exact::{
    exact_shapley, exact_shapley_many, shapley_size_weights, ShapleyExplanation, MAX_EXACT_FEATURES,
};

/// Default output names (joint angles of the 4-DoF arm).
pub use crate::kinematics::JOINT_FIELDS as OUTPUT_NAMES;
/// Default input feature names of the IK networks (position then unit quaternion).
pub use crate::kinematics::POSE_FIELDS as FEATURE_NAMES;
/// Number of leading position features (x, y, z); the rest are orientation.
pub const N_POSITION_FEATURES: usize = 3;

/// Input-validation errors of the attribution methods; callers receive them as
/// [`crate::Error::Xai`] and can match on the precise case.
#[derive(Debug, thiserror::Error, Clone, PartialEq)]
pub enum XaiError {
    #[error("{what}: expected {expected} values, got {got}")]
    Length {
        what: &'static str,
        expected: usize,
        got: usize,
    },
    #[error("{what}: length {len} is not a multiple of the row width {width}")]
    Ragged {
        what: &'static str,
        len: usize,
        width: usize,
    },
    #[error("{0} is empty")]
    Empty(&'static str),
    #[error("{what} contains a non-finite value at index {index}")]
    NonFinite { what: &'static str, index: usize },
    #[error("model output is not finite at row {row}, output {output}")]
    NonFiniteOutput { row: usize, output: usize },
    /// A count parameter (grid size, repeats, steps, …) is zero.
    #[error("invalid argument: {0} must be >= 1")]
    AtLeastOne(&'static str),
    /// The method's cost grows as 2^d; d is above its limit.
    #[error("invalid argument: {method} supports at most {max} features, got {got}")]
    TooManyFeatures {
        method: &'static str,
        max: usize,
        got: usize,
    },
    /// Inputs whose shapes (dimensions, matrix sizes, array lengths) do not fit together.
    #[error("invalid argument: {0}")]
    Shape(String),
    /// Magnitudes that are all zero cannot be normalised into shares.
    #[error("invalid argument: {0}")]
    AllZero(String),
    #[error("invalid argument: {0}")]
    Invalid(String),
}
