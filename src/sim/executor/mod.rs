//! Executors: how a solver's answer becomes servo set-points. The runner only senses and
//! measures; the executor decides what to command at every control step.
//!
//! - `direct`: the waypoint follower on the solver's per-waypoint answers (the paper's executor).
//! - `nullspace`: `direct` towards a goal refined along a 1-D family of answers to the clearest
//!   member: on a planar arm the approach pitch within ±Δ of the tolerance task (`nullspace.rs`),
//!   on a 7-joint arm its self-motion with the full pose kept (`self_motion.rs`); on an arm with
//!   finitely many answers per pose, the branch whose approach is clearest (`branches.rs`).
//! - `planned`: a seeded RRT-Connect path from the start to the solver's goal configuration,
//!   timed at the servo speed limit; dynamic scenes replan at a fixed rate (`planned.rs`).
//! - `filtered` / `planned+filtered`: a control-barrier-function safety filter on the commanded
//!   joint velocity of `direct` / `planned` (`filter.rs`).
//!
//! Executors see the obstacles only through an [`Observation`]: their poses at the current time
//! and a velocity from the last two poses, never their scripts.
pub mod branches;
pub mod direct;
pub mod filter;
pub mod nullspace;
pub mod planned;
pub mod self_motion;

use super::distance::Shape;
use super::geometry::{obstacle_shape, ArmGeometry};
use super::planner::PlannerConfig;
use super::servo::ServoConfig;
use crate::error::{Error, Result};
use crate::kinematics::{ArmChain, Joints};
use crate::sim::scenes::scene::Scene;
use crate::solvers::ExactIk;
use direct::DirectSource;
use filter::{FilterConfig, SafetyFilter};
use nalgebra::Vector3;
use nullspace::NullspaceConfig;
use planned::{PlanStatus, PlannedSource};
use std::sync::Arc;

/// The executor of an episode.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Executor {
    #[default]
    Direct,
    Nullspace,
    Planned,
    Filtered,
    #[serde(rename = "planned+filtered")]
    PlannedFiltered,
}

impl Executor {
    pub const ALL: [Executor; 5] = [
        Executor::Direct,
        Executor::Nullspace,
        Executor::Planned,
        Executor::Filtered,
        Executor::PlannedFiltered,
    ];

    pub fn name(&self) -> &'static str {
        match self {
            Executor::Direct => "direct",
            Executor::Nullspace => "nullspace",
            Executor::Planned => "planned",
            Executor::Filtered => "filtered",
            Executor::PlannedFiltered => "planned+filtered",
        }
    }

    pub fn parse(s: &str) -> Result<Self> {
        Executor::ALL
            .into_iter()
            .find(|e| e.name() == s)
            .ok_or_else(|| {
                Error::unknown_name(
                    "executor",
                    s,
                    "direct, nullspace, planned, filtered or planned+filtered",
                )
            })
    }

    pub fn planned(&self) -> bool {
        matches!(self, Executor::Planned | Executor::PlannedFiltered)
    }

    pub fn filtered(&self) -> bool {
        matches!(self, Executor::Filtered | Executor::PlannedFiltered)
    }
}

/// The arm's collision geometry, shared by every episode (Debug prints only its size).
#[derive(Clone)]
pub struct SharedGeometry(pub Arc<ArmGeometry>);

impl std::fmt::Debug for SharedGeometry {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "ArmGeometry({} shapes)", self.0.shapes.len())
    }
}

#[derive(Debug, Clone)]
pub struct ExecutorConfig {
    pub kind: Executor,
    /// The arm's geometry (set by `SimContext`); every executor but `direct` needs it.
    pub geometry: Option<SharedGeometry>,
    /// Replanning rate of `planned` in scenes with moving obstacles (Hz).
    pub replan_hz: f64,
    /// Clearance the planned path keeps (m), lowered to half the start's or goal's clearance
    /// when those are closer.
    pub plan_margin: f64,
    /// A moving obstacle is inflated by the distance its current velocity carries it in this
    /// long (s) when planning around its current pose.
    pub velocity_lookahead: f64,
    pub planner: PlannerConfig,
    pub filter: FilterConfig,
    pub nullspace: NullspaceConfig,
}

impl Default for ExecutorConfig {
    fn default() -> Self {
        ExecutorConfig {
            kind: Executor::Direct,
            geometry: None,
            replan_hz: 20.0,
            plan_margin: 0.005,
            velocity_lookahead: 0.1,
            planner: PlannerConfig::default(),
            filter: FilterConfig::default(),
            nullspace: NullspaceConfig::default(),
        }
    }
}

