//! The 4-DoF arm: a [`SerialChain`] of exactly four revolute joints to `end_effector_link`, held
//! in fixed-size arrays (and an f32 copy beside the networks) for the hot loops.
//! Nothing here is hard-coded: all offsets, axes and limits come from the parsed description.
use super::pose::{canonical_quaternion, Pose};
use super::serial::{ChainJoint, ChainLink, Dof, SerialChain, SideJoints, ToolFrame};
use super::{Joints, N_JOINTS};
use crate::error::{Error, Result};
use crate::robot::{JointKind, RobotModel};
use nalgebra::{Isometry3, Matrix6x4, RealField, Unit, UnitQuaternion, Vector3};

/// Name of the tool link whose pose is the end-effector pose.
pub const TOOL_LINK: &str = "end_effector_link";

/// Transforms in a precision of choice, so the networks' f32 path and the f64 path share one FK.
#[derive(Debug, Clone)]
struct ChainConstants<T: RealField + Copy> {
    /// origin[k]: frame after joint k−1's rotation (or the root for k = 0) → joint k's frame.
    origin: [Isometry3<T>; N_JOINTS],
    axis: [Unit<Vector3<T>>; N_JOINTS],
    /// Joint 4's frame → tool frame.
    tool: Isometry3<T>,
}

impl<T: RealField + Copy> ChainConstants<T> {
    #[inline]
    fn joint_frames(&self, q: &[T; N_JOINTS]) -> [Isometry3<T>; N_JOINTS] {
        let mut frames = [Isometry3::identity(); N_JOINTS];
        let mut t = Isometry3::identity();
        for k in 0..N_JOINTS {
            t *= self.origin[k];
            t.rotation *= UnitQuaternion::from_axis_angle(&self.axis[k], q[k]);
            frames[k] = t;
        }
        frames
    }

    #[inline]
    fn tool_pose(&self, q: &[T; N_JOINTS]) -> Isometry3<T> {
        let mut t = Isometry3::identity();
        for ((origin, axis), &angle) in self.origin.iter().zip(&self.axis).zip(q) {
            t *= *origin;
            t.rotation *= UnitQuaternion::from_axis_angle(axis, angle);
        }
        t * self.tool
    }
}

#[derive(Debug, Clone)]
pub struct ArmChain {
    pub joint_names: [String; N_JOINTS],
    pub lower: Joints,
    pub upper: Joints,
    pub max_velocity: Joints,
    pub max_effort: Joints,
    /// Every link with collision geometry that belongs to the arm, placed on the chain.
    pub links: Vec<ChainLink>,
    f64c: ChainConstants<f64>,
    f32c: ChainConstants<f32>,
}

impl ArmChain {
    /// Builds the chain with the gripper fingers held at `gripper_opening` (m, prismatic position).
    pub fn from_model(model: &RobotModel, gripper_opening: f64) -> Result<Self> {
        let err = |m: String| Error::Kinematics(format!("{}: {m}", model.source.display()));
        let tool = ToolFrame::Link(TOOL_LINK.into());
        let side = SideJoints {
            opening: gripper_opening,
        };
        let serial = SerialChain::from_model(model, &tool, side)?;
        let revolute = |j: &ChainJoint| j.kind == JointKind::Revolute && j.multiplier == 1.0;
        if serial.joints.len() != N_JOINTS
            || serial.dof() != N_JOINTS
            || !serial.joints.iter().all(revolute)
        {
            let kinds: Vec<String> = serial
                .joints
                .iter()
                .map(|j| format!("{}:{:?}", j.name, j.kind))
                .collect();
            return Err(err(format!(
                "expected exactly {N_JOINTS} revolute joints between the root and `{TOOL_LINK}`, found {kinds:?}"
            )));
        }
        let origin: [Isometry3<f64>; N_JOINTS] = std::array::from_fn(|k| serial.joints[k].origin);
        let axis: [Unit<Vector3<f64>>; N_JOINTS] = std::array::from_fn(|k| serial.joints[k].axis);
        let pick =
            |f: &dyn Fn(&Dof) -> f64| -> Joints { std::array::from_fn(|k| f(&serial.dofs[k])) };
        let f64c = ChainConstants {
            origin,
            axis,
            tool: serial.tool,
        };
        let f32c = ChainConstants {
            origin: origin.map(|o| o.cast::<f32>()),
            axis: axis.map(|a| Unit::new_normalize(a.into_inner().cast::<f32>())),
            tool: serial.tool.cast::<f32>(),
        };
        Ok(ArmChain {
            joint_names: std::array::from_fn(|k| serial.dofs[k].name.clone()),
            lower: pick(&|d| d.lower),
            upper: pick(&|d| d.upper),
            max_velocity: pick(&|d| d.velocity),
            max_effort: pick(&|d| d.effort),
            links: serial.links,
            f64c,
            f32c,
        })
    }

