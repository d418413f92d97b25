//! `failure_attribution.csv`: attribution shares of scenes that went wrong vs the rest.
use crate::schema::bench_scenes::BenchSceneRow;
use crate::schema::estimate_columns::EstimateColumns;
use crate::util::csv_rows;
use serde::{Deserialize, Serialize};

/// Which scenes count as the "bad" group (see the module comment).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Contrast {
    /// Collided vs collision-free.
    #[default]
    Collision,
    /// Collided or missed 5 mm vs succeeded.
    Failure,
}

impl Contrast {
    pub const ALL: [Contrast; 2] = [Contrast::Collision, Contrast::Failure];

    pub fn as_str(self) -> &'static str {
        match self {
            Contrast::Collision => "collision",
            Contrast::Failure => "failure",
        }
    }

    /// The scene belongs to the contrast's "bad" group.
    pub fn is_bad(self, r: &BenchSceneRow) -> bool {
        match self {
            Contrast::Collision => collided(r),
            Contrast::Failure => failed(r),
        }
    }
}

/// One row of `failure_attribution.csv`.
#[derive(Debug, Clone, Default, Serialize, Deserialize)]
pub struct FailureRow {
    pub solver: String,
    pub contrast: Contrast,
    pub feature: String,
    pub n_failed: usize,
    pub n_succeeded: usize,
    #[serde(with = "csv_rows::finite5_opt")]
    pub mean_share_failed: Option<f64>,
    #[serde(with = "csv_rows::finite5_opt")]
    pub mean_share_succeeded: Option<f64>,
    #[serde(with = "csv_rows::finite5_opt")]
    pub rank_biserial: Option<f64>,
    pub inference: EstimateColumns,
    pub note: String,
}

crate::flat_csv_row!(FailureRow);

/// A scene failed when the arm collided or the end effector missed the target by more than 5 mm.
pub fn failed(r: &BenchSceneRow) -> bool {
    r.scene.collided || !r.scene.success_5mm
}

fn collided(r: &BenchSceneRow) -> bool {
    r.scene.collided
}
