//! Heatmaps: the joints × features importance matrix, and one 2-D partial-dependence surface of a
//! feature pair with its colour bar.
use super::FigureLabels;
use crate::error::Result;
use crate::figures::common::{category_label, colormap, colour_scale, svg_document, tick};
use crate::xai::importance::ImportanceMatrix;
use crate::xai::interaction::PairInteraction;
use crate::xai::util::check_finite;
use crate::xai::XaiError;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

/// Heatmap of a joints × features matrix (joint 1 on top) with the value printed in
/// every cell; colour scaled from the matrix minimum to maximum.
pub fn importance_heatmap_svg(
    importance: &ImportanceMatrix,
    labels: &FigureLabels,
    title: &str,
) -> Result<String> {
    check_finite("importance", &importance.values)?;
    let (m, d) = (importance.n_outputs, importance.n_features);
    let (lo, span) = colour_scale(&importance.values);
    let fnames: Vec<String> = (0..d).map(|i| labels.feature(i)).collect();
    // Row j is drawn at y = m-1-j so the first joint is on top.
    let onames: Vec<String> = (0..m).rev().map(|j| labels.output(j)).collect();
    Ok(svg_document(
        (110 * d as u32 + 160, 70 * m as u32 + 140),
        |root| {
            let mut chart = ChartBuilder::on(root)
                .caption(title, ("sans-serif", 20))
                .margin(12)
                .x_label_area_size(30)
                .y_label_area_size(80)
                .build_cartesian_2d(-0.5..d as f64 - 0.5, -0.5..m as f64 - 0.5)?;
            let fx = |v: &f64| category_label(&fnames, *v);
            let fy = |v: &f64| category_label(&onames, *v);
            chart
                .configure_mesh()
                .disable_mesh()
                .x_labels(d + 1)
                .y_labels(m + 1)
                .x_label_formatter(&fx)
                .y_label_formatter(&fy)
                .draw()?;
            for j in 0..m {
                for i in 0..d {
                    let v = importance.get(j, i);
                    let t = (v - lo) / span;
                    let (x, y) = (i as f64, (m - 1 - j) as f64);
                    chart.draw_series([Rectangle::new(
                        [(x - 0.5, y - 0.5), (x + 0.5, y + 0.5)],
                        colormap(t).filled(),
                    )])?;
                    let tc = if t < 0.6 { WHITE } else { BLACK };
                    let style = ("sans-serif", 14)
                        .into_font()
                        .color(&tc)
                        .pos(Pos::new(HPos::Center, VPos::Center));
                    chart.draw_series([Text::new(format!("{v:.2}"), (x, y), style)])?;
                }
            }
            Ok(())
        },
    )?)
}

/// Cell edges halfway between grid values (uniform grids: equal cells).
fn cell_edges(g: &[f64]) -> Vec<f64> {
    let step = if g.len() > 1 {
        (g[g.len() - 1] - g[0]) / (g.len() - 1) as f64
    } else {
        0.0
    };
    let step = if step > 0.0 { step } else { 1.0 };
    (0..=g.len())
        .map(|k| g[0] + (k as f64 - 0.5) * step)
        .collect()
}

/// Heatmap of one 2-D partial-dependence surface (`feature_i` on x, `feature_j` on y)
/// with a colour bar; the caption reports eq. 9 strength and H².
pub fn interaction_heatmap_svg(
    pair: &PairInteraction,
    labels: &FigureLabels,
    title: &str,
) -> Result<String> {
    check_finite("interaction surface", &pair.surface)?;
    let (gi, gj) = (pair.grid_i.len(), pair.grid_j.len());
    if gi == 0 || gj == 0 || pair.surface.len() != gi * gj {
        return Err(XaiError::Shape("interaction surface does not match its grids".into()).into());
    }
    let (lo, span) = colour_scale(&pair.surface);
    let (ei, ej) = (cell_edges(&pair.grid_i), cell_edges(&pair.grid_j));
    Ok(svg_document((760, 600), |root| {
        let (main, bar) = root.split_horizontally(660);
        let caption = format!(
            "{title} — {}: I = {:.3}, H² = {:.3}",
            labels.output(pair.output),
            pair.strength,
            pair.h_squared
        );
        let mut chart = ChartBuilder::on(&main)
            .caption(caption, ("sans-serif", 16))
            .margin(12)
            .x_label_area_size(40)
            .y_label_area_size(60)
            .build_cartesian_2d(ei[0]..ei[gi], ej[0]..ej[gj])?;
        chart
            .configure_mesh()
            .disable_mesh()
            .x_desc(labels.feature(pair.feature_i))
            .y_desc(labels.feature(pair.feature_j))
            .x_label_formatter(&|v| tick(*v, 2))
            .y_label_formatter(&|v| tick(*v, 2))
            .draw()?;
        chart.draw_series((0..gi).flat_map(|a| {
            let ej = &ej;
            let ei = &ei;
            (0..gj).map(move |b| {
                let t = (pair.surface[a * gj + b] - lo) / span;
                Rectangle::new(
                    [(ei[a], ej[b]), (ei[a + 1], ej[b + 1])],
                    colormap(t).filled(),
                )
            })
        }))?;
        let mut cb = ChartBuilder::on(&bar)
            .margin_top(40)
            .margin_bottom(52)
            .margin_right(8)
            .y_label_area_size(52)
            .build_cartesian_2d(0.0..1.0, lo..lo + span)?;
        cb.configure_mesh()
            .disable_mesh()
            .y_label_style(("sans-serif", 12))
            .disable_x_axis()
            .y_labels(6)
            .y_label_formatter(&|v| tick(*v, 2))
            .draw()?;
        let steps = 64;
        cb.draw_series((0..steps).map(|k| {
            let (a, b) = (k as f64 / steps as f64, (k + 1) as f64 / steps as f64);
            Rectangle::new(
                [(0.0, lo + a * span), (1.0, lo + b * span)],
                colormap((a + b) / 2.0).filled(),
            )
        }))?;
        Ok(())
    })?)
}
