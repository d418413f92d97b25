//! An exact, self-contained f64 signed-distance oracle for pairs of boxes, spheres and capsules.
//!
//! It is the independent truth that the project's GJK/EPA-based routine (parry3d-f64) is tested
//! against, so it uses no collision library and no iteration: only `nalgebra` arithmetic and
//! closed forms that a reader can check one function at a time.
//!
//! # Method
//! 1. **Core + radius.** Every shape is a convex *core* swept by a ball ([`Core::of`]): a box is
//!    its own core with radius 0, a sphere is its centre point with radius r, a capsule is its
//!    axis segment with radius r. The signed distance of two convex sets is the signed distance
//!    of the origin to the boundary of their Minkowski difference; sweeping the shapes by balls
//!    sweeps that difference by a ball of radius r1 + r2, which lowers the signed distance of
//!    every point by exactly r1 + r2, apart or penetrating. Hence
//!    `signed_distance = sd(core1, core2) - r1 - r2`.
//! 2. **Separated cores.** The distance is attained between a feature of each core, so it is
//!    the least distance over the feature pairs, each in closed form: point–point, point–segment
//!    (clamped projection), segment–segment (Ericson's `ClosestPtSegmentSegment`), point–box
//!    (clamping in the box frame). A segment and a box are closest at an endpoint or on a box
//!    edge (a segment parallel to a face is as close at an endpoint or where it crosses an edge);
//!    two boxes are closest at a vertex of one or on an edge of each.
//! 3. **Overlapping cores.** Overlap and penetration depth come from the separating-axis
//!    theorem. The Minkowski difference of a box and a box (or a segment) is a convex polytope
//!    whose facets are parallel to a face of either box or to one edge (or segment) direction of
//!    each, so its facet normals are among the tested axes. The depth of a point inside a convex
//!    polytope is its least distance to a facet plane, i.e. the least overlap along a facet
//!    normal; any other unit axis overlaps at least that much, so extra axes do no harm and the
//!    minimum is exact. Points and segments have no volume: when they touch, depth is 0.
//!
//! # Numerics
//! Each box computation runs in a box's own frame, where that box's axes are exactly the unit
//! vectors: cross products with them are then exact (they only permute and negate components),
//! so even nearly parallel edge axes keep their exact direction. Segment–segment takes the
//! line–line parameter in a cross-product form that stays accurate for nearly parallel segments.

use nalgebra::{Isometry3, Matrix3, Point3, Vector3};

/// A shape in its local frame; [`signed_distance`] takes its world pose separately.
#[derive(Clone, Copy, Debug)]
pub enum OracleShape {
    /// Axis-aligned in its local frame, centred at the origin.
    Box {
        half: Vector3<f64>,
    },
    Sphere {
        radius: f64,
    },
    /// Segment from (0,0,-half_height) to (0,0,+half_height) in the local frame, swept by `radius`.
    Capsule {
        half_height: f64,
        radius: f64,
    },
}

/// Signed distance between shape 1 at pose p1 and shape 2 at pose p2 (world frame):
/// the Euclidean distance when apart, minus the penetration depth (minimum translation distance) when overlapping.
pub fn signed_distance(
    p1: &Isometry3<f64>,
    s1: &OracleShape,
    p2: &Isometry3<f64>,
    s2: &OracleShape,
) -> f64 {
    let (core1, radius1) = Core::of(p1, s1);
    let (core2, radius2) = Core::of(p2, s2);
    core_signed_distance(&core1, &core2) - radius1 - radius2
}

/// Cross products of unit directions shorter than this (the sine of the angle between them) are
/// not used as separating axes. Such directions are parallel to within 1e-12 rad, and the facet
/// their axis would bound is a sliver at most this sine times an edge length wide (< 1e-12 m for
/// shapes under a metre): that is all leaving it out can change the depth by. The axes kept are
/// exact (see Numerics above), so short ones lose no accuracy; the threshold only keeps out 0/0
/// and the rounding noise of parallel directions.
const MIN_AXIS_SINE: f64 = 1e-12;

/// A segment whose squared length is at most this (1e-12 m long) is treated as its first end.
const POINT_LIKE_LENGTH_SQ: f64 = 1e-24;

