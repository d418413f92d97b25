//! The end effector's path from the start pose to the target, as poses the arm can take, and the
//! timing the executor gives it when an exact IK solves every waypoint.
//!
//! An arm with a full-pose workspace (6 or more joints) takes the straight line: position linear,
//! orientation slerped. The 4-DoF OpenManipulator-X cannot:
//! its orientation is a yaw about the base axis times a pitch in the arm's plane, so a
//! slerp between two of them leaves that family (it rolls) and its waypoints are unreachable.
//! Waypoints instead move the position linearly, turn the yaw with the waypoint's azimuth and the
//! pitch linearly; when even that leaves the workspace (a waypoint out of reach, or start and
//! target on opposite yaw branches) the path falls back to joint-space interpolation towards the
//! analytic solution of the target, whose forward kinematics is reachable by construction. Any
//! arm falls back to that joint-space line when its exact IK cannot reach a waypoint.
use crate::kinematics::{canonical_quaternion, ArmChain, Joints, Pose};
use crate::sim::scenes::scene::Scene;
use crate::sim::scenes::timed_clearance::TimedPath;
use crate::sim::servo::{ServoConfig, WaypointFollower};
use crate::solvers::{ExactIk, IkStatus};
use nalgebra::{UnitQuaternion, Vector3};
use std::f64::consts::PI;

/// How the waypoints were interpolated.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum WaypointPlan {
    /// Position linear; the orientation slerped, or for the 4-DoF arm the yaw following the
    /// azimuth and the pitch linear.
    Cartesian,
    /// Forward kinematics of a joint-space line to the target's analytic solution.
    JointSpace,
}

fn wrap(a: f64) -> f64 {
    (a + PI).rem_euclid(2.0 * PI) - PI
}

/// The arm-plane description of a pose: azimuth of its position about the base axis, whether the
/// tool faces along it (false: the arm reaches back over its base), and the tool pitch in the
/// plane of the yaw.
fn arm_terms(chain: &ArmChain, pose: &Pose) -> (f64, bool, f64) {
    let axis = chain.joint_origin(0).0.translation.vector;
    let rel = pose.position - axis;
    let y_axis = pose.orientation * Vector3::y();
    let azimuth = if rel.x * rel.x + rel.y * rel.y > 1e-24 {
        rel.y.atan2(rel.x)
    } else {
        (-y_axis.x).atan2(y_axis.y)
    };
    let facing = -azimuth.sin() * y_axis.x + azimuth.cos() * y_axis.y >= 0.0;
    let yaw = if facing { azimuth } else { wrap(azimuth + PI) };
    let x_axis = pose.orientation * Vector3::x();
    let pitch = (-x_axis.z).atan2(x_axis.x * yaw.cos() + x_axis.y * yaw.sin());
    (azimuth, facing, pitch)
}

fn cartesian_waypoints(chain: &ArmChain, from: &Pose, to: &Pose, k: usize) -> Option<Vec<Pose>> {
    let axis = chain.joint_origin(0).0.translation.vector;
    let (_, facing_from, pitch_from) = arm_terms(chain, from);
    let (_, facing_to, pitch_to) = arm_terms(chain, to);
    if facing_from != facing_to {
        return None;
    }
    let turn = wrap(pitch_to - pitch_from);
    let poses = (1..k)
        .map(|i| {
            let u = i as f64 / k as f64;
            let position = from.position.lerp(&to.position, u);
            let rel = position - axis;
            let azimuth = rel.y.atan2(rel.x);
            let yaw = if facing_to {
                azimuth
            } else {
                wrap(azimuth + PI)
            };
            let orientation = UnitQuaternion::from_axis_angle(&Vector3::z_axis(), yaw)
                * UnitQuaternion::from_axis_angle(&Vector3::y_axis(), pitch_from + turn * u);
            Pose {
                position,
                orientation: canonical_quaternion(orientation),
            }
        })
        .chain(std::iter::once(*to))
        .collect();
    Some(poses)
}

