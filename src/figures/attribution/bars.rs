//! Bar charts of per-feature importance, one panel per joint.
use super::FigureLabels;
use crate::error::Result;
use crate::figures::common::{category_label, grid_shape, series_colour, svg_document, tick};
use crate::xai::importance::ImportanceMatrix;
use crate::xai::permutation::PermutationImportance;
use crate::xai::util::check_finite;
use crate::xai::XaiError;
use plotters::prelude::*;

/// Bar panels, one per output, optional symmetric error bars.
fn bar_panels(
    values: &[Vec<f64>],
    errors: Option<&[Vec<f64>]>,
    labels: &FigureLabels,
    title: &str,
    y_desc: &str,
) -> Result<String> {
    let m = values.len();
    let d = values.first().map_or(0, |v| v.len());
    if m == 0 || d == 0 {
        return Err(XaiError::Empty("bar chart data").into());
    }
    let (rows, cols) = grid_shape(m, 2);
    let names: Vec<String> = (0..d).map(|i| labels.feature(i)).collect();
    Ok(svg_document((900, 340 * rows as u32 + 50), |root| {
        let root = root.titled(title, ("sans-serif", 22))?;
        for (j, area) in root.split_evenly((rows, cols)).iter().enumerate().take(m) {
            let err = |i: usize| errors.map_or(0.0, |e| e[j][i]);
            let top = (0..d).map(|i| values[j][i] + err(i)).fold(0.0, f64::max);
            let top = if top > 0.0 { top * 1.1 } else { 1.0 };
            let mut chart = ChartBuilder::on(area)
                .caption(labels.output(j), ("sans-serif", 16))
                .margin(10)
                .x_label_area_size(28)
                .y_label_area_size(60)
                .build_cartesian_2d(-0.5..d as f64 - 0.5, 0.0..top)?;
            let fmt = |v: &f64| category_label(&names, *v);
            chart
                .configure_mesh()
                .disable_x_mesh()
                .max_light_lines(1)
                // d+1 requested labels make plotters pick unit steps: one per category.
                .x_labels(d + 1)
                .x_label_formatter(&fmt)
                .y_desc(y_desc)
                .y_label_formatter(&|v| tick(*v, 3))
                .draw()?;
            let c = series_colour(j);
            chart.draw_series((0..d).map(|i| {
                Rectangle::new(
                    [(i as f64 - 0.35, 0.0), (i as f64 + 0.35, values[j][i])],
                    c.filled(),
                )
            }))?;
            if errors.is_some() {
                for (i, &v) in values[j].iter().enumerate() {
                    let (x, e) = (i as f64, err(i));
                    let s = BLACK.stroke_width(1);
                    chart.draw_series([
                        PathElement::new(vec![(x, (v - e).max(0.0)), (x, v + e)], s),
                        PathElement::new(vec![(x - 0.12, v + e), (x + 0.12, v + e)], s),
                        PathElement::new(
                            vec![(x - 0.12, (v - e).max(0.0)), (x + 0.12, (v - e).max(0.0))],
                            s,
                        ),
                    ])?;
                }
            }
        }
        Ok(())
    })?)
}

/// A joints × features matrix as one row of bars per joint.
fn panel_rows(m: &ImportanceMatrix) -> Vec<Vec<f64>> {
    (0..m.n_outputs).map(|j| m.row(j).to_vec()).collect()
}

/// SHAP bar chart: mean |phi| per feature, one panel per joint (2 columns, so 2×2 for
/// four joints). `importance` is joints × features (e.g. from
/// [`crate::xai::importance::mean_abs_shap`]).
pub fn shap_bar_svg(
    importance: &ImportanceMatrix,
    labels: &FigureLabels,
    title: &str,
) -> Result<String> {
    check_finite("importance", &importance.values)?;
    bar_panels(&panel_rows(importance), None, labels, title, "mean |SHAP|")
}

/// Permutation-importance bars per joint with ±1 std error bars.
pub fn permutation_bars_svg(
    pi: &PermutationImportance,
    labels: &FigureLabels,
    title: &str,
) -> Result<String> {
    check_finite("permutation importance", &pi.mean.values)?;
    check_finite("permutation importance std", &pi.std.values)?;
    let (values, errs) = (panel_rows(&pi.mean), panel_rows(&pi.std));
    bar_panels(&values, Some(&errs), labels, title, "mean |Δ prediction|")
}