/// The vertex pairs of a box's 12 edges, with vertex `i` at the signs of bits 0, 1, 2 of `i`
/// (see [`corner_signs`]): each pair differs in exactly one bit.
const BOX_EDGES: [(usize, usize); 12] = [
    (0, 1),
    (2, 3),
    (4, 5),
    (6, 7),
    (0, 2),
    (1, 3),
    (4, 6),
    (5, 7),
    (0, 4),
    (1, 5),
    (2, 6),
    (3, 7),
];

/// The convex core of a shape, in world coordinates.
enum Core {
    Point(Vector3<f64>),
    Segment(Segment),
    Cuboid(Cuboid),
}

impl Core {
    /// The core of `shape` at `pose` and the radius by which it is swept.
    fn of(pose: &Isometry3<f64>, shape: &OracleShape) -> (Core, f64) {
        match *shape {
            OracleShape::Box { half } => (Core::Cuboid(Cuboid::posed(pose, half)), 0.0),
            OracleShape::Sphere { radius } => (Core::Point(pose.translation.vector), radius),
            OracleShape::Capsule {
                half_height,
                radius,
            } => {
                let end = |z: f64| pose.transform_point(&Point3::new(0.0, 0.0, z)).coords;
                let axis = Segment {
                    a: end(-half_height),
                    b: end(half_height),
                };
                (Core::Segment(axis), radius)
            }
        }
    }
}

/// Signed distance between two cores: distance when apart, minus the penetration depth when
/// overlapping. Mixed pairs share one routine for both orders, so those are exactly symmetric.
fn core_signed_distance(core1: &Core, core2: &Core) -> f64 {
    match (core1, core2) {
        (Core::Point(p), Core::Point(q)) => (p - q).norm(),
        (Core::Point(p), Core::Segment(s)) | (Core::Segment(s), Core::Point(p)) => {
            (s.closest_point(p) - p).norm()
        }
        (Core::Segment(s), Core::Segment(t)) => segment_segment_distance(s, t),
        (Core::Point(p), Core::Cuboid(c)) | (Core::Cuboid(c), Core::Point(p)) => {
            point_box_signed_distance(p, c)
        }
        (Core::Segment(s), Core::Cuboid(c)) | (Core::Cuboid(c), Core::Segment(s)) => {
            segment_box_signed_distance(s, c)
        }
        (Core::Cuboid(a), Core::Cuboid(b)) => box_box_signed_distance(a, b),
    }
}

/// The segment from `a` to `b` (a single point when they coincide).
#[derive(Clone, Copy)]
struct Segment {
    a: Vector3<f64>,
    b: Vector3<f64>,
}

impl Segment {
    fn direction(&self) -> Vector3<f64> {
        self.b - self.a
    }

    fn midpoint(&self) -> Vector3<f64> {
        (self.a + self.b) * 0.5
    }

    /// The point at parameter `t` (0 at `a`, 1 at `b`).
    fn at(&self, t: f64) -> Vector3<f64> {
        self.a + self.direction() * t
    }

    /// The point of the segment nearest to `p`: the projection onto the line, clamped.
    fn closest_point(&self, p: &Vector3<f64>) -> Vector3<f64> {
        let d = self.direction();
        let length_sq = d.norm_squared();
        if length_sq <= POINT_LIKE_LENGTH_SQ {
            return self.a;
        }
        self.at(clamp_unit((p - self.a).dot(&d) / length_sq))
    }
}

/// A box in some frame: centre, orthonormal axes (the columns of `axes`), half extents.
#[derive(Clone, Copy)]
struct Cuboid {
    centre: Vector3<f64>,
    axes: Matrix3<f64>,
    half: Vector3<f64>,
}

impl Cuboid {
    /// The box with half extents `half`, axis-aligned in the frame `pose` maps to the world.
    fn posed(pose: &Isometry3<f64>, half: Vector3<f64>) -> Self {
        Cuboid {
            centre: pose.translation.vector,
            axes: pose.rotation.to_rotation_matrix().into_inner(),
            half,
        }
    }

    /// The box with half extents `half` in its own frame: centred at the origin, axes the unit vectors.
    fn axis_aligned(half: Vector3<f64>) -> Self {
        Cuboid {
            centre: Vector3::zeros(),
            axes: Matrix3::identity(),
            half,
        }
    }

    /// Coordinates of `p` in this box's own frame.
    fn local_coordinates(&self, p: &Vector3<f64>) -> Vector3<f64> {
        self.axes.tr_mul(&(p - self.centre))
    }

