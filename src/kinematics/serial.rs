//! Any serial chain in a `RobotModel`: the moving joints on the path from the root to a tool link,
//! with every fixed joint folded into the next joint's origin (or the tool transform), mimic
//! joints driven by the joint they follow, and the links hanging off the path placed on it.
//! The 4-DoF [`super::ArmChain`] is built from this; solvers for other arms use it directly.
use super::pose::{canonical_quaternion, Pose};
use crate::error::{Error, Result};
use crate::robot::{Joint, JointKind, RobotModel};
use nalgebra::{DMatrix, Isometry3, Matrix3, Translation3, Unit, UnitQuaternion, Vector3};

/// A link that moves with the chain: `offset` places it relative to the frame after chain joint
/// `attached_after − 1` (0 = the fixed base, k = after the k-th moving joint's motion).
#[derive(Debug, Clone)]
pub struct ChainLink {
    pub link: usize,
    pub name: String,
    pub attached_after: usize,
    pub offset: Isometry3<f64>,
}

/// A link's mass that moves with the chain, placed as [`ChainLink`]s are (`com` and `inertia`
/// in the frame after chain joint `attached_after − 1`).
#[derive(Debug, Clone)]
pub struct ChainMass {
    pub attached_after: usize,
    pub com: Vector3<f64>,
    pub mass: f64,
    /// The link's rotational inertia about its centre of mass (kg·m²), in that frame's axes.
    pub inertia: Matrix3<f64>,
}

/// One moving joint on the tool path; its position is `multiplier · q[dof] + offset`.
#[derive(Debug, Clone)]
pub struct ChainJoint {
    pub name: String,
    /// Revolute, Continuous or Prismatic.
    pub kind: JointKind,
    /// Frame after the previous moving joint (or the root) → this joint's frame.
    pub origin: Isometry3<f64>,
    pub axis: Unit<Vector3<f64>>,
    pub dof: usize,
    pub multiplier: f64,
    pub offset: f64,
}

/// One degree of freedom: a moving joint on the path that mimics nobody.
#[derive(Debug, Clone, PartialEq)]
pub struct Dof {
    pub name: String,
    /// Limits as in the URDF; a continuous joint gets [−π, π] (one full turn).
    pub lower: f64,
    pub upper: f64,
    pub velocity: f64,
    pub effort: f64,
    pub continuous: bool,
}

/// Where the tool frame is: a named link, or the default rule of [`SerialChain::default_tool`].
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum ToolFrame {
    Link(String),
    Default,
}

/// How links off the tool path (fingers, jaws) are held: prismatic joints at `opening` (m),
/// revolute ones at 0, each clamped into its limits; a mimic joint follows its leader.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SideJoints {
    pub opening: f64,
}

#[derive(Debug, Clone)]
pub struct SerialChain {
    pub robot: String,
    pub tool_link: String,
    pub joints: Vec<ChainJoint>,
    pub dofs: Vec<Dof>,
    /// Frame after the last moving joint → tool frame.
    pub tool: Isometry3<f64>,
    /// Every link with collision geometry that belongs to the arm, placed on the chain.
    pub links: Vec<ChainLink>,
    /// Every link with mass that moves with the arm (side links included), placed on the chain.
    pub masses: Vec<ChainMass>,
}

impl SerialChain {
    pub fn from_model(model: &RobotModel, tool: &ToolFrame, side: SideJoints) -> Result<Self> {
        let err = |m: String| Error::Kinematics(format!("{}: {m}", model.source.display()));
        let tool_index = match tool {
            ToolFrame::Link(name) => model
                .link_index(name)
                .ok_or_else(|| err(format!("no link named `{name}`")))?,
            ToolFrame::Default => Self::default_tool(model),
        };
        let path = model.path_to(tool_index);
        let (joints, dofs) = chain_joints(&path).map_err(err)?;
        // Fold fixed joints into the next moving joint's origin (or into the tool transform).
        let mut folded = joints;
        let mut k = 0;
        let mut pending = Isometry3::identity();
        // Frame in which each link's own frame sits: (attached_after, offset).
        let mut placement: Vec<Option<(usize, Isometry3<f64>)>> = vec![None; model.links.len()];
        placement[model.root] = Some((0, Isometry3::identity()));
        for j in &path {
            if j.kind == JointKind::Fixed {
                pending *= j.origin;
                placement[j.child] = Some((k, pending));
            } else {
                folded[k].origin = pending * j.origin;
                pending = Isometry3::identity();
                k += 1;
                placement[j.child] = Some((k, Isometry3::identity()));
            }
        }
        place_side_links(model, &mut placement, side).map_err(err)?;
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
        let masses = model
            .links
            .iter()
            .enumerate()
            .filter(|(_, l)| l.inertial.mass > 0.0)
            .filter_map(|(i, l)| {
                placement[i].map(|(after, offset)| {
                    let at = offset * l.inertial.origin;
                    let r = at.rotation.to_rotation_matrix();
                    let [xx, xy, xz, yy, yz, zz] = l.inertial.inertia;
                    let local = Matrix3::new(xx, xy, xz, xy, yy, yz, xz, yz, zz);
                    ChainMass {
                        attached_after: after,
                        com: at.translation.vector,
                        mass: l.inertial.mass,
                        inertia: r.matrix() * local * r.matrix().transpose(),
                    }
                })
            })
            .collect();
        Ok(SerialChain {
            robot: model.name.clone(),
            tool_link: model.links[tool_index].name.clone(),
            joints: folded,
            dofs,
            tool: pending,
            links,
            masses,
        })
    }

