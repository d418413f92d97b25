//! Robot description types, independent of any file format.
use nalgebra::{Isometry3, Unit, Vector3};
use std::path::PathBuf;

#[derive(Debug, Clone, PartialEq)]
pub enum Geometry {
    /// Full edge lengths.
    Box {
        size: Vector3<f64>,
    },
    /// Along the local z axis (URDF convention).
    Cylinder {
        radius: f64,
        length: f64,
    },
    Sphere {
        radius: f64,
    },
    /// Along the local z axis; `length` is the distance between the two hemisphere centres.
    Capsule {
        radius: f64,
        length: f64,
    },
    Mesh {
        path: PathBuf,
        scale: Vector3<f64>,
    },
}

#[derive(Debug, Clone, PartialEq)]
pub struct Shape {
    /// Pose of the shape in its link's frame.
    pub origin: Isometry3<f64>,
    pub geometry: Geometry,
}

#[derive(Debug, Clone, PartialEq)]
pub struct Inertial {
    pub origin: Isometry3<f64>,
    pub mass: f64,
    /// ixx, ixy, ixz, iyy, iyz, izz.
    pub inertia: [f64; 6],
}

#[derive(Debug, Clone, PartialEq)]
pub struct Link {
    pub name: String,
    pub inertial: Inertial,
    pub collisions: Vec<Shape>,
    pub visuals: Vec<Shape>,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum JointKind {
    Fixed,
    Revolute,
    Continuous,
    Prismatic,
}

#[derive(Debug, Clone, PartialEq)]
pub struct Limits {
    pub lower: f64,
    pub upper: f64,
    pub velocity: f64,
    pub effort: f64,
}

#[derive(Debug, Clone, PartialEq)]
pub struct Joint {
    pub name: String,
    pub kind: JointKind,
    /// Index into `RobotModel::links`.
    pub parent: usize,
    pub child: usize,
    /// Pose of the joint frame in the parent link's frame.
    pub origin: Isometry3<f64>,
    pub axis: Unit<Vector3<f64>>,
    pub limits: Limits,
    /// (mimicked joint name, multiplier, offset)
    pub mimic: Option<(String, f64, f64)>,
}

/// The description exactly as urdf-rs parsed it, links and joints in the order of `RobotModel`'s.
/// The physics simulator's loader (rapier3d-urdf) builds its multibody from this type, so the
/// parse is kept here and the file is read only once; nothing else looks inside.
#[derive(Debug, Clone)]
pub struct ParsedUrdf(pub urdf_rs::Robot);

/// A validated tree of links and joints.
#[derive(Debug, Clone)]
pub struct RobotModel {
    pub name: String,
    pub source: PathBuf,
    pub links: Vec<Link>,
    /// In the file's order (as `ParsedUrdf`'s joints).
    pub joints: Vec<Joint>,
    /// Index of the root link (the one that is nobody's child).
    pub root: usize,
    pub parsed: ParsedUrdf,
}

impl RobotModel {
    pub fn link_index(&self, name: &str) -> Option<usize> {
        self.links.iter().position(|l| l.name == name)
    }

    pub fn joint(&self, name: &str) -> Option<&Joint> {
        self.joints.iter().find(|j| j.name == name)
    }

    /// The joint whose child is `link`, if any.
    pub fn parent_joint(&self, link: usize) -> Option<&Joint> {
        self.joints.iter().find(|j| j.child == link)
    }

    /// The joints from the root to `link`, in order.
    pub fn path_to(&self, link: usize) -> Vec<&Joint> {
        self.path_indices_to(link)
            .into_iter()
            .map(|i| &self.joints[i])
            .collect()
    }

    /// Indices into `joints` of the joints from the root to `link`, in order.
    pub fn path_indices_to(&self, link: usize) -> Vec<usize> {
        let mut path = Vec::new();
        let mut current = link;
        while let Some(i) = self.joints.iter().position(|j| j.child == current) {
            path.push(i);
            current = self.joints[i].parent;
        }
        path.reverse();
        path
    }
}
