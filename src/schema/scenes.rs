//! The per-scene result row (`simulate`'s CSV, the first columns of the bench's `scenes.csv`): one
//! typed row per scene, in scene order. Columns are documented in `results/README.md`.
use crate::error::Result;
use crate::sim::executor::planned::PlanStatus;
use crate::sim::runner::{EndReason, SceneResult};
use crate::sim::scenes::certificate::{ReferencePath, Stratum};
use crate::sim::scenes::scene::Scene;
use crate::sim::Executor;
use crate::sim::Suite;
use crate::util::csv_rows::{self, fixed};
use serde::{Deserialize, Serialize};
use std::path::Path;

/// Whether the physics stayed finite (`diverged`: the episode was stopped; see `end_reason`).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum EpisodeStatus {
    #[default]
    Ok,
    Diverged,
}

/// One scene-episode. Numbers carry 6 decimals (byte-identical files for any thread count); an
/// empty cell means "none" (never reached, no contact) or a non-finite value.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct SceneRow {
    pub suite: Suite,
    pub seed: u64,
    pub index: u64,
    pub solver: String,
    pub status: EpisodeStatus,
    pub end_reason: EndReason,
    #[serde(with = "csv_rows::finite6")]
    pub sim_time_s: f64,
    pub steps: usize,
    pub n_obstacles: usize,
    pub ik_failures: usize,
    #[serde(with = "csv_rows::finite6")]
    pub final_error_mm: f64,
    #[serde(with = "csv_rows::finite6")]
    pub final_orientation_deg: f64,
    /// FK of the solver's goal joints vs the target: pure IK accuracy, no physics.
    #[serde(with = "csv_rows::finite6")]
    pub ik_error_mm: f64,
    /// At least one arm–obstacle contact onset during the episode.
    pub collided: bool,
    /// Final error ≤ 5 / 10 / 20 mm, no contact, not diverged.
    pub success_5mm: bool,
    pub success_10mm: bool,
    pub success_20mm: bool,
    /// For a `success_5mm` episode: since when the end effector stayed within 5 mm.
    #[serde(with = "csv_rows::finite6_opt")]
    pub time_to_success_s: Option<f64>,
    /// The first time the end effector passed within 5 mm of the target (it may leave again).
    #[serde(with = "csv_rows::finite6_opt")]
    pub first_within_5mm_s: Option<f64>,
    #[serde(with = "csv_rows::finite6_opt")]
    pub settle_time_s: Option<f64>,
    #[serde(with = "csv_rows::finite6")]
    pub ee_path_length_m: f64,
    #[serde(with = "csv_rows::finite6")]
    pub joint_jerk_rms: f64,
    pub joint_limit_hits: usize,
    pub contact_onsets: usize,
    pub contact_pairs: usize,
    #[serde(with = "csv_rows::finite6_opt")]
    pub first_contact_s: Option<f64>,
    #[serde(with = "csv_rows::finite6")]
    pub contact_time_s: f64,
    #[serde(with = "csv_rows::finite6")]
    pub max_penetration_mm: f64,
    #[serde(with = "csv_rows::finite6")]
    pub max_contact_force_n: f64,
    pub self_contact_onsets: usize,
    #[serde(with = "csv_rows::finite6")]
    pub self_contact_time_s: f64,
    /// Minimum link–obstacle distance, clipped at 0 (contact).
    #[serde(with = "csv_rows::finite6")]
    pub min_clearance_mm: f64,
    /// The same minimum unclipped: negative = penetration depth found by parry (diagnostic).
    #[serde(with = "csv_rows::finite6")]
    pub min_signed_distance_mm: f64,
    #[serde(with = "csv_rows::finite6")]
    pub min_clearance_time_s: f64,
    pub critical_link: String,
    pub critical_obstacle: Option<usize>,
    #[serde(with = "csv_rows::finite6")]
    pub dt_s: f64,
    pub waypoints: usize,
    /// The obstacles' motion patterns, `;`-separated.
    pub obstacle_motions: String,
    /// Waypoints an exact IK cannot reach (a property of the scene, not of the solver).
    pub unreachable_waypoints: usize,
    /// The scene's feasibility certificate (computed by the generator, before any solver ran):
    /// the best IK branch's goal clearance over the time window (`inf` without obstacles).
    #[serde(serialize_with = "fixed::<6, _>")]
    pub goal_clearance_mm: f64,
    /// The executor's path with an exact IK is clear by the margins.
    pub straight_path_free: bool,
    /// The path the certificate found.
    pub reference_path: ReferencePath,
    #[serde(serialize_with = "fixed::<6, _>")]
    pub reference_clearance_mm: f64,
    /// Difficulty.
    pub stratum: Stratum,
    /// Infeasible candidates drawn and rejected before this scene.
    pub redraws: u32,
    pub executor: Executor,
    /// Wall-clock planning time (ms; 0 without planning): the one column that differs between
    /// runs.
    #[serde(with = "csv_rows::finite3")]
    pub plan_time_ms: f64,
    /// How the first plan went.
    pub plan_status: PlanStatus,
    pub replans: usize,
    #[serde(with = "csv_rows::finite6")]
    pub filter_active_s: f64,
    #[serde(with = "csv_rows::finite6")]
    pub nullspace_pitch_deg: f64,
    #[serde(with = "csv_rows::finite6")]
    pub nullspace_gain_mm: f64,
    /// The solver's goal configuration overlaps an obstacle as placed at t = 0.
    pub goal_in_collision: bool,
}

