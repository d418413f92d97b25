//! The crate's one distance routine: every arm–obstacle and arm–arm distance (measurements,
//! certificates, planner, filter, renders) is `signed_distance` or `proximity` below, in f64.
//!
//! Why not rapier's parry (f32) as it is: parry 0.31's `query::distance` for two cuboids
//! (separating axis, then a double projection of a support point) overestimates some separated
//! pairs by millimetres, once by 10.5 mm in the default static suite (dimforge/parry#431; #436
//! touched the SAT; 0.31.1 is the newest release), and its GJK stops at a relative gap of
//! √(10 ε) — 1e-3 in f32, and even in f64 it left 37 µm on a capsule against a box, and its EPA
//! misjudged overlapping boxes by millimetres (both found by `tests/distance_oracle.rs`).
//!
//! So every shape is a core (point, segment or box) swept by a radius (0 for a box), and the
//! signed distance is the cores' minus both radii (exact for such Minkowski sums, overlapping or
//! not), computed in f64 with parry3d-f64's parts where they are exact:
//! - a point core (sphere) against anything: parry's point projection (`query::contact`);
//! - segment–segment (capsules): parry's closed form (Ericson's);
//! - box–box and box–segment: GJK on the cores, which are polytopes, so it ends on the exact
//!   closest features; when the cores overlap, the separating-axis test over every candidate axis
//!   (face normals and edge × edge), whose least overlap is the exact penetration depth.
//!
//! Other shapes (cylinders, meshes of a user's URDF) go through parry's GJK/EPA unchanged.
//! `tests/distance_oracle.rs` checks the routine against an independent closed-form and
//! separating-axis oracle on 100,000 random pairs of every shape combination the harness uses.
use nalgebra::{Isometry3, Vector3};
use parry3d_f64::math::{Pose, Real, Rotation, Vector};
use parry3d_f64::query::gjk::{self, CsoPoint, GJKResult, VoronoiSimplex};
use parry3d_f64::query::{self, details, sat};
use parry3d_f64::shape::{Cuboid, Segment, SharedShape, SupportMap};
use rapier3d::parry::shape as rapier_shape;

/// What a shape is swept from: the shape is every point within its radius of the core.
#[derive(Clone, Debug)]
enum Core {
    Point,
    Segment(Segment),
    Cuboid(Cuboid),
    /// Not decomposed: parry's general queries on the whole shape.
    Other,
}

/// A convex (or composite) collision shape in its own frame, in f64.
#[derive(Clone, Debug)]
pub struct Shape {
    shape: SharedShape,
    core: Core,
    radius: f64,
    /// Bounding sphere in the shape frame: centre and radius.
    local_sphere: (Vector3<f64>, f64),
}

/// Closest features of two shapes, in the world frame.
#[derive(Clone, Copy, Debug)]
pub struct Proximity {
    /// Distance when apart, minus the penetration depth when overlapping (m).
    pub distance: f64,
    /// The point of shape 1 closest to (or deepest in) shape 2.
    pub point1: Vector3<f64>,
    /// The point of shape 2 closest to (or deepest in) shape 1.
    pub point2: Vector3<f64>,
    /// Unit normal pointing from shape 1 towards shape 2.
    pub normal1: Vector3<f64>,
}

fn vec_to(v: &Vector3<f64>) -> Vector {
    Vector::new(v.x, v.y, v.z)
}

fn vec_from(v: Vector) -> Vector3<f64> {
    Vector3::new(v.x, v.y, v.z)
}

fn pose_to(iso: &Isometry3<f64>) -> Pose {
    let q = iso.rotation.quaternion();
    Pose::from_parts(
        vec_to(&iso.translation.vector),
        Rotation::from_xyzw(q.i, q.j, q.k, q.w),
    )
}

impl Shape {
    fn new(shape: SharedShape) -> Self {
        let (core, radius) = if let Some(c) = shape.as_cuboid() {
            (Core::Cuboid(*c), 0.0)
        } else if let Some(b) = shape.as_ball() {
            (Core::Point, b.radius)
        } else if let Some(c) = shape.as_capsule() {
            (Core::Segment(c.segment), c.radius)
        } else {
            (Core::Other, 0.0)
        };
        let sphere = shape.compute_local_bounding_sphere();
        Shape {
            local_sphere: (vec_from(sphere.center()), sphere.radius()),
            shape,
            core,
            radius,
        }
    }

