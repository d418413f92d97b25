//! The arm's collision geometry placed by the kinematic chain, outside the physics engine: used to
//! check generated start configurations, and to draw and colour links in renders.
use crate::error::Result;
use crate::kinematics::{ArmChain, Joints};
use crate::robot::srdf::{load_srdf, self_collision_pairs, sibling_srdf, PairSource, Srdf};
use crate::robot::{Geometry, RobotModel};
use crate::sim::distance::{distance, signed_distance, Shape};
use crate::sim::scenes::scene::ObstacleShape;
use nalgebra::{Isometry3, UnitQuaternion, Vector3};
use rapier3d::parry::shape::SharedShape;

/// One collision primitive of one chain link.
#[derive(Clone)]
pub struct ArmShape {
    /// Index into `ArmChain::links`.
    pub chain_link: usize,
    /// Pose in the link frame.
    pub local: Isometry3<f64>,
    pub geometry: Geometry,
    pub shape: Shape,
}

#[derive(Clone)]
pub struct ArmGeometry {
    pub link_names: Vec<String>,
    pub shapes: Vec<ArmShape>,
    /// Pairs of chain links checked for self-collision (smaller index first, sorted): every pair
    /// not joined by a joint, less the pairs the robot's SRDF disables (`robot::srdf`).
    pub checked: Vec<(usize, usize)>,
    /// Where `checked` came from.
    pub pair_source: PairSource,
}

/// URDF geometry → distance shape and its pose in the geometry's frame: primitives as given, a
/// mesh as its convex hull (as rapier collides it, `sim::arm`); `None` for a mesh file that
/// cannot be read or has no volume.
pub fn distance_shape(g: &Geometry) -> Option<(Shape, Isometry3<f64>)> {
    Some(match g {
        Geometry::Box { size } => (Shape::cuboid(size / 2.0), Isometry3::identity()),
        Geometry::Sphere { radius } => (Shape::ball(*radius), Isometry3::identity()),
        Geometry::Capsule { radius, length } => (
            Shape::capsule_z(*length / 2.0, *radius),
            Isometry3::identity(),
        ),
        // parry cylinders run along y, URDF cylinders along z.
        Geometry::Cylinder { radius, length } => (
            Shape::cylinder_y(*length / 2.0, *radius),
            Isometry3::from_parts(
                nalgebra::Translation3::identity(),
                UnitQuaternion::from_axis_angle(&Vector3::x_axis(), std::f64::consts::FRAC_PI_2),
            ),
        ),
        Geometry::Mesh { path, scale } => {
            let mut mesh = crate::robot::mesh::read_stl(path).ok()?;
            for v in &mut mesh.vertices {
                *v = nalgebra::Point3::new(v.x * scale.x, v.y * scale.y, v.z * scale.z);
            }
            let hull = crate::sim::hulls::convex_hull(&mesh)?;
            (Shape::convex(hull), Isometry3::identity())
        }
    })
}

/// An obstacle's shape for distances (f64).
pub fn obstacle_shape(s: &ObstacleShape) -> Shape {
    match *s {
        ObstacleShape::Sphere { radius } => Shape::ball(radius),
        ObstacleShape::Box { half_extents: h } => Shape::cuboid(Vector3::from(h)),
        ObstacleShape::Capsule {
            half_height,
            radius,
        } => Shape::capsule_z(half_height, radius),
    }
}

/// An obstacle's shape for the physics engine (rapier's f32 parry).
pub fn obstacle_collider_shape(s: &ObstacleShape) -> SharedShape {
    match *s {
        ObstacleShape::Sphere { radius } => SharedShape::ball(radius as f32),
        ObstacleShape::Box { half_extents: h } => {
            SharedShape::cuboid(h[0] as f32, h[1] as f32, h[2] as f32)
        }
        ObstacleShape::Capsule {
            half_height,
            radius,
        } => SharedShape::capsule_z(half_height as f32, radius as f32),
    }
}

impl ArmGeometry {
    /// The chain's collision primitives; self-collision pairs from the SRDF beside the URDF when
    /// there is one (a malformed one is an error naming it).
    pub fn new(model: &RobotModel, chain: &ArmChain) -> Result<Self> {
        let srdf = sibling_srdf(model).map(|p| load_srdf(&p)).transpose()?;
        Self::with_srdf(model, chain, srdf.as_ref())
    }

    /// As [`ArmGeometry::new`] with the pairs `srdf` leaves (every non-adjacent pair for `None`).
    pub fn with_srdf(model: &RobotModel, chain: &ArmChain, srdf: Option<&Srdf>) -> Result<Self> {
        let mut shapes = Vec::new();
        for (ci, cl) in chain.links.iter().enumerate() {
            for s in &model.links[cl.link].collisions {
                if let Some((shape, fix)) = distance_shape(&s.geometry) {
                    shapes.push(ArmShape {
                        chain_link: ci,
                        local: s.origin * fix,
                        geometry: s.geometry.clone(),
                        shape,
                    });
                }
            }
        }
        let model_links: Vec<usize> = chain.links.iter().map(|l| l.link).collect();
        let (pairs, pair_source) = self_collision_pairs(model, &model_links, srdf)?;
        let chain_index = |link: usize| chain.links.iter().position(|l| l.link == link);
        let mut checked: Vec<(usize, usize)> = pairs
            .iter()
            .filter_map(|&(a, b)| {
                let (a, b) = (chain_index(a)?, chain_index(b)?);
                Some((a.min(b), a.max(b)))
            })
            .collect();
        checked.sort_unstable();
        Ok(ArmGeometry {
            link_names: chain.links.iter().map(|l| l.name.clone()).collect(),
            shapes,
            checked,
            pair_source,
        })
    }

