//! Scene generation (the paper's Algorithm 9, scaled to the OpenManipulator-X, reach 0.45 m;
//! every length scales with another arm's reach, so its scenes are the same scenes enlarged).
//! A scene is a pure function of (suite, master seed, index): its random stream is
//! `rng_for(seed, suite stream label, index)`, so any scene can be regenerated alone.
//!
//! Every scene carries a feasibility certificate (`certificate.rs`). The unfiltered suites are the
//! original draws, certified but kept whatever the verdict. The default suites redraw infeasible
//! candidates from the same stream, and make the dynamic patterns avoidable: each obstacle must
//! clear the goal configuration by the goal margin at every time, an appearing obstacle must clear
//! the arm on the executor's path at the instant it appears, and closing passages end at least as
//! wide as the arm plus the path margin on both sides.
use crate::error::{Error, Result};
use crate::kinematics::{ArmChain, Joints, Pose};
use crate::sim::distance::signed_distance;
use crate::sim::geometry::{obstacle_shape, ArmGeometry};
use crate::sim::scenes::certificate::Certificate;
use crate::sim::scenes::certify::{CertConfig, Certifier};
use crate::sim::scenes::motion::{Glide, Motion};
use crate::sim::scenes::scene::{Obstacle, ObstacleShape, Scene, Suite};
use crate::sim::scenes::timed_clearance::{ClearanceProbe, TimedPath};
use crate::sim::scenes::waypoints::{exact_targets, executor_path, path_at, waypoints_between};
use crate::sim::servo::ServoConfig;
use crate::solvers::{ExactIk, IkStatus};
use crate::util::seed::rng_for;
use nalgebra::{Isometry3, Vector3};
use rand::Rng;
use rand_chacha::ChaCha8Rng;
use std::f64::consts::{PI, TAU};

#[derive(Debug, Clone)]
pub struct GenConfig {
    pub obstacles: (usize, usize),
    /// Obstacle size range (m): sphere/capsule radius, box half-extent.
    pub radius: (f64, f64),
    /// Smallest horizontal distance of an obstacle centre from the base (joint 1) axis (m).
    pub min_axis_distance: f64,
    /// Target distance from the base origin (m).
    pub target_distance: (f64, f64),
    /// Smallest surface distance between the target and any obstacle (m).
    pub target_margin: f64,
    /// Smallest distance between the start configuration and any obstacle present at t = 0 (m).
    pub start_margin: f64,
    /// Times over which moving obstacles must respect `target_margin` (s).
    pub horizon: f64,
    /// Default suites: the narrowest end gap of a closing passage (m): the widest link (53 mm)
    /// plus the path margin on either side.
    pub passage_min_gap: f64,
    /// Default suites: candidates drawn per scene before giving up.
    pub max_draws: u32,
    /// The arm's reach over the OpenManipulator-X's ([`reach`] / [`OMX_REACH`]): the lengths
    /// above are already scaled by it; the generator scales its own placement constants by it.
    pub scale: f64,
    /// The checks added after the OpenManipulator-X's reference scenes were drawn (off for it,
    /// so `results/reference/` stays reproducible; see [`GenConfig::for_chain`]): a target only
    /// when the exact solver's goal keeps the start's self-clearance margin; a straight path only
    /// when it keeps that margin too and arrives 2 × [`LAG_WINDOW`] before the horizon; an
    /// appearing obstacle only where the arm is clear of it over the [`LAG_WINDOW`] of the exact
    /// path before it appears (the servos lag that path).
    pub strict: bool,
}

/// The OpenManipulator-X's [`reach`] (m), at which every length here was tuned (a test checks
/// the value against the shipped URDF).
pub const OMX_REACH: f64 = 0.4503941146056696;

/// Samples of [`reach`].
const REACH_SAMPLES: u64 = 4096;

/// The arm's reach (m): the largest distance of the tool point from the base origin over
/// `REACH_SAMPLES` configurations drawn uniformly within the limits (ChaCha8, seed 0).
pub fn reach(chain: &ArmChain) -> f64 {
    let mut rng = rand::SeedableRng::seed_from_u64(0);
    let rng: &mut ChaCha8Rng = &mut rng;
    (0..REACH_SAMPLES)
        .map(|_| {
            let q = Joints::from_fn(chain.dof(), |k| {
                rng.random_range(chain.lower[k]..=chain.upper[k])
            });
            chain.fk(&q).position.norm()
        })
        .fold(0.0, f64::max)
}

