//! SVG render of an episode, in 3-D truth: a top view (xy), a side view (the vertical plane through
//! the target's azimuth) and a close-up of the critical point (the closest link–obstacle pair at the
//! minimum-clearance time). The arm is drawn from FK link frames at several times, each collision
//! primitive projected as a polygon and coloured by its link's clearance at that moment. The top
//! and side views also show the executor's planned path(s) and the steps where the safety filter
//! acted (`overlay.rs`).
mod overlay;
mod panel;
mod projection;
mod snapshot;

use super::common::{svg_document, Area, DrawError};
use crate::error::{Error, Result};
use crate::sim::context::SimContext;
use crate::sim::runner::{ee_positions, SceneResult, Trace};
use crate::sim::scenes::scene::Scene;
use crate::util::atomic_file::write_bytes_atomically;
use nalgebra::Vector3;
use overlay::Overlay;
use panel::{draw_panel, Panel};
use plotters::prelude::*;
use projection::{fit, plot_size, View};
use snapshot::{critical_points, snapshot, Snapshot};
use std::path::Path;

/// Arm snapshots drawn per view (evenly spaced, first and last step included).
pub const SNAPSHOTS: usize = 6;
const SIZE: (u32, u32) = (1650, 620);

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
    let svg = svg_document(SIZE, |root| {
        let (header, body) = root.split_vertically(34);
        header.draw(&Text::new(
            header_text(scene, r),
            (12, 9),
            ("sans-serif", 17).into_font().color(&BLACK),
        ))?;
        draw_views(&body.split_evenly((1, 3)), ctx, scene, trace, r)
    })
    .map_err(|e| Error::from(e).context(format!("{}: SVG render failed", out.display())))?;
    write_bytes_atomically(out, svg.as_bytes())
}

fn header_text(scene: &Scene, r: &SceneResult) -> String {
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
    )
}

/// Recorded steps of the snapshots: `SNAPSHOTS` evenly spaced over `0..=last`, repeats dropped.
fn snapshot_steps(last: usize) -> Vec<usize> {
    let mut steps: Vec<usize> = (0..SNAPSHOTS)
        .map(|k| (k * last + (SNAPSHOTS - 1) / 2) / (SNAPSHOTS - 1).max(1))
        .collect();
    steps.dedup();
    steps
}

/// The obstacles with the times they are drawn at: a static one once (at the last snapshot), a
/// moving one at every snapshot time.
fn obstacle_times(scene: &Scene, times: &[f64]) -> Vec<(usize, Vec<f64>)> {
    scene
        .obstacles
        .iter()
        .enumerate()
        .map(|(i, o)| {
            let ts = if o.motion.name() == "static" {
                vec![times[times.len() - 1]]
            } else {
                times.to_vec()
            };
            (i, ts)
        })
        .collect()
}

/// The critical moment: the recorded step closest to the minimum-clearance time.
fn critical_step(trace: &Trace, r: &SceneResult) -> Option<usize> {
    r.min_clearance_time.is_finite().then(|| {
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
    })
}

/// The three panels: top view (with the legend), side view, close-up of the critical pair.
fn draw_views(
    panels: &[Area],
    ctx: &SimContext,
    scene: &Scene,
    trace: &Trace,
    r: &SceneResult,
) -> std::result::Result<(), DrawError> {
    let snaps: Vec<Snapshot> = snapshot_steps(trace.joints.len() - 1)
        .iter()
        .map(|&s| snapshot(ctx, scene, trace, s))
        .collect();
    let times: Vec<f64> = snaps.iter().map(|s| s.t).collect();
    let ee = ee_positions(&ctx.chain, trace);
    let overlay = Overlay::new(&ctx.chain, trace, &ee);
    let obstacles = obstacle_times(scene, &times);
    let tgt = scene.target.position;
    let az = tgt.y.atan2(tgt.x);
    let side = View::Side(az.cos(), az.sin());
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
        overlay: Some(&overlay),
    };
    draw_panel(&panels[0], scene, &ee, &top, true)?;
    let sidep = Panel {
        title: format!(
            "side view (vertical plane at azimuth {:.0}°)",
            az.to_degrees()
        ),
        view: side,
        snaps: snap_refs,
        links: None,
        obstacles,
        path: true,
        window: None,
        critical: None,
        overlay: Some(&overlay),
    };
    draw_panel(&panels[1], scene, &ee, &sidep, false)?;
    draw_close_up(&panels[2], ctx, scene, trace, r, &ee, side)
}

/// The critical link and obstacle at the critical step, in the side view around their closest
/// points — or a note when there is no critical pair.
fn draw_close_up(
    area: &Area,
    ctx: &SimContext,
    scene: &Scene,
    trace: &Trace,
    r: &SceneResult,
    ee: &[Vector3<f64>],
    side: View,
) -> std::result::Result<(), DrawError> {
    let link_index = ctx
        .geometry
        .link_names
        .iter()
        .position(|n| *n == r.critical_link);
    let crit = match (critical_step(trace, r), link_index, r.critical_obstacle) {
        (Some(step), Some(link), Some(ob)) => {
            critical_points(ctx, scene, trace, step, link, ob).map(|p| (step, link, ob, p))
        }
        _ => None,
    };
    let Some((step, link, ob, (a, b, d))) = crit else {
        area.draw(&Text::new(
            "no obstacle present: no critical point",
            (20, 40),
            ("sans-serif", 16).into_font().color(&BLACK),
        ))?;
        return Ok(());
    };
    let snap = snapshot(ctx, scene, trace, step);
    let mid = (a + b) / 2.0;
    let half = (3.0 * d.abs()).max(0.05);
    let (pw, ph) = plot_size(area.dim_in_pixel());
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
        overlay: None,
    };
    draw_panel(area, scene, ee, &close, false)
}
