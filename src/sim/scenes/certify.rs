//! Feasibility certificates: evidence, computed by the generator and independent of any solver
//! under test, that a scene's goal can be held and reached without touching an obstacle.
//!
//! - Goal: every IK branch of the target within the joint limits, the whole arm (fingers
//!   included) against every obstacle from the branch's earliest arrival (the slowest joint at
//!   the servo speed limit) to the horizon. `goal_clearance_mm` is the best branch's minimum.
//! - Path: first the path today's executor takes with an exact IK (the waypoints solved by the
//!   analytic solver, timed by the follower) — `straight_path_free` — else an RRT-Connect path
//!   in joint space to a clear goal branch, timed at the servo speed limit. Both are checked
//!   continuously against the obstacles' motion at the times the arm gets there.
use crate::kinematics::{ArmChain, Joints};
use crate::sim::geometry::ArmGeometry;
use crate::sim::planner::{plan_path, time_path_for, PlannerConfig};
use crate::sim::scenes::certificate::{Certificate, ReferencePath, Stratum};
use crate::sim::scenes::scene::Scene;
use crate::sim::scenes::timed_clearance::ClearanceProbe;
use crate::sim::scenes::waypoints::{exact_targets, executor_path, plan_waypoints_with};
use crate::sim::servo::ServoConfig;
use crate::solvers::ExactIk;

/// Which path certifies that the goal can be reached.
#[derive(Debug, Clone)]
pub struct CertConfig {
    /// Required goal clearance (m).
    pub goal_margin: f64,
    /// Required path clearance (m).
    pub path_margin: f64,
    /// Reference clearance below which a scene is `narrow` (m).
    pub narrow_below: f64,
    /// End of the goal hold window (s): the episode timeout.
    pub horizon: f64,
    /// The executor the straight path reproduces: waypoints K, physics step, servo and follower.
    pub waypoints: usize,
    pub dt: f64,
    pub servo: ServoConfig,
    pub planner: PlannerConfig,
    /// Self-clearance the straight path must keep (m), so that the servos' lag behind it does
    /// not bring the arm into itself. `None` on the OpenManipulator-X: its scenes were certified
    /// with a check that could not fail (a distance is never below 0), and stay as they are.
    pub self_margin: Option<f64>,
    /// The straight path must arrive this long before the horizon (s), for the servos' lag
    /// (0 on the OpenManipulator-X, as its scenes were certified).
    pub arrival_slack: f64,
}

impl CertConfig {
    /// The defaults of the issue, with the executor of `SimConfig::new`.
    pub fn for_chain(chain: &ArmChain) -> Self {
        CertConfig {
            goal_margin: 0.010,
            path_margin: 0.005,
            narrow_below: 0.020,
            horizon: 3.0,
            waypoints: 20,
            dt: 1.0 / 240.0,
            servo: ServoConfig::for_chain(chain),
            planner: PlannerConfig::default(),
            self_margin: None,
            arrival_slack: 0.0,
        }
    }
}

/// Minimum clearances are exact below this (m); above, any value ≥ it may be reported.
const EXACT_BELOW: f64 = 0.05;

#[derive(Clone)]
pub struct Certifier {
    pub chain: ArmChain,
    pub geometry: ArmGeometry,
    pub ik: ExactIk,
    pub config: CertConfig,
}

impl Certifier {
    /// `ik`: the robot's exact solver (its chain is the certifier's).
    pub fn new(ik: ExactIk, geometry: ArmGeometry, config: CertConfig) -> Self {
        Certifier {
            chain: ik.chain().clone(),
            geometry,
            ik,
            config,
        }
    }

    /// When the slowest joint, at the servo speed limit, first gets from `start` to `goal` (s).
    fn earliest_arrival(&self, start: &Joints, goal: &Joints) -> f64 {
        (0..start.len())
            .map(|k| (goal[k] - start[k]).abs())
            .fold(0.0, f64::max)
            / self.config.servo.max_velocity
    }

    /// Minimum clearance of the goal configuration `q` from its earliest arrival to the horizon.
    fn goal_clearance(&self, probe: &ClearanceProbe, start: &Joints, q: &Joints) -> f64 {
        let t0 = self.earliest_arrival(start, q).min(self.config.horizon);
        probe.min_over_time(q, t0, self.config.horizon, EXACT_BELOW, f64::NEG_INFINITY)
    }