impl GenConfig {
    /// The defaults with every length multiplied by `scale`.
    pub fn scaled(scale: f64) -> Self {
        let d = GenConfig::default();
        let s = |(a, b): (f64, f64)| (a * scale, b * scale);
        GenConfig {
            radius: s(d.radius),
            min_axis_distance: d.min_axis_distance * scale,
            target_distance: s(d.target_distance),
            target_margin: d.target_margin * scale,
            start_margin: d.start_margin * scale,
            passage_min_gap: d.passage_min_gap * scale,
            scale,
            ..d
        }
    }

    /// The defaults scaled to `chain`'s reach, for a robot whose exact solver is `exact`. The
    /// OpenManipulator-X's scenes (its closed form) keep the goals they had before the goal's
    /// self-clearance was checked, so `results/reference/` stays reproducible: 51 of its first
    /// 1,000 static scenes would change (docs/findings.md, "Goals touching the arm itself").
    pub fn for_chain(chain: &ArmChain, exact: &ExactIk) -> Self {
        GenConfig {
            strict: !exact.is_paper_arm(),
            ..Self::scaled(reach(chain) / OMX_REACH)
        }
    }
}

impl Default for GenConfig {
    fn default() -> Self {
        GenConfig {
            obstacles: (2, 5),
            radius: (0.018, 0.048),
            min_axis_distance: 0.09,
            target_distance: (0.18, 0.30),
            target_margin: 0.018,
            start_margin: 0.01,
            horizon: 3.0,
            passage_min_gap: 0.063,
            max_draws: 200,
            scale: 1.0,
            strict: true,
        }
    }
}

#[derive(Clone)]
pub struct SceneGenerator {
    pub chain: ArmChain,
    pub geometry: ArmGeometry,
    ik: ExactIk,
    pub config: GenConfig,
    pub certifier: Certifier,
}

/// What the default suites check each obstacle against: the goal configuration the executor
/// ends in with an exact IK, and the executor's timed path (for appearing obstacles).
struct AvoidableChecks {
    goal: Joints,
    path: TimedPath,
}

const MAX_ATTEMPTS: usize = 2000;

/// How far the arm may lag the exact path when an obstacle appears (s): the follower's waypoint
/// budget. Checked at `LAG_STEPS` + 1 evenly spaced times.
pub const LAG_WINDOW: f64 = 0.25;
const LAG_STEPS: usize = 10;

/// The arm's clearance from itself at the start (and, off the OpenManipulator-X, at the goal and
/// along a straight path), at the OpenManipulator-X's scale (m).
const SELF_MARGIN: f64 = 0.003;

impl SceneGenerator {
    /// `ik`: the robot's exact solver (its chain is the generator's).
    pub fn new(ik: ExactIk, geometry: ArmGeometry, config: GenConfig) -> Self {
        let chain = ik.chain().clone();
        let mut cert = CertConfig::for_chain(&chain);
        cert.servo = ServoConfig::for_arm(&chain, &ik);
        cert.horizon = config.horizon;
        cert.goal_margin *= config.scale;
        cert.path_margin *= config.scale;
        cert.narrow_below *= config.scale;
        if config.strict {
            cert.self_margin = Some(SELF_MARGIN * config.scale);
            cert.arrival_slack = 2.0 * LAG_WINDOW;
        }
        let certifier = Certifier::new(ik.clone(), geometry.clone(), cert);
        SceneGenerator {
            chain,
            geometry,
            ik,
            config,
            certifier,
        }
    }

    /// The robot's exact solver, which decides reachability and certifies scenes.
    pub fn exact(&self) -> &ExactIk {
        &self.ik
    }

    fn uniform_joints(&self, rng: &mut ChaCha8Rng, shrink: f64) -> Joints {
        Joints::from_fn(self.chain.dof(), |k| {
            let mid = 0.5 * (self.chain.lower[k] + self.chain.upper[k]);
            let half = 0.5 * (self.chain.upper[k] - self.chain.lower[k]) * shrink;
            rng.random_range(mid - half..=mid + half)
        })
    }

