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
pub mod shapley_exact;
pub mod solver_model;
pub(crate) mod util;

pub use balance::{
    balance, balance_matrix, balance_with_split, shares, Balance, MatrixBalance, PoseBalance,
};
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

pub use crate::error::XaiError;
