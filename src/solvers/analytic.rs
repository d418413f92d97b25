//! Closed-form IK for the OpenManipulator-X geometry: joint 1 yaws about a vertical axis, joints
//! 2–4 pitch about parallel horizontal axes, so the arm lies in the vertical plane through joint 1's
//! axis. Yaw comes from the target position (two branches: facing it, or facing away and reaching
//! back), the tool pitch from the target orientation, and joints 2–3 from a planar two-link problem
//! (two elbow branches). All lengths and offsets are read from the `ArmChain`, which the caller
//! built from the URDF; `PlanarGeometry::from_chain` rejects chains without this structure.
use super::{IkSolution, IkSolver, IkStatus};
use crate::error::{Error, Result};
use crate::kinematics::{ArmChain, Joints, Pose};
use nalgebra::{Vector2, Vector3};
use std::f64::consts::PI;

/// Tolerance on joint limits for accepting a branch (rad).
const LIMIT_TOLERANCE: f64 = 1e-9;

/// Planar lengths and offsets, derived from the chain.
#[derive(Debug, Clone)]
pub struct PlanarGeometry {
    /// Joint 1's axis position in the base xy-plane.
    axis_xy: Vector2<f64>,
    /// Joint 2's position in the arm plane (r along the yaw direction, z up).
    shoulder: Vector2<f64>,
    /// Joint 4 → tool in its link frame's (x, z).
    tool: Vector2<f64>,
    /// |joint 2 → joint 3| and |joint 3 → joint 4|.
    upper_arm_len: f64,
    forearm_len: f64,
    /// Direction of each link vector in its own frame, atan2(z, x).
    upper_arm_angle: f64,
    forearm_angle: f64,
}

/// Rotation about the link y axis, as it acts on (x, z): positive angles point the link down.
#[inline]
fn pitch(v: Vector2<f64>, theta: f64) -> Vector2<f64> {
    let (s, c) = theta.sin_cos();
    Vector2::new(v.x * c + v.y * s, -v.x * s + v.y * c)
}

/// Wraps an angle into (−π, π]. Inputs here are sums of a few angles in (−π, π], so a couple of
/// conditional shifts are exact and much cheaper than a floating-point remainder.
#[inline]
fn wrap(mut a: f64) -> f64 {
    if !a.is_finite() {
        return a;
    }
    while a > PI {
        a -= 2.0 * PI;
    }
    while a <= -PI {
        a += 2.0 * PI;
    }
    a
}

impl PlanarGeometry {
    pub fn from_chain(chain: &ArmChain) -> Result<Self> {
        let bad =
            |m: String| Error::Kinematics(format!("analytic IK does not apply to this chain: {m}"));
        let near = |a: f64, b: f64| (a - b).abs() < 1e-12;
        let (o1, a1) = chain.joint_origin(0);
        if !(near(a1.z.abs(), 1.0)) || o1.rotation.angle() > 1e-12 {
            return Err(bad(
                "joint 1 must yaw about the base z axis with an unrotated origin".into(),
            ));
        }
        if a1.z < 0.0 {
            return Err(bad("joint 1 axis must point up (+z)".into()));
        }
        let mut planar = Vec::new();
        for k in 1..4 {
            let (o, a) = chain.joint_origin(k);
            if !near(a.y, 1.0) || o.rotation.angle() > 1e-12 || !near(o.translation.y, 0.0) {
                return Err(bad(format!(
                    "joint {} must pitch about +y with an in-plane, unrotated origin",
                    k + 1
                )));
            }
            planar.push(Vector2::new(o.translation.x, o.translation.z));
        }
        let t = chain.tool_offset();
        if t.rotation.angle() > 1e-12 || !near(t.translation.y, 0.0) {
            return Err(bad("tool offset must be in-plane and unrotated".into()));
        }
        let b = o1.translation.vector;
        let (upper_arm, forearm) = (planar[1], planar[2]);
        if upper_arm.norm() < 1e-9 || forearm.norm() < 1e-9 {
            return Err(bad("zero-length upper arm or forearm".into()));
        }
        Ok(PlanarGeometry {
            axis_xy: Vector2::new(b.x, b.y),
            shoulder: Vector2::new(planar[0].x, b.z + planar[0].y),
            tool: Vector2::new(t.translation.x, t.translation.z),
            upper_arm_len: upper_arm.norm(),
            forearm_len: forearm.norm(),
            upper_arm_angle: upper_arm.y.atan2(upper_arm.x),
            forearm_angle: forearm.y.atan2(forearm.x),
        })
    }