    fn sample_target(&self, rng: &mut ChaCha8Rng) -> Option<Pose> {
        let (lo, hi) = self.config.target_distance;
        let c = self.config.scale;
        for _ in 0..MAX_ATTEMPTS {
            let q = self.uniform_joints(rng, 1.0);
            let pose = self.chain.fk(&q);
            let r = pose.position.norm();
            // Above the table plane, inside the distance band, and reachable by the reference
            // solver in a configuration clear of itself (the goal the executor ends in: on an
            // arm with several branches, the one it picks may touch itself where `q` does not).
            if pose.position.z < 0.02 * c || r < lo || r > hi {
                continue;
            }
            let goal = self.ik.solve_one(&pose);
            let clear = !self.config.strict || self.self_clear(&goal.joints);
            if goal.status == IkStatus::Ok && clear {
                return Some(pose);
            }
        }
        None
    }

    /// Whether the arm at `q` keeps the start's self-clearance margin.
    fn self_clear(&self, q: &Joints) -> bool {
        let poses = self.geometry.shape_poses(&self.chain, q);
        self.geometry.self_clearance(&poses) > SELF_MARGIN * self.config.scale
    }

    fn sample_start(&self, rng: &mut ChaCha8Rng) -> Option<(Joints, Vec<Isometry3<f64>>)> {
        let c = self.config.scale;
        for _ in 0..MAX_ATTEMPTS {
            let q = self.uniform_joints(rng, 0.6);
            let ee = self.chain.fk(&q).position;
            if ee.z < 0.05 * c || ee.norm() < 0.12 * c {
                continue;
            }
            let poses = self.geometry.shape_poses(&self.chain, &q);
            if self.geometry.self_clearance(&poses) > SELF_MARGIN * c {
                return Some((q, poses));
            }
        }
        None
    }

    fn sample_shape(&self, rng: &mut ChaCha8Rng) -> ObstacleShape {
        let (lo, hi) = self.config.radius;
        match rng.random_range(0..3) {
            0 => ObstacleShape::Sphere {
                radius: rng.random_range(lo..=hi),
            },
            1 => ObstacleShape::Box {
                half_extents: [0, 1, 2].map(|_| rng.random_range(lo..=hi)),
            },
            _ => ObstacleShape::Capsule {
                half_height: rng.random_range(lo..=hi),
                radius: rng.random_range(lo..=hi),
            },
        }
    }

    /// A point near the end effector's straight path (obstacles there are in the solver's way).
    fn near_path(
        &self,
        rng: &mut ChaCha8Rng,
        a: &Vector3<f64>,
        b: &Vector3<f64>,
        spread: f64,
    ) -> Vector3<f64> {
        let u = rng.random_range(0.25..=0.75);
        let off = Vector3::new(
            rng.random_range(-1.0..=1.0),
            rng.random_range(-1.0..=1.0),
            rng.random_range(-1.0..=1.0),
        );
        a.lerp(b, u) + off * spread
    }

    fn in_workspace(&self, rng: &mut ChaCha8Rng) -> Vector3<f64> {
        let c = self.config.scale;
        let r = rng.random_range(self.config.min_axis_distance..=0.34 * c);
        let a = rng.random_range(-PI..PI);
        Vector3::new(
            r * a.cos(),
            r * a.sin(),
            rng.random_range(0.02 * c..=0.32 * c),
        )
    }

    fn motion(
        &self,
        rng: &mut ChaCha8Rng,
        base: &Vector3<f64>,
        path: (&Vector3<f64>, &Vector3<f64>),
    ) -> Motion {
        let c = self.config.scale;
        let towards_axis = {
            let h = Vector3::new(base.x, base.y, 0.0);
            let n = h.norm().max(1e-9);
            base - h / n * rng.random_range(0.03 * c..=0.08 * c)
        };
        match rng.random_range(0..5) {
            0 => Motion::Approach(Glide {
                to: towards_axis,
                start: rng.random_range(0.0..=0.8),
                duration: rng.random_range(0.5..=1.5),
            }),
            1 => Motion::Appear {
                at: rng.random_range(0.2..=1.0),
            },
            2 => Motion::Perturb {
                amplitude: rng.random_range(0.003 * c..=0.012 * c),
                frequency: [0, 1, 2].map(|_| rng.random_range(0.3..=1.5)),
                phase: [0, 1, 2].map(|_| rng.random_range(0.0..TAU)),
            },
            3 => {
                let d = (path.1 - path.0).normalize() * rng.random_range(0.04 * c..=0.10 * c);
                Motion::LinearPatrol {
                    to: base + d,
                    period: rng.random_range(1.0..=3.0),
                    phase: rng.random_range(0.0..1.0),
                }
            }
            _ => Motion::CircularPatrol {
                radius: rng.random_range(0.02 * c..=0.05 * c),
                period: rng.random_range(1.5..=4.0),
                phase: rng.random_range(0.0..1.0),
            },
        }
    }

