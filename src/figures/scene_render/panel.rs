//! One panel of the episode render: obstacles, end-effector path and target, arm snapshots
//! coloured by link clearance, and optionally the critical pair's label or the colour legend.
use super::overlay::{Overlay, FILTER, PLAN};
use super::projection::{fit, hull, obstacle_outline, plot_size, View, Window};
use super::snapshot::Snapshot;
use crate::figures::common::{Area, DrawError, TAB_BLUE, TAB_GREEN, TAB_ORANGE, TAB_RED};
use crate::sim::scenes::scene::Scene;
use nalgebra::Vector3;
use plotters::coord::types::RangedCoordf64;
use plotters::element::DashedPathElement;
use plotters::prelude::*;

/// A link closer than this to an obstacle (m) is drawn as close.
const NEAR: f64 = 0.010;

const CONTACT: RGBColor = TAB_RED;
const CLOSE: RGBColor = TAB_ORANGE;
const CLEAR: RGBColor = TAB_GREEN;
const OBSTACLE: RGBColor = RGBColor(90, 110, 160);
const PATH: RGBColor = TAB_BLUE;

type PanelChart<'a, 'b> =
    ChartContext<'a, SVGBackend<'b>, Cartesian2d<RangedCoordf64, RangedCoordf64>>;

/// What one panel shows.
pub(super) struct Panel<'s> {
    pub(super) title: String,
    pub(super) view: View,
    pub(super) snaps: Vec<&'s Snapshot>,
    /// Only these chain links are drawn (None: all).
    pub(super) links: Option<Vec<usize>>,
    /// Obstacles drawn: (index, times).
    pub(super) obstacles: Vec<(usize, Vec<f64>)>,
    pub(super) path: bool,
    /// Data window (None: fitted around everything drawn).
    pub(super) window: Option<Window>,
    /// The critical pair's closest points and its multi-line label.
    pub(super) critical: Option<(Vector3<f64>, Vector3<f64>, String)>,
    /// The executor's planned paths and filter interventions (None: not drawn).
    pub(super) overlay: Option<&'s Overlay>,
}

fn clearance_colour(d: f64) -> RGBColor {
    if d <= 0.0 {
        CONTACT
    } else if d < NEAR {
        CLOSE
    } else {
        CLEAR
    }
}

/// Draws panel `p` into `area`; `ee` is the end-effector path, `legend` adds the colour legend.
pub(super) fn draw_panel(
    area: &Area,
    scene: &Scene,
    ee: &[Vector3<f64>],
    p: &Panel,
    legend: bool,
) -> Result<(), DrawError> {
    let (xr, yr) = p.window.unwrap_or_else(|| fitted_window(area, scene, p));
    let (ux, uy) = p.view.axis_names();
    let mut chart = ChartBuilder::on(area)
        .caption(&p.title, ("sans-serif", 18))
        .margin(8)
        .x_label_area_size(35)
        .y_label_area_size(55)
        .build_cartesian_2d(xr.0..xr.1, yr.0..yr.1)?;
    chart
        .configure_mesh()
        .x_desc(ux)
        .y_desc(uy)
        .x_labels(6)
        .y_labels(6)
        .light_line_style(WHITE.mix(0.0))
        .draw()?;
    draw_obstacles(&mut chart, scene, p)?;
    draw_path_and_target(&mut chart, scene, ee, p)?;
    draw_arm(&mut chart, p)?;
    if let Some(overlay) = p.overlay {
        draw_overlay(&mut chart, overlay, p.view)?;
    }
    if let Some(critical) = &p.critical {
        draw_critical(&mut chart, (xr, yr), p.view, critical)?;
    }
    if legend {
        let extra = p.overlay.map(Overlay::legend_entries).unwrap_or_default();
        draw_legend(&mut chart, (xr, yr), extra)?;
    }
    Ok(())
}

/// The window around every arm sample, obstacle outline and the target, at the plot's aspect.
fn fitted_window(area: &Area, scene: &Scene, p: &Panel) -> Window {
    let (w, h) = plot_size(area.dim_in_pixel());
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
    if let Some(overlay) = p.overlay {
        for (_, curve) in &overlay.plans {
            pts.extend(curve.iter().map(|v| p.view.project(v)));
        }
    }
    pts.push(p.view.project(&scene.target.position));
    fit(&pts, w, h, 0.02)
}

/// A filled polygon with its closed outline drawn over it.
fn draw_outlined(
    chart: &mut PanelChart,
    poly: Vec<(f64, f64)>,
    fill: RGBAColor,
    edge: RGBAColor,
) -> Result<(), DrawError> {
    chart.draw_series(std::iter::once(Polygon::new(poly.clone(), fill.filled())))?;
    let mut closed = poly;
    closed.push(closed[0]);
    chart.draw_series(std::iter::once(PathElement::new(closed, edge)))?;
    Ok(())
}

/// Obstacles at their drawn times, oldest most faded, the latest labelled with its index.
fn draw_obstacles(chart: &mut PanelChart, scene: &Scene, p: &Panel) -> Result<(), DrawError> {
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
            draw_outlined(chart, poly, OBSTACLE.mix(alpha), OBSTACLE.mix(alpha + 0.2))?;
            if k + 1 == n {
                let (x, y) = p.view.project(&c);
                chart.draw_series(std::iter::once(Text::new(
                    format!("obstacle {i}"),
                    (x, y),
                    ("sans-serif", 12).into_font().color(&BLACK),
                )))?;
            }
        }
    }
    Ok(())
}