    /// All IK branches for a pose, each with a flag telling whether it is exact and inside the limits.
    /// Returns 4 candidates: (yaw facing, yaw reversed) × (elbow a, elbow b); at most two are valid.
    pub fn candidates(&self, pose: &Pose, lower: &[f64], upper: &[f64]) -> [(Joints, bool); 4] {
        let (yaw0, facing_ok) = self.yaws(pose);
        let first = self.branch(pose, yaw0, facing_ok, lower, upper);
        let second = self.branch(pose, wrap(yaw0 + PI), !facing_ok, lower, upper);
        [first[0], first[1], second[0], second[1]]
    }

    /// The two elbow branches of the orientation-consistent yaw (the only ones that can be valid).
    pub fn consistent_candidates(
        &self,
        pose: &Pose,
        lower: &[f64],
        upper: &[f64],
    ) -> [(Joints, bool); 2] {
        let (yaw0, facing_ok) = self.yaws(pose);
        let yaw = if facing_ok { yaw0 } else { wrap(yaw0 + PI) };
        self.branch(pose, yaw, true, lower, upper)
    }

    /// The yaw that faces the target position, and whether it (rather than yaw + π) agrees with the
    /// target orientation. Yaw and yaw + π both put the tool on the target position, but reversing
    /// the yaw turns the tool's y axis over (a roll of π the arm cannot undo).
    #[inline]
    fn yaws(&self, pose: &Pose) -> (f64, bool) {
        let p = pose.position;
        let rel = Vector2::new(p.x - self.axis_xy.x, p.y - self.axis_xy.y);
        let y_axis = pose.orientation * Vector3::y();
        // On the yaw axis the position says nothing about yaw: take it from the orientation.
        let yaw0 = if rel.norm_squared() > 1e-24 {
            rel.y.atan2(rel.x)
        } else {
            (-y_axis.x).atan2(y_axis.y)
        };
        let (s, c) = yaw0.sin_cos();
        // Agreement of joint 1's y axis (−sin, cos, 0) with the target's; the reversed yaw has the
        // opposite sign.
        (yaw0, -s * y_axis.x + c * y_axis.y >= 0.0)
    }

    #[inline]
    fn branch(
        &self,
        pose: &Pose,
        yaw: f64,
        yaw_ok: bool,
        lower: &[f64],
        upper: &[f64],
    ) -> [(Joints, bool); 2] {
        let p = pose.position;
        let x_axis = pose.orientation * Vector3::x();
        let (sy, cy) = yaw.sin_cos();
        let r = (p.x - self.axis_xy.x) * cy + (p.y - self.axis_xy.y) * sy;
        // Tool pitch measured in this yaw's plane; the out-of-plane part of the orientation
        // (roll, or a yaw that disagrees with the position) cannot be realised by a 4-DoF arm.
        let c = (-x_axis.z).atan2(x_axis.x * cy + x_axis.y * sy);
        let w = Vector2::new(r, p.z) - self.shoulder - pitch(self.tool, c);
        let (la, lb) = (self.upper_arm_len, self.forearm_len);
        let cos_g = (w.norm_squared() - la * la - lb * lb) / (2.0 * la * lb);
        let exact = cos_g.abs() <= 1.0 + 1e-12;
        let cos_g = cos_g.clamp(-1.0, 1.0);
        let sin_g = (1.0 - cos_g * cos_g).sqrt();
        let w_angle = w.y.atan2(w.x);
        let mut out = [(Joints::zeros(4), false); 2];
        for (ei, sign) in [1.0, -1.0].into_iter().enumerate() {
            let g_sin = sign * sin_g;
            let g = g_sin.atan2(cos_g);
            let alpha = w_angle - (lb * g_sin).atan2(la + lb * cos_g);
            let a = self.upper_arm_angle - alpha;
            let b = self.forearm_angle - alpha - g;
            let q = Joints::from([yaw, wrap(a), wrap(b - a), wrap(c - b)]);
            let inside = (0..4)
                .all(|k| q[k] >= lower[k] - LIMIT_TOLERANCE && q[k] <= upper[k] + LIMIT_TOLERANCE);
            out[ei] = (q, yaw_ok && exact && inside);
        }
        out
    }
}