    /// Checks one obstacle against the placement rules at every sampled time of the horizon.
    fn admissible(
        &self,
        o: &Obstacle,
        target: &Vector3<f64>,
        start_poses: &[Isometry3<f64>],
        avoidable: Option<&AvoidableChecks>,
    ) -> bool {
        if !self.admissible_original(o, target, start_poses) {
            return false;
        }
        let Some(checks) = avoidable else {
            return true;
        };
        let cert = &self.certifier.config;
        let alone = Scene {
            suite: Suite::Static,
            seed: 0,
            index: 0,
            start: checks.goal,
            target: self.chain.fk(&checks.goal),
            obstacles: vec![o.clone()],
            certificate: Certificate::uncertified(),
        };
        let probe = ClearanceProbe::new(&self.chain, &self.geometry, &alone);
        let goal_margin = cert.goal_margin;
        if probe.min_over_time(
            &checks.goal,
            0.0,
            self.config.horizon,
            goal_margin,
            goal_margin,
        ) < goal_margin
        {
            return false;
        }
        let clear_at = |t: f64, at: f64| probe.clearance(&path_at(&checks.path, t), at);
        match o.motion.appears_at() {
            Some(at) if self.config.strict => (0..=LAG_STEPS).all(|i| {
                let t = (at - LAG_WINDOW * i as f64 / LAG_STEPS as f64).max(0.0);
                clear_at(t, at) >= cert.path_margin
            }),
            Some(at) => clear_at(at, at) >= cert.path_margin,
            None => true,
        }
    }

    /// The placement rules of the original generator.
    fn admissible_original(
        &self,
        o: &Obstacle,
        target: &Vector3<f64>,
        start_poses: &[Isometry3<f64>],
    ) -> bool {
        let c = &self.config;
        let steps = if o.motion == Motion::Static {
            0
        } else {
            (c.horizon / 0.05).ceil() as usize
        };
        let shape = obstacle_shape(&o.shape);
        for i in 0..=steps {
            let t = i as f64 * 0.05;
            let Some(p) = o.position(t) else { continue };
            if (p.x * p.x + p.y * p.y).sqrt() < c.min_axis_distance || p.z < -0.01 * c.scale {
                return false;
            }
            if o.shape.signed_distance(&p, target) < c.target_margin {
                return false;
            }
            if i == 0 {
                let op = Isometry3::translation(p.x, p.y, p.z);
                for (s, sp) in self.geometry.shapes.iter().zip(start_poses) {
                    if signed_distance(sp, &s.shape, &op, &shape) < c.start_margin {
                        return false;
                    }
                }
            }
        }
        true
    }

    /// Scene `index` of `suite`, with its certificate. Unfiltered suites keep the first draw;
    /// the default suites draw again from the same stream until a candidate is feasible.
    pub fn generate(&self, suite: Suite, seed: u64, index: u64) -> Result<Scene> {
        let mut rng = rng_for(seed, suite.stream_label(), index);
        for redraws in 0..self.config.max_draws.max(1) {
            let mut scene = self.draw(suite, seed, index, &mut rng)?;
            let planner_seed: u64 = rng.random();
            let mut certificate = self.certifier.certify(&scene, planner_seed);
            if certificate.feasible || !suite.feasible_only() {
                certificate.redraws = redraws;
                scene.certificate = certificate;
                return Ok(scene);
            }
        }
        Err(Error::Invalid(format!(
            "scene {} #{index} (seed {seed}): no feasible candidate in {} draws",
            suite.name(),
            self.config.max_draws
        )))
    }

    /// The avoidable-pattern checks of the default suites for one (start, target) candidate.
    fn avoidable_checks(&self, start: &Joints, target: &Pose) -> AvoidableChecks {
        let cert = &self.certifier.config;
        let (waypoints, _) = waypoints_between(&self.ik, start, target, cert.waypoints);
        let targets = exact_targets(&self.ik, start, &waypoints);
        let goal = *targets.last().expect("at least one waypoint");
        let (path, _) = executor_path(*start, targets, &cert.servo, cert.dt, cert.horizon);
        AvoidableChecks { goal, path }
    }

