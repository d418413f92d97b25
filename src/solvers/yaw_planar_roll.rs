//! The closed form of a 5-DoF "yaw + planar 3-link + roll" arm (the SO-101): joint 1 turns about
//! a fixed axis, joints 2–4 about parallel axes perpendicular to it, joint 5 about the approach
//! axis, perpendicular to those. The target's approach axis fixes the pitch-axis direction (two
//! signs: yaw and yaw + π), the approach angle in the arm's plane fixes the sum of the three
//! pitches, the wrist point then leaves a planar 2-link problem (elbow up or down), and the roll
//! follows from the orientation — four branches.
//!
//! Real descriptions are parallel only to their export precision (the SO-101's Onshape URDF
//! writes π/2 as 1.5708, so its axes are parallel to 4e-6 rad): each closed-form branch is
//! therefore polished by the numerical reference from that seed, and kept only when it converges.
use super::numerical::{wrap_angle, NumericalIk};
use crate::kinematics::{Pose, SerialChain};
use nalgebra::{Isometry3, Translation3, Unit, UnitQuaternion, Vector3};

/// LM steps allowed to polish a seed: a seed of an existing branch (≤ ~1 mm off) converges in a
/// handful; a seed of a branch the target does not have stops here instead of after the
/// numerical reference's full budget.
const POLISH_ITERATIONS: usize = 20;

/// How far from parallel (or perpendicular) the axes may be: the sine of the angle.
const STRUCTURE_TOLERANCE: f64 = 1e-4;

#[derive(Debug, Clone)]
pub struct YawPlanarRoll {
    chain: SerialChain,
    /// Joint 1's axis in the world, and joint 2's axis direction in the world at q1 = 0.
    yaw_axis: Unit<Vector3<f64>>,
    pitch_at_zero: Vector3<f64>,
    /// A basis of the plane of joints 2–4 (normal to joint 2's axis), in joint 2's frame.
    ex: Vector3<f64>,
    ey: Vector3<f64>,
    /// ±1: whether joints 2, 3, 4 turn with or against joint 2's axis.
    sign: [f64; 3],
    /// In-plane lengths of joint 2 → 3, 3 → 4 and 4 → 5, and the angles (at q = 0) of those
    /// segments and of joint 5's axis.
    length: [f64; 3],
    angle: [f64; 4],
}

impl YawPlanarRoll {
    /// `None` unless the chain has this structure (to [`STRUCTURE_TOLERANCE`]).
    pub fn new(chain: &SerialChain) -> Option<Self> {
        if chain.dof() != 5 || chain.joints.len() != 5 {
            return None;
        }
        let j = &chain.joints;
        // Joint frames at q = 0, in joint 2's frame.
        let f3 = j[2].origin;
        let f4 = f3 * j[3].origin;
        let f5 = f4 * j[4].origin;
        let normal = j[1].axis.into_inner();
        let axes = [
            normal,
            f3.rotation * j[2].axis.into_inner(),
            f4.rotation * j[3].axis.into_inner(),
        ];
        let roll = f5.rotation * j[4].axis.into_inner();
        let parallel = axes
            .iter()
            .all(|a| a.cross(&normal).norm() < STRUCTURE_TOLERANCE);
        let world_yaw = j[0].origin.rotation * j[0].axis.into_inner();
        let world_pitch = (j[0].origin * j[1].origin).rotation * normal;
        let perpendicular = world_yaw.dot(&world_pitch).abs() < STRUCTURE_TOLERANCE
            && roll.dot(&normal).abs() < STRUCTURE_TOLERANCE;
        if !(parallel && perpendicular) {
            return None;
        }
        let ex = roll - normal * roll.dot(&normal);
        let ex = ex.normalize();
        let ey = normal.cross(&ex);
        let planar = |v: Vector3<f64>| (v.dot(&ex), v.dot(&ey));
        let segments = [
            f3.translation.vector,
            f4.translation.vector - f3.translation.vector,
            f5.translation.vector - f4.translation.vector,
        ];
        let mut length = [0.0; 3];
        let mut angle = [0.0; 4];
        for (k, s) in segments.iter().enumerate() {
            let (x, y) = planar(*s);
            length[k] = x.hypot(y);
            angle[k] = y.atan2(x);
        }
        let (x, y) = planar(roll);
        angle[3] = y.atan2(x);
        Some(YawPlanarRoll {
            chain: chain.clone(),
            yaw_axis: Unit::new_normalize(world_yaw),
            pitch_at_zero: world_pitch,
            ex,
            ey,
            sign: axes.map(|a| a.dot(&normal).signum()),
            length,
            angle,
        })
    }

