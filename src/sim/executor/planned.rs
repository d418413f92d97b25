//! `planned`: a seeded RRT-Connect path (openrr's `rrt`, via `sim/planner.rs`: parry validity,
//! continuously checked shortcuts) from the start to the solver's goal configuration, timed at
//! the servo speed limit and followed as a set-point trajectory.
//!
//! The planner sees the obstacles only as sensed now: each present obstacle frozen at its
//! current pose and inflated by the distance its current velocity carries it within
//! `velocity_lookahead`. Static scenes plan once. Scenes with moving or appearing obstacles
//! check the rest of the path against a fresh snapshot at `replan_hz`, and replan from the
//! current set-point when it is blocked (or hold the set-point until a plan is found).
use super::{scene_is_dynamic, ExecutorConfig, Observation};
use crate::kinematics::{ArmChain, Joints};
use crate::sim::geometry::ArmGeometry;
use crate::sim::planner::{plan_path, time_path_for, PlannerConfig};
use crate::sim::scenes::motion::Motion;
use crate::sim::scenes::scene::{Obstacle, ObstacleShape, Scene};
use crate::sim::scenes::timed_clearance::{ClearanceProbe, TimedPath};
use crate::sim::scenes::waypoints::path_at;
use crate::sim::servo::ServoConfig;
use crate::util::seed::{derive, Stream};
use std::sync::Arc;
use std::time::Instant;

/// How the episode's first plan went.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum PlanStatus {
    /// The executor does not plan.
    #[serde(rename = "none")]
    #[default]
    NotPlanned,
    Planned,
    /// No path found: the episode ran `direct` instead.
    Failed,
    /// The solver's goal overlaps an obstacle: not planned, the episode ran `direct`.
    GoalInCollision,
}

impl PlanStatus {
    pub fn as_str(&self) -> &'static str {
        match self {
            PlanStatus::NotPlanned => "none",
            PlanStatus::Planned => "planned",
            PlanStatus::Failed => "failed",
            PlanStatus::GoalInCollision => "goal_in_collision",
        }
    }
}

/// Planning attempts (fresh seeds) per plan before giving up.
const ATTEMPTS: u64 = 3;

/// Sampling rounds per attempt of a replan (dynamic scenes, up to 20 a second): the
/// OpenManipulator-X's budget, whatever the chain's. A replan that fails is retried at the next
/// tick; the chain's full budget there raised the planning time of 200 dynamic Panda episodes
/// from 16.7 to 24.6 s for one more success.
const REPLAN_TRIES: usize = 500;

/// Share of the planning margin the whole timed path must keep when checked continuously (the
/// tree's own edges are checked only at their vertices).
const CHECKED_SHARE: f64 = 0.6;

/// `shape` grown by `by` in every direction (a box by its half extents).
fn inflate(shape: &ObstacleShape, by: f64) -> ObstacleShape {
    match *shape {
        ObstacleShape::Sphere { radius } => ObstacleShape::Sphere {
            radius: radius + by,
        },
        ObstacleShape::Box { half_extents: h } => ObstacleShape::Box {
            half_extents: h.map(|x| x + by),
        },
        ObstacleShape::Capsule {
            half_height,
            radius,
        } => ObstacleShape::Capsule {
            half_height,
            radius: radius + by,
        },
    }
}

/// The scene as sensed now: present obstacles frozen at their current poses, inflated by their
/// velocity over `lookahead`.
pub fn snapshot(scene: &Scene, observation: &Observation, lookahead: f64) -> Scene {
    let obstacles = scene
        .obstacles
        .iter()
        .zip(&observation.obstacles)
        .filter_map(|(o, seen)| {
            Some(Obstacle {
                shape: inflate(&o.shape, seen.velocity.norm() * lookahead),
                base: seen.position?,
                motion: Motion::Static,
            })
        })
        .collect();
    Scene {
        obstacles,
        ..scene.clone()
    }
}

pub struct PlannedSource {
    chain: ArmChain,
    geometry: Arc<ArmGeometry>,
    scene: Scene,
    planner: PlannerConfig,
    plan_margin: f64,
    lookahead: f64,
    goal: Joints,
    dynamic: bool,
    /// Rate of the path checks in dynamic scenes (Hz; 0 = never).
    replan_hz: f64,
    steps: usize,
    seed: u64,
    plans: u64,
    path: TimedPath,
    progress: f64,
    setpoint: Joints,
    /// The last replan failed: hold the set-point until one succeeds.
    holding: bool,
    /// The episode's servo: paths are timed at its speed limit, and the set-point holds while
    /// the arm lags it by more than its hold error.
    servo: ServoConfig,
    pub plan_time_ms: f64,
    pub replans: usize,
}

/// Half a clearance `c` when positive (the margin a path leaving a close configuration can
/// keep), else a millimetre below it (leaving an overlap is allowed, deepening it is not).
fn half(c: f64) -> f64 {
    if c > 0.0 {
        0.5 * c
    } else {
        c - 0.001
    }
}

