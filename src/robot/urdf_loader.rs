//! URDF → `RobotModel`. The only module that sees urdf-rs types. Every error names the file and
//! the element (link or joint) at fault.
use super::model::*;
use crate::error::{Error, Result};
use nalgebra::{Isometry3, Translation3, Unit, UnitQuaternion, Vector3};
use std::collections::{HashMap, HashSet};
use std::path::{Path, PathBuf};

pub fn load_urdf(path: &Path) -> Result<RobotModel> {
    let text = std::fs::read_to_string(path).map_err(|e| Error::io(path, e))?;
    parse_urdf(&text, path)
}

/// Parses URDF text; `path` is used for messages and to resolve relative mesh file names.
pub fn parse_urdf(text: &str, path: &Path) -> Result<RobotModel> {
    let err = |message: String| Error::Urdf {
        path: path.to_path_buf(),
        message,
    };
    check_joint_types(text).map_err(err)?;
    let robot = urdf_rs::read_from_string(text).map_err(|e| err(format!("malformed URDF: {e}")))?;
    let base_dir = path.parent().map(Path::to_path_buf).unwrap_or_default();

    let mut index: HashMap<String, usize> = HashMap::new();
    let mut links = Vec::with_capacity(robot.links.len());
    for l in &robot.links {
        if index.insert(l.name.clone(), links.len()).is_some() {
            return Err(err(format!("link `{}` is defined twice", l.name)));
        }
        links.push(convert_link(l, &base_dir).map_err(|m| err(format!("link `{}`: {m}", l.name)))?);
    }

    let mut joints = Vec::with_capacity(robot.joints.len());
    let mut children = HashSet::new();
    let mut joint_names = HashSet::new();
    for j in &robot.joints {
        let ctx = |m: String| err(format!("joint `{}`: {m}", j.name));
        if !joint_names.insert(j.name.clone()) {
            return Err(ctx("defined twice".into()));
        }
        let parent = *index
            .get(&j.parent.link)
            .ok_or_else(|| ctx(format!("parent link `{}` does not exist", j.parent.link)))?;
        let child = *index
            .get(&j.child.link)
            .ok_or_else(|| ctx(format!("child link `{}` does not exist", j.child.link)))?;
        if !children.insert(child) {
            return Err(ctx(format!(
                "link `{}` has two parent joints",
                j.child.link
            )));
        }
        let kind = match j.joint_type {
            urdf_rs::JointType::Fixed => JointKind::Fixed,
            urdf_rs::JointType::Revolute => JointKind::Revolute,
            urdf_rs::JointType::Continuous => JointKind::Continuous,
            urdf_rs::JointType::Prismatic => JointKind::Prismatic,
            ref other => return Err(ctx(format!("unsupported joint type {other:?}"))),
        };
        let axis_v = Vector3::from(j.axis.xyz.0);
        finite(axis_v.as_slice()).map_err(|m| ctx(format!("axis: {m}")))?;
        // A fixed joint's axis means nothing; exporters (Onshape's) write `0 0 0` there.
        let axis = match Unit::try_new(axis_v, 1e-9) {
            Some(a) => a,
            None if kind == JointKind::Fixed => Vector3::x_axis(),
            None => return Err(ctx("axis has zero length".into())),
        };
        let origin = pose(&j.origin).map_err(|m| ctx(format!("origin: {m}")))?;
        let l = &j.limit;
        finite(&[l.lower, l.upper, l.velocity, l.effort])
            .map_err(|m| ctx(format!("limit: {m}")))?;
        if matches!(kind, JointKind::Revolute | JointKind::Prismatic) && l.lower > l.upper {
            return Err(ctx(format!("limit lower {} > upper {}", l.lower, l.upper)));
        }
        let limits = Limits {
            lower: l.lower,
            upper: l.upper,
            velocity: l.velocity,
            effort: l.effort,
        };
        let mimic = j.mimic.as_ref().map(|m| {
            (
                m.joint.clone(),
                m.multiplier.unwrap_or(1.0),
                m.offset.unwrap_or(0.0),
            )
        });
        joints.push(Joint {
            name: j.name.clone(),
            kind,
            parent,
            child,
            origin,
            axis,
            limits,
            mimic,
        });
    }

    let roots: Vec<usize> = (0..links.len()).filter(|i| !children.contains(i)).collect();
    let root = match roots.as_slice() {
        [r] => *r,
        [] => return Err(err("no root link: the joints form a cycle".into())),
        many => {
            let names: Vec<&str> = many.iter().map(|&i| links[i].name.as_str()).collect();
            return Err(err(format!(
                "more than one root link (disconnected tree): {names:?}"
            )));
        }
    };
    // Every link must be reachable from the root; otherwise part of the graph is a cycle.
    let mut reached = vec![false; links.len()];
    let mut stack = vec![root];
    while let Some(l) = stack.pop() {
        if std::mem::replace(&mut reached[l], true) {
            continue;
        }
        stack.extend(joints.iter().filter(|j| j.parent == l).map(|j| j.child));
    }
    if let Some(i) = reached.iter().position(|r| !r) {
        return Err(err(format!(
            "link `{}` is part of a joint cycle",
            links[i].name
        )));
    }
    Ok(RobotModel {
        name: robot.name.clone(),
        source: path.to_path_buf(),
        links,
        joints,
        root,
        parsed: ParsedUrdf(robot),
    })
}

