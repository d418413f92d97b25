//! SVG figures (plotters, `svg_backend` only). Every function returns the SVG document
//! as a `String` (rendered with `SVGBackend::with_string`), leaving file writing
//! (atomic renames etc.) to the caller. Text is emitted as SVG `<text>` elements, so no
//! fonts are needed at render time; plotters only estimates text extents for layout.

use crate::xai::importance::ImportanceMatrix;
use crate::xai::interaction::PairInteraction;
use crate::xai::pdp::PartialDependence;
use crate::xai::permutation::PermutationImportance;
use crate::xai::util::check_finite;
use crate::xai::{XaiError, FEATURE_NAMES, OUTPUT_NAMES};
use anyhow::Result;
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

type Area<'a> = DrawingArea<SVGBackend<'a>, Shift>;

/// Names used on axes and legends. Missing names fall back to `f{i}` / `out{j}`.
#[derive(Debug, Clone, PartialEq)]
pub struct FigureLabels {
    pub features: Vec<String>,
    pub outputs: Vec<String>,
}

impl Default for FigureLabels {
    /// `["x","y","z","qx","qy","qz","qw"]` and `["joint1".."joint4"]`.
    fn default() -> Self {
        Self {
            features: FEATURE_NAMES.iter().map(|s| s.to_string()).collect(),
            outputs: OUTPUT_NAMES.iter().map(|s| s.to_string()).collect(),
        }
    }
}

impl FigureLabels {
    pub fn feature(&self, i: usize) -> String {
        self.features
            .get(i)
            .cloned()
            .unwrap_or_else(|| format!("f{i}"))
    }
    pub fn output(&self, j: usize) -> String {
        self.outputs
            .get(j)
            .cloned()
            .unwrap_or_else(|| format!("out{j}"))
    }
}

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

const PALETTE: [RGBColor; 8] = [
    RGBColor(31, 119, 180),
    RGBColor(255, 127, 14),
    RGBColor(44, 160, 44),
    RGBColor(214, 39, 40),
    RGBColor(148, 103, 189),
    RGBColor(140, 86, 75),
    RGBColor(227, 119, 194),
    RGBColor(127, 127, 127),
];

fn color(k: usize) -> RGBColor {
    PALETTE[k % PALETTE.len()]
}

/// Viridis-like colour map on t ∈ [0, 1] (piecewise linear through 5 anchors).
fn colormap(t: f64) -> RGBColor {
    const A: [(f64, f64, f64); 5] = [
        (68.0, 1.0, 84.0),
        (59.0, 82.0, 139.0),
        (33.0, 145.0, 140.0),
        (94.0, 201.0, 98.0),
        (253.0, 231.0, 37.0),
    ];
    let t = if t.is_finite() {
        t.clamp(0.0, 1.0)
    } else {
        0.0
    } * 4.0;
    let k = (t.floor() as usize).min(3);
    let u = t - k as f64;
    let l = |a: f64, b: f64| (a + (b - a) * u).round() as u8;
    RGBColor(
        l(A[k].0, A[k + 1].0),
        l(A[k].1, A[k + 1].1),
        l(A[k].2, A[k + 1].2),
    )
}

fn render(size: (u32, u32), draw: impl FnOnce(&Area) -> Result<()>) -> Result<String> {
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, size).into_drawing_area();
        root.fill(&WHITE)?;
        draw(&root)?;
        root.present()?;
    }
    Ok(svg)
}

/// Axis tick text; values that round to zero print as "0.00" rather than "-0.00".
fn tick(v: f64, prec: usize) -> String {
    let v = if v.abs() < 0.5 * 10f64.powi(-(prec as i32)) {
        0.0
    } else {
        v
    };
    format!("{v:.prec$}")
}

fn category_label(names: &[String], v: f64) -> String {
    let k = v.round();
    if (v - k).abs() < 1e-6 && k >= 0.0 && (k as usize) < names.len() {
        names[k as usize].clone()
    } else {
        String::new()
    }
}

fn grid_shape(n: usize, max_cols: usize) -> (usize, usize) {
    let cols = n.clamp(1, max_cols);
    (n.div_ceil(cols), cols)
}