/// What an executor reports about one episode (the executor columns of `scenes.csv`).
#[derive(Debug, Clone, PartialEq)]
pub struct ExecutionStats {
    /// Wall-clock time spent planning (ms): the only timing in a result row, so the only value
    /// that differs between runs.
    pub plan_time_ms: f64,
    /// Plans made after the first one (dynamic scenes, when the current path became blocked).
    pub replans: usize,
    /// Time during which the safety filter modified the command (s).
    pub filter_active_s: f64,
    /// Change of the goal along its family by the null-space refinement (degrees; 0 without it):
    /// the approach pitch, the self-motion's driver joint, or a branch switch's largest joint change.
    pub nullspace_pitch_deg: f64,
    /// Clearance gained at the goal by the null-space refinement (mm; 0 without it).
    pub nullspace_gain_mm: f64,
    /// The solver's goal configuration overlaps an obstacle as placed at t = 0.
    pub goal_in_collision: bool,
    pub plan_status: PlanStatus,
}

impl Default for ExecutionStats {
    fn default() -> Self {
        ExecutionStats {
            plan_time_ms: 0.0,
            replans: 0,
            filter_active_s: 0.0,
            nullspace_pitch_deg: 0.0,
            nullspace_gain_mm: 0.0,
            goal_in_collision: false,
            plan_status: PlanStatus::NotPlanned,
        }
    }
}

/// One obstacle as an executor senses it.
#[derive(Clone)]
pub struct SensedObstacle {
    pub shape: Shape,
    pub bounding_radius: f64,
    /// Centre now; `None` while absent.
    pub position: Option<Vector3<f64>>,
    /// Backward difference of the last two centres (zero until two have been seen).
    pub velocity: Vector3<f64>,
}

/// The obstacles as an executor may see them: current poses and velocities, nothing ahead.
#[derive(Clone)]
pub struct Observation {
    pub obstacles: Vec<SensedObstacle>,
}

impl Observation {
    pub fn new(scene: &Scene) -> Self {
        Observation {
            obstacles: scene
                .obstacles
                .iter()
                .map(|o| SensedObstacle {
                    shape: obstacle_shape(&o.shape),
                    bounding_radius: o.shape.bounding_radius(),
                    position: None,
                    velocity: Vector3::zeros(),
                })
                .collect(),
        }
    }

    /// Senses the obstacles at time `t` (where the world placed them), the velocity from their
    /// pose one step `dt` earlier.
    pub fn sense(&mut self, scene: &Scene, t: f64, dt: f64) {
        for (o, s) in scene.obstacles.iter().zip(&mut self.obstacles) {
            s.position = o.position(t);
            s.velocity = match (s.position, o.position(t - dt)) {
                (Some(now), Some(before)) if t >= dt => (now - before) / dt,
                _ => Vector3::zeros(),
            };
        }
    }

    /// Whether any obstacle moved between the last two poses.
    pub fn any_moving(&self) -> bool {
        self.obstacles.iter().any(|o| o.velocity.norm() > 0.0)
    }
}

/// Whether any obstacle of `scene` moves or appears: such scenes replan.
pub fn scene_is_dynamic(scene: &Scene) -> bool {
    scene
        .obstacles
        .iter()
        .any(|o| !matches!(o.motion, crate::sim::scenes::motion::Motion::Static))
}

enum Source {
    Direct(Box<DirectSource>),
    Planned(Box<PlannedSource>),
}

/// One episode's executor: a set-point source (the waypoint follower or a planned path),
/// optionally behind the safety filter.
pub struct Commander {
    source: Source,
    filter: Option<SafetyFilter>,
    goal: Joints,
    stats: ExecutionStats,
}

/// What the executor needs to know about the episode.
pub struct EpisodeSetup<'a> {
    pub chain: &'a ArmChain,
    /// The robot's exact solver (the `nullspace` executor's branches).
    pub exact: &'a ExactIk,
    pub scene: &'a Scene,
    /// The solver's answers for the waypoints, clamped into the joint limits (last = goal).
    pub targets: Vec<Joints>,
    pub timeout: f64,
    pub servo: &'a ServoConfig,
    /// The obstacles at t = 0.
    pub observation: &'a Observation,
}