/// urdf-rs silently maps unknown joint types to an error without naming the joint; we check first
/// so the message says which joint has which type.
fn check_joint_types(text: &str) -> std::result::Result<(), String> {
    const KNOWN: [&str; 6] = [
        "fixed",
        "revolute",
        "continuous",
        "prismatic",
        "floating",
        "planar",
    ];
    let mut rest = text;
    while let Some(pos) = rest.find("<joint") {
        rest = &rest[pos + 6..];
        let Some(end) = rest.find('>') else { break };
        let tag = &rest[..end];
        if let Some(t) = attribute(tag, "type") {
            if !KNOWN.contains(&t) {
                let name = attribute(tag, "name").unwrap_or("?");
                return Err(format!("joint `{name}`: unknown joint type `{t}`"));
            }
        }
    }
    Ok(())
}

fn attribute<'a>(tag: &'a str, name: &str) -> Option<&'a str> {
    for quote in ['"', '\''] {
        let key = format!("{name}={quote}");
        if let Some(p) = tag.find(&key) {
            let v = &tag[p + key.len()..];
            return v.find(quote).map(|e| &v[..e]);
        }
    }
    None
}

fn finite(values: &[f64]) -> std::result::Result<(), String> {
    match values.iter().find(|v| !v.is_finite()) {
        Some(v) => Err(format!("non-finite number {v}")),
        None => Ok(()),
    }
}

fn pose(p: &urdf_rs::Pose) -> std::result::Result<Isometry3<f64>, String> {
    finite(&p.xyz.0)?;
    finite(&p.rpy.0)?;
    let [r, pch, y] = p.rpy.0;
    Ok(Isometry3::from_parts(
        Translation3::new(p.xyz.0[0], p.xyz.0[1], p.xyz.0[2]),
        UnitQuaternion::from_euler_angles(r, pch, y),
    ))
}

fn geometry(g: &urdf_rs::Geometry, base_dir: &Path) -> std::result::Result<Geometry, String> {
    let positive = |name: &str, v: f64| {
        if v.is_finite() && v > 0.0 {
            Ok(v)
        } else {
            Err(format!("{name} must be a positive number, got {v}"))
        }
    };
    Ok(match g {
        urdf_rs::Geometry::Box { size } => {
            for (i, v) in size.0.iter().enumerate() {
                positive(&format!("box size[{i}]"), *v)?;
            }
            Geometry::Box {
                size: Vector3::from(size.0),
            }
        }
        urdf_rs::Geometry::Cylinder { radius, length } => Geometry::Cylinder {
            radius: positive("cylinder radius", *radius)?,
            length: positive("cylinder length", *length)?,
        },
        urdf_rs::Geometry::Capsule { radius, length } => Geometry::Capsule {
            radius: positive("capsule radius", *radius)?,
            length: positive("capsule length", *length)?,
        },
        urdf_rs::Geometry::Sphere { radius } => Geometry::Sphere {
            radius: positive("sphere radius", *radius)?,
        },
        urdf_rs::Geometry::Mesh { filename, scale } => {
            let scale = scale
                .map(|s| Vector3::from(s.0))
                .unwrap_or_else(|| Vector3::repeat(1.0));
            finite(scale.as_slice())?;
            let rel = filename.strip_prefix("file://").unwrap_or(filename);
            let path = if Path::new(rel).is_absolute() {
                PathBuf::from(rel)
            } else {
                base_dir.join(rel)
            };
            Geometry::Mesh { path, scale }
        }
    })
}

fn convert_link(l: &urdf_rs::Link, base_dir: &Path) -> std::result::Result<Link, String> {
    let i = &l.inertial;
    let inertia = [
        i.inertia.ixx,
        i.inertia.ixy,
        i.inertia.ixz,
        i.inertia.iyy,
        i.inertia.iyz,
        i.inertia.izz,
    ];
    finite(&inertia).map_err(|m| format!("inertia: {m}"))?;
    if !(i.mass.value.is_finite() && i.mass.value >= 0.0) {
        return Err(format!(
            "mass must be a non-negative number, got {}",
            i.mass.value
        ));
    }
    let inertial = Inertial {
        origin: pose(&i.origin).map_err(|m| format!("inertial origin: {m}"))?,
        mass: i.mass.value,
        inertia,
    };
    let shape = |origin: &urdf_rs::Pose,
                 g: &urdf_rs::Geometry,
                 what: &str|
     -> std::result::Result<Shape, String> {
        Ok(Shape {
            origin: pose(origin).map_err(|m| format!("{what} origin: {m}"))?,
            geometry: geometry(g, base_dir).map_err(|m| format!("{what} geometry: {m}"))?,
        })
    };
    let collisions = l
        .collision
        .iter()
        .map(|c| shape(&c.origin, &c.geometry, "collision"))
        .collect::<std::result::Result<_, _>>()?;
    let visuals = l
        .visual
        .iter()
        .map(|v| shape(&v.origin, &v.geometry, "visual"))
        .collect::<std::result::Result<_, _>>()?;
    Ok(Link {
        name: l.name.clone(),
        inertial,
        collisions,
        visuals,
    })
}