/// The analytic solver. Among valid branches it returns the one closest (Euclidean in joint space)
/// to `preferred` — by default the zero configuration, i.e. the least contorted solution.
#[derive(Debug, Clone)]
pub struct AnalyticIk {
    chain: ArmChain,
    geometry: PlanarGeometry,
    pub preferred: Joints,
}

impl AnalyticIk {
    pub fn new(chain: ArmChain) -> Result<Self> {
        let geometry = PlanarGeometry::from_chain(&chain)?;
        Ok(AnalyticIk {
            chain,
            geometry,
            preferred: Joints::zeros(4),
        })
    }

    pub fn chain(&self) -> &ArmChain {
        &self.chain
    }

    /// All valid solutions (exact and within limits), in branch order.
    pub fn solve_all(&self, pose: &Pose) -> Vec<Joints> {
        self.geometry
            .candidates(pose, &self.chain.lower, &self.chain.upper)
            .into_iter()
            .filter_map(|(q, ok)| ok.then_some(q))
            .collect()
    }

    pub fn solve_one(&self, pose: &Pose) -> IkSolution {
        let fast = self
            .geometry
            .consistent_candidates(pose, &self.chain.lower, &self.chain.upper);
        let dist = |q: &Joints| {
            q.iter()
                .zip(&self.preferred)
                .map(|(a, b)| (a - b) * (a - b))
                .sum::<f64>()
        };
        match fast {
            [(q, true), (r, true)] => {
                return IkSolution {
                    joints: if dist(&r) < dist(&q) { r } else { q },
                    status: IkStatus::Ok,
                }
            }
            [(q, true), _] | [_, (q, true)] => {
                return IkSolution {
                    joints: q,
                    status: IkStatus::Ok,
                }
            }
            _ => {}
        }
        let cands = self
            .geometry
            .candidates(pose, &self.chain.lower, &self.chain.upper);
        let best = cands
            .iter()
            .filter(|(_, ok)| *ok)
            .min_by(|a, b| dist(&a.0).total_cmp(&dist(&b.0)));
        match best {
            Some((q, _)) => IkSolution {
                joints: *q,
                status: IkStatus::Ok,
            },
            None => {
                // Best effort for an unreachable target: clamp every branch into the limits and keep
                // the one whose end effector lands nearest the target.
                let q = cands
                    .iter()
                    .map(|(q, _)| self.chain.clamp(q))
                    .min_by(|a, b| {
                        let ea = (self.chain.fk(a).position - pose.position).norm();
                        let eb = (self.chain.fk(b).position - pose.position).norm();
                        ea.total_cmp(&eb)
                    })
                    .unwrap_or(Joints::zeros(4));
                IkSolution {
                    joints: q,
                    status: IkStatus::Unreachable,
                }
            }
        }
    }
}

impl IkSolver for AnalyticIk {
    fn inference_path(&self) -> String {
        "f64 closed form".into()
    }

    fn name(&self) -> String {
        "analytic".into()
    }

    fn solve_batch(&self, poses: &[Pose]) -> Result<Vec<IkSolution>> {
        Ok(poses.iter().map(|p| self.solve_one(p)).collect())
    }
}