    /// The tool link when none is named: the link reached through the most rotational joints,
    /// then the fewest prismatic ones (a TCP frame rather than a finger), then the most fixed
    /// ones (the TCP beyond the flange), then the last such link in the file.
    pub fn default_tool(model: &RobotModel) -> usize {
        let score = |l: usize| {
            let path = model.path_to(l);
            let count = |f: &dyn Fn(JointKind) -> bool| path.iter().filter(|j| f(j.kind)).count();
            let rotational = count(&|k| matches!(k, JointKind::Revolute | JointKind::Continuous));
            let prismatic = count(&|k| k == JointKind::Prismatic);
            (rotational, usize::MAX - prismatic, path.len(), l)
        };
        (0..model.links.len())
            .max_by_key(|&l| score(l))
            .unwrap_or(model.root)
    }

    pub fn dof(&self) -> usize {
        self.dofs.len()
    }

    pub fn lower(&self) -> Vec<f64> {
        self.dofs.iter().map(|d| d.lower).collect()
    }

    pub fn upper(&self) -> Vec<f64> {
        self.dofs.iter().map(|d| d.upper).collect()
    }

    pub fn within_limits(&self, q: &[f64], tol: f64) -> bool {
        q.len() == self.dof()
            && self
                .dofs
                .iter()
                .zip(q)
                .all(|(d, &v)| v >= d.lower - tol && v <= d.upper + tol)
    }

    /// `q` with every joint clamped into its limits.
    pub fn clamp(&self, q: &mut [f64]) {
        for (v, d) in q.iter_mut().zip(&self.dofs) {
            *v = v.clamp(d.lower, d.upper);
        }
    }

    /// World frame after each moving joint's motion (`q` has one entry per degree of freedom).
    pub fn joint_frames(&self, q: &[f64]) -> Vec<Isometry3<f64>> {
        assert_eq!(
            q.len(),
            self.dof(),
            "{} joint values for {} DoF",
            q.len(),
            self.dof()
        );
        let mut t = Isometry3::identity();
        self.joints
            .iter()
            .map(|j| {
                t *= j.origin;
                let position = j.multiplier * q[j.dof] + j.offset;
                if j.kind == JointKind::Prismatic {
                    t *= Translation3::from(j.axis.into_inner() * position);
                } else {
                    t.rotation *= UnitQuaternion::from_axis_angle(&j.axis, position);
                }
                t
            })
            .collect()
    }

    pub fn tool_frame(&self, q: &[f64]) -> Isometry3<f64> {
        self.joint_frames(q)
            .last()
            .copied()
            .unwrap_or_else(Isometry3::identity)
            * self.tool
    }

    /// Tool pose, quaternion canonical (w ≥ 0).
    pub fn fk(&self, q: &[f64]) -> Pose {
        let t = self.tool_frame(q);
        Pose {
            position: t.translation.vector,
            orientation: canonical_quaternion(t.rotation),
        }
    }

    /// World pose of every chain link's own frame (collision shapes are placed relative to these).
    pub fn link_frames(&self, q: &[f64]) -> Vec<Isometry3<f64>> {
        let frames = self.joint_frames(q);
        let after = |k: usize| {
            if k == 0 {
                Isometry3::identity()
            } else {
                frames[k - 1]
            }
        };
        self.links
            .iter()
            .map(|l| after(l.attached_after) * l.offset)
            .collect()
    }

