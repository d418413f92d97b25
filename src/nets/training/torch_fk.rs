//! Differentiable forward kinematics in tch, built from a list of revolute joints — in the
//! project, always the parsed [`ArmChain`]'s ([`TorchFk::from_chain`]).
//!
//! Orientation is composed as a product of quaternions (joint axis-angle quaternions and the
//! constant quaternions of each joint origin's rpy), which is smooth everywhere, so the pose
//! loss can back-propagate through it without the branch switching of a matrix→quaternion
//! conversion. Positions are accumulated by rotating each constant origin offset by the
//! quaternion accumulated so far.
use crate::error::{bail_as, Result};
use crate::kinematics::{ArmChain, Joints};
use tch::{Kind, Tensor};

/// One revolute joint as it appears in a URDF: fixed origin (parent→joint frame), unit axis
/// in the joint frame, and position limits in radians.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct JointSpec {
    pub origin_xyz: [f64; 3],
    pub origin_rpy: [f64; 3],
    pub axis: [f64; 3],
    pub lower: f64,
    pub upper: f64,
}

/// A serial chain of revolute joints followed by a fixed tool transform.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct TorchFk {
    joints: Vec<JointSpec>,
    tool_xyz: [f64; 3],
    tool_rpy: [f64; 3],
}

/// Quaternion (x, y, z, w) of URDF roll-pitch-yaw: R = Rz(yaw)·Ry(pitch)·Rx(roll).
pub fn rpy_to_quat(rpy: [f64; 3]) -> [f64; 4] {
    let (sr, cr) = (rpy[0] * 0.5).sin_cos();
    let (sp, cp) = (rpy[1] * 0.5).sin_cos();
    let (sy, cy) = (rpy[2] * 0.5).sin_cos();
    [
        sr * cp * cy - cr * sp * sy,
        cr * sp * cy + sr * cp * sy,
        cr * cp * sy - sr * sp * cy,
        cr * cp * cy + sr * sp * sy,
    ]
}

/// Hamilton product a ⊗ b of [N,4] (or broadcastable) quaternions stored as (x, y, z, w).
pub fn quat_mul(a: &Tensor, b: &Tensor) -> Tensor {
    let (ax, ay, az, aw) = (
        a.narrow(-1, 0, 1),
        a.narrow(-1, 1, 1),
        a.narrow(-1, 2, 1),
        a.narrow(-1, 3, 1),
    );
    let (bx, by, bz, bw) = (
        b.narrow(-1, 0, 1),
        b.narrow(-1, 1, 1),
        b.narrow(-1, 2, 1),
        b.narrow(-1, 3, 1),
    );
    let x = &aw * &bx + &ax * &bw + &ay * &bz - &az * &by;
    let y = &aw * &by - &ax * &bz + &ay * &bw + &az * &bx;
    let z = &aw * &bz + &ax * &by - &ay * &bx + &az * &bw;
    let w = &aw * &bw - &ax * &bx - &ay * &by - &az * &bz;
    Tensor::cat(&[x, y, z, w], -1)
}

/// Rotates vectors v [N,3] (or a broadcastable [1,3]) by unit quaternions q [N,4]:
/// v' = v + 2w(u×v) + 2u×(u×v), u = (x, y, z).
pub fn quat_rotate(q: &Tensor, v: &Tensor) -> Tensor {
    let u = q.narrow(-1, 0, 3);
    let w = q.narrow(-1, 3, 1);
    let uv = cross(&u, v);
    let uuv = cross(&u, &uv);
    v + (&uv * &w + uuv) * 2.0
}

fn cross(a: &Tensor, b: &Tensor) -> Tensor {
    // Written out instead of Tensor::cross so that broadcasting [N,3]×[1,3] works directly.
    let (a0, a1, a2) = (a.narrow(-1, 0, 1), a.narrow(-1, 1, 1), a.narrow(-1, 2, 1));
    let (b0, b1, b2) = (b.narrow(-1, 0, 1), b.narrow(-1, 1, 1), b.narrow(-1, 2, 1));
    Tensor::cat(
        &[
            &a1 * &b2 - &a2 * &b1,
            &a2 * &b0 - &a0 * &b2,
            &a0 * &b1 - &a1 * &b0,
        ],
        -1,
    )
}

/// Flips quaternions (x, y, z, w) so that w ≥ 0 (q and −q are the same rotation).
pub fn canonicalize_quat(q: &Tensor) -> Tensor {
    let w = q.narrow(-1, 3, 1);
    let sign = w.ge(0.0).to_kind(q.kind()) * 2.0 - 1.0;
    q * sign
}

