//! The arm: a [`SerialChain`] of revolute joints to its tool link (4 for the OpenManipulator-X,
//! up to [`MAX_JOINTS`]), held in fixed-capacity arrays (and an f32 copy beside the networks) for
//! the hot loops. Nothing here is hard-coded: all offsets, axes and limits come from the parsed
//! description.
use super::joints::MAX_JOINTS;
use super::pose::{canonical_quaternion, Pose};
use super::serial::{ChainJoint, ChainLink, ChainMass, Dof, SerialChain, SideJoints, ToolFrame};
use super::{Joints, N_JOINTS};
use crate::error::{Error, Result};
use crate::robot::{JointKind, RobotModel};
use nalgebra::{Isometry3, Matrix6xX, RealField, Unit, UnitQuaternion, Vector3};

/// Name of the OpenManipulator-X's tool link, whose pose is its end-effector pose.
pub const TOOL_LINK: &str = "end_effector_link";

/// World frames after each joint's rotation (index 0 = base, k = after joint k); the slots past
/// the chain's joint count are the identity.
pub type JointFrames = [Isometry3<f64>; MAX_JOINTS + 1];

/// Transforms in a precision of choice, so the networks' f32 path and the f64 path share one FK.
#[derive(Debug, Clone)]
struct ChainConstants<T: RealField + Copy> {
    n: usize,
    /// origin[k]: frame after joint k−1's rotation (or the root for k = 0) → joint k's frame.
    origin: [Isometry3<T>; MAX_JOINTS],
    axis: [Unit<Vector3<T>>; MAX_JOINTS],
    /// The last joint's frame → tool frame.
    tool: Isometry3<T>,
}

impl<T: RealField + Copy> ChainConstants<T> {
    #[inline]
    fn joint_frames(&self, q: &[T]) -> [Isometry3<T>; MAX_JOINTS] {
        let mut frames = [Isometry3::identity(); MAX_JOINTS];
        let mut t = Isometry3::identity();
        for k in 0..self.n {
            t *= self.origin[k];
            t.rotation *= UnitQuaternion::from_axis_angle(&self.axis[k], q[k]);
            frames[k] = t;
        }
        frames
    }

    #[inline]
    fn tool_pose(&self, q: &[T]) -> Isometry3<T> {
        let mut t = Isometry3::identity();
        for ((origin, axis), &angle) in self.origin[..self.n].iter().zip(&self.axis).zip(q) {
            t *= *origin;
            t.rotation *= UnitQuaternion::from_axis_angle(axis, angle);
        }
        t * self.tool
    }
}

#[derive(Debug, Clone)]
pub struct ArmChain {
    /// The tool link whose pose the chain's FK gives.
    pub tool_link: String,
    pub joint_names: Vec<String>,
    pub lower: Joints,
    pub upper: Joints,
    pub max_velocity: Joints,
    pub max_effort: Joints,
    /// Every link with collision geometry that belongs to the arm, placed on the chain.
    pub links: Vec<ChainLink>,
    /// Every link with mass that moves with the arm, placed on the chain.
    pub masses: Vec<ChainMass>,
    f64c: ChainConstants<f64>,
    f32c: ChainConstants<f32>,
}

impl ArmChain {
    /// The OpenManipulator-X's 4-DoF chain to `end_effector_link`, with the gripper fingers held
    /// at `gripper_opening` (m, prismatic position).
    pub fn from_model(model: &RobotModel, gripper_opening: f64) -> Result<Self> {
        let tool = ToolFrame::Link(TOOL_LINK.into());
        let side = SideJoints {
            opening: gripper_opening,
        };
        let chain = Self::new(model, &tool, side)?;
        if chain.dof() != N_JOINTS {
            return Err(Error::Kinematics(format!(
                "{}: expected exactly {N_JOINTS} revolute joints between the root and `{TOOL_LINK}`, found {}",
                model.source.display(),
                chain.dof()
            )));
        }
        Ok(chain)
    }

