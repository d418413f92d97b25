//! `leaderboard.csv`: one row per solver (and per solver × executor).
use crate::schema::bench_scenes::SolverIdentity;
use crate::sim::Executor;
use crate::util::csv_rows::fixed;
use serde::{Deserialize, Serialize};

/// One solver's leaderboard entry, a row of `leaderboard.csv` (columns documented in
/// `results/README.md`): the success and collision CIs as `_ci_lo` / `_ci_hi`, the strata of
/// [`STRATA`] as `straight_` / `detour_` / `narrow_` columns.
#[derive(Debug, Clone, Default, Serialize, Deserialize)]
pub struct LeaderboardRow {
    pub rank: usize,
    pub rank_group: usize,
    pub solver: String,
    pub scenes: usize,
    pub diverged: usize,
    #[serde(serialize_with = "fixed::<4, _>")]
    pub success_5mm_pct: f64,
    #[serde(serialize_with = "fixed::<4, _>")]
    pub success_5mm_ci_lo: f64,
    #[serde(serialize_with = "fixed::<4, _>")]
    pub success_5mm_ci_hi: f64,
    #[serde(serialize_with = "fixed::<4, _>")]
    pub success_10mm_pct: f64,
    #[serde(serialize_with = "fixed::<4, _>")]
    pub success_20mm_pct: f64,
    #[serde(serialize_with = "fixed::<4, _>")]
    pub success_diff_vs_analytic_pp: f64,
    #[serde(serialize_with = "fixed::<4, _>")]
    pub success_diff_ci_lo: f64,
    #[serde(serialize_with = "fixed::<4, _>")]
    pub success_diff_ci_hi: f64,
    #[serde(serialize_with = "fixed::<6, _>")]
    pub p_vs_analytic_holm: f64,
    #[serde(serialize_with = "fixed::<4, _>")]
    pub collision_pct: f64,
    #[serde(serialize_with = "fixed::<4, _>")]
    pub collision_ci_lo: f64,
    #[serde(serialize_with = "fixed::<4, _>")]
    pub collision_ci_hi: f64,
    #[serde(serialize_with = "fixed::<4, _>")]
    pub final_error_mm_median: f64,
    #[serde(serialize_with = "fixed::<4, _>")]
    pub final_error_mm_p95: f64,
    #[serde(serialize_with = "fixed::<4, _>")]
    pub ik_error_mm_median: f64,
    #[serde(serialize_with = "fixed::<4, _>")]
    pub clearance_mm_mean: f64,
    #[serde(serialize_with = "fixed::<4, _>")]
    pub penetration_mm_p99: f64,
    #[serde(serialize_with = "fixed::<3, _>")]
    pub contact_force_n_p99: f64,
    pub straight_scenes: usize,
    #[serde(serialize_with = "fixed::<4, _>")]
    pub straight_success_5mm_pct: f64,
    #[serde(serialize_with = "fixed::<4, _>")]
    pub straight_collision_pct: f64,
    pub detour_scenes: usize,
    #[serde(serialize_with = "fixed::<4, _>")]
    pub detour_success_5mm_pct: f64,
    #[serde(serialize_with = "fixed::<4, _>")]
    pub detour_collision_pct: f64,
    pub narrow_scenes: usize,
    #[serde(serialize_with = "fixed::<4, _>")]
    pub narrow_success_5mm_pct: f64,
    #[serde(serialize_with = "fixed::<4, _>")]
    pub narrow_collision_pct: f64,
    #[serde(serialize_with = "fixed::<5, _>")]
    pub local_entropy_mean: f64,
    #[serde(with = "crate::util::csv_rows::finite4")]
    pub goal_in_collision_pct: f64,
    #[serde(with = "crate::util::csv_rows::finite4")]
    pub plan_failed_pct: f64,
    #[serde(with = "crate::util::csv_rows::finite4")]
    pub failures_goal_in_collision_pct: f64,
    #[serde(with = "crate::util::csv_rows::finite4")]
    pub failures_plan_failed_pct: f64,
    /// The executor of the row's episodes.
    pub executor: Executor,
    /// The solver's identity columns (as in `scenes.csv`).
    pub identity: SolverIdentity,
}

crate::flat_csv_row!(LeaderboardRow);
