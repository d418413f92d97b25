//! Ordinary least-squares line with a confidence band for the mean response.

use serde::Serialize;

use crate::stats::special::t_quantile;
use crate::stats::validate;
use crate::stats::validate::err;
use crate::stats::{Result, StatsError};

/// y = intercept + slope·x fitted by least squares.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct LineFit {
    pub n: usize,
    pub slope: f64,
    pub intercept: f64,
    /// x̄, needed for the band.
    pub x_mean: f64,
    /// Sxx = Σ(x - x̄)².
    pub sxx: f64,
    /// Residual standard error s = sqrt(SSE / (n - 2)).
    pub residual_se: f64,
    /// Coefficient of determination 1 - SSE/SST (NaN if y is constant, as
    /// R² is then undefined; the fit itself is still valid).
    pub r_squared: f64,
}

/// One point of a confidence band.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct BandPoint {
    pub x: f64,
    /// Fitted mean response ŷ(x).
    pub fit: f64,
    pub lower: f64,
    pub upper: f64,
}

/// A line fit together with its band on a grid.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct LineFitBand {
    pub fit: LineFit,
    pub level: f64,
    pub band: Vec<BandPoint>,
}

/// Least-squares line. Needs n >= 3 (so that s has n - 2 >= 1 degrees of
/// freedom) and non-constant x.
pub fn fit_line(x: &[f64], y: &[f64]) -> Result<LineFit> {
    validate::paired(x, y)?;
    validate::at_least(x.len(), 3)?;
    if x.iter().all(|v| *v == x[0]) {
        return err(StatsError::Undefined("line fit with constant x".into()));
    }
    let n = x.len() as f64;
    let mx = x.iter().sum::<f64>() / n;
    let my = y.iter().sum::<f64>() / n;
    let (mut sxx, mut sxy, mut syy) = (0.0, 0.0, 0.0);
    for (a, b) in x.iter().zip(y) {
        sxx += (a - mx) * (a - mx);
        sxy += (a - mx) * (b - my);
        syy += (b - my) * (b - my);
    }
    let slope = sxy / sxx;
    let intercept = my - slope * mx;
    let sse: f64 = x
        .iter()
        .zip(y)
        .map(|(a, b)| {
            let r = b - (intercept + slope * a);
            r * r
        })
        .sum();
    Ok(LineFit {
        n: x.len(),
        slope,
        intercept,
        x_mean: mx,
        sxx,
        residual_se: (sse / (n - 2.0)).sqrt(),
        r_squared: if syy > 0.0 { 1.0 - sse / syy } else { f64::NAN },
    })
}

impl LineFit {
    /// ŷ(x₀) = intercept + slope·x₀.
    pub fn predict(&self, x0: f64) -> f64 {
        self.intercept + self.slope * x0
    }

    /// Pointwise confidence band for the mean response:
    /// ŷ(x₀) ± t_{n-2,(1+level)/2} · s · sqrt(1/n + (x₀ - x̄)²/Sxx).
    /// (This is the band for E[y|x₀], not the wider prediction band.)
    pub fn band(&self, grid: &[f64], level: f64) -> Result<Vec<BandPoint>> {
        validate::level(level)?;
        validate::finite(grid)?;
        let t = t_quantile(0.5 + level / 2.0, (self.n - 2) as f64)?;
        let n = self.n as f64;
        Ok(grid
            .iter()
            .map(|&x0| {
                let fit = self.predict(x0);
                let d = x0 - self.x_mean;
                let half = t * self.residual_se * (1.0 / n + d * d / self.sxx).sqrt();
                BandPoint {
                    x: x0,
                    fit,
                    lower: fit - half,
                    upper: fit + half,
                }
            })
            .collect())
    }
}

/// Fit a line and evaluate its mean-response confidence band on `grid`.
pub fn fit_line_with_band(x: &[f64], y: &[f64], grid: &[f64], level: f64) -> Result<LineFitBand> {
    let fit = fit_line(x, y)?;
    let band = fit.band(grid, level)?;
    Ok(LineFitBand { fit, level, band })
}