    /// A convex polyhedron (a mesh's hull, `sim::hulls`).
    pub fn convex(hull: parry3d_f64::shape::ConvexPolyhedron) -> Self {
        Self::new(SharedShape::new(hull))
    }

    /// A triangle mesh's surface (for intersection tests; distances need convex shapes).
    pub fn trimesh(mesh: &crate::robot::mesh::TriMesh) -> Option<Self> {
        let vertices = mesh
            .vertices
            .iter()
            .map(|v| Vector::new(v.x, v.y, v.z))
            .collect();
        let shape = parry3d_f64::shape::TriMesh::new(vertices, mesh.triangles.clone()).ok()?;
        Some(Self::new(SharedShape::new(shape)))
    }

    /// The lowest world z of the shape placed at `pose` (its bounding box's floor).
    pub fn lowest_z(&self, pose: &Isometry3<f64>) -> f64 {
        self.shape.compute_aabb(&pose_to(pose)).mins.z
    }

    /// A box with half extents `half` along the frame's axes.
    pub fn cuboid(half: Vector3<f64>) -> Self {
        Self::new(SharedShape::cuboid(half.x, half.y, half.z))
    }

    pub fn ball(radius: f64) -> Self {
        Self::new(SharedShape::ball(radius))
    }

    /// A capsule whose segment runs from z = −half_height to z = +half_height.
    pub fn capsule_z(half_height: f64, radius: f64) -> Self {
        Self::new(SharedShape::capsule_z(half_height, radius))
    }

    /// A cylinder along the frame's y axis (parry's convention).
    pub fn cylinder_y(half_height: f64, radius: f64) -> Self {
        Self::new(SharedShape::cylinder(half_height, radius))
    }

    /// The f64 twin of a physics collider's shape (the simulator's edge). Shapes rapier3d-urdf
    /// never creates fall back to their bounding box, which only lowers a clearance.
    pub fn from_rapier(s: &dyn rapier_shape::Shape) -> Self {
        let v = |p: rapier3d::math::Vector| Vector::new(p.x as f64, p.y as f64, p.z as f64);
        let f = |x: f32| x as f64;
        let points = |ps: &[rapier3d::math::Vector]| ps.iter().map(|&p| v(p)).collect::<Vec<_>>();
        let shape = if let Some(c) = s.as_cuboid() {
            let h = c.half_extents;
            SharedShape::cuboid(f(h.x), f(h.y), f(h.z))
        } else if let Some(b) = s.as_ball() {
            SharedShape::ball(f(b.radius))
        } else if let Some(c) = s.as_capsule() {
            SharedShape::capsule(v(c.segment.a), v(c.segment.b), f(c.radius))
        } else if let Some(c) = s.as_cylinder() {
            SharedShape::cylinder(f(c.half_height), f(c.radius))
        } else if let Some(h) = s
            .as_convex_polyhedron()
            .and_then(|c| SharedShape::convex_hull(&points(c.points())))
        {
            h
        } else if let Some(m) = s
            .as_trimesh()
            .and_then(|m| SharedShape::trimesh(points(m.vertices()), m.indices().to_vec()).ok())
        {
            m
        } else {
            let aabb = s.compute_local_aabb();
            let (c, h) = (aabb.center(), aabb.half_extents());
            SharedShape::compound(vec![(
                Pose::from_translation(v(c)),
                SharedShape::cuboid(f(h.x), f(h.y), f(h.z)),
            )])
        };
        Self::new(shape)
    }

    /// The shape's bounding sphere at `pose`: centre and radius.
    pub fn bounding_sphere(&self, pose: &Isometry3<f64>) -> (Vector3<f64>, f64) {
        let (c, r) = &self.local_sphere;
        ((pose * nalgebra::Point3::from(*c)).coords, *r)
    }

    /// The shape's bounding sphere in its own frame: centre and radius.
    pub fn local_bounding_sphere(&self) -> (Vector3<f64>, f64) {
        self.local_sphere
    }

