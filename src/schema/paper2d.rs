//! `paper2d.csv`: the paper's planar protocol per solver.
use crate::util::csv_rows::display;
use serde::{Deserialize, Serialize};

/// One row of `paper2d.csv`: one solver on N scenarios of the planar protocol, with the top
/// features of its global attributions (comma-separated, one per joint).
#[derive(Debug, Clone, Default, Serialize, Deserialize)]
pub struct Paper2dRow {
    pub solver: String,
    pub scenarios: usize,
    #[serde(serialize_with = "display")]
    pub mean_clearance: f64,
    #[serde(serialize_with = "display")]
    pub worst_clearance: f64,
    #[serde(serialize_with = "display")]
    pub mean_target_error: f64,
    pub collisions: usize,
    pub top_shap_features: String,
    pub top_permutation_features: String,
}

crate::flat_csv_row!(Paper2dRow);