fn finite_range(values: impl Iterator<Item = f64>) -> (f64, f64) {
    let (lo, hi) = values.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
        (a.min(v), b.max(v))
    });
    if !lo.is_finite() || !hi.is_finite() {
        return (0.0, 1.0);
    }
    if hi - lo <= 1e-12 * hi.abs().max(1.0) {
        let pad = 0.5 * hi.abs().max(1e-3);
        return (lo - pad, hi + pad);
    }
    let pad = 0.05 * (hi - lo);
    (lo - pad, hi + pad)
}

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
    render((900, 340 * rows as u32 + 50), |root| {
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
            let c = color(j);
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
    })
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
    let values: Vec<Vec<f64>> = (0..importance.n_outputs)
        .map(|j| importance.row(j).to_vec())
        .collect();
    bar_panels(&values, None, labels, title, "mean |SHAP|")
}

/// Permutation-importance bars per joint with ±1 std error bars.
pub fn permutation_bars_svg(
    pi: &PermutationImportance,
    labels: &FigureLabels,
    title: &str,
) -> Result<String> {
    check_finite("permutation importance", &pi.mean)?;
    check_finite("permutation importance std", &pi.std)?;
    let (d, m) = (pi.n_inputs, pi.n_outputs);
    let values: Vec<Vec<f64>> = (0..m)
        .map(|j| (0..d).map(|i| pi.mean(i, j)).collect())
        .collect();
    let errs: Vec<Vec<f64>> = (0..m)
        .map(|j| (0..d).map(|i| pi.std(i, j)).collect())
        .collect();
    bar_panels(&values, Some(&errs), labels, title, "mean |Δ prediction|")
}

/// Heatmap of a joints × features matrix (joint 1 on top) with the value printed in
/// every cell; colour scaled from the matrix minimum to maximum.
pub fn importance_heatmap_svg(
    importance: &ImportanceMatrix,
    labels: &FigureLabels,
    title: &str,
) -> Result<String> {
    check_finite("importance", &importance.values)?;
    let (m, d) = (importance.n_outputs, importance.n_features);
    let (lo, hi) = importance
        .values
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &v| {
            (a.min(v), b.max(v))
        });
    let span = if hi > lo { hi - lo } else { 1.0 };
    let fnames: Vec<String> = (0..d).map(|i| labels.feature(i)).collect();
    // Row j is drawn at y = m-1-j so the first joint is on top.
    let onames: Vec<String> = (0..m).rev().map(|j| labels.output(j)).collect();
    render((110 * d as u32 + 160, 70 * m as u32 + 140), |root| {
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
    })
}