    fn core_support_map(&self) -> Option<&dyn SupportMap> {
        match &self.core {
            Core::Segment(s) => Some(s),
            Core::Cuboid(c) => Some(c),
            Core::Point | Core::Other => None,
        }
    }
}

/// Closest (or deepest) features of two cores, in the frame of core 1: signed distance, the
/// point of each, and the unit normal from core 1 towards core 2.
struct CoreContact {
    distance: Real,
    point1: Vector,
    point2: Vector,
    normal1: Vector,
}

/// Segment–segment: Ericson's closed form. Crossing segments (distance 0) have no penetration
/// depth; their normal is any direction perpendicular to both.
fn segment_segment(pos12: &Pose, a: &Segment, b: &Segment) -> CoreContact {
    let (l1, l2) = details::closest_points_segment_segment_with_locations(pos12, a, b);
    let (point1, point2) = (a.point_at(&l1), pos12 * b.point_at(&l2));
    let gap = point2 - point1;
    let distance = gap.length();
    let normal1 = gap.try_normalize().unwrap_or_else(|| {
        let (d1, d2) = (a.b - a.a, pos12.rotation * (b.b - b.a));
        d1.cross(d2)
            .try_normalize()
            .unwrap_or_else(|| d1.any_orthonormal_vector())
    });
    CoreContact {
        distance,
        point1,
        point2,
        normal1,
    }
}

/// Separated polytope cores: GJK's closest points (it ends on the exact features of polytopes).
/// `None` when the cores overlap (or GJK did not converge).
fn gjk_apart(pos12: &Pose, g1: &dyn SupportMap, g2: &dyn SupportMap) -> Option<CoreContact> {
    let dir = pos12.translation.try_normalize().unwrap_or(Vector::X);
    let mut simplex = VoronoiSimplex::new();
    simplex.reset(CsoPoint::from_shapes(pos12, g1, g2, dir));
    match gjk::closest_points(pos12, g1, g2, Real::MAX, true, &mut simplex) {
        GJKResult::ClosestPoints(point1, point2, _) => {
            let gap = point2 - point1;
            let normal1 = gap.try_normalize()?;
            Some(CoreContact {
                distance: gap.length(),
                point1,
                point2,
                normal1,
            })
        }
        _ => None,
    }
}

/// The largest separation of box `c1` and polytope `g2` over the candidate axes (box 1's face
/// normals, `g2`'s face normals `faces2` in its own frame, and box 1's edges × `edges2`), with its
/// axis from 1 towards 2: for two convex polytopes, minus the penetration depth when they overlap.
fn box_sat<G: SupportMap>(
    c1: &Cuboid,
    g2: &G,
    faces2: &[Vector],
    edges2: &[Vector],
    pos12: &Pose,
) -> (Real, Vector) {
    let mut best = sat::cuboid_support_map_find_local_separating_normal_oneway(c1, g2, pos12);
    let mut consider = |axis: Vector| {
        let (separation, axis) =
            sat::cuboid_support_map_compute_separation_wrt_local_line(c1, g2, pos12, axis);
        if separation > best.0 {
            best = (separation, axis);
        }
    };
    for f in faces2 {
        consider(pos12.rotation * *f);
    }
    for e in edges2 {
        let e = pos12.rotation * *e;
        for k in [Vector::X, Vector::Y, Vector::Z] {
            if let Some(axis) = k.cross(e).try_normalize() {
                consider(axis);
            }
        }
    }
    best
}

/// Overlapping box `c1` and polytope core `g2`: depth by separating axes, witnesses on the axis
/// (the deepest point of 2 and its image on 1's supporting plane).
fn box_overlap<G: SupportMap>(
    c1: &Cuboid,
    g2: &G,
    faces2: &[Vector],
    edges2: &[Vector],
    pos12: &Pose,
) -> CoreContact {
    let (distance, normal1) = box_sat(c1, g2, faces2, edges2, pos12);
    let point2 = g2.support_point(pos12, -normal1);
    CoreContact {
        distance,
        point1: point2 - normal1 * distance,
        point2,
        normal1,
    }
}

/// The same contact seen from the other shape: frame 2 → frame 1, roles swapped.
fn swapped(c: CoreContact, pos12: &Pose) -> CoreContact {
    CoreContact {
        distance: c.distance,
        point1: pos12 * c.point2,
        point2: pos12 * c.point1,
        normal1: -(pos12.rotation * c.normal1),
    }
}