    /// The tool frame and its geometric Jacobian (6 × DoF; rows linear x, y, z then angular, in
    /// world axes). A mimic joint adds its column, times its multiplier, to its leader's.
    pub fn tool_and_jacobian(&self, q: &[f64]) -> (Isometry3<f64>, DMatrix<f64>) {
        let frames = self.joint_frames(q);
        let tool = frames.last().copied().unwrap_or_else(Isometry3::identity) * self.tool;
        let tip = tool.translation.vector;
        let mut jac = DMatrix::zeros(6, self.dof());
        for (frame, j) in frames.iter().zip(&self.joints) {
            let z = frame.rotation * j.axis.into_inner();
            let (lin, ang) = if j.kind == JointKind::Prismatic {
                (z, Vector3::zeros())
            } else {
                (z.cross(&(tip - frame.translation.vector)), z)
            };
            for r in 0..3 {
                jac[(r, j.dof)] += j.multiplier * lin[r];
                jac[(r + 3, j.dof)] += j.multiplier * ang[r];
            }
        }
        (tool, jac)
    }
}

/// The moving joints on `path` (origins not yet folded) and the degrees of freedom they make.
fn chain_joints(path: &[&Joint]) -> std::result::Result<(Vec<ChainJoint>, Vec<Dof>), String> {
    let moving: Vec<&Joint> = path
        .iter()
        .copied()
        .filter(|j| j.kind != JointKind::Fixed)
        .collect();
    let mut dofs = Vec::new();
    let mut dof_of = Vec::with_capacity(moving.len());
    for j in &moving {
        if j.mimic.is_some() {
            dof_of.push(None);
            continue;
        }
        dof_of.push(Some(dofs.len()));
        let continuous = j.kind == JointKind::Continuous;
        let (lower, upper) = if continuous {
            (-std::f64::consts::PI, std::f64::consts::PI)
        } else {
            (j.limits.lower, j.limits.upper)
        };
        dofs.push(Dof {
            name: j.name.clone(),
            lower,
            upper,
            velocity: j.limits.velocity,
            effort: j.limits.effort,
            continuous,
        });
    }
    let joints = moving
        .iter()
        .zip(&dof_of)
        .map(|(j, own)| {
            let (dof, multiplier, offset) = match (&j.mimic, own) {
                (_, Some(d)) => (*d, 1.0, 0.0),
                (Some((leader, m, o)), None) => {
                    let at = moving.iter().position(|l| &l.name == leader);
                    let dof = at.and_then(|i| dof_of[i]).ok_or_else(|| {
                        format!(
                            "joint `{}` mimics `{leader}`, which is not a moving joint of the chain",
                            j.name
                        )
                    })?;
                    (dof, *m, *o)
                }
                (None, None) => unreachable!("a joint without mimic has its own DoF"),
            };
            Ok(ChainJoint {
                name: j.name.clone(),
                kind: j.kind,
                origin: j.origin,
                axis: j.axis,
                dof,
                multiplier,
                offset,
            })
        })
        .collect::<std::result::Result<Vec<_>, String>>()?;
    if dofs.is_empty() {
        return Err("no moving joint between the root and the tool link".into());
    }
    Ok((joints, dofs))
}

/// Places the links hanging off the tool path (through fixed joints, or through moving joints
/// held as `side` says) relative to the chain frame they ride on.
fn place_side_links(
    model: &RobotModel,
    placement: &mut [Option<(usize, Isometry3<f64>)>],
    side: SideJoints,
) -> std::result::Result<(), String> {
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
                    let d = held_position(model, j, side, 0)?;
                    parent_off * j.origin * Translation3::from(j.axis.into_inner() * d)
                }
                JointKind::Revolute | JointKind::Continuous => {
                    let a = held_position(model, j, side, 0)?;
                    parent_off * j.origin * UnitQuaternion::from_axis_angle(&j.axis, a)
                }
            };
            placement[j.child] = Some((after, off));
            changed = true;
        }
        if !changed {
            return Ok(());
        }
    }
}

/// Where joint `j`, off the tool path, is held (see [`SideJoints`]): m for a prismatic joint,
/// rad for a revolute one.
pub fn side_joint_position(
    model: &RobotModel,
    j: &Joint,
    side: SideJoints,
) -> std::result::Result<f64, String> {
    held_position(model, j, side, 0)
}

fn held_position(
    model: &RobotModel,
    j: &Joint,
    side: SideJoints,
    depth: usize,
) -> std::result::Result<f64, String> {
    if let Some((leader, m, o)) = &j.mimic {
        let l = model
            .joint(leader)
            .filter(|_| depth < model.joints.len())
            .ok_or_else(|| {
                format!(
                    "joint `{}` mimics `{leader}`, which does not exist (or mimics in a cycle)",
                    j.name
                )
            })?;
        return Ok(m * held_position(model, l, side, depth + 1)? + o);
    }
    let wanted = match j.kind {
        JointKind::Prismatic => side.opening,
        _ => 0.0,
    };
    Ok(match j.kind {
        JointKind::Continuous | JointKind::Fixed => wanted,
        _ => wanted.clamp(j.limits.lower, j.limits.upper),
    })
}
