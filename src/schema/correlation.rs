//! `correlation.csv` (the balance ↔ safety study) and `correlation_models.csv`.
use crate::schema::bench_scenes::BenchSceneRow;
use crate::schema::estimate_columns::EstimateColumns;
use crate::util::csv_rows::{self, fixed};
use serde::{Deserialize, Serialize};

/// A safety outcome of the study, named as its `scenes.csv` column.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Outcome {
    #[default]
    MinClearanceMm,
    Collided,
    ContactTimeS,
    FinalErrorMm,
}

impl Outcome {
    pub const ALL: [Outcome; 4] = [
        Outcome::MinClearanceMm,
        Outcome::Collided,
        Outcome::ContactTimeS,
        Outcome::FinalErrorMm,
    ];

    pub fn as_str(self) -> &'static str {
        match self {
            Outcome::MinClearanceMm => "min_clearance_mm",
            Outcome::Collided => "collided",
            Outcome::ContactTimeS => "contact_time_s",
            Outcome::FinalErrorMm => "final_error_mm",
        }
    }

    /// The sign the paper's claim predicts for more balanced attributions.
    pub fn claimed_sign(self) -> f64 {
        match self {
            Outcome::MinClearanceMm => 1.0,
            _ => -1.0,
        }
    }

    /// The outcome's value in a scene row (`collided` as 0/1).
    pub fn of(self, row: &BenchSceneRow) -> f64 {
        match self {
            Outcome::Collided => row.scene.collided as u8 as f64,
            Outcome::MinClearanceMm => row.scene.min_clearance_mm,
            Outcome::ContactTimeS => row.scene.contact_time_s,
            Outcome::FinalErrorMm => row.scene.final_error_mm,
        }
    }
}

/// A study design (the `design` column; see results/README.md).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Design {
    #[default]
    Marginal,
    MarginalReference,
    Partial,
    WithinScene,
    AcrossModels,
    BetweenSeeds,
    AcrossArchitectures,
}

impl Design {
    pub fn as_str(self) -> &'static str {
        match self {
            Design::Marginal => "marginal",
            Design::MarginalReference => "marginal_reference",
            Design::Partial => "partial",
            Design::WithinScene => "within_scene",
            Design::AcrossModels => "across_models",
            Design::BetweenSeeds => "between_seeds",
            Design::AcrossArchitectures => "across_architectures",
        }
    }

    /// A per-solver design (the others pool networks or architectures).
    pub fn is_marginal(self) -> bool {
        matches!(self, Design::Marginal | Design::MarginalReference)
    }
}

/// One row of `correlation.csv` (columns documented in results/README.md).
#[derive(Debug, Clone, Default, Serialize, Deserialize)]
pub struct StudyRow {
    pub scope: String,
    pub outcome: Outcome,
    pub n: usize,
    pub design: Design,
    /// The balance column used: local_entropy (target pose) or local_path_entropy.
    pub balance: String,
    pub n_units: usize,
    #[serde(with = "csv_rows::finite5_opt")]
    pub effect: Option<f64>,
    pub inference: EstimateColumns,
    #[serde(with = "csv_rows::finite6_opt")]
    pub slope: Option<f64>,
    #[serde(with = "csv_rows::finite6_opt")]
    pub slope_ci_lo: Option<f64>,
    #[serde(with = "csv_rows::finite6_opt")]
    pub slope_ci_hi: Option<f64>,
    #[serde(serialize_with = "csv_rows::finite_opt::<4, _>")]
    pub min_detectable_rho: Option<f64>,
    pub verdict: String,
    pub note: String,
}

crate::flat_csv_row!(StudyRow);

/// One row of `correlation_models.csv`: one point per solver of the across-model test.
#[derive(Debug, Clone, Default, Serialize, Deserialize)]
pub struct ModelPointRow {
    pub solver: String,
    #[serde(serialize_with = "fixed::<6, _>")]
    pub mean_local_entropy: f64,
    #[serde(serialize_with = "fixed::<4, _>")]
    pub mean_min_clearance_mm: f64,
    #[serde(serialize_with = "fixed::<5, _>")]
    pub collision_rate: f64,
}

crate::flat_csv_row!(ModelPointRow);
