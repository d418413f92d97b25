//! Leaderboard figures: success and collision rate per solver with their Wilson CIs, the
//! final-error vs collision Pareto chart, and the distribution of per-scene minimum clearance per
//! solver (box: p25–p75, whiskers p5–p95, median), success and collision per stratum, and what
//! each executor changes per solver.
use crate::bench::analysis::leaderboard::STRATA;
use crate::error::{Error, Result};
use crate::figures::common::{category_label, series_colour, svg_document, Area, DrawError};
use crate::schema::bench_scenes::BenchSceneRow;
use crate::schema::leaderboard::LeaderboardRow;
use crate::sim::{Executor, Stratum};
use plotters::coord::types::RangedCoordf64;
use plotters::prelude::*;

type RowChart<'a, 'b> =
    ChartContext<'a, SVGBackend<'b>, Cartesian2d<RangedCoordf64, RangedCoordf64>>;

fn figure_error(e: DrawError) -> Error {
    Error::from(e).context("figure")
}

/// Width of the solver names left of a chart with one row per solver (fits
/// `improved-s1+planned+filtered`).
const ROW_LABEL_PX: u32 = 190;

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
        .y_label_area_size(ROW_LABEL_PX)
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

/// A stratum's (success %, collision %) of one leaderboard row; NaN where it has no scene.
fn stratum_rates(e: &LeaderboardRow, stratum: Stratum) -> (f64, f64) {
    let (n, success, collision) = match stratum {
        Stratum::Straight => (
            e.straight_scenes,
            e.straight_success_5mm_pct,
            e.straight_collision_pct,
        ),
        Stratum::Detour => (
            e.detour_scenes,
            e.detour_success_5mm_pct,
            e.detour_collision_pct,
        ),
        Stratum::Narrow => (
            e.narrow_scenes,
            e.narrow_success_5mm_pct,
            e.narrow_collision_pct,
        ),
        Stratum::Infeasible => (0, f64::NAN, f64::NAN),
    };
    match n {
        0 => (f64::NAN, f64::NAN),
        _ => (success, collision),
    }
}

/// One panel per stratum of the certificate: success (upper bar) and collision (lower bar) per
/// solver, so a reader sees where each solver's failures are.
pub fn strata_svg(entries: &[LeaderboardRow]) -> Result<String> {
    let (w, h) = rows_size(entries);
    svg_document((w + 700, h), |root| {
        let panels = root.split_evenly((1, STRATA.len()));
        for (panel, &stratum) in panels.iter().zip(&STRATA) {
            let caption = format!("{} scenes: success / collision %", stratum.as_str());
            let mut chart = solver_rows_chart(panel, entries, &caption, 0.0..100.0, "% of scenes")?;
            for (k, (offset, colour)) in
                [(0.0, RGBColor(70, 130, 180)), (0.4, RGBColor(214, 39, 40))]
                    .into_iter()
                    .enumerate()
            {
                chart.draw_series(entries.iter().enumerate().filter_map(|(i, e)| {
                    let rate = [stratum_rates(e, stratum).0, stratum_rates(e, stratum).1][k];
                    let y = i as f64 - 0.4 + offset;
                    rate.is_finite()
                        .then(|| Rectangle::new([(0.0, y), (rate, y + 0.38)], colour.filled()))
                }))?;
            }
        }
        Ok(())
    })
    .map_err(figure_error)
}

/// A base solver and its rows' (executor, success %, collision %).
type ExecutorGroup = (String, Vec<(Executor, f64, f64)>);

/// The base solvers that ran more than one executor, in leaderboard order of their best row,
/// each with its rows' (executor, success %, collision %).
fn executor_groups(entries: &[LeaderboardRow]) -> Vec<ExecutorGroup> {
    let mut groups: Vec<ExecutorGroup> = Vec::new();
    for e in entries {
        let point = (e.executor, e.success_5mm_pct, e.collision_pct);
        match groups
            .iter_mut()
            .find(|(s, _)| *s == e.identity.base_solver)
        {
            Some((_, points)) => points.push(point),
            None => groups.push((e.identity.base_solver.clone(), vec![point])),
        }
    }
    groups.retain(|(_, points)| points.len() > 1);
    for (_, points) in &mut groups {
        points.sort_by_key(|p| Executor::ALL.iter().position(|x| *x == p.0));
    }
    groups
}

const EXECUTOR_X_MAX: f64 = 140.0;