/// Position linear and orientation slerped: the line of an arm that can take any orientation.
fn slerp_waypoints(from: &Pose, to: &Pose, k: usize) -> Vec<Pose> {
    (1..k)
        .map(|i| {
            let u = i as f64 / k as f64;
            Pose {
                position: from.position.lerp(&to.position, u),
                orientation: canonical_quaternion(from.orientation.slerp(&to.orientation, u)),
            }
        })
        .chain(std::iter::once(*to))
        .collect()
}

/// K waypoints from the start pose to the target, the last one exactly the target, and how they
/// were made. `ik` is the exact solver that decides reachability.
pub fn plan_waypoints_with(ik: &ExactIk, scene: &Scene, k: usize) -> (Vec<Pose>, WaypointPlan) {
    waypoints_between(ik, &scene.start, &scene.target, k)
}

/// `plan_waypoints_with` for a start configuration and target not (yet) in a scene.
pub fn waypoints_between(
    ik: &ExactIk,
    start: &Joints,
    target: &Pose,
    k: usize,
) -> (Vec<Pose>, WaypointPlan) {
    let chain = ik.chain();
    let from = chain.fk(start);
    let line = match ik.analytic() {
        Some(_) => cartesian_waypoints(chain, &from, target, k),
        None => Some(slerp_waypoints(&from, target, k)),
    };
    if let Some(poses) = line {
        if poses.iter().all(|p| ik.solve_one(p).status == IkStatus::Ok) {
            return (poses, WaypointPlan::Cartesian);
        }
    }
    let goal = ik.solve_one(target).joints;
    let poses = (1..k)
        .map(|i| {
            let u = i as f64 / k as f64;
            chain.fk(&start.zip_map(&goal, |s, g| s + (g - s) * u))
        })
        .chain(std::iter::once(*target))
        .collect();
    (poses, WaypointPlan::JointSpace)
}

/// The joint targets an exact IK gives the executor for `waypoints` from `start` (clamped into
/// the limits, as the runner clamps every solver's output; see [`ExactIk::solve_path`]).
pub fn exact_targets(ik: &ExactIk, start: &Joints, waypoints: &[Pose]) -> Vec<Joints> {
    let chain = ik.chain();
    ik.solve_path(start, waypoints)
        .iter()
        .map(|s| chain.clamp(&s.joints))
        .collect()
}

/// The configuration of a timed path at time `t` (its end after it ends).
pub fn path_at(path: &[(f64, Joints)], t: f64) -> Joints {
    let i = path.partition_point(|(ti, _)| *ti < t);
    match i {
        0 => path[0].1,
        i if i >= path.len() => path[path.len() - 1].1,
        i => {
            let (a, b) = (&path[i - 1], &path[i]);
            let u = (t - a.0) / (b.0 - a.0);
            a.1.zip_map(&b.1, |a, b| a + (b - a) * u)
        }
    }
}

/// Waypoints the exact IK cannot reach (within the joint limits).
pub fn unreachable_waypoints(ik: &ExactIk, waypoints: &[Pose]) -> usize {
    waypoints
        .iter()
        .filter(|p| ik.solve_one(p).status != IkStatus::Ok)
        .count()
}

/// The set-point trajectory the follower produces for `targets` when the arm tracks it exactly:
/// one point per physics step until the last waypoint is reached, or the timeout.
pub fn executor_path(
    start: Joints,
    targets: Vec<Joints>,
    servo: &ServoConfig,
    dt: f64,
    timeout: f64,
) -> (TimedPath, bool) {
    let mut follower = WaypointFollower::new(start, targets, timeout, servo);
    let mut q = start;
    let mut path = vec![(0.0, q)];
    let max_steps = (timeout / dt).ceil() as usize;
    for step in 1..=max_steps {
        let (sp, _) = follower.update(&q, dt, servo);
        q = sp;
        path.push((step as f64 * dt, q));
        if follower.on_last() && follower.setpoint_reached() {
            return (path, true);
        }
    }
    (path, false)
}
