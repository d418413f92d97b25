//! Scatter plot with a fitted line and an optional confidence band (generic; the bench draws
//! attribution balance vs obstacle clearance with it).
use super::common::{finite_range, series_colour, svg_document, tick};
use crate::error::Result;
use crate::xai::util::check_finite;
use crate::xai::XaiError;
use plotters::prelude::*;

/// Confidence band for [`scatter_fit_svg`]: `lower[k]..upper[k]` at `x[k]` (x ascending).
#[derive(Debug, Clone, PartialEq)]
pub struct Band {
    pub x: Vec<f64>,
    pub lower: Vec<f64>,
    pub upper: Vec<f64>,
}

/// Inputs of [`scatter_fit_svg`]: points, fitted line `y = intercept + slope·x`, an
/// optional CI band, and axis texts (e.g. attribution balance vs obstacle clearance).
#[derive(Debug, Clone, PartialEq)]
pub struct ScatterFit<'a> {
    pub points: &'a [(f64, f64)],
    pub intercept: f64,
    pub slope: f64,
    pub band: Option<&'a Band>,
    pub title: &'a str,
    pub x_label: &'a str,
    pub y_label: &'a str,
}

/// Scatter plot with a fitted line `y = intercept + slope·x` and an optional shaded
/// confidence band (generic; e.g. attribution balance vs obstacle clearance).
pub fn scatter_fit_svg(s: &ScatterFit) -> Result<String> {
    if s.points.is_empty() {
        return Err(XaiError::Empty("scatter points").into());
    }
    let flat: Vec<f64> = s.points.iter().flat_map(|&(x, y)| [x, y]).collect();
    check_finite("scatter points", &flat)?;
    check_finite("fit coefficients", &[s.intercept, s.slope])?;
    if let Some(b) = s.band {
        if b.x.len() != b.lower.len() || b.x.len() != b.upper.len() || b.x.is_empty() {
            return Err(XaiError::Shape(
                "band arrays must be non-empty and of equal length".into(),
            )
            .into());
        }
        check_finite("band x", &b.x)?;
        check_finite("band lower", &b.lower)?;
        check_finite("band upper", &b.upper)?;
    }
    let band_x = s.band.map(|b| b.x.clone()).unwrap_or_default();
    let (x0, x1) = finite_range(s.points.iter().map(|p| p.0).chain(band_x.iter().copied()));
    let line_y = [s.intercept + s.slope * x0, s.intercept + s.slope * x1];
    let band_y: Vec<f64> = s
        .band
        .map(|b| b.lower.iter().chain(&b.upper).copied().collect())
        .unwrap_or_default();
    let (y0, y1) = finite_range(s.points.iter().map(|p| p.1).chain(line_y).chain(band_y));
    Ok(svg_document((800, 560), |root| {
        let mut chart = ChartBuilder::on(root)
            .caption(s.title, ("sans-serif", 20))
            .margin(14)
            .x_label_area_size(40)
            .y_label_area_size(60)
            .build_cartesian_2d(x0..x1, y0..y1)?;
        chart
            .configure_mesh()
            .max_light_lines(1)
            .x_desc(s.x_label)
            .y_desc(s.y_label)
            .x_label_formatter(&|v| tick(*v, 3))
            .y_label_formatter(&|v| tick(*v, 3))
            .draw()?;
        let c = series_colour(0);
        if let Some(b) = s.band {
            let mut poly: Vec<(f64, f64)> =
                b.x.iter().copied().zip(b.upper.iter().copied()).collect();
            poly.extend(b.x.iter().copied().zip(b.lower.iter().copied()).rev());
            chart
                .draw_series([Polygon::new(poly, c.mix(0.2).filled())])?
                .label("95% CI")
                .legend(move |(x, y)| {
                    Rectangle::new([(x, y - 5), (x + 16, y + 5)], c.mix(0.2).filled())
                });
        }
        chart
            .draw_series(
                s.points
                    .iter()
                    .map(|&p| Circle::new(p, 3, series_colour(1).mix(0.8).filled())),
            )?
            .label("data")
            .legend(|(x, y)| Circle::new((x + 8, y), 3, series_colour(1).filled()));
        chart
            .draw_series(LineSeries::new(
                [(x0, line_y[0]), (x1, line_y[1])],
                c.stroke_width(2),
            ))?
            .label(format!("fit: y = {:.3} + {:.3} x", s.intercept, s.slope))
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 16, y)], c.stroke_width(2)));
        chart
            .configure_series_labels()
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK)
            .draw()?;
        Ok(())
    })?)
}