    /// Joint k's origin (in the frame after joint k−1) and its axis, for solvers that need the geometry.
    pub fn joint_origin(&self, k: usize) -> (Isometry3<f64>, Unit<Vector3<f64>>) {
        (self.f64c.origin[k], self.f64c.axis[k])
    }

    pub fn tool_offset(&self) -> Isometry3<f64> {
        self.f64c.tool
    }

    pub fn within_limits(&self, q: &Joints, tol: f64) -> bool {
        (0..N_JOINTS).all(|k| q[k] >= self.lower[k] - tol && q[k] <= self.upper[k] + tol)
    }

    /// End-effector pose (tool link) for one configuration.
    pub fn fk(&self, q: &Joints) -> Pose {
        let t = self.f64c.tool_pose(q);
        Pose {
            position: t.translation.vector,
            orientation: canonical_quaternion(t.rotation),
        }
    }

    /// End-effector poses as 7-vectors for many configurations (f64).
    pub fn fk_batch(&self, qs: &[Joints], out: &mut Vec<[f64; 7]>) {
        out.clear();
        out.extend(qs.iter().map(|q| self.fk(q).to_array()));
    }

    /// The f32 path used next to the networks.
    pub fn fk_batch_f32(&self, qs: &[[f32; N_JOINTS]], out: &mut Vec<[f32; 7]>) {
        out.clear();
        out.extend(qs.iter().map(|q| {
            let t = self.f32c.tool_pose(q);
            let r = if t.rotation.w < 0.0 {
                -t.rotation.into_inner()
            } else {
                t.rotation.into_inner()
            };
            let p = t.translation.vector;
            [p.x, p.y, p.z, r.i, r.j, r.k, r.w]
        }));
    }

    /// World frames after each joint's rotation (index 0 = base, k = after joint k) and the tool frame.
    pub fn frames(&self, q: &Joints) -> ([Isometry3<f64>; N_JOINTS + 1], Isometry3<f64>) {
        let jf = self.f64c.joint_frames(q);
        let frames = [Isometry3::identity(), jf[0], jf[1], jf[2], jf[3]];
        (frames, jf[3] * self.f64c.tool)
    }

    /// World pose of every chain link's own frame (collision shapes are placed relative to these).
    pub fn link_frames(&self, q: &Joints) -> Vec<Isometry3<f64>> {
        let (frames, _) = self.frames(q);
        self.links
            .iter()
            .map(|l| frames[l.attached_after] * l.offset)
            .collect()
    }

    /// Geometric Jacobian of the tool frame (rows: linear x, y, z, angular x, y, z) in world axes.
    pub fn jacobian(&self, q: &Joints) -> Matrix6x4<f64> {
        self.tool_and_jacobian(q).1
    }

    /// The tool frame (as `fk`, but the rotation not made canonical) and its Jacobian from one
    /// pass over the joints: a DLS step needs both, and the joint frames are most of the cost.
    pub fn tool_and_jacobian(&self, q: &Joints) -> (Isometry3<f64>, Matrix6x4<f64>) {
        let jf = self.f64c.joint_frames(q);
        let tool = jf[3] * self.f64c.tool;
        let tip = tool.translation.vector;
        let mut j = Matrix6x4::zeros();
        for (k, (frame, axis)) in jf.iter().zip(&self.f64c.axis).enumerate() {
            let z = frame.rotation * axis.into_inner();
            let lin = z.cross(&(tip - frame.translation.vector));
            j.fixed_view_mut::<3, 1>(0, k).copy_from(&lin);
            j.fixed_view_mut::<3, 1>(3, k).copy_from(&z);
        }
        (tool, j)
    }
}
