//! The serial arm chain extracted from a `RobotModel`: the four actuated revolute joints on the path
//! from the root to the tool link, with every fixed transform folded into the joint origins.
//! Nothing here is hard-coded: all offsets, axes and limits come from the parsed description.
use super::pose::{canonical_quaternion, Pose};
use super::{Joints, N_JOINTS};
use crate::error::{Error, Result};
use crate::robot::{JointKind, RobotModel};
use nalgebra::{Isometry3, Matrix6x4, RealField, Translation3, Unit, UnitQuaternion, Vector3};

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

/// A link that moves with the chain: `offset` places it relative to the frame after joint
/// `attached_after` (0 = the fixed base, k = after joint k's rotation).
#[derive(Debug, Clone)]
pub struct ChainLink {
    pub link: usize,
    pub name: String,
    pub attached_after: usize,
    pub offset: Isometry3<f64>,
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
        let tool = model
            .link_index(TOOL_LINK)
            .ok_or_else(|| err(format!("no link named `{TOOL_LINK}`")))?;
        let path = model.path_to(tool);
        let actuated: Vec<_> = path.iter().filter(|j| j.kind != JointKind::Fixed).collect();
        if actuated.len() != N_JOINTS || actuated.iter().any(|j| j.kind != JointKind::Revolute) {
            let kinds: Vec<String> = actuated
                .iter()
                .map(|j| format!("{}:{:?}", j.name, j.kind))
                .collect();
            return Err(err(format!(
                "expected exactly {N_JOINTS} revolute joints between the root and `{TOOL_LINK}`, found {kinds:?}"
            )));
        }
        // Fold fixed joints into the next actuated joint's origin (or into the tool transform).
        let mut origin = [Isometry3::identity(); N_JOINTS];
        let mut axis = [Vector3::z_axis(); N_JOINTS];
        let mut pending = Isometry3::identity();
        let mut k = 0;
        // Frame in which each link's own frame sits: (attached_after, offset).
        let mut placement: Vec<Option<(usize, Isometry3<f64>)>> = vec![None; model.links.len()];
        placement[model.root] = Some((0, Isometry3::identity()));
        for j in &path {
            if j.kind == JointKind::Fixed {
                pending *= j.origin;
                placement[j.child] = Some((k, pending));
            } else {
                origin[k] = pending * j.origin;
                axis[k] = j.axis;
                pending = Isometry3::identity();
                k += 1;
                placement[j.child] = Some((k, Isometry3::identity()));
            }
        }
        let tool_tf = pending;
        // Side links (fingers, …) hang off chain links through fixed or prismatic joints.
        loop {
            let mut changed = false;
            for j in &model.joints {
                if placement[j.child].is_some() {
                    continue;
                }
                let Some((after, parent_off)) = placement[j.parent] else {
                    continue;
                };
                let off = match j.kind {
                    JointKind::Fixed => parent_off * j.origin,
                    JointKind::Prismatic => {
                        let d = gripper_opening.clamp(j.limits.lower, j.limits.upper);
                        parent_off * j.origin * Translation3::from(j.axis.into_inner() * d)
                    }
                    _ => {
                        return Err(err(format!(
                            "joint `{}` ({:?}) is off the arm chain; only fixed or prismatic side joints are supported",
                            j.name, j.kind
                        )))
                    }
                };
                placement[j.child] = Some((after, off));
                changed = true;
            }
            if !changed {
                break;
            }
        }
        let links = model
            .links
            .iter()
            .enumerate()
            .filter(|(_, l)| !l.collisions.is_empty())
            .filter_map(|(i, l)| {
                placement[i].map(|(after, offset)| ChainLink {
                    link: i,
                    name: l.name.clone(),
                    attached_after: after,
                    offset,
                })
            })
            .collect();

        let pick = |f: &dyn Fn(&crate::robot::Joint) -> f64| -> Joints {
            [
                f(actuated[0]),
                f(actuated[1]),
                f(actuated[2]),
                f(actuated[3]),
            ]
        };
        let f64c = ChainConstants {
            origin,
            axis,
            tool: tool_tf,
        };
        let f32c = ChainConstants {
            origin: origin.map(|o| o.cast::<f32>()),
            axis: axis.map(|a| Unit::new_normalize(a.into_inner().cast::<f32>())),
            tool: tool_tf.cast::<f32>(),
        };
        Ok(ArmChain {
            joint_names: [0, 1, 2, 3].map(|i| actuated[i].name.clone()),
            lower: pick(&|j| j.limits.lower),
            upper: pick(&|j| j.limits.upper),
            max_velocity: pick(&|j| j.limits.velocity),
            max_effort: pick(&|j| j.limits.effort),
            links,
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
