//! `robots.csv` of `bench --robots …`: one row per robot, from that robot's bench folder.
use crate::util::csv_rows::fixed;
use serde::{Deserialize, Serialize};

/// One robot's bench in the cross-robot table (columns documented in `results/README.md`).
/// Percentages are over the robot's scenes of every suite; "exact" is the robot's exact solver
/// (`analytic` on the OpenManipulator-X, else `reference`) executed `direct` unless named.
#[derive(Debug, Clone, Default, Serialize, Deserialize)]
pub struct RobotRow {
    pub robot: String,
    /// Joints of the arm's chain.
    pub dof: usize,
    pub exact_solver: String,
    /// Scenes per solver (every suite).
    pub scenes: usize,
    #[serde(serialize_with = "fixed::<2, _>")]
    pub straight_pct: f64,
    #[serde(serialize_with = "fixed::<2, _>")]
    pub detour_pct: f64,
    #[serde(serialize_with = "fixed::<2, _>")]
    pub narrow_pct: f64,
    /// Candidate scenes drawn and rejected per kept scene (the generator's redraws).
    #[serde(serialize_with = "fixed::<3, _>")]
    pub redraws_per_scene: f64,
    #[serde(serialize_with = "fixed::<2, _>")]
    pub exact_success_pct: f64,
    #[serde(serialize_with = "fixed::<2, _>")]
    pub exact_collision_pct: f64,
    /// The sanity rule's stratum: the exact solver on `straight` scenes.
    #[serde(serialize_with = "fixed::<2, _>")]
    pub exact_straight_success_pct: f64,
    #[serde(serialize_with = "fixed::<2, _>")]
    pub exact_straight_collision_pct: f64,
    /// Straight-stratum success ≥ 95% with ≤ 1% collisions.
    pub sanity_rule_holds: bool,
    #[serde(serialize_with = "fixed::<2, _>")]
    pub dls_success_pct: f64,
    #[serde(serialize_with = "fixed::<2, _>")]
    pub dls_collision_pct: f64,
    /// The exact solver under `planned+filtered` (NaN when that executor did not run).
    #[serde(serialize_with = "fixed::<2, _>")]
    pub exact_planned_filtered_success_pct: f64,
    #[serde(serialize_with = "fixed::<2, _>")]
    pub exact_planned_filtered_collision_pct: f64,
    /// Success under `planned+filtered` minus under `direct` (percentage points).
    #[serde(serialize_with = "fixed::<2, _>")]
    pub planned_filtered_gain_pp: f64,
}

crate::flat_csv_row!(RobotRow);
