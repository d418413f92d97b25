//! SVG render of an episode, in 3-D truth: a top view (xy), a side view (the vertical plane through
//! the target's azimuth) and a close-up of the critical point (the closest link–obstacle pair at the
//! minimum-clearance time). The arm is drawn from FK link frames at several times, each collision
//! primitive projected as a polygon and coloured by its link's clearance at that moment.
use super::context::SimContext;
use super::geometry::{obstacle_shape, signed_distance};
use super::runner::{ee_positions, SceneResult, Trace};
use super::scene::{ObstacleShape, Scene};
use crate::error::{Error, Result};
use crate::robot::Geometry;
use crate::util::atomic_file::write_bytes_atomically;
use nalgebra::{Isometry3, Point3, Vector3};
use plotters::prelude::*;
use std::path::Path;

/// Arm snapshots drawn per view (evenly spaced, first and last step included).
pub const SNAPSHOTS: usize = 6;
const NEAR: f64 = 0.010;
const SIZE: (u32, u32) = (1650, 620);

const CONTACT: RGBColor = RGBColor(214, 39, 40);
const CLOSE: RGBColor = RGBColor(255, 127, 14);
const CLEAR: RGBColor = RGBColor(44, 160, 44);
const OBSTACLE: RGBColor = RGBColor(90, 110, 160);
const PATH: RGBColor = RGBColor(31, 119, 180);

/// A 2-D projection of world points.
#[derive(Clone, Copy)]
enum View {
    Top,
    /// Horizontal axis: the unit azimuth direction (ux, uy); vertical: z.
    Side(f64, f64),
}

impl View {
    fn project(&self, p: &Vector3<f64>) -> (f64, f64) {
        match *self {
            View::Top => (p.x, p.y),
            View::Side(ux, uy) => (p.x * ux + p.y * uy, p.z),
        }
    }
}

fn colour(d: f64) -> RGBColor {
    if d <= 0.0 {
        CONTACT
    } else if d < NEAR {
        CLOSE
    } else {
        CLEAR
    }
}

