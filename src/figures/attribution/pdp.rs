//! Partial-dependence curves: one panel per feature, one line per joint.
use super::FigureLabels;
use crate::error::Result;
use crate::figures::common::{finite_range, grid_shape, series_colour, svg_document, tick};
use crate::xai::pdp::PartialDependence;
use crate::xai::util::check_finite;
use crate::xai::XaiError;
use plotters::prelude::*;

/// Partial-dependence lines: one panel per feature (up to 4 columns), one line per
/// joint, legend in the first panel.
pub fn pdp_lines_svg(pd: &PartialDependence, labels: &FigureLabels, title: &str) -> Result<String> {
    check_finite("partial dependence", &pd.pd)?;
    check_finite("partial dependence grid", &pd.grid)?;
    let (d, m) = (pd.n_inputs, pd.n_outputs);
    if d == 0 || m == 0 || pd.n_grid() == 0 {
        return Err(XaiError::Empty("partial dependence").into());
    }
    let (rows, cols) = grid_shape(d, 4);
    Ok(svg_document(
        (300 * cols as u32, 280 * rows as u32 + 50),
        |root| {
            let root = root.titled(title, ("sans-serif", 22))?;
            for (i, area) in root.split_evenly((rows, cols)).iter().enumerate().take(d) {
                let g = pd.grid_of(i);
                let (x0, x1) = finite_range(g.iter().copied());
                let (y0, y1) = finite_range((0..m).flat_map(|j| pd.curve(i, j)));
                let mut chart = ChartBuilder::on(area)
                    .caption(labels.feature(i), ("sans-serif", 16))
                    .margin(8)
                    .x_label_area_size(26)
                    .y_label_area_size(48)
                    .build_cartesian_2d(x0..x1, y0..y1)?;
                chart
                    .configure_mesh()
                    .max_light_lines(1)
                    .x_labels(4)
                    .y_labels(5)
                    .x_label_formatter(&|v| tick(*v, 2))
                    .y_label_formatter(&|v| tick(*v, 2))
                    .draw()?;
                for j in 0..m {
                    let c = series_colour(j);
                    let s = chart.draw_series(LineSeries::new(
                        g.iter().copied().zip(pd.curve(i, j)),
                        c.stroke_width(2),
                    ))?;
                    if i == 0 {
                        s.label(labels.output(j)).legend(move |(x, y)| {
                            PathElement::new(vec![(x, y), (x + 16, y)], c.stroke_width(2))
                        });
                    }
                }
                if i == 0 {
                    chart
                        .configure_series_labels()
                        .background_style(WHITE.mix(0.8))
                        .border_style(BLACK)
                        .label_font(("sans-serif", 11))
                        .draw()?;
                }
            }
            Ok(())
        },
    )?)
}