    /// This box in the coordinates of `frame`'s own frame.
    fn in_frame_of(&self, frame: &Cuboid) -> Cuboid {
        Cuboid {
            centre: frame.local_coordinates(&self.centre),
            axes: frame.axes.tr_mul(&self.axes),
            half: self.half,
        }
    }

    fn axis_directions(&self) -> [Vector3<f64>; 3] {
        std::array::from_fn(|i| self.axes.column(i).into_owned())
    }

    /// The vertices, vertex `i` at the signs [`corner_signs`] gives.
    fn vertices(&self) -> [Vector3<f64>; 8] {
        std::array::from_fn(|i| self.centre + self.axes * self.half.component_mul(&corner_signs(i)))
    }

    fn edges(&self) -> [Segment; 12] {
        let v = self.vertices();
        BOX_EDGES.map(|(i, j)| Segment { a: v[i], b: v[j] })
    }

    /// Half the width of the box's projection onto the unit axis `n`.
    fn projection_radius(&self, n: &Vector3<f64>) -> f64 {
        self.axes.tr_mul(n).abs().dot(&self.half)
    }
}

/// Signs of the box vertex `i` along the box axes: bit k of `i` set means + along axis k.
fn corner_signs(i: usize) -> Vector3<f64> {
    Vector3::from_fn(|k, _| if i >> k & 1 == 1 { 1.0 } else { -1.0 })
}

fn clamp_unit(t: f64) -> f64 {
    t.clamp(0.0, 1.0)
}

/// Point–box: outside, the nearest point is `p` clamped into the box in its frame, at the
/// per-axis excesses; inside, the nearest face is the one with the least slack.
fn point_box_signed_distance(p: &Vector3<f64>, cuboid: &Cuboid) -> f64 {
    let excess = cuboid.local_coordinates(p).abs() - cuboid.half;
    let most = excess.max();
    if most > 0.0 {
        excess.map(|e| e.max(0.0)).norm()
    } else {
        most
    }
}

/// Segment–box, in the box's own frame: the SAT depth when they overlap, else the least of the
/// endpoint–box and segment–edge distances.
fn segment_box_signed_distance(segment: &Segment, cuboid: &Cuboid) -> f64 {
    let local = Segment {
        a: cuboid.local_coordinates(&segment.a),
        b: cuboid.local_coordinates(&segment.b),
    };
    let aligned = Cuboid::axis_aligned(cuboid.half);
    let depth = segment_box_penetration(&local, &aligned);
    if depth > 0.0 {
        return -depth;
    }
    let endpoints = [local.a, local.b].map(|p| point_box_signed_distance(&p, &aligned));
    let edges = aligned
        .edges()
        .map(|edge| segment_segment_distance(&local, &edge));
    endpoints
        .into_iter()
        .chain(edges)
        .fold(f64::INFINITY, f64::min)
}

/// SAT depth of a segment and a box: axes are the 3 face normals and the segment direction
/// crossed with the 3 box axes (a point-like segment has no direction and so only the faces).
fn segment_box_penetration(segment: &Segment, cuboid: &Cuboid) -> f64 {
    let d = segment.direction();
    let direction = (d.norm_squared() > POINT_LIKE_LENGTH_SQ).then(|| d.normalize());
    let box_axes = cuboid.axis_directions();
    let offset = segment.midpoint() - cuboid.centre;
    let overlap =
        |n: &Vector3<f64>| cuboid.projection_radius(n) + 0.5 * d.dot(n).abs() - offset.dot(n).abs();
    sat_penetration(&box_axes, &box_axes, direction.as_slice(), overlap)
}

/// Box–box, in box 1's own frame: the SAT depth when they overlap, else the least of the
/// vertex–box distances (both ways) and the 144 edge–edge distances.
fn box_box_signed_distance(box1: &Cuboid, box2: &Cuboid) -> f64 {
    let a = Cuboid::axis_aligned(box1.half);
    let b = box2.in_frame_of(box1);
    let depth = box_box_penetration(&a, &b);
    if depth > 0.0 {
        return -depth;
    }
    let vertices_a = a.vertices().map(|v| point_box_signed_distance(&v, &b));
    let vertices_b = b.vertices().map(|v| point_box_signed_distance(&v, &a));
    let (edges_a, edges_b) = (a.edges(), b.edges());
    let edge_pairs = edges_a.iter().flat_map(|ea| {
        edges_b
            .iter()
            .map(move |eb| segment_segment_distance(ea, eb))
    });
    vertices_a
        .into_iter()
        .chain(vertices_b)
        .chain(edge_pairs)
        .fold(f64::INFINITY, f64::min)
}