    /// The closed-form seeds (before polishing), each angle unwrapped.
    pub fn seeds(&self, target: &Pose) -> Vec<Vec<f64>> {
        let j = &self.chain.joints;
        let t = Isometry3::from_parts(Translation3::from(target.position), target.orientation);
        let wrist = t * self.chain.tool.inverse();
        let approach = wrist.rotation * j[4].axis.into_inner();
        let across = self.yaw_axis.cross(&approach);
        if across.norm() < 1e-9 {
            return vec![];
        }
        let mut out = Vec::with_capacity(4);
        for pitch in [across.normalize(), -across.normalize()] {
            let q1 = signed_angle(&self.pitch_at_zero, &pitch, &self.yaw_axis);
            let frame2 =
                j[0].origin * UnitQuaternion::from_axis_angle(&j[0].axis, q1) * j[1].origin;
            // The wrist point (a point: translated, not only turned) and the approach direction.
            let p =
                frame2.inverse_transform_point(&nalgebra::Point3::from(wrist.translation.vector));
            let d = frame2.rotation.inverse() * approach;
            for seed in self.planar(p.coords, d) {
                let mut q = vec![q1, seed[0], seed[1], seed[2], 0.0];
                q[4] = self.roll(&q, &wrist);
                out.push(q);
            }
        }
        out
    }

    /// Joints 2–4 for the wrist point `p` and approach `d` (both in joint 2's frame).
    fn planar(&self, p: Vector3<f64>, d: Vector3<f64>) -> Vec<[f64; 3]> {
        let [l2, l3, l4] = self.length;
        let [c2, c3, c4, c5] = self.angle;
        let [s2, s3, s4] = self.sign;
        let sum = d.dot(&self.ey).atan2(d.dot(&self.ex)) - c5;
        let theta4 = sum + c4;
        let (x, y) = (
            p.dot(&self.ex) - l4 * theta4.cos(),
            p.dot(&self.ey) - l4 * theta4.sin(),
        );
        let cos_beta = (x * x + y * y - l2 * l2 - l3 * l3) / (2.0 * l2 * l3);
        if !(-1.0 - 1e-9..=1.0 + 1e-9).contains(&cos_beta) {
            return vec![];
        }
        let beta = cos_beta.clamp(-1.0, 1.0).acos();
        [beta, -beta]
            .into_iter()
            .map(|b| {
                let theta2 = y.atan2(x) - (l3 * b.sin()).atan2(l2 + l3 * b.cos());
                let theta3 = theta2 + b;
                // θ2 = s2 q2 + c2, θ3 = s2 q2 + s3 q3 + c3, Σ = s2 q2 + s3 q3 + s4 q4.
                let q2 = s2 * (theta2 - c2);
                let q3 = s3 * (theta3 - c3 - (theta2 - c2));
                let q4 = s4 * (sum - (theta3 - c3));
                [q2, q3, q4]
            })
            .collect()
    }

    /// Joint 5 that turns the frame after joint 4 onto the wrist frame.
    fn roll(&self, q: &[f64], wrist: &Isometry3<f64>) -> f64 {
        let j = &self.chain.joints;
        let frames = self.chain.joint_frames(q);
        let before = frames[3] * j[4].origin;
        let turn = before.rotation.inverse() * wrist.rotation;
        let axis = j[4].axis.into_inner();
        let v = turn.quaternion().vector().dot(&axis);
        2.0 * v.atan2(turn.quaternion().scalar())
    }

    /// Every polished branch within the limits (distinct to `numerical`'s tolerance).
    pub fn branches(&self, target: &Pose, numerical: &NumericalIk) -> Vec<Vec<f64>> {
        let mut found: Vec<Vec<f64>> = Vec::new();
        for seed in self.seeds(target) {
            let mut s = seed;
            wrap_into_limits(&self.chain, &mut s);
            numerical.keep_distinct(&mut found, numerical.polish(target, &s, POLISH_ITERATIONS));
        }
        found
    }
}

/// Each angle moved by whole turns to lie within its limits where it can.
fn wrap_into_limits(chain: &SerialChain, q: &mut [f64]) {
    let turn = std::f64::consts::TAU;
    for (v, d) in q.iter_mut().zip(&chain.dofs) {
        let mut w = wrap_angle(*v);
        if w < d.lower {
            w += turn;
        } else if w > d.upper {
            w -= turn;
        }
        *v = w;
    }
}

/// The angle turning `from` onto `to` about `axis` (both projected onto the plane ⟂ axis).
fn signed_angle(from: &Vector3<f64>, to: &Vector3<f64>, axis: &Unit<Vector3<f64>>) -> f64 {
    let a = from - axis.into_inner() * from.dot(axis);
    let b = to - axis.into_inner() * to.dot(axis);
    a.cross(&b).dot(axis).atan2(a.dot(&b))
}
