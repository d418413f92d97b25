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
    /// Joint 2 → joint 3, joint 3 → joint 4, joint 4 → tool, each in its link frame's (x, z).
    upper_arm: Vector2<f64>,
    forearm: Vector2<f64>,
    tool: Vector2<f64>,
}

/// Rotation about the link y axis, as it acts on (x, z): positive angles point the link down.
#[inline]
fn pitch(v: Vector2<f64>, theta: f64) -> Vector2<f64> {
    let (s, c) = theta.sin_cos();
    Vector2::new(v.x * c + v.y * s, -v.x * s + v.y * c)
}

#[inline]
fn wrap(a: f64) -> f64 {
    let w = (a + PI).rem_euclid(2.0 * PI) - PI;
    if w <= -PI {
        w + 2.0 * PI
    } else {
        w
    }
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
        Ok(PlanarGeometry {
            axis_xy: Vector2::new(b.x, b.y),
            shoulder: Vector2::new(planar[0].x, b.z + planar[0].y),
            upper_arm: planar[1],
            forearm: planar[2],
            tool: Vector2::new(t.translation.x, t.translation.z),
        })
    }

    /// All IK branches for a pose, each with a flag telling whether it is exact and inside the limits.
    /// Returns up to 4 candidates: (yaw facing, yaw reversed) × (elbow a, elbow b).
    pub fn candidates(&self, pose: &Pose, lower: &Joints, upper: &Joints) -> [(Joints, bool); 4] {
        let p = pose.position;
        let rel = Vector2::new(p.x - self.axis_xy.x, p.y - self.axis_xy.y);
        let x_axis = pose.orientation * Vector3::x();
        // On the yaw axis the position says nothing about yaw: take it from the orientation.
        let yaw0 = if rel.norm() > 1e-12 {
            rel.y.atan2(rel.x)
        } else {
            let y_axis = pose.orientation * Vector3::y();
            (-y_axis.x).atan2(y_axis.y)
        };
        let la = self.upper_arm.norm();
        let lb = self.forearm.norm();
        let da = self.upper_arm.y.atan2(self.upper_arm.x);
        let db = self.forearm.y.atan2(self.forearm.x);
        let mut out = [([0.0; 4], false); 4];
        for (yi, yaw) in [yaw0, wrap(yaw0 + PI)].into_iter().enumerate() {
            let (sy, cy) = yaw.sin_cos();
            let r = rel.x * cy + rel.y * sy;
            // Tool pitch measured in this yaw's plane; the out-of-plane part of the orientation
            // (roll, or a yaw that disagrees with the position) cannot be realised by a 4-DoF arm.
            let c = (-x_axis.z).atan2(x_axis.x * cy + x_axis.y * sy);
            let w = Vector2::new(r, p.z) - self.shoulder - pitch(self.tool, c);
            let w2 = w.norm_squared();
            let cos_g = (w2 - la * la - lb * lb) / (2.0 * la * lb);
            let exact = cos_g.abs() <= 1.0 + 1e-12;
            let cos_g = cos_g.clamp(-1.0, 1.0);
            for (ei, sign) in [1.0, -1.0].into_iter().enumerate() {
                let g = sign * cos_g.acos();
                let alpha = w.y.atan2(w.x) - (lb * g.sin()).atan2(la + lb * g.cos());
                let a = da - alpha;
                let b = db - alpha - g;
                let q = [yaw, wrap(a), wrap(b - a), wrap(c - b)];
                let inside = (0..4).all(|k| {
                    q[k] >= lower[k] - LIMIT_TOLERANCE && q[k] <= upper[k] + LIMIT_TOLERANCE
                });
                out[yi * 2 + ei] = (q, exact && inside);
            }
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
            preferred: [0.0; 4],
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
        let cands = self
            .geometry
            .candidates(pose, &self.chain.lower, &self.chain.upper);
        let dist = |q: &Joints| {
            q.iter()
                .zip(&self.preferred)
                .map(|(a, b)| (a - b) * (a - b))
                .sum::<f64>()
        };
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
                let clamp = |q: &Joints| -> Joints {
                    [0, 1, 2, 3].map(|k| q[k].clamp(self.chain.lower[k], self.chain.upper[k]))
                };
                let q = cands
                    .iter()
                    .map(|(q, _)| clamp(q))
                    .min_by(|a, b| {
                        let ea = (self.chain.fk(a).position - pose.position).norm();
                        let eb = (self.chain.fk(b).position - pose.position).norm();
                        ea.total_cmp(&eb)
                    })
                    .unwrap_or([0.0; 4]);
                IkSolution {
                    joints: q,
                    status: IkStatus::Unreachable,
                }
            }
        }
    }
}

impl IkSolver for AnalyticIk {
    fn name(&self) -> String {
        "analytic".into()
    }

    fn solve_batch(&self, poses: &[Pose]) -> Result<Vec<IkSolution>> {
        Ok(poses.iter().map(|p| self.solve_one(p)).collect())
    }
}