    /// One candidate scene (uncertified). For the unfiltered suites this is exactly the original
    /// generator, random draw for random draw.
    fn draw(&self, suite: Suite, seed: u64, index: u64, rng: &mut ChaCha8Rng) -> Result<Scene> {
        let c = self.config.scale;
        let dynamic = suite.is_dynamic();
        let avoidable = suite.feasible_only();
        let fail = |what: &str| {
            Error::Invalid(format!(
                "scene {} #{index} (seed {seed}): could not {what} in {MAX_ATTEMPTS} attempts",
                suite.name()
            ))
        };
        for _ in 0..50 {
            let target = self
                .sample_target(rng)
                .ok_or_else(|| fail("sample a reachable target"))?;
            let (start, start_poses) = self
                .sample_start(rng)
                .ok_or_else(|| fail("sample a collision-free start"))?;
            let ee0 = self.chain.fk(&start).position;
            let checks = avoidable.then(|| self.avoidable_checks(&start, &target));
            let n = rng.random_range(self.config.obstacles.0..=self.config.obstacles.1);
            let mut obstacles: Vec<Obstacle> = Vec::with_capacity(n);
            let mut tries = 0;
            while obstacles.len() < n && tries < 400 {
                tries += 1;
                let shape = self.sample_shape(rng);
                // Half of the obstacles are put near the path, the rest anywhere in the workspace.
                let near = rng.random_bool(0.5);
                let base = if near {
                    self.near_path(rng, &ee0, &target.position, 0.06 * c)
                } else {
                    self.in_workspace(rng)
                };
                let remaining = n - obstacles.len();
                if dynamic && remaining >= 2 && rng.random_bool(0.2) {
                    // (b) two obstacles on either side of the path, closing the gap between them.
                    let mid = self.near_path(rng, &ee0, &target.position, 0.0);
                    let dir = (target.position - ee0).cross(&Vector3::z());
                    let side = if dir.norm() > 1e-9 {
                        dir.normalize()
                    } else {
                        Vector3::x()
                    };
                    let gap = rng.random_range(0.08 * c..=0.14 * c);
                    // Originally the passage could close to 0–40 mm, narrower than the links.
                    let closed = if avoidable {
                        let half = 0.5 * self.config.passage_min_gap;
                        rng.random_range(half..=half + 0.02 * c)
                    } else {
                        rng.random_range(0.0..=0.02 * c)
                    };
                    let (start_t, dur) = (rng.random_range(0.0..=0.6), rng.random_range(0.6..=1.5));
                    let pair = [1.0, -1.0].map(|s: f64| Obstacle {
                        shape,
                        base: mid + side * (s * (gap + shape.bounding_radius())),
                        motion: Motion::ClosePassage(Glide {
                            to: mid + side * (s * (closed + shape.bounding_radius())),
                            start: start_t,
                            duration: dur,
                        }),
                    });
                    if pair.iter().all(|o| {
                        self.admissible(o, &target.position, &start_poses, checks.as_ref())
                    }) {
                        obstacles.extend(pair);
                    }
                    continue;
                }
                let motion = if dynamic {
                    self.motion(rng, &base, (&ee0, &target.position))
                } else {
                    Motion::Static
                };
                // (c) a sudden obstacle is placed right on the path, where it is most disruptive.
                let base = if matches!(motion, Motion::Appear { .. }) {
                    self.near_path(rng, &ee0, &target.position, 0.0)
                } else {
                    base
                };
                let o = Obstacle {
                    shape,
                    base,
                    motion,
                };
                if self.admissible(&o, &target.position, &start_poses, checks.as_ref()) {
                    obstacles.push(o);
                }
            }
            if obstacles.len() == n {
                return Ok(Scene {
                    suite,
                    seed,
                    index,
                    start,
                    target,
                    obstacles,
                    certificate: Certificate::uncertified(),
                });
            }
        }
        Err(fail("place the obstacles"))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The constant every length was scaled from is the shipped arm's measured reach, so the
    /// OpenManipulator-X's scale is exactly 1 (and its scenes are the unscaled ones).
    #[test]
    fn omx_reach_constant_is_the_shipped_arms_reach() {
        let model = crate::robot::default_robot().unwrap();
        let chain = ArmChain::from_model(&model, crate::sim::arm::GRIPPER_OPEN).unwrap();
        let r = reach(&chain);
        println!("OpenManipulator-X reach {r:?} m");
        assert_eq!(r, OMX_REACH);
        let ctx = crate::sim::SimContext::new(model, None).unwrap();
        assert_eq!(ctx.generator.config.scale, 1.0);
        assert!(!ctx.generator.config.strict);
    }
}
