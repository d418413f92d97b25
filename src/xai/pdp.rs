//! One-dimensional partial dependence (paper Algorithm 3 / eq. 8).

use crate::error::Result;
use crate::xai::model::{model_dims, predict_checked, BatchModel};
use crate::xai::util::{check_rows, column_range};
use crate::xai::XaiError;
use serde::Serialize;

/// Paper default grid size for 1-D partial dependence.
pub const DEFAULT_PDP_GRID: usize = 20;

/// Partial dependence of every output on every feature.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PartialDependence {
    pub n_inputs: usize,
    pub n_outputs: usize,
    /// `[d × g]`: grid values of feature `i` at `i * g + k` (`g` = [`Self::n_grid`]).
    pub grid: Vec<f64>,
    /// `[d × g × m]`: `PD_i(grid_ik)_j` at `(i * g + k) * m + j`.
    pub pd: Vec<f64>,
}

impl PartialDependence {
    /// Grid points per feature (0 without features).
    pub fn n_grid(&self) -> usize {
        self.grid.len().checked_div(self.n_inputs).unwrap_or(0)
    }
    pub fn grid_of(&self, i: usize) -> &[f64] {
        let g = self.n_grid();
        &self.grid[i * g..(i + 1) * g]
    }
    /// `PD_i` of output `j` along the grid.
    pub fn curve(&self, i: usize, j: usize) -> Vec<f64> {
        let g = self.n_grid();
        (0..g)
            .map(|k| self.pd[(i * g + k) * self.n_outputs + j])
            .collect()
    }
}

/// `n` evenly spaced values from `lo` to `hi` inclusive (`[lo]` for n = 1); the last
/// value is exactly `hi`.
pub fn linspace(lo: f64, hi: f64, n: usize) -> Vec<f64> {
    match n {
        0 => vec![],
        1 => vec![lo],
        _ => (0..n)
            .map(|k| {
                if k == n - 1 {
                    hi
                } else {
                    lo + (hi - lo) * k as f64 / (n - 1) as f64
                }
            })
            .collect(),
    }
}

/// Grid of `n_grid` values over the observed min..max of column `feature` of `x`.
pub(crate) fn feature_grid(x: &[f64], d: usize, feature: usize, n_grid: usize) -> Vec<f64> {
    let (lo, hi) = column_range(x, d, feature);
    linspace(lo, hi, n_grid)
}

/// Rows of `x` with the listed columns overwritten by `values` (appended to `rows`).
pub(crate) fn push_modified(
    rows: &mut Vec<f64>,
    x: &[f64],
    d: usize,
    cols: &[usize],
    values: &[f64],
) {
    for r in x.chunks_exact(d) {
        let start = rows.len();
        rows.extend_from_slice(r);
        for (&c, &v) in cols.iter().zip(values) {
            rows[start + c] = v;
        }
    }
}

/// Column means of `[blocks × n × m]` outputs: `[blocks × m]`.
pub(crate) fn block_means(out: &[f64], n: usize, m: usize) -> Vec<f64> {
    out.chunks_exact(n * m)
        .flat_map(|block| {
            (0..m).map(move |j| (0..n).map(|k| block[k * m + j]).sum::<f64>() / n as f64)
        })
        .collect()
}

/// Partial dependence (eq. 8) `PD_i(v) = (1/n) sum_rows f(X with column i set to v)` for
/// every feature `i` on an `n_grid`-point grid spanning its observed min..max in `x`
/// (`[n × d]`). A constant column gives a grid of identical values. All `d·n_grid·n`
/// rows go through ONE predict call.
pub fn partial_dependence<M: BatchModel + ?Sized>(
    model: &M,
    x: &[f64],
    n_grid: usize,
) -> Result<PartialDependence> {
    let (d, m) = model_dims(model)?;
    let n = check_rows("X", x, d)?;
    if n_grid == 0 {
        return Err(XaiError::AtLeastOne("n_grid").into());
    }
    let mut grid = Vec::with_capacity(d * n_grid);
    let mut rows = Vec::with_capacity(d * n_grid * n * d);
    for i in 0..d {
        let g = feature_grid(x, d, i, n_grid);
        for &v in &g {
            push_modified(&mut rows, x, d, &[i], &[v]);
        }
        grid.extend(g);
    }
    let out = predict_checked(model, &rows)?;
    let pd = block_means(&out, n, m);
    Ok(PartialDependence {
        n_inputs: d,
        n_outputs: m,
        grid,
        pd,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::xai::model::{CountingModel, FnModel};
    use crate::xai::shapley_exact::tests::random_matrix;

    #[test]
    fn additive_components_recovered_up_to_constant() {
        let comps = [
            |v: f64| v.sin(),
            |v: f64| v * v,
            |v: f64| (0.5 * v).exp(),
            |_: f64| 0.0,
        ];
        let model = CountingModel::new(FnModel::new(4, 1, move |x: &[f64]| {
            vec![comps.iter().zip(x).map(|(c, &v)| c(v)).sum()]
        }));
        let x = random_matrix(61, 150, 4, -2.0, 2.0);
        let pd = partial_dependence(&model, &x, DEFAULT_PDP_GRID).unwrap();
        assert_eq!(model.calls(), 1);
        for (i, comp) in comps.iter().enumerate() {
            let g = pd.grid_of(i);
            let (lo, hi) = column_range(&x, 4, i);
            assert_eq!((g[0], g[19]), (lo, hi));
            let curve = pd.curve(i, 0);
            let offs: Vec<f64> = g.iter().zip(&curve).map(|(&v, &p)| p - comp(v)).collect();
            let spread = offs.iter().cloned().fold(f64::NEG_INFINITY, f64::max)
                - offs.iter().cloned().fold(f64::INFINITY, f64::min);
            assert!(spread < 1e-12, "feature {i}: spread {spread}");
        }
    }

    #[test]
    fn linspace_endpoints() {
        assert_eq!(linspace(0.0, 1.0, 5), vec![0.0, 0.25, 0.5, 0.75, 1.0]);
        assert_eq!(linspace(2.0, 3.0, 1), vec![2.0]);
        assert!(linspace(0.0, 1.0, 0).is_empty());
    }

    #[test]
    fn errors() {
        let model = FnModel::new(2, 1, |x: &[f64]| vec![x[0]]);
        assert!(partial_dependence(&model, &[], 5).is_err());
        assert!(partial_dependence(&model, &[1.0, 2.0], 0).is_err());
        assert!(partial_dependence(&model, &[1.0, f64::INFINITY], 3).is_err());
    }
}