impl TorchFk {
    /// Builds the chain; axes are normalised here, and zero axes or inverted limits are errors.
    pub fn new(joints: Vec<JointSpec>, tool_xyz: [f64; 3], tool_rpy: [f64; 3]) -> Result<Self> {
        if joints.is_empty() {
            bail_as!(Model, "TorchFk: joint list is empty");
        }
        let mut joints = joints;
        for (i, j) in joints.iter_mut().enumerate() {
            let all = j
                .origin_xyz
                .iter()
                .chain(&j.origin_rpy)
                .chain(&j.axis)
                .chain([&j.lower, &j.upper]);
            if all.into_iter().any(|v| !v.is_finite()) {
                bail_as!(Model, "TorchFk: joint {i} has a non-finite field");
            }
            let n = j.axis.iter().map(|a| a * a).sum::<f64>().sqrt();
            if n < 1e-12 {
                bail_as!(Model, "TorchFk: joint {i} axis is zero");
            }
            j.axis = j.axis.map(|a| a / n);
            if j.lower > j.upper {
                bail_as!(
                    Model,
                    "TorchFk: joint {i} lower limit {} > upper limit {}",
                    j.lower,
                    j.upper
                );
            }
        }
        if tool_xyz.iter().chain(&tool_rpy).any(|v| !v.is_finite()) {
            bail_as!(Model, "TorchFk: tool transform has a non-finite field");
        }
        Ok(Self {
            joints,
            tool_xyz,
            tool_rpy,
        })
    }

    /// The chain's actuated joints and tool transform as parsed from the robot description
    /// (fixed joints already folded in), so the differentiable FK is the arm every other
    /// kinematic routine uses.
    pub fn from_chain(chain: &ArmChain) -> Result<Self> {
        let joints = (0..chain.dof())
            .map(|k| {
                let (origin, axis) = chain.joint_origin(k);
                let (r, p, y) = origin.rotation.euler_angles();
                let t = origin.translation.vector;
                JointSpec {
                    origin_xyz: [t.x, t.y, t.z],
                    origin_rpy: [r, p, y],
                    axis: [axis.x, axis.y, axis.z],
                    lower: chain.lower[k],
                    upper: chain.upper[k],
                }
            })
            .collect();
        let tool = chain.tool_offset();
        let (r, p, y) = tool.rotation.euler_angles();
        let t = tool.translation.vector;
        Self::new(joints, [t.x, t.y, t.z], [r, p, y])
    }

    pub fn joints(&self) -> &[JointSpec] {
        &self.joints
    }

    /// The fixed tool transform after the last joint: (xyz, rpy).
    pub fn tool(&self) -> ([f64; 3], [f64; 3]) {
        (self.tool_xyz, self.tool_rpy)
    }

    pub fn dof(&self) -> usize {
        self.joints.len()
    }

    /// Lower and upper limits as [dof] tensors of the given kind.
    pub fn limits(&self, kind: Kind) -> (Tensor, Tensor) {
        let lo: Vec<f64> = self.joints.iter().map(|j| j.lower).collect();
        let hi: Vec<f64> = self.joints.iter().map(|j| j.upper).collect();
        (
            Tensor::from_slice(&lo).to_kind(kind),
            Tensor::from_slice(&hi).to_kind(kind),
        )
    }

    /// Poses (x, y, z, qx, qy, qz, qw), w ≥ 0, of joint vectors of the chain's length,
    /// computed in f64.
    pub fn poses_f64(&self, joints: &[Joints]) -> Result<Vec<[f64; 7]>> {
        let flat: Vec<f64> = joints.iter().flat_map(|q| q.iter()).copied().collect();
        if flat.len() != joints.len() * self.dof() {
            bail_as!(
                Model,
                "TorchFk::poses_f64: joint vectors must have {} entries",
                self.dof()
            );
        }
        let t = Tensor::from_slice(&flat).view([joints.len() as i64, self.dof() as i64]);
        let (pos, quat) = self.forward(&t)?;
        let pose = Tensor::cat(&[pos, quat], 1)
            .to_kind(Kind::Double)
            .contiguous()
            .view([-1]);
        let pv = Vec::<f64>::try_from(pose)?;
        Ok(pv
            .chunks_exact(7)
            .map(|c| [c[0], c[1], c[2], c[3], c[4], c[5], c[6]])
            .collect())
    }