    /// The chain of revolute joints from the root to `tool`, side links held as `side`.
    pub fn new(model: &RobotModel, tool: &ToolFrame, side: SideJoints) -> Result<Self> {
        let serial = SerialChain::from_model(model, tool, side)?;
        Self::from_serial(serial)
            .map_err(|m| Error::Kinematics(format!("{}: {m}", model.source.display())))
    }

    /// `serial` in fixed-capacity form: every joint on its tool path must be revolute (or
    /// continuous), not a mimic, and there may be at most [`MAX_JOINTS`].
    pub fn from_serial(serial: SerialChain) -> std::result::Result<Self, String> {
        let revolute = |j: &ChainJoint| {
            matches!(j.kind, JointKind::Revolute | JointKind::Continuous) && j.multiplier == 1.0
        };
        let n = serial.dof();
        if serial.joints.len() != n
            || n == 0
            || n > MAX_JOINTS
            || !serial.joints.iter().all(revolute)
        {
            let kinds: Vec<String> = serial
                .joints
                .iter()
                .map(|j| format!("{}:{:?}", j.name, j.kind))
                .collect();
            return Err(format!(
                "expected 1 to {MAX_JOINTS} revolute joints between the root and `{}`, found {kinds:?}",
                serial.tool_link
            ));
        }
        let origin: [Isometry3<f64>; MAX_JOINTS] = std::array::from_fn(|k| {
            serial
                .joints
                .get(k)
                .map_or(Isometry3::identity(), |j| j.origin)
        });
        let axis: [Unit<Vector3<f64>>; MAX_JOINTS] =
            std::array::from_fn(|k| serial.joints.get(k).map_or(Vector3::z_axis(), |j| j.axis));
        let pick = |f: &dyn Fn(&Dof) -> f64| Joints::from_fn(n, |k| f(&serial.dofs[k]));
        let f64c = ChainConstants {
            n,
            origin,
            axis,
            tool: serial.tool,
        };
        let f32c = ChainConstants {
            n,
            origin: origin.map(|o| o.cast::<f32>()),
            axis: axis.map(|a| Unit::new_normalize(a.into_inner().cast::<f32>())),
            tool: serial.tool.cast::<f32>(),
        };
        Ok(ArmChain {
            joint_names: serial.dofs.iter().map(|d| d.name.clone()).collect(),
            lower: pick(&|d| d.lower),
            upper: pick(&|d| d.upper),
            max_velocity: pick(&|d| d.velocity),
            max_effort: pick(&|d| d.effort),
            tool_link: serial.tool_link,
            links: serial.links,
            masses: serial.masses,
            f64c,
            f32c,
        })
    }

    /// Number of joints.
    pub fn dof(&self) -> usize {
        self.f64c.n
    }

    /// `n` zeros, one per joint.
    pub fn zeros(&self) -> Joints {
        Joints::zeros(self.dof())
    }

    /// Joint k's origin (in the frame after joint k−1) and its axis, for solvers that need the geometry.
    pub fn joint_origin(&self, k: usize) -> (Isometry3<f64>, Unit<Vector3<f64>>) {
        (self.f64c.origin[k], self.f64c.axis[k])
    }

    pub fn tool_offset(&self) -> Isometry3<f64> {
        self.f64c.tool
    }

    pub fn within_limits(&self, q: &[f64], tol: f64) -> bool {
        (0..self.dof()).all(|k| q[k] >= self.lower[k] - tol && q[k] <= self.upper[k] + tol)
    }

    /// `q` clamped into the joint limits.
    pub fn clamp(&self, q: &[f64]) -> Joints {
        Joints::from_fn(self.dof(), |k| q[k].clamp(self.lower[k], self.upper[k]))
    }