impl PlannedSource {
    pub fn new(
        cfg: &ExecutorConfig,
        chain: &ArmChain,
        geometry: Arc<ArmGeometry>,
        scene: &Scene,
        goal: Joints,
        servo: &ServoConfig,
    ) -> Self {
        PlannedSource {
            chain: chain.clone(),
            geometry,
            scene: scene.clone(),
            planner: cfg.planner.clone(),
            plan_margin: cfg.plan_margin,
            lookahead: cfg.velocity_lookahead,
            goal,
            dynamic: scene_is_dynamic(scene),
            replan_hz: cfg.replan_hz,
            steps: 0,
            seed: derive(
                scene.seed,
                Stream::Named {
                    label: "executor-planner",
                    index: scene.index,
                },
            ),
            plans: 0,
            path: vec![(0.0, scene.start)],
            progress: 0.0,
            setpoint: scene.start,
            holding: false,
            servo: servo.clone(),
            plan_time_ms: 0.0,
            replans: 0,
        }
    }

    /// A path from `from` to the goal around the obstacles as sensed now, timed at the servo
    /// speed limit; `None` if the goal is blocked now or no path was found.
    fn plan(&mut self, from: &Joints, observation: &Observation) -> Option<TimedPath> {
        let started = Instant::now();
        let mut planner = self.planner.clone();
        if self.steps > 0 {
            planner.max_tries = planner.max_tries.min(REPLAN_TRIES);
        }
        let snap = snapshot(&self.scene, observation, self.lookahead);
        let probe = ClearanceProbe::new(&self.chain, &self.geometry, &snap);
        let goal_clearance = probe.clearance(&self.goal, 0.0);
        let mut found = None;
        if goal_clearance >= 0.0 {
            let margin = self
                .plan_margin
                .min(half(probe.clearance(from, 0.0)))
                .min(half(goal_clearance));
            for _ in 0..ATTEMPTS {
                let seed = self.seed.wrapping_add(self.plans);
                self.plans += 1;
                let Some(path) = plan_path(
                    &self.chain,
                    &self.geometry,
                    &probe,
                    from,
                    &self.goal,
                    margin,
                    0.0,
                    &planner,
                    seed,
                ) else {
                    continue;
                };
                let timed = time_path_for(&path, &self.servo);
                // The tree's own edges are checked only at its vertices: check the whole path.
                let floor = if margin > 0.0 {
                    CHECKED_SHARE * margin
                } else {
                    margin
                };
                if probe.path_min_clearance(&timed, 0.05, floor) >= floor {
                    found = Some(timed);
                    break;
                }
            }
        }
        self.plan_time_ms += started.elapsed().as_secs_f64() * 1000.0;
        found
    }

    /// Plans from the start with the obstacles at t = 0.
    pub fn initial_plan(&mut self, observation: &Observation) -> PlanStatus {
        let start = self.setpoint;
        match self.plan(&start, observation) {
            Some(path) => {
                self.path = path;
                PlanStatus::Planned
            }
            None => PlanStatus::Failed,
        }
    }

    /// The rest of the current path from the set-point, its times starting at 0.
    fn remaining(&self) -> TimedPath {
        let mut out = vec![(0.0, self.setpoint)];
        out.extend(
            self.path
                .iter()
                .filter(|(t, _)| *t > self.progress)
                .map(|(t, q)| (t - self.progress, *q)),
        );
        out
    }

    fn blocked(&self, observation: &Observation) -> bool {
        let snap = snapshot(&self.scene, observation, self.lookahead);
        let probe = ClearanceProbe::new(&self.chain, &self.geometry, &snap);
        probe.path_min_clearance(&self.remaining(), 0.05, 0.0) < 0.0
    }

    pub fn update(&mut self, q: &Joints, observation: &Observation, dt: f64) -> (Joints, Joints) {
        self.steps += 1;
        let every = ((1.0 / (self.replan_hz * dt)).round() as usize).max(1);
        let tick = self.dynamic && self.replan_hz > 0.0 && self.steps.is_multiple_of(every);
        if tick && (self.holding || self.blocked(observation)) {
            self.replans += 1;
            let from = self.setpoint;
            match self.plan(&from, observation) {
                Some(path) => {
                    self.path = path;
                    self.progress = 0.0;
                    self.holding = false;
                }
                None => self.holding = true,
            }
        }
        let lagging = (0..q.len()).any(|k| (q[k] - self.setpoint[k]).abs() > self.servo.hold_error);
        if self.holding || lagging {
            return (self.setpoint, Joints::zeros(q.len()));
        }
        self.progress += dt;
        let next = path_at(&self.path, self.progress);
        let v = next.zip_map(&self.setpoint, |n, s| (n - s) / dt);
        self.setpoint = next;
        (self.setpoint, v)
    }

    /// The timed joint path being followed now (the latest successful plan, times from when it
    /// was made).
    pub fn path(&self) -> &[(f64, Joints)] {
        &self.path
    }

    /// The set-point sits on the goal at the end of the path.
    pub fn finished(&self) -> bool {
        !self.holding
            && self.path.last().is_some_and(|(t, _)| self.progress >= *t)
            && self.setpoint == self.goal
    }
}