fn draw_path_and_target(
    chart: &mut PanelChart,
    scene: &Scene,
    ee: &[Vector3<f64>],
    p: &Panel,
) -> Result<(), DrawError> {
    if p.path && ee.len() > 1 {
        chart.draw_series(std::iter::once(PathElement::new(
            ee.iter().map(|v| p.view.project(v)).collect::<Vec<_>>(),
            PATH.stroke_width(2),
        )))?;
    }
    let tp = p.view.project(&scene.target.position);
    chart.draw_series(std::iter::once(Cross::new(tp, 7, BLACK.stroke_width(2))))?;
    Ok(())
}

/// Filter-active steps as translucent dots, then the planned end-effector curves dashed over
/// them (the first plan wider), so a plan the arm follows stays visible under the markers.
fn draw_overlay(chart: &mut PanelChart, overlay: &Overlay, view: View) -> Result<(), DrawError> {
    chart.draw_series(
        overlay
            .filter_marks
            .iter()
            .map(|v| Circle::new(view.project(v), 2, FILTER.mix(0.6).filled())),
    )?;
    for (curve, width) in overlay.projected_plans(view) {
        chart.draw_series(std::iter::once(DashedPathElement::new(
            curve,
            6,
            4,
            PLAN.stroke_width(width),
        )))?;
    }
    Ok(())
}

/// Arm snapshots, oldest most faded, each primitive as its projected outline.
fn draw_arm(chart: &mut PanelChart, p: &Panel) -> Result<(), DrawError> {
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
            let c = clearance_colour(s.link_clearance[*link]);
            draw_outlined(chart, poly, c.mix(alpha), BLACK.mix(alpha * 0.8))?;
        }
    }
    Ok(())
}

/// The segment between the critical pair's closest points and its label box (top left).
fn draw_critical(
    chart: &mut PanelChart,
    (xr, yr): Window,
    view: View,
    (a, b, label): &(Vector3<f64>, Vector3<f64>, String),
) -> Result<(), DrawError> {
    let (pa, pb) = (view.project(a), view.project(b));
    chart.draw_series(std::iter::once(PathElement::new(
        vec![pa, pb],
        BLACK.stroke_width(2),
    )))?;
    for q in [pa, pb] {
        chart.draw_series(std::iter::once(Circle::new(q, 4, BLACK.filled())))?;
    }
    let font = ("sans-serif", 15).into_font().color(&BLACK);
    let (x0, y1) = (xr.0 + 0.03 * (xr.1 - xr.0), yr.1 - 0.04 * (yr.1 - yr.0));
    let rows = label.lines().count() as f64;
    chart.draw_series(std::iter::once(Rectangle::new(
        [
            (xr.0 + 0.01 * (xr.1 - xr.0), yr.1 - 0.01 * (yr.1 - yr.0)),
            (
                xr.0 + 0.62 * (xr.1 - xr.0),
                y1 - (rows - 0.2) * 0.06 * (yr.1 - yr.0),
            ),
        ],
        WHITE.mix(0.85).filled(),
    )))?;
    for (k, line) in label.lines().enumerate() {
        let y = y1 - k as f64 * 0.06 * (yr.1 - yr.0);
        chart.draw_series(std::iter::once(Text::new(
            line.to_string(),
            (x0, y),
            font.clone(),
        )))?;
    }
    Ok(())
}

/// The colour legend (top left), `extra` entries after the fixed ones, and the marker note
/// below them.
fn draw_legend(
    chart: &mut PanelChart,
    (xr, yr): Window,
    extra: Vec<(RGBColor, String)>,
) -> Result<(), DrawError> {
    let mut entries = vec![
        (CONTACT, "link in contact (clearance ≤ 0)".to_string()),
        (CLOSE, format!("link clearance < {:.0} mm", NEAR * 1e3)),
        (CLEAR, format!("link clearance ≥ {:.0} mm", NEAR * 1e3)),
        (OBSTACLE, "obstacle (moving: faded = earlier)".to_string()),
        (PATH, "end-effector path".to_string()),
    ];
    entries.extend(extra);
    let (dx, dy) = (xr.1 - xr.0, yr.1 - yr.0);
    for (k, (c, label)) in entries.iter().enumerate() {
        let y = yr.1 - (0.05 + 0.055 * k as f64) * dy;
        let x = xr.0 + 0.03 * dx;
        chart.draw_series(std::iter::once(Rectangle::new(
            [(x, y - 0.012 * dy), (x + 0.04 * dx, y + 0.012 * dy)],
            c.mix(0.8).filled(),
        )))?;
        chart.draw_series(std::iter::once(Text::new(
            label.clone(),
            (x + 0.055 * dx, y + 0.015 * dy),
            ("sans-serif", 13).into_font().color(&BLACK),
        )))?;
    }
    let y = yr.1 - (0.05 + 0.055 * entries.len() as f64) * dy;
    chart.draw_series(std::iter::once(Text::new(
        "× target; arm faded = earlier".to_string(),
        (xr.0 + 0.03 * dx, y + 0.015 * dy),
        ("sans-serif", 13).into_font().color(&BLACK),
    )))?;
    Ok(())
}