/// SAT depth of two boxes: the 3 + 3 face normals and the 9 cross products of their axes.
fn box_box_penetration(a: &Cuboid, b: &Cuboid) -> f64 {
    let (axes_a, axes_b) = (a.axis_directions(), b.axis_directions());
    let faces: [Vector3<f64>; 6] =
        std::array::from_fn(|i| if i < 3 { axes_a[i] } else { axes_b[i - 3] });
    let offset = b.centre - a.centre;
    let overlap =
        |n: &Vector3<f64>| a.projection_radius(n) + b.projection_radius(n) - offset.dot(n).abs();
    sat_penetration(&faces, &axes_a, &axes_b, overlap)
}

/// Penetration depth by the separating-axis theorem: the least `overlap` (of the two
/// projections on a unit axis) over the face normals and the normalised cross products of
/// the edge directions `edges1` × `edges2`. It is ≤ 0 when some axis separates (or touches).
fn sat_penetration(
    face_normals: &[Vector3<f64>],
    edges1: &[Vector3<f64>],
    edges2: &[Vector3<f64>],
    overlap: impl Fn(&Vector3<f64>) -> f64,
) -> f64 {
    let cross_axes = edges1
        .iter()
        .flat_map(|e1| edges2.iter().map(move |e2| e1.cross(e2)))
        .filter_map(|c| {
            let sine = c.norm();
            (sine >= MIN_AXIS_SINE).then(|| c / sine)
        });
    face_normals
        .iter()
        .copied()
        .chain(cross_axes)
        .map(|n| overlap(&n))
        .fold(f64::INFINITY, f64::min)
}

/// Distance between two segments, at the closest parameters [`closest_parameters`] finds.
fn segment_segment_distance(s1: &Segment, s2: &Segment) -> f64 {
    let (s, t) = closest_parameters(s1, s2);
    (s1.at(s) - s2.at(t)).norm()
}

/// Ericson's `ClosestPtSegmentSegment` (Real-Time Collision Detection, 5.1.9): the parameters
/// (s, t) of the closest points of two segments, either of which may be a point. The line–line
/// parameter is clamped to segment 1, t follows from it, and if t leaves [0, 1] it is clamped
/// and s recomputed; parallel segments take s = 0 (every s is then as close).
fn closest_parameters(s1: &Segment, s2: &Segment) -> (f64, f64) {
    let (d1, d2) = (s1.direction(), s2.direction());
    let r = s1.a - s2.a;
    let (a, e, f) = (d1.norm_squared(), d2.norm_squared(), d2.dot(&r));
    let (point1, point2) = (a <= POINT_LIKE_LENGTH_SQ, e <= POINT_LIKE_LENGTH_SQ);
    if point1 && point2 {
        return (0.0, 0.0);
    }
    if point1 {
        return (0.0, clamp_unit(f / e));
    }
    let c = d1.dot(&r);
    if point2 {
        return (clamp_unit(-c / a), 0.0);
    }
    let b = d1.dot(&d2);
    let s = clamp_unit(line_line_parameter(&d1, &d2, &r));
    let t = (b * s + f) / e;
    if t < 0.0 {
        (clamp_unit(-c / a), 0.0)
    } else if t > 1.0 {
        (clamp_unit((b - c) / a), 1.0)
    } else {
        (s, t)
    }
}

/// The parameter on line 1 (through a1 along d1) of its closest point to line 2 (through a2
/// along d2), r = a1 − a2; 0 for parallel lines. Ericson's (bf − ce)/(ae − b²) equals
/// (d1×d2)·(d2×r)/|d1×d2|² (Lagrange's identity). For lines at a small angle θ the dot-product
/// form loses about ε/θ² of relative accuracy to cancellation, the cross-product form only about
/// ε/θ; and an error Δs moves the distance by at most Δs·|d1|·θ, so the distance keeps an error
/// of about ε times the lengths (Ericson's form gives ~1e-9 m for nearly parallel crossing
/// segments at θ ~ 1e-8).
fn line_line_parameter(d1: &Vector3<f64>, d2: &Vector3<f64>, r: &Vector3<f64>) -> f64 {
    let n = d1.cross(d2);
    let n_sq = n.norm_squared();
    if n_sq == 0.0 {
        return 0.0;
    }
    n.dot(&d2.cross(r)) / n_sq
}
