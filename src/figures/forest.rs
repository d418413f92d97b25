//! Forest plot: one horizontal line per estimate (point and CI) against a zero line, labelled on
//! the left — the balance study's effects of every design, scope and outcome on one scale.
use super::common::{category_label, svg_document, tick, TAB_BLUE, TAB_RED};
use crate::error::Result;
use crate::xai::XaiError;
use plotters::prelude::*;

/// One estimate of the plot; `highlight` draws it in the accent colour (e.g. CI excludes 0).
#[derive(Debug, Clone)]
pub struct ForestRow {
    pub label: String,
    pub estimate: f64,
    pub lo: f64,
    pub hi: f64,
    pub highlight: bool,
}

pub fn forest_svg(title: &str, x_label: &str, rows: &[ForestRow]) -> Result<String> {
    let rows: Vec<&ForestRow> = rows
        .iter()
        .filter(|r| r.estimate.is_finite() && r.lo.is_finite() && r.hi.is_finite())
        .collect();
    if rows.is_empty() {
        return Err(XaiError::Empty("forest rows").into());
    }
    let span = rows
        .iter()
        .fold(0.05_f64, |m, r| m.max(r.lo.abs()).max(r.hi.abs()))
        .min(1.0)
        * 1.1;
    let n = rows.len();
    let height = 90 + 22 * n as u32;
    Ok(svg_document((1000, height), |root| {
        let mut chart = ChartBuilder::on(root)
            .caption(title, ("sans-serif", 18))
            .margin(12)
            .x_label_area_size(40)
            .y_label_area_size(420)
            .build_cartesian_2d(-span..span, -0.5..(n as f64 - 0.5))?;
        // Bottom to top: the first row is drawn at the top (y = n - 1).
        let labels: Vec<String> = rows.iter().rev().map(|r| r.label.clone()).collect();
        chart
            .configure_mesh()
            .disable_y_mesh()
            .label_style(("sans-serif", 12))
            .y_labels(n)
            .y_label_formatter(&|v| category_label(&labels, *v))
            .x_label_formatter(&|v| tick(*v, 2))
            .x_desc(x_label)
            .draw()?;
        chart.draw_series(LineSeries::new(
            [(0.0, -0.5), (0.0, n as f64 - 0.5)],
            BLACK.stroke_width(1),
        ))?;
        for (i, r) in rows.iter().enumerate() {
            let y = (n - 1 - i) as f64;
            let c = if r.highlight { TAB_RED } else { TAB_BLUE };
            let clamp = |v: f64| v.clamp(-span, span);
            chart.draw_series(LineSeries::new(
                [(clamp(r.lo), y), (clamp(r.hi), y)],
                c.stroke_width(2),
            ))?;
            chart.draw_series([Circle::new((clamp(r.estimate), y), 4, c.filled())])?;
        }
        Ok(())
    })?)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn draws_every_finite_row_and_rejects_none() {
        let rows = vec![
            ForestRow {
                label: "a".into(),
                estimate: 0.1,
                lo: -0.1,
                hi: 0.3,
                highlight: false,
            },
            ForestRow {
                label: "b".into(),
                estimate: f64::NAN,
                lo: 0.0,
                hi: 0.0,
                highlight: false,
            },
            ForestRow {
                label: "c".into(),
                estimate: -0.4,
                lo: -0.5,
                hi: -0.3,
                highlight: true,
            },
        ];
        let svg = forest_svg("t", "effect", &rows).unwrap();
        let has = |label: &str| svg.contains(&format!(">\n{label}\n<"));
        assert!(has("a") && has("c") && !has("b"), "{svg}");
        assert!(forest_svg("t", "x", &rows[1..2]).is_err());
    }
}
