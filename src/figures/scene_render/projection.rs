//! From 3-D world points to a panel's 2-D drawing: the view projections, sample points of arm
//! primitives and obstacle outlines, convex hulls, and the data window of a panel.
use crate::robot::Geometry;
use crate::sim::scenes::scene::ObstacleShape;
use nalgebra::{Isometry3, Point3, Vector3};

/// A 2-D projection of world points.
#[derive(Clone, Copy)]
pub(super) enum View {
    Top,
    /// Horizontal axis: the unit azimuth direction (ux, uy); vertical: z.
    Side(f64, f64),
}

impl View {
    pub(super) fn project(&self, p: &Vector3<f64>) -> (f64, f64) {
        match *self {
            View::Top => (p.x, p.y),
            View::Side(ux, uy) => (p.x * ux + p.y * uy, p.z),
        }
    }

    /// Axis descriptions (horizontal, vertical).
    pub(super) fn axis_names(&self) -> (&'static str, &'static str) {
        match self {
            View::Top => ("x (m)", "y (m)"),
            View::Side(..) => ("horizontal, along the target azimuth (m)", "z (m)"),
        }
    }
}

/// Convex hull (monotone chain), counter-clockwise.
pub(super) fn hull(mut pts: Vec<(f64, f64)>) -> Vec<(f64, f64)> {
    pts.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.total_cmp(&b.1)));
    pts.dedup();
    if pts.len() < 3 {
        return pts;
    }
    let cross = |o: (f64, f64), a: (f64, f64), b: (f64, f64)| {
        (a.0 - o.0) * (b.1 - o.1) - (a.1 - o.1) * (b.0 - o.0)
    };
    let mut h: Vec<(f64, f64)> = Vec::with_capacity(pts.len() * 2);
    for pass in 0..2 {
        let start = h.len();
        let it: Box<dyn Iterator<Item = &(f64, f64)>> = if pass == 0 {
            Box::new(pts.iter())
        } else {
            Box::new(pts.iter().rev())
        };
        for &p in it {
            while h.len() >= start + 2 && cross(h[h.len() - 2], h[h.len() - 1], p) <= 0.0 {
                h.pop();
            }
            h.push(p);
        }
        h.pop();
    }
    h
}

/// Sixteen points on a circle of radius `r` in the plane z = `z` (local frame).
fn ring(r: f64, z: f64, out: &mut Vec<Point3<f64>>) {
    for k in 0..16 {
        let a = k as f64 * std::f64::consts::TAU / 16.0;
        out.push(Point3::new(r * a.cos(), r * a.sin(), z));
    }
}

/// Surface sample points of an arm primitive (box corners; sphere/cylinder/capsule rings).
pub(super) fn primitive_points(g: &Geometry, pose: &Isometry3<f64>) -> Vec<Vector3<f64>> {
    let mut local = Vec::new();
    match g {
        Geometry::Box { size } => {
            for sx in [-0.5, 0.5] {
                for sy in [-0.5, 0.5] {
                    for sz in [-0.5, 0.5] {
                        local.push(Point3::new(sx * size.x, sy * size.y, sz * size.z));
                    }
                }
            }
        }
        Geometry::Sphere { radius } => {
            for z in [-0.7f64, 0.0, 0.7] {
                ring(radius * (1.0 - z * z).sqrt(), radius * z, &mut local);
            }
            local.push(Point3::new(0.0, 0.0, *radius));
            local.push(Point3::new(0.0, 0.0, -*radius));
        }
        // `pose` already includes the parry fix-up rotation for cylinders (axis along y there).
        Geometry::Cylinder { radius, length } => {
            for y in [-length / 2.0, length / 2.0] {
                for k in 0..16 {
                    let a = k as f64 * std::f64::consts::TAU / 16.0;
                    local.push(Point3::new(radius * a.cos(), y, radius * a.sin()));
                }
            }
        }
        Geometry::Capsule { radius, length } => {
            for z in [-length / 2.0, length / 2.0] {
                for dz in [-1.0, -0.7, 0.0, 0.7, 1.0] {
                    ring(
                        radius * (1.0f64 - dz * dz).max(0.0).sqrt(),
                        z + radius * dz,
                        &mut local,
                    );
                }
            }
        }
        Geometry::Mesh { .. } => {}
    }
    local.iter().map(|p| (pose * p).coords).collect()
}

/// Outline of an obstacle at centre `c` in a view (obstacles are axis-aligned, capsules along z).
pub(super) fn obstacle_outline(s: &ObstacleShape, c: &Vector3<f64>, view: View) -> Vec<(f64, f64)> {
    let mut pts = Vec::new();
    let circle = |r: f64, at: (f64, f64), out: &mut Vec<(f64, f64)>| {
        for k in 0..48 {
            let a = k as f64 * std::f64::consts::TAU / 48.0;
            out.push((at.0 + r * a.cos(), at.1 + r * a.sin()));
        }
    };
    match *s {
        ObstacleShape::Sphere { radius } => circle(radius, view.project(c), &mut pts),
        ObstacleShape::Capsule {
            half_height,
            radius,
        } => {
            for dz in [-half_height, half_height] {
                circle(
                    radius,
                    view.project(&(c + Vector3::new(0.0, 0.0, dz))),
                    &mut pts,
                );
            }
        }
        ObstacleShape::Box { half_extents: h } => {
            for sx in [-1.0, 1.0] {
                for sy in [-1.0, 1.0] {
                    for sz in [-1.0, 1.0] {
                        let p = c + Vector3::new(sx * h[0], sy * h[1], sz * h[2]);
                        pts.push(view.project(&p));
                    }
                }
            }
        }
    }
    hull(pts)
}

/// Data ranges (x, y) of a panel.
pub(super) type Window = ((f64, f64), (f64, f64));

/// Plot width and height in pixels of a panel `dim` pixels large, less its axis label areas and
/// caption.
pub(super) fn plot_size(dim: (u32, u32)) -> (f64, f64) {
    (dim.0 as f64 - 70.0, dim.1 as f64 - 90.0)
}

/// Data ranges with the panel's pixel aspect ratio (so circles stay round), around `pts`.
pub(super) fn fit(pts: &[(f64, f64)], w: f64, h: f64, pad: f64) -> Window {
    let (mut x0, mut x1, mut y0, mut y1) = (
        f64::INFINITY,
        f64::NEG_INFINITY,
        f64::INFINITY,
        f64::NEG_INFINITY,
    );
    for &(x, y) in pts {
        x0 = x0.min(x);
        x1 = x1.max(x);
        y0 = y0.min(y);
        y1 = y1.max(y);
    }
    if !x0.is_finite() {
        (x0, x1, y0, y1) = (-0.1, 0.1, -0.1, 0.1);
    }
    let (cx, cy) = ((x0 + x1) / 2.0, (y0 + y1) / 2.0);
    let mut sx = (x1 - x0) / 2.0 + pad;
    let mut sy = (y1 - y0) / 2.0 + pad;
    if sx / sy < w / h {
        sx = sy * w / h;
    } else {
        sy = sx * h / w;
    }
    ((cx - sx, cx + sx), (cy - sy, cy + sy))
}