impl Commander {
    pub fn new(cfg: &ExecutorConfig, setup: EpisodeSetup) -> Result<Self> {
        let kind = cfg.kind;
        let geometry = cfg.geometry.as_ref().map(|g| g.0.clone());
        let need = || {
            geometry.clone().ok_or_else(|| {
                Error::Invalid(format!(
                    "executor `{}` needs the arm's geometry (build the simulation with SimContext)",
                    kind.name()
                ))
            })
        };
        let mut stats = ExecutionStats::default();
        let mut targets = setup.targets;
        let Some(&solver_goal) = targets.last() else {
            return Err(Error::Invalid(
                "an episode needs at least one waypoint".into(),
            ));
        };
        if let Some(g) = &geometry {
            stats.goal_in_collision =
                filter::clearance(setup.chain, g, setup.observation, &solver_goal) < 0.0;
        }
        if kind == Executor::Nullspace {
            let g = need()?;
            let from = match targets.len() {
                1 => setup.scene.start,
                n => targets[n - 2],
            };
            let approach =
                branches::Approach::within(from, setup.servo.max_velocity, setup.timeout);
            let refined = nullspace::refine(
                setup.chain,
                &g,
                setup.observation,
                setup.exact,
                &approach,
                &solver_goal,
                &cfg.nullspace,
            );
            stats.nullspace_pitch_deg = refined.family_change.to_degrees();
            stats.nullspace_gain_mm = refined.clearance_gain * 1000.0;
            *targets.last_mut().expect("checked above") = refined.joints;
        }
        let goal = *targets.last().expect("checked above");
        let start = setup.scene.start;
        let source = if kind.planned() && !stats.goal_in_collision {
            let g = need()?;
            let mut planned =
                PlannedSource::new(cfg, setup.chain, g, setup.scene, goal, setup.servo);
            let status = planned.initial_plan(setup.observation);
            stats.plan_status = status;
            if status == PlanStatus::Planned {
                Source::Planned(Box::new(planned))
            } else {
                stats.plan_time_ms = planned.plan_time_ms;
                Source::Direct(Box::new(DirectSource::new(
                    start,
                    targets,
                    setup.timeout,
                    setup.servo,
                )))
            }
        } else {
            if kind.planned() {
                stats.plan_status = PlanStatus::GoalInCollision;
            }
            Source::Direct(Box::new(DirectSource::new(
                start,
                targets,
                setup.timeout,
                setup.servo,
            )))
        };
        let filter = if kind.filtered() {
            Some(SafetyFilter::new(setup.chain, need()?, start, &cfg.filter))
        } else {
            None
        };
        Ok(Commander {
            source,
            filter,
            goal,
            stats,
        })
    }

    /// The set-point and its velocity for the next step, given the measured joints `q` and the
    /// obstacles as sensed now.
    pub fn update(
        &mut self,
        q: &Joints,
        observation: &Observation,
        dt: f64,
        servo: &ServoConfig,
    ) -> (Joints, Joints) {
        let (sp, sv) = match &mut self.source {
            Source::Direct(d) => d.update(q, dt, servo),
            Source::Planned(p) => p.update(q, observation, dt),
        };
        match &mut self.filter {
            Some(f) => f.filter(observation, &sp, dt, servo.max_velocity),
            None => (sp, sv),
        }
    }

    /// Every set-point has been issued: the last one is the goal.
    pub fn finished(&self) -> bool {
        let source = match &self.source {
            Source::Direct(d) => d.finished(),
            Source::Planned(p) => p.finished(),
        };
        source
            && self
                .filter
                .as_ref()
                .is_none_or(|f| f.setpoint() == self.goal)
    }

    pub fn goal(&self) -> Joints {
        self.goal
    }

    /// The timed joint path the executor follows now (`None` unless it follows a plan).
    pub fn current_path(&self) -> Option<&[(f64, Joints)]> {
        match &self.source {
            Source::Planned(p) => Some(p.path()),
            Source::Direct(_) => None,
        }
    }

    /// Whether the safety filter modified the last update's command (false without a filter).
    pub fn filter_active(&self) -> bool {
        self.filter.as_ref().is_some_and(|f| f.last_modified())
    }

    pub fn stats(&self) -> ExecutionStats {
        let mut s = self.stats.clone();
        if let Source::Planned(p) = &self.source {
            s.plan_time_ms = p.plan_time_ms;
            s.replans = p.replans;
        }
        if let Some(f) = &self.filter {
            s.filter_active_s = f.active_time;
        }
        s
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_round_trip_and_unknown_names_fail() {
        for e in Executor::ALL {
            assert_eq!(Executor::parse(e.name()).unwrap(), e);
        }
        let err = Executor::parse("teleport").unwrap_err().to_string();
        assert!(
            err.contains("teleport") && err.contains("planned+filtered"),
            "{err}"
        );
        assert!(Executor::PlannedFiltered.planned() && Executor::PlannedFiltered.filtered());
        assert!(!Executor::Nullspace.planned() && !Executor::Direct.filtered());
    }
}