    /// joints [N, dof] (f32 or f64) → (position [N,3], quaternion [N,4] (x,y,z,w), w ≥ 0).
    /// Computation stays in the input's kind, so f64 inputs give f64 accuracy.
    pub fn forward(&self, joints: &Tensor) -> Result<(Tensor, Tensor)> {
        let size = joints.size();
        if size.len() != 2 || size[1] != self.dof() as i64 {
            bail_as!(
                Model,
                "TorchFk::forward: expected joints of shape [N, {}], got {:?}",
                self.dof(),
                size
            );
        }
        let kind = joints.kind();
        if kind != Kind::Float && kind != Kind::Double {
            bail_as!(
                Model,
                "TorchFk::forward: expected f32 or f64 joints, got {kind:?}"
            );
        }
        let n = size[0];
        let dev = joints.device();
        let vec3 = |v: [f64; 3]| {
            Tensor::from_slice(&v)
                .to_kind(kind)
                .to_device(dev)
                .view([1, 3])
        };
        let quat = |q: [f64; 4]| {
            Tensor::from_slice(&q)
                .to_kind(kind)
                .to_device(dev)
                .view([1, 4])
        };
        let mut pos = Tensor::zeros([n, 3], (kind, dev));
        let mut q = quat([0.0, 0.0, 0.0, 1.0]).expand([n, 4], false);
        for (i, j) in self.joints.iter().enumerate() {
            pos += quat_rotate(&q, &vec3(j.origin_xyz));
            if j.origin_rpy.iter().any(|&a| a != 0.0) {
                q = quat_mul(&q, &quat(rpy_to_quat(j.origin_rpy)));
            }
            let half = joints.narrow(1, i as i64, 1) * 0.5;
            let (s, c) = (half.sin(), half.cos());
            let joint_q = Tensor::cat(&[&s * j.axis[0], &s * j.axis[1], &s * j.axis[2], c], 1);
            q = quat_mul(&q, &joint_q);
        }
        pos += quat_rotate(&q, &vec3(self.tool_xyz));
        if self.tool_rpy.iter().any(|&a| a != 0.0) {
            q = quat_mul(&q, &quat(rpy_to_quat(self.tool_rpy)));
        }
        Ok((pos, canonicalize_quat(&q)))
    }
}

/// The project's OpenManipulator-X ([`crate::robot::default_robot`]) as a differentiable FK, for
/// tests and benchmarks.
pub fn open_manipulator_x() -> TorchFk {
    let model = crate::robot::default_robot().expect("the project's URDF parses");
    let chain = ArmChain::from_model(&model, 0.0).expect("the project's URDF is a 4-DoF arm");
    TorchFk::from_chain(&chain).expect("a parsed chain is a valid TorchFk")
}

/// A shipped robot's chain (its TCP frame) and its differentiable FK, for tests.
#[cfg(test)]
pub(crate) fn shipped(name: &str) -> (ArmChain, TorchFk) {
    use crate::kinematics::{SerialChain, SideJoints, ToolFrame};
    let r = crate::robot::registry::shipped(name).expect("a shipped robot");
    let model = crate::robot::load_urdf(&r.urdf_path()).expect("its URDF parses");
    let tool = ToolFrame::Link(r.tool_link.into());
    let serial = SerialChain::from_model(&model, &tool, SideJoints { opening: 0.0 }).unwrap();
    let chain = ArmChain::from_serial(serial).unwrap();
    let fk = TorchFk::from_chain(&chain).unwrap();
    (chain, fk)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::datasets::generate::sample_joints;

    /// Every shipped arm's differentiable FK reproduces its chain's f64 FK (an independent
    /// implementation: frames composed as isometries, not quaternion products on tensors).
    #[test]
    fn every_shipped_arm_matches_its_chain_fk() {
        for name in ["so101", "ur5", "panda"] {
            let (chain, fk) = shipped(name);
            assert_eq!(fk.dof(), chain.dof());
            let joints = sample_joints(&chain.lower, &chain.upper, 500, 23);
            let poses = fk.poses_f64(&joints).unwrap();
            for (q, got) in joints.iter().zip(&poses) {
                let want = chain.fk(q).to_array();
                for (k, (g, w)) in got.iter().zip(&want).enumerate() {
                    let d = (g - w).abs();
                    assert!(d <= 1e-9, "{name} {q:?}: pose component {k} off by {d}");
                }
            }
        }
    }

    /// The differentiable FK reproduces the parsed chain's f64 FK on random joints.
    #[test]
    fn from_chain_matches_the_chain_fk() {
        let model = crate::robot::default_robot().unwrap();
        let chain = ArmChain::from_model(&model, 0.0).unwrap();
        let fk = TorchFk::from_chain(&chain).unwrap();
        let joints = sample_joints(&chain.lower, &chain.upper, 500, 17);
        let poses = fk.poses_f64(&joints).unwrap();
        for (q, got) in joints.iter().zip(&poses) {
            // Both canonicalise the quaternion to w ≥ 0, so all seven components compare directly.
            let want = chain.fk(q).to_array();
            for (k, (g, w)) in got.iter().zip(&want).enumerate() {
                let d = (g - w).abs();
                assert!(d <= 1e-6, "joints {q:?}: pose component {k} off by {d}");
            }
        }
    }
}
