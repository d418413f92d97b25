//! What every figure shares: the SVG document setup, the colours, category labels on a numeric
//! axis, tick texts and axis ranges.
use plotters::coord::Shift;
use plotters::prelude::*;

/// The drawing surface of one SVG document (or a part of one).
pub type Area<'a> = DrawingArea<SVGBackend<'a>, Shift>;

/// What plotters reports when drawing into an SVG string fails.
pub type DrawError = DrawingAreaErrorKind<std::io::Error>;

impl From<DrawError> for crate::Error {
    fn from(e: DrawError) -> Self {
        crate::Error::Figure(e.to_string())
    }
}

/// Renders one SVG document of `size` pixels on a white background and returns its text
/// (`SVGBackend::with_string`), leaving file writing to the caller.
pub fn svg_document(
    size: (u32, u32),
    draw: impl FnOnce(&Area) -> Result<(), DrawError>,
) -> Result<String, DrawError> {
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, size).into_drawing_area();
        root.fill(&WHITE)?;
        draw(&root)?;
        root.present()?;
    }
    Ok(svg)
}

// The first four colours of matplotlib's "tab10" cycle, named where a figure gives them a meaning.
pub const TAB_BLUE: RGBColor = RGBColor(31, 119, 180);
pub const TAB_ORANGE: RGBColor = RGBColor(255, 127, 14);
pub const TAB_GREEN: RGBColor = RGBColor(44, 160, 44);
pub const TAB_RED: RGBColor = RGBColor(214, 39, 40);

/// Colours of series drawn side by side (joints, panels), in order ("tab10").
const PALETTE: [RGBColor; 8] = [
    TAB_BLUE,
    TAB_ORANGE,
    TAB_GREEN,
    TAB_RED,
    RGBColor(148, 103, 189),
    RGBColor(140, 86, 75),
    RGBColor(227, 119, 194),
    RGBColor(127, 127, 127),
];

/// Colour of the `k`-th series (the palette repeats).
pub fn series_colour(k: usize) -> RGBColor {
    PALETTE[k % PALETTE.len()]
}

/// Viridis-like colour map on t ∈ [0, 1] (piecewise linear through 5 anchors).
pub fn colormap(t: f64) -> RGBColor {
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

/// The lowest value and the span a colour map stretches over (1 when all values are equal).
pub fn colour_scale(values: &[f64]) -> (f64, f64) {
    let (lo, hi) = values
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &v| {
            (a.min(v), b.max(v))
        });
    (lo, if hi > lo { hi - lo } else { 1.0 })
}

/// Label of a one-row (or one-column) per category axis: the category's name at integer
/// positions, nothing between them or past the last.
pub fn category_label(names: &[String], v: f64) -> String {
    let k = v.round();
    if (v - k).abs() < 1e-6 && k >= 0.0 && (k as usize) < names.len() {
        names[k as usize].clone()
    } else {
        String::new()
    }
}

/// Axis tick text; values that round to zero print as "0.00" rather than "-0.00".
pub fn tick(v: f64, prec: usize) -> String {
    let v = if v.abs() < 0.5 * 10f64.powi(-(prec as i32)) {
        0.0
    } else {
        v
    };
    format!("{v:.prec$}")
}

/// Rows and columns of a grid of `n` panels at most `max_cols` wide.
pub fn grid_shape(n: usize, max_cols: usize) -> (usize, usize) {
    let cols = n.clamp(1, max_cols);
    (n.div_ceil(cols), cols)
}

/// Axis range around the values, padded by 5 % (a flat or empty range gets a visible width).
pub fn finite_range(values: impl Iterator<Item = f64>) -> (f64, f64) {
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
