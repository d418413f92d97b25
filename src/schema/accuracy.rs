//! `accuracy.csv` and `accuracy_latency.csv`: IK accuracy per solver and evaluation set, and latency.
use crate::util::csv_rows::{display, display_opt, fixed};
use serde::{Deserialize, Serialize};

/// CSV through the csv crate, so set names with commas are quoted.
/// One row of `accuracy.csv`: one solver on one evaluation set (columns in `results/README.md`).
#[derive(Debug, Clone, Default, Serialize, Deserialize)]
pub struct AccuracyRow {
    pub set: String,
    pub solver: String,
    pub rows: usize,
    #[serde(serialize_with = "display")]
    pub joint_mae_rad_1: f64,
    #[serde(serialize_with = "display")]
    pub joint_mae_rad_2: f64,
    #[serde(serialize_with = "display")]
    pub joint_mae_rad_3: f64,
    #[serde(serialize_with = "display")]
    pub joint_mae_rad_4: f64,
    #[serde(serialize_with = "display")]
    pub position_error_mm_mean: f64,
    #[serde(serialize_with = "display")]
    pub position_error_mm_median: f64,
    #[serde(serialize_with = "display")]
    pub position_error_mm_p95: f64,
    #[serde(serialize_with = "display")]
    pub position_error_mm_max: f64,
    #[serde(serialize_with = "display")]
    pub orientation_error_deg_mean: f64,
    #[serde(serialize_with = "display")]
    pub orientation_error_deg_median: f64,
    #[serde(serialize_with = "display")]
    pub orientation_error_deg_p95: f64,
    #[serde(serialize_with = "display")]
    pub orientation_error_deg_max: f64,
    #[serde(serialize_with = "display")]
    pub limit_violation_pct: f64,
    pub failures: usize,
    /// Median position error minus the analytic solver's on the same set; empty without analytic.
    #[serde(serialize_with = "display_opt")]
    pub median_gap_to_analytic_mm: Option<f64>,
}

crate::flat_csv_row!(AccuracyRow);

/// One row of `accuracy_latency.csv` (columns in `results/README.md`).
#[derive(Debug, Clone, Default, Serialize, Deserialize)]
pub struct LatencyRow {
    pub solver: String,
    #[serde(serialize_with = "fixed::<4, _>")]
    pub us_per_pose_batch_1: f64,
    #[serde(serialize_with = "fixed::<4, _>")]
    pub us_per_pose_batch_1024: f64,
    pub inference_path: String,
}

crate::flat_csv_row!(LatencyRow);