    /// World poses of every shape at configuration `q`.
    pub fn shape_poses(&self, chain: &ArmChain, q: &Joints) -> Vec<Isometry3<f64>> {
        let frames = chain.link_frames(q);
        self.shapes
            .iter()
            .map(|s| frames[s.chain_link] * s.local)
            .collect()
    }

    /// World bounding spheres of the shapes at `poses` (centre, radius).
    pub fn shape_spheres(&self, poses: &[Isometry3<f64>]) -> Vec<(Vector3<f64>, f64)> {
        self.shapes
            .iter()
            .zip(poses)
            .map(|(s, p)| s.shape.bounding_sphere(p))
            .collect()
    }

    /// Whether chain links `a` and `b` are checked against each other for self-collision.
    pub fn checks(&self, a: usize, b: usize) -> bool {
        self.checked.binary_search(&(a.min(b), a.max(b))).is_ok()
    }

    /// The checked pairs by link name.
    pub fn checked_names(&self) -> Vec<(String, String)> {
        self.checked
            .iter()
            .map(|&(a, b)| (self.link_names[a].clone(), self.link_names[b].clone()))
            .collect()
    }

    /// Smallest distance between shapes of checked link pairs (0 when touching or overlapping).
    pub fn self_clearance(&self, poses: &[Isometry3<f64>]) -> f64 {
        let mut best = f64::INFINITY;
        for i in 0..self.shapes.len() {
            for j in i + 1..self.shapes.len() {
                let (a, b) = (&self.shapes[i], &self.shapes[j]);
                if !self.checks(a.chain_link, b.chain_link) {
                    continue;
                }
                let d = distance(&poses[i], &a.shape, &poses[j], &b.shape);
                best = best.min(d);
            }
        }
        best
    }

    /// Indices into `shapes` of every pair of shapes on links checked against each other.
    pub fn checked_shape_pairs(&self) -> Vec<(usize, usize)> {
        let n = self.shapes.len();
        (0..n)
            .flat_map(|i| (i + 1..n).map(move |j| (i, j)))
            .filter(|&(i, j)| self.checks(self.shapes[i].chain_link, self.shapes[j].chain_link))
            .collect()
    }

    /// The distance of shapes `i` and `j` at `poses`, or, where their bounding spheres
    /// (`spheres`, from [`ArmGeometry::shape_spheres`]) keep `exact_below` apart, the spheres'
    /// gap: a lower bound, exact wherever the distance is below `exact_below`.
    pub fn shape_gap(
        &self,
        poses: &[Isometry3<f64>],
        spheres: &[(Vector3<f64>, f64)],
        (i, j): (usize, usize),
        exact_below: f64,
    ) -> f64 {
        let gap = (spheres[i].0 - spheres[j].0).norm() - spheres[i].1 - spheres[j].1;
        if gap >= exact_below {
            gap
        } else {
            let (a, b) = (&self.shapes[i], &self.shapes[j]);
            distance(&poses[i], &a.shape, &poses[j], &b.shape)
        }
    }

    /// Whether the checked link pairs stay `margin` apart: [`ArmGeometry::self_clearance`] with
    /// the exact query only for pairs whose bounding spheres come that close (most never do).
    pub fn self_clear(&self, poses: &[Isometry3<f64>], margin: f64) -> bool {
        let spheres = self.shape_spheres(poses);
        for i in 0..self.shapes.len() {
            for j in i + 1..self.shapes.len() {
                let (a, b) = (&self.shapes[i], &self.shapes[j]);
                if !self.checks(a.chain_link, b.chain_link) {
                    continue;
                }
                let lower = (spheres[i].0 - spheres[j].0).norm() - spheres[i].1 - spheres[j].1;
                if lower >= margin {
                    continue;
                }
                if distance(&poses[i], &a.shape, &poses[j], &b.shape) < margin {
                    return false;
                }
            }
        }
        true
    }

    /// Per-chain-link distance to an obstacle (negative when penetrating).
    pub fn link_clearances(
        &self,
        poses: &[Isometry3<f64>],
        obstacle: &Shape,
        at: &Vector3<f64>,
    ) -> Vec<f64> {
        let mut out = vec![f64::INFINITY; self.link_names.len()];
        let op = Isometry3::translation(at.x, at.y, at.z);
        for (s, p) in self.shapes.iter().zip(poses) {
            let d = signed_distance(p, &s.shape, &op, obstacle);
            out[s.chain_link] = out[s.chain_link].min(d);
        }
        out
    }
}
