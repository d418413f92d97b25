//! Leaderboard figures: success and collision rate per solver with their Wilson CIs, the
//! final-error vs collision Pareto chart, and the distribution of per-scene minimum clearance per
//! solver (box: p25–p75, whiskers p5–p95, median).
use crate::error::{Error, Result};
use crate::figures::common::{category_label, svg_document, Area, DrawError};
use crate::schema::bench_scenes::BenchSceneRow;
use crate::schema::leaderboard::LeaderboardRow;
use plotters::coord::types::RangedCoordf64;
use plotters::prelude::*;

type RowChart<'a, 'b> =
    ChartContext<'a, SVGBackend<'b>, Cartesian2d<RangedCoordf64, RangedCoordf64>>;

fn figure_error(e: DrawError) -> Error {
    Error::from(e).context("figure")
}

/// Document size of a chart with one row per solver.
fn rows_size(entries: &[LeaderboardRow]) -> (u32, u32) {
    (900, 60 + 28 * entries.len().max(1) as u32)
}

/// A chart with one horizontal row per solver (row i at y = i, labelled with its name) over the
/// x range `x`, with its axes drawn.
fn solver_rows_chart<'a, 'b>(
    root: &'a Area<'b>,
    entries: &[LeaderboardRow],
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

/// A percentage per solver with its CI as horizontal bars.
fn rate_bars_svg(
    entries: &[LeaderboardRow],
    caption: &str,
    x_desc: &str,
    rate: &dyn Fn(&LeaderboardRow) -> (f64, [f64; 2]),
) -> Result<String> {
    svg_document(rows_size(entries), |root| {
        let mut chart = solver_rows_chart(root, entries, caption, 0.0..100.0, x_desc)?;
        chart.draw_series(entries.iter().enumerate().map(|(i, e)| {
            Rectangle::new(
                [(0.0, i as f64 - 0.35), (rate(e).0, i as f64 + 0.35)],
                RGBColor(70, 130, 180).filled(),
            )
        }))?;
        chart.draw_series(entries.iter().enumerate().map(|(i, e)| {
            let ci = rate(e).1;
            PathElement::new(
                vec![(ci[0], i as f64), (ci[1], i as f64)],
                BLACK.stroke_width(2),
            )
        }))?;
        Ok(())
    })
    .map_err(figure_error)
}

pub fn collision_bars_svg(entries: &[LeaderboardRow]) -> Result<String> {
    rate_bars_svg(
        entries,
        "Collision rate per solver (95% Wilson CI)",
        "scenes with an arm–obstacle contact (%)",
        &|e| (e.collision_pct, [e.collision_ci_lo, e.collision_ci_hi]),
    )
}

pub fn success_bars_svg(entries: &[LeaderboardRow]) -> Result<String> {
    rate_bars_svg(
        entries,
        "Success per solver: final error ≤ 5 mm and no contact (95% Wilson CI)",
        "successful scenes (%)",
        &|e| {
            (
                e.success_5mm_pct,
                [e.success_5mm_ci_lo, e.success_5mm_ci_hi],
            )
        },
    )
}

/// Final error (median, log scale) against collision rate, one labelled point per solver; the
/// solvers no other solver beats on both axes (the Pareto front) are joined by a line.
pub fn pareto_svg(entries: &[LeaderboardRow]) -> Result<String> {
    let pts: Vec<(f64, f64, &str)> = entries
        .iter()
        .filter(|e| e.final_error_mm_median.is_finite() && e.collision_pct.is_finite())
        .map(|e| {
            (
                e.final_error_mm_median.max(1e-4),
                e.collision_pct,
                e.solver.as_str(),
            )
        })
        .collect();
    let (lo, hi) = pts.iter().fold((f64::INFINITY, 0.0f64), |(lo, hi), p| {
        (lo.min(p.0), hi.max(p.0))
    });
    let (lo, hi) = if pts.is_empty() {
        (1e-4, 1.0)
    } else {
        (lo / 2.0, hi * 2.0)
    };
    let ymax = pts.iter().map(|p| p.1).fold(10.0f64, f64::max) * 1.1;
    let front = pareto_front(&pts);
    svg_document((900, 520), |root| {
        let mut chart = ChartBuilder::on(root)
            .caption(
                "Final error vs collision rate (lower left is better; line: Pareto front)",
                ("sans-serif", 20),
            )
            .margin(15)
            .x_label_area_size(40)
            .y_label_area_size(60)
            .build_cartesian_2d((lo..hi).log_scale(), 0.0..ymax)?;
        chart
            .configure_mesh()
            .x_labels(6)
            .x_label_formatter(&|v| crate::figures::common::tick(*v, if *v < 1.0 { 3 } else { 1 }))
            .max_light_lines(1)
            .x_desc("median final error (mm, log scale)")
            .y_desc("collision rate (%)")
            .draw()?;
        chart.draw_series(LineSeries::new(
            front.iter().map(|&i| (pts[i].0, pts[i].1)),
            RGBColor(200, 80, 60).stroke_width(2),
        ))?;
        chart.draw_series(pts.iter().map(|p| {
            EmptyElement::at((p.0, p.1))
                + Circle::new((0, 0), 5, RGBColor(70, 130, 180).filled())
                + Text::new(p.2.to_string(), (7, -12), ("sans-serif", 13))
        }))?;
        Ok(())
    })
    .map_err(figure_error)
}

/// Indices of the points not dominated on (x, y) both lower-is-better, sorted by x.
fn pareto_front(pts: &[(f64, f64, &str)]) -> Vec<usize> {
    let mut front: Vec<usize> = (0..pts.len())
        .filter(|&i| {
            !pts.iter().enumerate().any(|(j, q)| {
                j != i && q.0 <= pts[i].0 && q.1 <= pts[i].1 && (q.0 < pts[i].0 || q.1 < pts[i].1)
            })
        })
        .collect();
    front.sort_by(|&a, &b| pts[a].0.total_cmp(&pts[b].0));
    front
}

/// p5, p25, p50, p75, p95 of each solver's finite per-scene minimum clearances (NaN without any).
fn clearance_quantiles(table: &[BenchSceneRow], entries: &[LeaderboardRow]) -> Vec<[f64; 5]> {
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

pub fn clearance_distribution_svg(
    table: &[BenchSceneRow],
    entries: &[LeaderboardRow],
) -> Result<String> {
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
            "minimum link–obstacle clearance (mm, clipped at 0 = contact)",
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_pareto_front_keeps_only_undominated_solvers() {
        let pts = [
            (1.0, 10.0, "a"),
            (2.0, 5.0, "b"),
            (3.0, 20.0, "c"),
            (0.5, 30.0, "d"),
        ];
        assert_eq!(pareto_front(&pts), vec![3, 0, 1]);
    }
}