    /// The certificate of `scene` (`redraws` left at 0 for the generator to fill in).
    /// `planner_seed` seeds the RRT; the generator draws it from the scene's stream.
    pub fn certify(&self, scene: &Scene, planner_seed: u64) -> Certificate {
        let c = &self.config;
        let probe = ClearanceProbe::new(&self.chain, &self.geometry, scene);
        let mut branches: Vec<(Joints, f64)> = self
            .ik
            .solve_all(&scene.target)
            .into_iter()
            .map(|q| (q, self.goal_clearance(&probe, &scene.start, &q)))
            .collect();
        branches.sort_by(|a, b| b.1.total_cmp(&a.1));
        let goal_clearance = branches.first().map_or(f64::NEG_INFINITY, |b| b.1);

        // The executor's path with an exact IK.
        let (waypoints, _) = plan_waypoints_with(&self.ik, scene, c.waypoints);
        let targets = exact_targets(&self.ik, &scene.start, &waypoints);
        let straight_goal = *targets.last().expect("at least one waypoint");
        let (path, arrives) = executor_path(scene.start, targets, &c.servo, c.dt, c.horizon);
        let in_time = path
            .last()
            .is_some_and(|(t, _)| *t <= c.horizon - c.arrival_slack);
        let straight_goal_ok = arrives
            && in_time
            && self.goal_clearance(&probe, &scene.start, &straight_goal) >= c.goal_margin;
        let straight_clearance = if straight_goal_ok {
            probe.path_min_clearance(&path, EXACT_BELOW, c.path_margin)
        } else {
            f64::NEG_INFINITY
        };
        // The arm must also clear itself along the path, by `self_margin` (the planner checks
        // the same); without one (the OpenManipulator-X) the path is not checked against itself.
        let self_free = || {
            c.self_margin.is_none_or(|margin| {
                path.iter().all(|(_, q)| {
                    self.geometry
                        .self_clear(&self.geometry.shape_poses(&self.chain, q), margin)
                })
            })
        };
        let straight_path_free =
            straight_goal_ok && straight_clearance >= c.path_margin && self_free();

        let (reference_path, reference_clearance) = if straight_path_free {
            (ReferencePath::Straight, straight_clearance)
        } else {
            self.planned(&probe, scene, &branches, planner_seed)
                .map_or((ReferencePath::None, f64::NAN), |r| {
                    (ReferencePath::Planned, r)
                })
        };
        let feasible = goal_clearance >= c.goal_margin && reference_path != ReferencePath::None;
        let stratum = if !feasible {
            Stratum::Infeasible
        } else if reference_clearance < c.narrow_below {
            Stratum::Narrow
        } else if straight_path_free {
            Stratum::Straight
        } else {
            Stratum::Detour
        };
        Certificate {
            goal_clearance_mm: goal_clearance * 1000.0,
            straight_path_free,
            reference_path,
            reference_clearance_mm: reference_clearance * 1000.0,
            stratum,
            redraws: 0,
            feasible,
        }
    }

    /// A planned path to the clearest goal branch that admits one: its minimum clearance (m).
    /// Planned first with the `narrow_below` clearance, so that `narrow` means no roomy path was
    /// found (a path planned and shortcut at the bare margin hugs the obstacles), then with the
    /// path margin.
    fn planned(
        &self,
        probe: &ClearanceProbe,
        scene: &Scene,
        branches: &[(Joints, f64)],
        seed: u64,
    ) -> Option<f64> {
        let c = &self.config;
        for (tier, (clearance, planner)) in
            [(c.narrow_below, &c.planner), (c.path_margin, &c.planner)]
                .into_iter()
                .enumerate()
        {
            for (i, (goal, goal_clearance)) in branches.iter().enumerate() {
                if *goal_clearance < c.goal_margin {
                    break;
                }
                let Some(path) = plan_path(
                    &self.chain,
                    &self.geometry,
                    probe,
                    &scene.start,
                    goal,
                    clearance,
                    c.horizon,
                    planner,
                    seed.wrapping_add((2 * tier + i) as u64),
                ) else {
                    continue;
                };
                let timed = time_path_for(&path, &c.servo);
                if timed.last().is_some_and(|(t, _)| *t > c.horizon) {
                    continue;
                }
                let min = probe.path_min_clearance(&timed, EXACT_BELOW, c.path_margin);
                if min >= c.path_margin {
                    return Some(min);
                }
            }
        }
        None
    }
}