const BOX_AXES: [Vector; 3] = [Vector::X, Vector::Y, Vector::Z];

/// The cores' contact when both are segments or boxes; `None` for any other pair.
fn polytope_cores(pos12: &Pose, s1: &Shape, s2: &Shape) -> Option<CoreContact> {
    let overlap = || match (&s1.core, &s2.core) {
        (Core::Cuboid(a), Core::Cuboid(b)) => box_overlap(a, b, &BOX_AXES, &BOX_AXES, pos12),
        (Core::Cuboid(a), Core::Segment(b)) => box_overlap(a, b, &[], &[b.b - b.a], pos12),
        (Core::Segment(a), Core::Cuboid(b)) => {
            let pos21 = pos12.inverse();
            swapped(box_overlap(b, a, &[], &[a.b - a.a], &pos21), pos12)
        }
        _ => unreachable!("only box pairs reach the separating axes"),
    };
    match (&s1.core, &s2.core) {
        (Core::Segment(a), Core::Segment(b)) => Some(segment_segment(pos12, a, b)),
        (Core::Point | Core::Other, _) | (_, Core::Point | Core::Other) => None,
        _ => {
            let (g1, g2) = (s1.core_support_map()?, s2.core_support_map()?);
            Some(gjk_apart(pos12, g1, g2).unwrap_or_else(overlap))
        }
    }
}

/// The closest (or deepest) features of shape 1 at `p1` and shape 2 at `p2`, when their signed
/// distance is at most `max_distance`; `None` beyond it.
pub fn proximity(
    p1: &Isometry3<f64>,
    s1: &Shape,
    p2: &Isometry3<f64>,
    s2: &Shape,
    max_distance: f64,
) -> Option<Proximity> {
    let (pose1, pose2) = (pose_to(p1), pose_to(p2));
    let pos12 = pose1.inv_mul(&pose2);
    if let Some(c) = polytope_cores(&pos12, s1, s2) {
        let distance = c.distance - s1.radius - s2.radius;
        if distance > max_distance {
            return None;
        }
        let n = pose1.rotation * c.normal1;
        return Some(Proximity {
            distance,
            point1: vec_from(pose1 * c.point1 + n * s1.radius),
            point2: vec_from(pose1 * c.point2 - n * s2.radius),
            normal1: vec_from(n),
        });
    }
    let c = query::contact(
        &pose1,
        s1.shape.as_ref(),
        &pose2,
        s2.shape.as_ref(),
        max_distance,
    )
    .ok()??;
    Some(Proximity {
        distance: c.dist,
        point1: vec_from(c.point1),
        point2: vec_from(c.point2),
        normal1: vec_from(c.normal1),
    })
}

/// Distance when apart, minus the penetration depth when overlapping (m).
pub fn signed_distance(p1: &Isometry3<f64>, s1: &Shape, p2: &Isometry3<f64>, s2: &Shape) -> f64 {
    // Unbounded, every pair of primitives has an answer; `None` is left only for composite
    // shapes (a user's meshes) that are apart, and for an EPA failure on a grazing overlap.
    proximity(p1, s1, p2, s2, f64::MAX).map_or_else(
        || {
            query::distance(
                &pose_to(p1),
                s1.shape.as_ref(),
                &pose_to(p2),
                s2.shape.as_ref(),
            )
            .map_or(0.0, |d| d.distance)
        },
        |c| c.distance,
    )
}

/// Whether two shapes touch or overlap (parry's intersection test; for meshes, whether their
/// surfaces do).
pub fn intersects(p1: &Isometry3<f64>, s1: &Shape, p2: &Isometry3<f64>, s2: &Shape) -> bool {
    query::intersection_test(
        &pose_to(p1),
        s1.shape.as_ref(),
        &pose_to(p2),
        s2.shape.as_ref(),
    )
    .is_ok_and(|i| i.intersecting)
}

/// Distance, 0 when touching or overlapping (m).
pub fn distance(p1: &Isometry3<f64>, s1: &Shape, p2: &Isometry3<f64>, s2: &Shape) -> f64 {
    signed_distance(p1, s1, p2, s2).max(0.0)
}