    /// End-effector pose (tool link) for one configuration.
    pub fn fk(&self, q: &[f64]) -> Pose {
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

    /// The f32 path used next to the networks: `qs` holds `dof()` values per configuration.
    pub fn fk_batch_f32(&self, qs: &[f32], out: &mut Vec<[f32; 7]>) {
        out.clear();
        out.extend(qs.chunks_exact(self.dof()).map(|q| {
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
    pub fn frames(&self, q: &[f64]) -> (JointFrames, Isometry3<f64>) {
        let n = self.dof();
        debug_assert_eq!(q.len(), n);
        let jf = self.f64c.joint_frames(q);
        let mut frames = [Isometry3::identity(); MAX_JOINTS + 1];
        frames[1..=n].copy_from_slice(&jf[..n]);
        (frames, jf[n - 1] * self.f64c.tool)
    }

    /// World pose of every chain link's own frame (collision shapes are placed relative to these).
    pub fn link_frames(&self, q: &[f64]) -> Vec<Isometry3<f64>> {
        let (frames, _) = self.frames(q);
        self.links
            .iter()
            .map(|l| frames[l.attached_after] * l.offset)
            .collect()
    }

    /// The torque gravity (9.81 m/s² along −z) exerts about each joint at `q` (N·m): for joint k,
    /// Σ over the masses it carries of (z_k × (c − o_k)) · m g.
    pub fn gravity_torques(&self, q: &[f64]) -> Joints {
        let g = Vector3::new(0.0, 0.0, -9.81);
        self.sum_over_carried(q, |z, r, _, m| z.cross(r).dot(&(g * m.mass)))
    }

    /// The diagonal of the joint-space mass matrix at `q` (kg·m²): for joint k, the inertia of
    /// everything it carries about its axis with the other joints held, Σ zₖᵀ I zₖ + m |zₖ × (c − oₖ)|²
    /// over the links beyond it (`tests/serial_chain.rs` checks it against the kinetic energy of
    /// finite-differenced link motions).
    pub fn axis_inertias(&self, q: &[f64]) -> Joints {
        self.sum_over_carried(q, |z, r, frame, m| {
            let axis_local = frame.rotation.inverse() * z;
            axis_local.dot(&(m.inertia * axis_local)) + m.mass * z.cross(r).norm_squared()
        })
    }

    /// Per joint k at `q`: Σ `term`(zₖ, c − oₖ, the mass's frame, the mass) over the masses joint
    /// k carries (zₖ its world axis, oₖ its origin, c the mass's centre).
    fn sum_over_carried(
        &self,
        q: &[f64],
        term: impl Fn(&Vector3<f64>, &Vector3<f64>, &Isometry3<f64>, &ChainMass) -> f64,
    ) -> Joints {
        let (frames, _) = self.frames(q);
        Joints::from_fn(self.dof(), |k| {
            let f = &frames[k + 1];
            let z = f.rotation * self.f64c.axis[k].into_inner();
            self.masses
                .iter()
                .filter(|m| m.attached_after > k)
                .map(|m| {
                    let frame = &frames[m.attached_after];
                    let c = frame * nalgebra::Point3::from(m.com);
                    term(&z, &(c.coords - f.translation.vector), frame, m)
                })
                .sum()
        })
    }

    /// Geometric Jacobian of the tool frame (rows: linear x, y, z, angular x, y, z; one column
    /// per joint) in world axes.
    pub fn jacobian(&self, q: &[f64]) -> Matrix6xX<f64> {
        self.tool_and_jacobian(q).1
    }

    /// The tool frame (as `fk`, but the rotation not made canonical) and its Jacobian from one
    /// pass over the joints: a DLS step needs both, and the joint frames are most of the cost.
    pub fn tool_and_jacobian(&self, q: &[f64]) -> (Isometry3<f64>, Matrix6xX<f64>) {
        let n = self.dof();
        let jf = self.f64c.joint_frames(q);
        let tool = jf[n - 1] * self.f64c.tool;
        let tip = tool.translation.vector;
        let mut j = Matrix6xX::zeros(n);
        for (k, (frame, axis)) in jf[..n].iter().zip(&self.f64c.axis).enumerate() {
            let z = frame.rotation * axis.into_inner();
            let lin = z.cross(&(tip - frame.translation.vector));
            j.fixed_view_mut::<3, 1>(0, k).copy_from(&lin);
            j.fixed_view_mut::<3, 1>(3, k).copy_from(&z);
        }
        (tool, j)
    }
}