/// Convex hull (monotone chain), counter-clockwise.
fn hull(mut pts: Vec<(f64, f64)>) -> Vec<(f64, f64)> {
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

/// Surface sample points of an arm primitive (box corners; sphere/cylinder/capsule rings).
fn primitive_points(g: &Geometry, pose: &Isometry3<f64>) -> Vec<Vector3<f64>> {
    let mut local = Vec::new();
    let ring = |r: f64, z: f64, out: &mut Vec<Point3<f64>>| {
        for k in 0..16 {
            let a = k as f64 * std::f64::consts::TAU / 16.0;
            out.push(Point3::new(r * a.cos(), r * a.sin(), z));
        }
    };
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
fn obstacle_outline(s: &ObstacleShape, c: &Vector3<f64>, view: View) -> Vec<(f64, f64)> {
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

/// One arm snapshot: per collision primitive, world sample points and its link's clearance.
struct Snapshot {
    t: f64,
    shapes: Vec<(usize, Vec<Vector3<f64>>)>,
    link_clearance: Vec<f64>,
}

fn snapshot(ctx: &SimContext, scene: &Scene, trace: &Trace, step: usize) -> Snapshot {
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

/// Data ranges with the panel's pixel aspect ratio (so circles stay round), around `pts`.
fn fit(pts: &[(f64, f64)], w: f64, h: f64, pad: f64) -> ((f64, f64), (f64, f64)) {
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

type Area<'a> = DrawingArea<SVGBackend<'a>, plotters::coord::Shift>;

fn err(out: &Path, e: impl std::fmt::Display) -> Error {
    Error::Invalid(format!("{}: SVG render failed: {e}", out.display()))
}

/// A filled polygon with its closed outline drawn over it.
fn draw_outlined<DB: DrawingBackend>(
    chart: &mut ChartContext<
        '_,
        DB,
        Cartesian2d<plotters::coord::types::RangedCoordf64, plotters::coord::types::RangedCoordf64>,
    >,
    out: &Path,
    poly: Vec<(f64, f64)>,
    fill: RGBAColor,
    edge: RGBAColor,
) -> Result<()> {
    chart
        .draw_series(std::iter::once(Polygon::new(poly.clone(), fill.filled())))
        .map_err(|e| err(out, e))?;
    let mut closed = poly;
    closed.push(closed[0]);
    chart
        .draw_series(std::iter::once(PathElement::new(closed, edge)))
        .map_err(|e| err(out, e))?;
    Ok(())
}

struct Panel<'s> {
    title: String,
    view: View,
    snaps: Vec<&'s Snapshot>,
    /// Only these chain links are drawn (None: all).
    links: Option<Vec<usize>>,
    /// Obstacles drawn: (index, times).
    obstacles: Vec<(usize, Vec<f64>)>,
    path: bool,
    window: Option<((f64, f64), (f64, f64))>,
    critical: Option<(Vector3<f64>, Vector3<f64>, String)>,
}

#[allow(clippy::too_many_arguments)]
fn draw_panel(
    area: &Area,
    out: &Path,
    ctx: &SimContext,
    scene: &Scene,
    ee: &[Vector3<f64>],
    p: &Panel,
    legend: bool,
) -> Result<()> {
    let (w, h) = area.dim_in_pixel();
    let (w, h) = (w as f64 - 70.0, h as f64 - 90.0);
    let (xr, yr) = match p.window {
        Some(win) => win,
        None => {
            let mut pts: Vec<(f64, f64)> = Vec::new();
            for s in &p.snaps {
                for (_, sp) in &s.shapes {
                    pts.extend(sp.iter().map(|v| p.view.project(v)));
                }
            }
            for (i, ts) in &p.obstacles {
                for &t in ts {
                    if let Some(c) = scene.obstacles[*i].position(t) {
                        pts.extend(obstacle_outline(&scene.obstacles[*i].shape, &c, p.view));
                    }
                }
            }
            pts.push(p.view.project(&scene.target.position));
            fit(&pts, w, h, 0.02)
        }
    };
    let (ux, uy) = match p.view {
        View::Top => ("x (m)", "y (m)"),
        View::Side(..) => ("horizontal, along the target azimuth (m)", "z (m)"),
    };
    let mut chart = ChartBuilder::on(area)
        .caption(&p.title, ("sans-serif", 18))
        .margin(8)
        .x_label_area_size(35)
        .y_label_area_size(55)
        .build_cartesian_2d(xr.0..xr.1, yr.0..yr.1)
        .map_err(|e| err(out, e))?;
    chart
        .configure_mesh()
        .x_desc(ux)
        .y_desc(uy)
        .x_labels(6)
        .y_labels(6)
        .light_line_style(WHITE.mix(0.0))
        .draw()
        .map_err(|e| err(out, e))?;
    // Obstacles, oldest most faded.
    for (i, ts) in &p.obstacles {
        let o = &scene.obstacles[*i];
        let n = ts.len();
        for (k, &t) in ts.iter().enumerate() {
            let Some(c) = o.position(t) else { continue };
            let alpha = if n == 1 {
                0.45
            } else {
                0.12 + 0.38 * (k + 1) as f64 / n as f64
            };
            let poly = obstacle_outline(&o.shape, &c, p.view);
            draw_outlined(
                &mut chart,
                out,
                poly,
                OBSTACLE.mix(alpha),
                OBSTACLE.mix(alpha + 0.2),
            )?;
            if k + 1 == n {
                let (x, y) = p.view.project(&c);
                chart
                    .draw_series(std::iter::once(Text::new(
                        format!("obstacle {i}"),
                        (x, y),
                        ("sans-serif", 12).into_font().color(&BLACK),
                    )))
                    .map_err(|e| err(out, e))?;
            }
        }
    }
    // End-effector path and target.
    if p.path && ee.len() > 1 {
        chart
            .draw_series(std::iter::once(PathElement::new(
                ee.iter().map(|v| p.view.project(v)).collect::<Vec<_>>(),
                PATH.stroke_width(2),
            )))
            .map_err(|e| err(out, e))?;
    }
    let tp = p.view.project(&scene.target.position);
    chart
        .draw_series(std::iter::once(Cross::new(tp, 7, BLACK.stroke_width(2))))
        .map_err(|e| err(out, e))?;
    // Arm snapshots, oldest most faded, each primitive as its projected outline.
    let n = p.snaps.len();
    for (k, s) in p.snaps.iter().enumerate() {
        let alpha = if n == 1 {
            0.6
        } else {
            0.15 + 0.5 * (k + 1) as f64 / n as f64
        };
        for (link, pts) in &s.shapes {
            if p.links.as_ref().is_some_and(|l| !l.contains(link)) {
                continue;
            }
            let poly = hull(pts.iter().map(|v| p.view.project(v)).collect());
            if poly.len() < 3 {
                continue;
            }
            let c = colour(s.link_clearance[*link]);
            draw_outlined(&mut chart, out, poly, c.mix(alpha), BLACK.mix(alpha * 0.8))?;
        }
    }
    if let Some((a, b, label)) = &p.critical {
        let (pa, pb) = (p.view.project(a), p.view.project(b));
        chart
            .draw_series(std::iter::once(PathElement::new(
                vec![pa, pb],
                BLACK.stroke_width(2),
            )))
            .map_err(|e| err(out, e))?;
        for q in [pa, pb] {
            chart
                .draw_series(std::iter::once(Circle::new(q, 4, BLACK.filled())))
                .map_err(|e| err(out, e))?;
        }
        let font = ("sans-serif", 15).into_font().color(&BLACK);
        let (x0, y1) = (xr.0 + 0.03 * (xr.1 - xr.0), yr.1 - 0.04 * (yr.1 - yr.0));
        let rows = label.lines().count() as f64;
        chart
            .draw_series(std::iter::once(Rectangle::new(
                [
                    (xr.0 + 0.01 * (xr.1 - xr.0), yr.1 - 0.01 * (yr.1 - yr.0)),
                    (
                        xr.0 + 0.62 * (xr.1 - xr.0),
                        y1 - (rows - 0.2) * 0.06 * (yr.1 - yr.0),
                    ),
                ],
                WHITE.mix(0.85).filled(),
            )))
            .map_err(|e| err(out, e))?;
        for (k, line) in label.lines().enumerate() {
            let y = y1 - k as f64 * 0.06 * (yr.1 - yr.0);
            chart
                .draw_series(std::iter::once(Text::new(
                    line.to_string(),
                    (x0, y),
                    font.clone(),
                )))
                .map_err(|e| err(out, e))?;
        }
    }
    if legend {
        let entries = [
            (CONTACT, "link in contact (clearance ≤ 0)".to_string()),
            (CLOSE, format!("link clearance < {:.0} mm", NEAR * 1e3)),
            (CLEAR, format!("link clearance ≥ {:.0} mm", NEAR * 1e3)),
            (OBSTACLE, "obstacle (moving: faded = earlier)".to_string()),
            (PATH, "end-effector path".to_string()),
        ];
        let (dx, dy) = (xr.1 - xr.0, yr.1 - yr.0);
        for (k, (c, label)) in entries.iter().enumerate() {
            let y = yr.1 - (0.05 + 0.055 * k as f64) * dy;
            let x = xr.0 + 0.03 * dx;
            chart
                .draw_series(std::iter::once(Rectangle::new(
                    [(x, y - 0.012 * dy), (x + 0.04 * dx, y + 0.012 * dy)],
                    c.mix(0.8).filled(),
                )))
                .map_err(|e| err(out, e))?;
            chart
                .draw_series(std::iter::once(Text::new(
                    label.clone(),
                    (x + 0.055 * dx, y + 0.015 * dy),
                    ("sans-serif", 13).into_font().color(&BLACK),
                )))
                .map_err(|e| err(out, e))?;
        }
        let y = yr.1 - (0.05 + 0.055 * entries.len() as f64) * dy;
        chart
            .draw_series(std::iter::once(Text::new(
                "× target; arm faded = earlier".to_string(),
                (xr.0 + 0.03 * dx, y + 0.015 * dy),
                ("sans-serif", 13).into_font().color(&BLACK),
            )))
            .map_err(|e| err(out, e))?;
    }
    let _ = ctx;
    Ok(())
}

/// Closest points between the critical link's primitives and the critical obstacle at `step`.
fn critical_points(
    ctx: &SimContext,
    scene: &Scene,
    trace: &Trace,
    step: usize,
    link: usize,
    obstacle: usize,
) -> Option<(Vector3<f64>, Vector3<f64>, f64)> {
    use super::convert::{iso_to_rapier, vec_from_rapier};
    use rapier3d::parry::query;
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
        let d = signed_distance(p, &s.shape, &op, &os);
        let (a, b) = (iso_to_rapier(p), iso_to_rapier(&op));
        let pts = if d > 0.0 {
            match query::closest_points(&a, s.shape.as_ref(), &b, os.as_ref(), f32::MAX) {
                Ok(query::ClosestPoints::WithinMargin(x, y)) => {
                    Some((vec_from_rapier(x), vec_from_rapier(y)))
                }
                _ => None,
            }
        } else {
            match query::contact(&a, s.shape.as_ref(), &b, os.as_ref(), 0.0) {
                Ok(Some(k)) => Some((vec_from_rapier(k.point1), vec_from_rapier(k.point2))),
                _ => None,
            }
        };
        if let Some((x, y)) = pts {
            if best.as_ref().is_none_or(|b| d < b.2) {
                best = Some((x, y, d));
            }
        }
    }
    best
}

/// Renders the episode to `out` (SVG, written atomically).
pub fn render_episode(
    out: &Path,
    ctx: &SimContext,
    scene: &Scene,
    trace: &Trace,
    r: &SceneResult,
) -> Result<()> {
    if trace.joints.is_empty() || trace.joints.len() != trace.times.len() {
        return Err(Error::Invalid(format!(
            "{}: nothing to render (empty trace)",
            out.display()
        )));
    }
    let last = trace.joints.len() - 1;
    let mut steps: Vec<usize> = (0..SNAPSHOTS)
        .map(|k| (k * last + (SNAPSHOTS - 1) / 2) / (SNAPSHOTS - 1).max(1))
        .collect();
    steps.dedup();
    let snaps: Vec<Snapshot> = steps
        .iter()
        .map(|&s| snapshot(ctx, scene, trace, s))
        .collect();
    let times: Vec<f64> = snaps.iter().map(|s| s.t).collect();
    let ee = ee_positions(&ctx.chain, trace);
    let obstacles: Vec<(usize, Vec<f64>)> = scene
        .obstacles
        .iter()
        .enumerate()
        .map(|(i, o)| {
            let ts = if o.motion.name() == "static" {
                vec![times[times.len() - 1]]
            } else {
                times.clone()
            };
            (i, ts)
        })
        .collect();
    let tgt = scene.target.position;
    let az = tgt.y.atan2(tgt.x);
    let side = View::Side(az.cos(), az.sin());

    // The critical moment: the recorded step closest to the minimum-clearance time.
    let link_index = ctx
        .geometry
        .link_names
        .iter()
        .position(|n| *n == r.critical_link);
    let crit_step = r.min_clearance_time.is_finite().then(|| {
        trace
            .times
            .iter()
            .enumerate()
            .min_by(|a, b| {
                (a.1 - r.min_clearance_time)
                    .abs()
                    .total_cmp(&(b.1 - r.min_clearance_time).abs())
            })
            .map(|(i, _)| i)
            .unwrap_or(0)
    });
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, SIZE).into_drawing_area();
        root.fill(&WHITE).map_err(|e| err(out, e))?;
        let (header, body) = root.split_vertically(34);
        header
            .draw(&Text::new(
                format!(
                    "{} scene {} (seed {}): final error {:.1} mm, {} contact onset(s), min clearance {} — {}",
                    scene.suite.name(),
                    scene.index,
                    scene.seed,
                    r.final_error_mm,
                    r.contact_onsets,
                    if r.min_clearance_mm.is_finite() {
                        format!("{:.1} mm", r.min_clearance_mm)
                    } else {
                        "n/a".into()
                    },
                    r.end.as_str()
                ),
                (12, 9),
                ("sans-serif", 17).into_font().color(&BLACK),
            ))
            .map_err(|e| err(out, e))?;
        let panels = body.split_evenly((1, 3));
        let snap_refs: Vec<&Snapshot> = snaps.iter().collect();
        let label_times = times
            .iter()
            .map(|t| format!("{t:.2}"))
            .collect::<Vec<_>>()
            .join(", ");
        let top = Panel {
            title: format!("top view (xy), arm at t = {label_times} s"),
            view: View::Top,
            snaps: snap_refs.clone(),
            links: None,
            obstacles: obstacles.clone(),
            path: true,
            window: None,
            critical: None,
        };
        draw_panel(&panels[0], out, ctx, scene, &ee, &top, true)?;
        let sidep = Panel {
            title: format!(
                "side view (vertical plane at azimuth {:.0}°)",
                az.to_degrees()
            ),
            view: side,
            snaps: snap_refs,
            links: None,
            obstacles: obstacles.clone(),
            path: true,
            window: None,
            critical: None,
        };
        draw_panel(&panels[1], out, ctx, scene, &ee, &sidep, false)?;
        let crit = match (crit_step, link_index, r.critical_obstacle) {
            (Some(step), Some(link), Some(ob)) => {
                critical_points(ctx, scene, trace, step, link, ob).map(|p| (step, link, ob, p))
            }
            _ => None,
        };
        match crit {
            Some((step, link, ob, (a, b, d))) => {
                let snap = snapshot(ctx, scene, trace, step);
                let mid = (a + b) / 2.0;
                let half = (3.0 * d.abs()).max(0.05);
                let (pw, ph) = panels[2].dim_in_pixel();
                let (pw, ph) = (pw as f64 - 70.0, ph as f64 - 90.0);
                let m = side.project(&mid);
                let window = fit(
                    &[(m.0 - half, m.1 - half), (m.0 + half, m.1 + half)],
                    pw,
                    ph,
                    0.0,
                );
                let o = &scene.obstacles[ob];
                let close = Panel {
                    title: format!(
                        "close-up: critical pair at t = {:.3} s (side view)",
                        trace.times[step]
                    ),
                    view: side,
                    snaps: vec![&snap],
                    links: Some(vec![link]),
                    obstacles: vec![(ob, vec![trace.times[step]])],
                    path: false,
                    window: Some(window),
                    critical: Some((
                        a,
                        b,
                        format!(
                            "clearance {:.1} mm{}\nlink: {}\nobstacle {} ({}, {})",
                            d * 1e3,
                            if d <= 0.0 { " (penetration)" } else { "" },
                            ctx.geometry.link_names[link],
                            ob,
                            o.shape.kind(),
                            o.motion.name()
                        ),
                    )),
                };
                draw_panel(&panels[2], out, ctx, scene, &ee, &close, false)?;
            }
            None => {
                panels[2]
                    .draw(&Text::new(
                        "no obstacle present: no critical point",
                        (20, 40),
                        ("sans-serif", 16).into_font().color(&BLACK),
                    ))
                    .map_err(|e| err(out, e))?;
            }
        }
        root.present().map_err(|e| err(out, e))?;
    }
    write_bytes_atomically(out, svg.as_bytes())
}
