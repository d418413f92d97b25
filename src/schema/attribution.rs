//! The rows of the attribution CSVs that `explain` writes (one typed row per file; floats in
//! Rust's `Debug` form, i.e. the shortest text that round-trips). Columns: `results/README.md`.
use crate::util::csv_rows::debug;
use serde::{Deserialize, Serialize};

/// `shap_exact_points.csv`: exact Shapley value of one feature for one joint at one test point.
#[derive(Debug, Clone, Default, Serialize, Deserialize)]
pub struct ShapPointRow {
    pub point: usize,
    pub joint: String,
    pub feature: String,
    #[serde(serialize_with = "debug")]
    pub phi: f64,
    #[serde(serialize_with = "debug")]
    pub base_value: f64,
    #[serde(serialize_with = "debug")]
    pub fx: f64,
}

/// `shap_importance.csv`: mean |SHAP| per (joint, feature) and its model-max normalisation.
#[derive(Debug, Clone, Default, Serialize, Deserialize)]
pub struct ShapImportanceRow {
    pub joint: String,
    pub feature: String,
    #[serde(serialize_with = "debug")]
    pub mean_abs_shap: f64,
    #[serde(serialize_with = "debug")]
    pub normalised: f64,
}

/// `balance.csv`: attribution balance per joint and overall.
#[derive(Debug, Clone, Default, Serialize, Deserialize)]
pub struct BalanceRow {
    pub scope: String,
    #[serde(serialize_with = "debug")]
    pub entropy: f64,
    #[serde(serialize_with = "debug")]
    pub gini: f64,
    #[serde(serialize_with = "debug")]
    pub max_share: f64,
    #[serde(serialize_with = "debug")]
    pub position_share: f64,
    #[serde(serialize_with = "debug")]
    pub orientation_share: f64,
}

/// `shap_kernel_points.csv`: KernelSHAP beside the exact value.
#[derive(Debug, Clone, Default, Serialize, Deserialize)]
pub struct KernelPointRow {
    pub point: usize,
    pub joint: String,
    pub feature: String,
    #[serde(serialize_with = "debug")]
    pub phi_kernel: f64,
    #[serde(serialize_with = "debug")]
    pub phi_exact: f64,
}

/// `permutation_importance.csv`: mean and std over repeats of the error increase.
#[derive(Debug, Clone, Default, Serialize, Deserialize)]
pub struct PermutationRow {
    pub joint: String,
    pub feature: String,
    #[serde(serialize_with = "debug")]
    pub mean: f64,
    #[serde(serialize_with = "debug")]
    pub std: f64,
}

/// `pdp.csv`: partial dependence of one joint on one feature at one grid value.
#[derive(Debug, Clone, Default, Serialize, Deserialize)]
pub struct PdpRow {
    pub feature: String,
    #[serde(serialize_with = "debug")]
    pub value: f64,
    pub joint: String,
    #[serde(serialize_with = "debug")]
    pub pd: f64,
}

/// `interaction.csv`: pairwise interaction strength (paper eq. 9) and Friedman's H².
#[derive(Debug, Clone, Default, Serialize, Deserialize)]
pub struct InteractionRow {
    pub joint: String,
    pub feature_i: String,
    pub feature_j: String,
    #[serde(serialize_with = "debug")]
    pub strength_eq9: f64,
    #[serde(serialize_with = "debug")]
    pub h_squared: f64,
}

/// `integrated_gradients.csv`: integrated gradients per test point.
#[derive(Debug, Clone, Default, Serialize, Deserialize)]
pub struct IgRow {
    pub point: usize,
    pub joint: String,
    pub feature: String,
    #[serde(serialize_with = "debug")]
    pub ig: f64,
}

crate::flat_csv_row!(
    ShapPointRow,
    ShapImportanceRow,
    BalanceRow,
    KernelPointRow,
    PermutationRow,
    PdpRow,
    InteractionRow,
    IgRow
);