/// Partial-dependence lines: one panel per feature (up to 4 columns), one line per
/// joint, legend in the first panel.
pub fn pdp_lines_svg(pd: &PartialDependence, labels: &FigureLabels, title: &str) -> Result<String> {
    check_finite("partial dependence", &pd.pd)?;
    check_finite("partial dependence grid", &pd.grid)?;
    let (d, m) = (pd.n_inputs, pd.n_outputs);
    if d == 0 || m == 0 || pd.n_grid == 0 {
        return Err(XaiError::Empty("partial dependence").into());
    }
    let (rows, cols) = grid_shape(d, 4);
    render((300 * cols as u32, 280 * rows as u32 + 50), |root| {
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
                let c = color(j);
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
    })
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
        return Err(
            XaiError::Invalid("interaction surface does not match its grids".into()).into(),
        );
    }
    let (lo, hi) = pair
        .surface
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &v| {
            (a.min(v), b.max(v))
        });
    let span = if hi > lo { hi - lo } else { 1.0 };
    // Cell edges halfway between grid values (uniform grids: equal cells).
    let edges = |g: &[f64]| -> Vec<f64> {
        let step = if g.len() > 1 {
            (g[g.len() - 1] - g[0]) / (g.len() - 1) as f64
        } else {
            0.0
        };
        let step = if step > 0.0 { step } else { 1.0 };
        (0..=g.len())
            .map(|k| g[0] + (k as f64 - 0.5) * step)
            .collect()
    };
    let (ei, ej) = (edges(&pair.grid_i), edges(&pair.grid_j));
    render((760, 600), |root| {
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
    })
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
            return Err(XaiError::Invalid(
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
    render((800, 560), |root| {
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
        let c = color(0);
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
                    .map(|&p| Circle::new(p, 3, color(1).mix(0.8).filled())),
            )?
            .label("data")
            .legend(|(x, y)| Circle::new((x + 8, y), 3, color(1).filled()));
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
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::xai::interaction::{pair_interaction, InteractionConfig};
    use crate::xai::model::FnModel;
    use crate::xai::pdp::partial_dependence;
    use crate::xai::permutation::{permutation_importance, PermutationConfig};
    use crate::xai::shapley_exact::tests::{nonlinear, random_matrix};

    fn assert_svg(svg: &str, must: &[&str]) {
        assert!(
            svg.starts_with("<svg") || svg.contains("<svg"),
            "not an SVG"
        );
        assert!(svg.trim_end().ends_with("</svg>"));
        assert!(svg.contains("<text"), "no text elements");
        for m in must {
            assert!(svg.contains(m), "missing {m:?}");
        }
    }

    fn dump(name: &str, svg: &str) {
        if let Ok(dir) = std::env::var("XAI_FIG_DIR") {
            std::fs::write(format!("{dir}/{name}.svg"), svg).unwrap();
        }
    }

    #[test]
    fn all_figures_render() {
        let labels = FigureLabels::default();
        let model = FnModel::new(7, 4, nonlinear);
        let x = random_matrix(81, 40, 7, -1.0, 1.0);
        let imp = ImportanceMatrix::new(
            4,
            7,
            (0..28)
                .map(|k| (k % 7) as f64 * 0.1 + (k / 7) as f64 * 0.05)
                .collect(),
        )
        .unwrap();

        let s = shap_bar_svg(&imp, &labels, "Mean |SHAP|").unwrap();
        assert_svg(&s, &["joint1", "joint4", "qw", "Mean |SHAP|"]);
        dump("shap_bar", &s);

        let s = importance_heatmap_svg(&imp, &labels, "Normalised importance").unwrap();
        assert_svg(&s, &["joint3", "qx", "0.60"]);
        dump("heatmap", &s);

        let pd = partial_dependence(&model, &x, 20).unwrap();
        let s = pdp_lines_svg(&pd, &labels, "Partial dependence").unwrap();
        assert_svg(&s, &["joint2", "qz", "<polyline"]);
        dump("pdp", &s);

        let pi = permutation_importance(&model, &x, &PermutationConfig::default()).unwrap();
        let s = permutation_bars_svg(&pi, &labels, "Permutation importance").unwrap();
        assert_svg(&s, &["joint1", "x"]);
        dump("perm", &s);

        let p = &pair_interaction(&model, &x, 0, 1, &InteractionConfig::default()).unwrap()[0];
        let s = interaction_heatmap_svg(p, &labels, "x × y").unwrap();
        assert_svg(&s, &["H²", "joint1"]);
        dump("interaction", &s);

        let pts: Vec<(f64, f64)> = (0..30)
            .map(|k| {
                (
                    k as f64 * 0.01,
                    0.5 + 0.3 * k as f64 * 0.01 + ((k * 7 % 5) as f64 - 2.0) * 0.01,
                )
            })
            .collect();
        let bx: Vec<f64> = (0..10).map(|k| k as f64 * 0.0322).collect();
        let band = Band {
            lower: bx.iter().map(|x| 0.48 + 0.3 * x).collect(),
            upper: bx.iter().map(|x| 0.52 + 0.3 * x).collect(),
            x: bx,
        };
        let sf = ScatterFit {
            points: &pts,
            intercept: 0.5,
            slope: 0.3,
            band: Some(&band),
            title: "Balance vs clearance",
            x_label: "clearance [m]",
            y_label: "entropy",
        };
        let s = scatter_fit_svg(&sf).unwrap();
        assert_svg(&s, &["clearance [m]", "<polygon", "<circle"]);
        dump("scatter", &s);
    }

    #[test]
    fn figure_errors() {
        let labels = FigureLabels::default();
        let bad = ImportanceMatrix {
            n_outputs: 1,
            n_features: 2,
            values: vec![f64::NAN, 1.0],
        };
        assert!(shap_bar_svg(&bad, &labels, "t").is_err());
        assert!(importance_heatmap_svg(&bad, &labels, "t").is_err());
        let sf = ScatterFit {
            points: &[],
            intercept: 0.0,
            slope: 0.0,
            band: None,
            title: "",
            x_label: "",
            y_label: "",
        };
        assert!(scatter_fit_svg(&sf).is_err());
        let band = Band {
            x: vec![0.0, 1.0],
            lower: vec![0.0],
            upper: vec![1.0, 2.0],
        };
        let sf = ScatterFit {
            points: &[(0.0, 1.0)],
            band: Some(&band),
            ..sf
        };
        assert!(scatter_fit_svg(&sf).is_err());
        assert_eq!(FigureLabels::default().feature(9), "f9");
    }
}
