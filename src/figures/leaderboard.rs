//! Leaderboard figures: collision rate per solver with its Wilson CI, and the distribution of
//! per-scene minimum clearance per solver (box: p25–p75, whiskers p5–p95, median).
use super::common::{category_label, svg_document, Area, DrawError};
use crate::bench::leaderboard::Entry;
use crate::bench::scene_rows::BenchSceneRow;
use crate::error::{Error, Result};
use plotters::coord::types::RangedCoordf64;
use plotters::prelude::*;

type RowChart<'a, 'b> =
    ChartContext<'a, SVGBackend<'b>, Cartesian2d<RangedCoordf64, RangedCoordf64>>;

fn figure_error(e: DrawError) -> Error {
    Error::from(e).context("figure")
}

/// Document size of a chart with one row per solver.
fn rows_size(entries: &[Entry]) -> (u32, u32) {
    (900, 60 + 28 * entries.len().max(1) as u32)
}

/// A chart with one horizontal row per solver (row i at y = i, labelled with its name) over the
/// x range `x`, with its axes drawn.
fn solver_rows_chart<'a, 'b>(
    root: &'a Area<'b>,
    entries: &[Entry],
    caption: &str,
    x: std::ops::Range<f64>,
    x_desc: &str,
) -> std::result::Result<RowChart<'a, 'b>, DrawError> {
    let n = entries.len().max(1);
    let mut chart = ChartBuilder::on(root)
        .caption(caption, ("sans-serif", 20))
        .margin(10)
        .x_label_area_size(30)
        .y_label_area_size(120)
        .build_cartesian_2d(x, -0.5..n as f64 - 0.5)?;
    let names: Vec<String> = entries.iter().map(|e| e.solver.clone()).collect();
    chart
        .configure_mesh()
        .disable_y_mesh()
        .y_labels(n + 1)
        .y_label_formatter(&|v| category_label(&names, *v))
        .x_desc(x_desc)
        .draw()?;
    Ok(chart)
}

pub fn collision_bars_svg(entries: &[Entry]) -> Result<String> {
    svg_document(rows_size(entries), |root| {
        let mut chart = solver_rows_chart(
            root,
            entries,
            "Collision rate per solver (95% Wilson CI)",
            0.0..100.0,
            "scenes with an arm–obstacle contact (%)",
        )?;
        chart.draw_series(entries.iter().enumerate().map(|(i, e)| {
            Rectangle::new(
                [
                    (0.0, i as f64 - 0.35),
                    (e.collision_rate_pct, i as f64 + 0.35),
                ],
                RGBColor(70, 130, 180).filled(),
            )
        }))?;
        chart.draw_series(entries.iter().enumerate().map(|(i, e)| {
            PathElement::new(
                vec![
                    (e.collision_ci_pct[0], i as f64),
                    (e.collision_ci_pct[1], i as f64),
                ],
                BLACK.stroke_width(2),
            )
        }))?;
        Ok(())
    })
    .map_err(figure_error)
}

/// p5, p25, p50, p75, p95 of each solver's finite per-scene minimum clearances (NaN without any).
fn clearance_quantiles(table: &[BenchSceneRow], entries: &[Entry]) -> Vec<[f64; 5]> {
    entries
        .iter()
        .map(|e| {
            let v: Vec<f64> = table
                .iter()
                .filter(|r| r.scene.solver == e.solver)
                .map(|r| r.scene.min_clearance_mm)
                .filter(|v| v.is_finite())
                .collect();
            let q = |p| crate::stats::quantile(&v, p).unwrap_or(f64::NAN);
            [q(0.05), q(0.25), q(0.5), q(0.75), q(0.95)]
        })
        .collect()
}

pub fn clearance_distribution_svg(table: &[BenchSceneRow], entries: &[Entry]) -> Result<String> {
    let stats = clearance_quantiles(table, entries);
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
    let n = entries.len().max(1);
    svg_document(rows_size(entries), |root| {
        let mut chart = solver_rows_chart(
            root,
            entries,
            "Minimum clearance per scene (box p25–p75, whiskers p5–p95, median)",
            lo * 1.05..hi * 1.05,
            "minimum link–obstacle clearance (mm; negative = penetration)",
        )?;
        let ok: Vec<(usize, [f64; 5])> = stats
            .iter()
            .copied()
            .enumerate()
            .filter(|(_, s)| s.iter().all(|v| v.is_finite()))
            .collect();
        chart.draw_series(ok.iter().map(|(i, s)| {
            PathElement::new(
                vec![(s[0], *i as f64), (s[4], *i as f64)],
                BLACK.stroke_width(1),
            )
        }))?;
        chart.draw_series(ok.iter().map(|(i, s)| {
            Rectangle::new(
                [(s[1], *i as f64 - 0.3), (s[3], *i as f64 + 0.3)],
                RGBColor(250, 160, 60).filled(),
            )
        }))?;
        chart.draw_series(ok.iter().map(|(i, s)| {
            PathElement::new(
                vec![(s[2], *i as f64 - 0.35), (s[2], *i as f64 + 0.35)],
                BLACK.stroke_width(2),
            )
        }))?;
        chart.draw_series(std::iter::once(PathElement::new(
            vec![(0.0, -0.5), (0.0, n as f64 - 0.5)],
            RED.stroke_width(1),
        )))?;
        Ok(())
    })
    .map_err(figure_error)
}
