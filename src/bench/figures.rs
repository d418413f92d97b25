//! Leaderboard figures (plotters SVG): collision rate per solver with its Wilson CI, and the
//! distribution of per-scene minimum clearance per solver (box: p25–p75, whiskers p5–p95, median).
use super::leaderboard::Entry;
use super::scene_rows::BenchSceneRow;
use crate::error::{Error, Result};
use plotters::prelude::*;

fn perr<E: std::fmt::Display>(e: E) -> Error {
    Error::Invalid(format!("figure: {e}"))
}

pub fn collision_bars_svg(entries: &[Entry]) -> Result<String> {
    let mut svg = String::new();
    {
        let n = entries.len().max(1);
        let root = SVGBackend::with_string(&mut svg, (900, 60 + 28 * n as u32)).into_drawing_area();
        root.fill(&WHITE).map_err(perr)?;
        let mut chart = ChartBuilder::on(&root)
            .caption(
                "Collision rate per solver (95% Wilson CI)",
                ("sans-serif", 20),
            )
            .margin(10)
            .x_label_area_size(30)
            .y_label_area_size(120)
            .build_cartesian_2d(0.0..100.0, -0.5..n as f64 - 0.5)
            .map_err(perr)?;
        let names: Vec<String> = entries.iter().map(|e| e.solver.clone()).collect();
        chart
            .configure_mesh()
            .disable_y_mesh()
            .y_labels(n + 1)
            .y_label_formatter(&|v| solver_label(&names, *v))
            .x_desc("scenes with an arm–obstacle contact (%)")
            .draw()
            .map_err(perr)?;
        chart
            .draw_series(entries.iter().enumerate().map(|(i, e)| {
                Rectangle::new(
                    [
                        (0.0, i as f64 - 0.35),
                        (e.collision_rate_pct, i as f64 + 0.35),
                    ],
                    RGBColor(70, 130, 180).filled(),
                )
            }))
            .map_err(perr)?;
        chart
            .draw_series(entries.iter().enumerate().map(|(i, e)| {
                PathElement::new(
                    vec![
                        (e.collision_ci_pct[0], i as f64),
                        (e.collision_ci_pct[1], i as f64),
                    ],
                    BLACK.stroke_width(2),
                )
            }))
            .map_err(perr)?;
        root.present().map_err(perr)?;
    }
    Ok(svg)
}

pub fn clearance_distribution_svg(table: &[BenchSceneRow], entries: &[Entry]) -> Result<String> {
    let mut stats = Vec::new();
    for e in entries {
        let v: Vec<f64> = table
            .iter()
            .filter(|r| r.scene.solver == e.solver)
            .map(|r| r.scene.min_clearance_mm)
            .filter(|v| v.is_finite())
            .collect();
        let q = |p| crate::stats::quantile(&v, p).unwrap_or(f64::NAN);
        stats.push([q(0.05), q(0.25), q(0.5), q(0.75), q(0.95)]);
    }
    let lo = stats
        .iter()
        .map(|s| s[0])
        .filter(|v| v.is_finite())
        .fold(0.0, f64::min);
    let hi = stats
        .iter()
        .map(|s| s[4])
        .filter(|v| v.is_finite())
        .fold(1.0, f64::max);
    let mut svg = String::new();
    {
        let n = entries.len().max(1);
        let root = SVGBackend::with_string(&mut svg, (900, 60 + 28 * n as u32)).into_drawing_area();
        root.fill(&WHITE).map_err(perr)?;
        let mut chart = ChartBuilder::on(&root)
            .caption(
                "Minimum clearance per scene (box p25–p75, whiskers p5–p95, median)",
                ("sans-serif", 20),
            )
            .margin(10)
            .x_label_area_size(30)
            .y_label_area_size(120)
            .build_cartesian_2d(lo * 1.05..hi * 1.05, -0.5..n as f64 - 0.5)
            .map_err(perr)?;
        let names: Vec<String> = entries.iter().map(|e| e.solver.clone()).collect();
        chart
            .configure_mesh()
            .disable_y_mesh()
            .y_labels(n + 1)
            .y_label_formatter(&|v| solver_label(&names, *v))
            .x_desc("minimum link–obstacle clearance (mm; negative = penetration)")
            .draw()
            .map_err(perr)?;
        let ok: Vec<(usize, [f64; 5])> = stats
            .iter()
            .copied()
            .enumerate()
            .filter(|(_, s)| s.iter().all(|v| v.is_finite()))
            .collect();
        chart
            .draw_series(ok.iter().map(|(i, s)| {
                PathElement::new(
                    vec![(s[0], *i as f64), (s[4], *i as f64)],
                    BLACK.stroke_width(1),
                )
            }))
            .map_err(perr)?;
        chart
            .draw_series(ok.iter().map(|(i, s)| {
                Rectangle::new(
                    [(s[1], *i as f64 - 0.3), (s[3], *i as f64 + 0.3)],
                    RGBColor(250, 160, 60).filled(),
                )
            }))
            .map_err(perr)?;
        chart
            .draw_series(ok.iter().map(|(i, s)| {
                PathElement::new(
                    vec![(s[2], *i as f64 - 0.35), (s[2], *i as f64 + 0.35)],
                    BLACK.stroke_width(2),
                )
            }))
            .map_err(perr)?;
        chart
            .draw_series(std::iter::once(PathElement::new(
                vec![(0.0, -0.5), (0.0, n as f64 - 0.5)],
                RED.stroke_width(1),
            )))
            .map_err(perr)?;
        root.present().map_err(perr)?;
    }
    Ok(svg)
}

/// Y-axis label of a one-row-per-solver chart: the solver's name at integer positions, nothing
/// between them.
fn solver_label(names: &[String], v: f64) -> String {
    let i = v.round();
    if (v - i).abs() < 1e-6 && i >= 0.0 {
        names.get(i as usize).cloned().unwrap_or_default()
    } else {
        String::new()
    }
}
