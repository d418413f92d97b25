//! What the render needs from the simulation at one recorded step: the arm's primitives as world
//! sample points with each link's clearance, and the closest points of the critical pair.
use super::projection::primitive_points;
use crate::sim::context::SimContext;
use crate::sim::distance::proximity;
use crate::sim::geometry::obstacle_shape;
use crate::sim::runner::Trace;
use crate::sim::scenes::scene::Scene;
use nalgebra::{Isometry3, Vector3};

/// One arm snapshot: per collision primitive, world sample points and its link's clearance.
pub(super) struct Snapshot {
    pub(super) t: f64,
    pub(super) shapes: Vec<(usize, Vec<Vector3<f64>>)>,
    pub(super) link_clearance: Vec<f64>,
}

pub(super) fn snapshot(ctx: &SimContext, scene: &Scene, trace: &Trace, step: usize) -> Snapshot {
    let g = &ctx.geometry;
    let q = trace.joints[step];
    let t = trace.times[step];
    let poses = g.shape_poses(&ctx.chain, &q);
    let mut link_clearance = vec![f64::INFINITY; g.link_names.len()];
    for o in &scene.obstacles {
        if let Some(c) = o.position(t) {
            let d = g.link_clearances(&poses, &obstacle_shape(&o.shape), &c);
            for (a, b) in link_clearance.iter_mut().zip(d) {
                *a = a.min(b);
            }
        }
    }
    let shapes = g
        .shapes
        .iter()
        .zip(&poses)
        .map(|(s, p)| (s.chain_link, primitive_points(&s.geometry, p)))
        .collect();
    Snapshot {
        t,
        shapes,
        link_clearance,
    }
}

/// Closest points between the critical link's primitives and the critical obstacle at `step`,
/// with their signed distance.
pub(super) fn critical_points(
    ctx: &SimContext,
    scene: &Scene,
    trace: &Trace,
    step: usize,
    link: usize,
    obstacle: usize,
) -> Option<(Vector3<f64>, Vector3<f64>, f64)> {
    let g = &ctx.geometry;
    let t = trace.times[step];
    let o = scene.obstacles.get(obstacle)?;
    let c = o.position(t)?;
    let op = Isometry3::translation(c.x, c.y, c.z);
    let os = obstacle_shape(&o.shape);
    let poses = g.shape_poses(&ctx.chain, &trace.joints[step]);
    let mut best: Option<(Vector3<f64>, Vector3<f64>, f64)> = None;
    for (s, p) in g.shapes.iter().zip(&poses) {
        if s.chain_link != link {
            continue;
        }
        let Some(c) = proximity(p, &s.shape, &op, &os, f64::MAX) else {
            continue;
        };
        let (x, y, d) = (c.point1, c.point2, c.distance);
        if best.as_ref().is_none_or(|b| d < b.2) {
            best = Some((x, y, d));
        }
    }
    best
}