/// What each executor changes: per solver that ran several, success (left) and collision
/// (right) under every executor, one colour per executor, joined by a line from `direct`.
pub fn executor_effect_svg(entries: &[LeaderboardRow]) -> Result<String> {
    let groups = executor_groups(entries);
    let names: Vec<String> = groups.iter().map(|g| g.0.clone()).collect();
    let n = names.len().max(1);
    svg_document((1200, 90 + 34 * n as u32), |root| {
        let panels = root.split_evenly((1, 2));
        for (p, panel) in panels.iter().enumerate() {
            let caption = ["Success % per executor", "Collision % per executor"][p];
            let mut chart = ChartBuilder::on(panel)
                .caption(caption, ("sans-serif", 20))
                .margin(10)
                .x_label_area_size(30)
                .y_label_area_size(ROW_LABEL_PX)
                // Past 100 % is the legend's room, clear of the dots.
                .build_cartesian_2d(0.0..EXECUTOR_X_MAX, -0.5..n as f64 - 0.5)?;
            chart
                .configure_mesh()
                .disable_y_mesh()
                .y_labels(n + 1)
                .y_label_formatter(&|v| category_label(&names, *v))
                .x_label_formatter(&|v| match *v <= 100.0 {
                    true => format!("{v:.0}"),
                    false => String::new(),
                })
                .x_desc("% of scenes")
                .draw()?;
            let value = |q: &(Executor, f64, f64)| if p == 0 { q.1 } else { q.2 };
            for (i, (_, points)) in groups.iter().enumerate() {
                chart.draw_series(std::iter::once(PathElement::new(
                    points
                        .iter()
                        .map(|q| (value(q), i as f64))
                        .collect::<Vec<_>>(),
                    RGBColor(160, 160, 160).stroke_width(1),
                )))?;
            }
            for executor in Executor::ALL {
                let k = Executor::ALL
                    .iter()
                    .position(|x| *x == executor)
                    .unwrap_or(0);
                let colour = series_colour(k);
                let dots: Vec<(f64, f64)> = groups
                    .iter()
                    .enumerate()
                    .flat_map(|(i, (_, points))| {
                        points
                            .iter()
                            .filter(move |q| q.0 == executor)
                            .map(move |q| (value(q), i as f64))
                    })
                    .collect();
                if dots.is_empty() {
                    continue;
                }
                chart
                    .draw_series(dots.into_iter().map(|d| Circle::new(d, 6, colour.filled())))?
                    .label(executor.name())
                    .legend(move |(x, y)| Circle::new((x, y), 5, colour.filled()));
            }
            chart
                .configure_series_labels()
                .position(SeriesLabelPosition::UpperRight)
                .background_style(WHITE.mix(0.8))
                .border_style(BLACK)
                .draw()?;
        }
        Ok(())
    })
    .map_err(figure_error)
}

/// A log-scale x against a percentage y, one labelled point per solver, with the solvers no
/// other beats on both axes (lower x; lower or, with `higher_y_better`, higher y) joined.
struct FrontChart<'a> {
    caption: &'a str,
    x_desc: &'a str,
    y_desc: &'a str,
    higher_y_better: bool,
}

fn front_svg(
    entries: &[LeaderboardRow],
    spec: &FrontChart,
    point: &dyn Fn(&LeaderboardRow) -> (f64, f64),
) -> Result<String> {
    let pts: Vec<(f64, f64, &str)> = entries
        .iter()
        .map(|e| (point(e), e.solver.as_str()))
        .filter(|((x, y), _)| x.is_finite() && y.is_finite())
        .map(|((x, y), name)| (x.max(1e-4), y, name))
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
    let sign = if spec.higher_y_better { -1.0 } else { 1.0 };
    let oriented: Vec<(f64, f64, &str)> = pts.iter().map(|p| (p.0, sign * p.1, p.2)).collect();
    let front = pareto_front(&oriented);
    svg_document((900, 520), |root| {
        let mut chart = ChartBuilder::on(root)
            .caption(spec.caption, ("sans-serif", 20))
            .margin(15)
            .x_label_area_size(40)
            .y_label_area_size(60)
            .build_cartesian_2d((lo..hi).log_scale(), 0.0..ymax)?;
        chart
            .configure_mesh()
            .x_labels(6)
            .x_label_formatter(&|v| crate::figures::common::tick(*v, if *v < 1.0 { 3 } else { 1 }))
            .max_light_lines(1)
            .x_desc(spec.x_desc)
            .y_desc(spec.y_desc)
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

/// Final error (median, log scale) against collision rate, one labelled point per solver; the
/// solvers no other solver beats on both axes (the Pareto front) are joined by a line.
pub fn pareto_svg(entries: &[LeaderboardRow]) -> Result<String> {
    let spec = FrontChart {
        caption: "Final error vs collision rate (lower left is better; line: Pareto front)",
        x_desc: "median final error (mm, log scale)",
        y_desc: "collision rate (%)",
        higher_y_better: false,
    };
    front_svg(entries, &spec, &|e| {
        (e.final_error_mm_median, e.collision_pct)
    })
}

/// Accuracy against safety: median IK error (log scale) against success, one point per solver
/// row, the Pareto front joined (upper left is better).
pub fn accuracy_vs_success_svg(entries: &[LeaderboardRow]) -> Result<String> {
    let spec = FrontChart {
        caption: "Success vs IK error (upper left is better; line: Pareto front)",
        x_desc: "median IK error of the solver's answers (mm, log scale)",
        y_desc: "success 5 mm (%)",
        higher_y_better: true,
    };
    front_svg(entries, &spec, &|e| {
        (e.ik_error_mm_median, e.success_5mm_pct)
    })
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

    fn row(base: &str, executor: Executor, success: f64) -> LeaderboardRow {
        let mut r = LeaderboardRow {
            solver: base.to_string(),
            executor,
            success_5mm_pct: success,
            ..LeaderboardRow::default()
        };
        r.identity.base_solver = base.to_string();
        r
    }

    #[test]
    fn executor_groups_keep_solvers_with_several_executors_in_executor_order() {
        let entries = [
            row("a", Executor::Planned, 90.0),
            row("b", Executor::Direct, 80.0),
            row("a", Executor::Direct, 70.0),
            row("a", Executor::PlannedFiltered, 60.0),
        ];
        let groups = executor_groups(&entries);
        assert_eq!(groups.len(), 1, "b ran one executor only");
        let order: Vec<Executor> = groups[0].1.iter().map(|p| p.0).collect();
        assert_eq!(
            order,
            [
                Executor::Direct,
                Executor::Planned,
                Executor::PlannedFiltered
            ]
        );
        let svg = executor_effect_svg(&entries).unwrap();
        assert!(svg.matches("<circle").count() >= 6, "3 dots per panel");
        assert!(strata_svg(&entries).unwrap().contains("narrow scenes"));
    }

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