crate::flat_csv_row!(SceneRow);

impl SceneRow {
    pub fn new(scene: &Scene, solver: &str, r: &SceneResult, dt: f64, waypoints: usize) -> Self {
        let motions: Vec<&str> = scene.obstacles.iter().map(|o| o.motion.name()).collect();
        let collided = r.contact_onsets > 0;
        // Success: the task done (final error within the radius) without touching anything.
        let succeeded = |radius_mm: f64| !r.diverged && !collided && r.final_error_mm <= radius_mm;
        SceneRow {
            suite: scene.suite,
            seed: scene.seed,
            index: scene.index,
            solver: solver.into(),
            status: if r.diverged {
                EpisodeStatus::Diverged
            } else {
                EpisodeStatus::Ok
            },
            end_reason: r.end,
            sim_time_s: r.sim_time,
            steps: r.steps,
            n_obstacles: r.n_obstacles,
            ik_failures: r.ik_failures,
            final_error_mm: r.final_error_mm,
            final_orientation_deg: r.final_orientation_error_deg,
            ik_error_mm: r.ik_error_mm,
            collided,
            success_5mm: succeeded(5.0),
            success_10mm: succeeded(10.0),
            success_20mm: succeeded(20.0),
            time_to_success_s: if succeeded(5.0) {
                r.within_5mm_since
            } else {
                None
            },
            first_within_5mm_s: r.time_to_5mm,
            settle_time_s: r.settle_time,
            ee_path_length_m: r.ee_path_length,
            joint_jerk_rms: r.jerk_rms,
            joint_limit_hits: r.joint_limit_hits,
            contact_onsets: r.contact_onsets,
            contact_pairs: r.contact_pairs,
            first_contact_s: r.first_contact_time,
            contact_time_s: r.contact_time,
            max_penetration_mm: r.max_penetration_mm,
            max_contact_force_n: r.max_contact_force,
            self_contact_onsets: r.self_contact_onsets,
            self_contact_time_s: r.self_contact_time,
            // NaN (no obstacle was ever present) stays NaN: f64::max would turn it into 0.
            min_clearance_mm: if r.min_clearance_mm.is_nan() {
                f64::NAN
            } else {
                r.min_clearance_mm.max(0.0)
            },
            min_signed_distance_mm: r.min_clearance_mm,
            min_clearance_time_s: r.min_clearance_time,
            critical_link: r.critical_link.clone(),
            critical_obstacle: r.critical_obstacle,
            dt_s: dt,
            waypoints,
            obstacle_motions: motions.join(";"),
            unreachable_waypoints: r.unreachable_waypoints,
            goal_clearance_mm: scene.certificate.goal_clearance_mm,
            straight_path_free: scene.certificate.straight_path_free,
            reference_path: scene.certificate.reference_path,
            reference_clearance_mm: scene.certificate.reference_clearance_mm,
            stratum: scene.certificate.stratum,
            redraws: scene.certificate.redraws,
            executor: r.executor,
            plan_time_ms: r.execution.plan_time_ms,
            plan_status: r.execution.plan_status,
            replans: r.execution.replans,
            filter_active_s: r.execution.filter_active_s,
            nullspace_pitch_deg: r.execution.nullspace_pitch_deg,
            nullspace_gain_mm: r.execution.nullspace_gain_mm,
            goal_in_collision: r.execution.goal_in_collision,
        }
    }

    pub fn diverged(&self) -> bool {
        self.status == EpisodeStatus::Diverged
    }
}

pub fn write_results(
    path: &Path,
    solver: &str,
    scenes: &[Scene],
    results: &[SceneResult],
    dt: f64,
    waypoints: usize,
) -> Result<()> {
    let rows: Vec<SceneRow> = scenes
        .iter()
        .zip(results)
        .map(|(s, r)| SceneRow::new(s, solver, r, dt, waypoints))
        .collect();
    csv_rows::write_rows(path, &rows)
}
