//! Pairwise feature interaction (paper Algorithm 4 / eq. 9) and Friedman's H-statistic.

use crate::error::Result;
use crate::xai::importance::ImportanceMatrix;
use crate::xai::model::{model_dims, predict_checked, BatchModel};
use crate::xai::pdp::{block_means, feature_grid, push_modified};
use crate::xai::util::{check_finite, check_rows};
use crate::xai::XaiError;
use serde::Serialize;
use std::collections::BTreeMap;

/// Settings for the interaction analysis (paper defaults: top 3 features, 10×10 grid).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct InteractionConfig {
    /// Features per output, ranked by the supplied importance.
    pub top_k: usize,
    /// Grid points per feature of the 2-D partial-dependence surface.
    pub n_grid: usize,
    /// The H-statistic costs O(n²) rows per pair; with more data rows than this, an
    /// evenly strided deterministic subset of this many rows is used for it.
    pub h_max_points: usize,
}

impl Default for InteractionConfig {
    fn default() -> Self {
        Self {
            top_k: 3,
            n_grid: 10,
            h_max_points: 200,
        }
    }
}

/// Interaction of features `feature_i < feature_j` for one output.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PairInteraction {
    pub output: usize,
    pub feature_i: usize,
    pub feature_j: usize,
    pub grid_i: Vec<f64>,
    pub grid_j: Vec<f64>,
    /// `[g_i × g_j]`: `PD_ij(grid_i[a], grid_j[b])` at `a * g_j + b` (average prediction
    /// with both features set, other features at their observed values).
    pub surface: Vec<f64>,
    /// 1-D partial dependences on the same grids.
    pub pd_i: Vec<f64>,
    pub pd_j: Vec<f64>,
    /// Mean prediction over the data, `f_0` of eq. 9.
    pub f0: f64,
    /// Paper eq. 9: `sum_{a,b} |PD_ij(a,b) − PD_i(a) − PD_j(b) + f_0|` over the grid.
    pub strength: f64,
    /// Friedman & Popescu (2008) normalised `H²_ij` (see [`h_statistic`]).
    pub h_squared: f64,
}

/// Result of [`interaction_analysis`].
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct InteractionAnalysis {
    /// Per output: the top-k feature indices, most important first.
    pub top_features: Vec<Vec<usize>>,
    /// Per output: one entry per pair of its top features (pairs in ranked-combination
    /// order, each oriented so that `feature_i < feature_j`).
    pub pairs: Vec<Vec<PairInteraction>>,
}

/// Indices of the `k` largest entries (descending; ties keep the lower index first).
/// `k` is clamped to the vector length. Non-finite importances are an error.
pub fn top_features(importance: &[f64], k: usize) -> Result<Vec<usize>> {
    check_finite("importance", importance)?;
    let mut idx: Vec<usize> = (0..importance.len()).collect();
    idx.sort_by(|&a, &b| importance[b].total_cmp(&importance[a]).then(a.cmp(&b)));
    idx.truncate(k.min(importance.len()));
    Ok(idx)
}

fn strided_subset(x: &[f64], d: usize, max_points: usize) -> Vec<f64> {
    let n = x.len() / d;
    if n <= max_points {
        return x.to_vec();
    }
    (0..max_points)
        .flat_map(|k| x[(k * n / max_points) * d..][..d].iter().copied())
        .collect()
}

/// Appends the H-statistic rows: for every row k of `xs` (n_h rows), the dataset `xs`
/// with (i, j), i only, and j only set to row k's values: 3·n_h blocks of n_h rows.
fn push_h_rows(rows: &mut Vec<f64>, xs: &[f64], d: usize, i: usize, j: usize) {
    for sets in [&[i, j][..], &[i][..], &[j][..]] {
        for r in xs.chunks_exact(d) {
            let vals: Vec<f64> = sets.iter().map(|&c| r[c]).collect();
            push_modified(rows, xs, d, sets, &vals);
        }
    }
}

/// H² from partial dependences evaluated at the n_h data points (`[n_h × m]` each).
fn h_from_blocks(pd_ij: &[f64], pd_i: &[f64], pd_j: &[f64], n_h: usize, m: usize) -> Vec<f64> {
    (0..m)
        .map(|o| {
            let col = |v: &[f64]| -> Vec<f64> {
                let c: Vec<f64> = (0..n_h).map(|k| v[k * m + o]).collect();
                let mu = c.iter().sum::<f64>() / n_h as f64;
                c.iter().map(|a| a - mu).collect()
            };
            let (a, b, c) = (col(pd_ij), col(pd_i), col(pd_j));
            let num: f64 = (0..n_h).map(|k| (a[k] - b[k] - c[k]).powi(2)).sum();
            let den: f64 = a.iter().map(|v| v * v).sum();
            // A pair with no joint effect at all has an undefined ratio; report 0
            // (no interaction) rather than NaN or amplified round-off.
            let scale = pd_ij
                .iter()
                .map(|v| v.abs())
                .fold(0.0, f64::max)
                .max(1e-300);
            if den <= (1e-13 * scale).powi(2) * n_h as f64 {
                0.0
            } else {
                num / den
            }
        })
        .collect()
}

fn check_pair(d: usize, i: usize, j: usize) -> Result<()> {
    if i >= d || j >= d || i == j {
        return Err(
            XaiError::Shape(format!("feature pair ({i}, {j}) invalid for {d} features")).into(),
        );
    }
    Ok(())
}

/// Friedman & Popescu's normalised pairwise H-statistic per output:
/// `H²_ij = sum_k [PD_ij(x_ki, x_kj) − PD_i(x_ki) − PD_j(x_kj)]² / sum_k PD_ij(x_ki, x_kj)²`
/// where every PD is averaged over the data rows and evaluated at the data points
/// `k`, then centred to mean zero over `k`. Uses at most `h_max_points` rows (evenly
/// strided subset) for both the evaluation points and the averaging, i.e. `3·n_h²` rows
/// in one predict call. 0 for additive structure in (i, j), > 0 otherwise; a pair
/// without any joint effect (zero denominator) returns 0.
pub fn h_statistic<M: BatchModel + ?Sized>(
    model: &M,
    x: &[f64],
    i: usize,
    j: usize,
    h_max_points: usize,
) -> Result<Vec<f64>> {
    let (d, m) = model_dims(model)?;
    check_rows("X", x, d)?;
    check_pair(d, i, j)?;
    if h_max_points == 0 {
        return Err(XaiError::AtLeastOne("h_max_points").into());
    }
    let xs = strided_subset(x, d, h_max_points);
    let n_h = xs.len() / d;
    let mut rows = Vec::with_capacity(3 * n_h * n_h * d);
    push_h_rows(&mut rows, &xs, d, i, j);
    let out = predict_checked(model, &rows)?;
    let means = block_means(&out, n_h, m);
    let b = n_h * m;
    Ok(h_from_blocks(
        &means[..b],
        &means[b..2 * b],
        &means[2 * b..],
        n_h,
        m,
    ))
}

/// Interaction of features `i` and `j` for every output, from ONE predict call: the
/// `n_grid × n_grid` 2-D partial-dependence surface over each feature's min..max,
/// the 1-D PDs on the same grids, `f_0 = mean_rows f(X)`, the paper's eq. 9 strength
/// and Friedman's H² (see [`h_statistic`]). The pair is reported with
/// `feature_i = min(i, j)`.
pub fn pair_interaction<M: BatchModel + ?Sized>(
    model: &M,
    x: &[f64],
    i: usize,
    j: usize,
    cfg: &InteractionConfig,
) -> Result<Vec<PairInteraction>> {
    let (d, m) = model_dims(model)?;
    let n = check_rows("X", x, d)?;
    check_pair(d, i, j)?;
    if cfg.n_grid == 0 || cfg.h_max_points == 0 {
        return Err(XaiError::AtLeastOne("n_grid and h_max_points").into());
    }
    let (i, j) = (i.min(j), i.max(j));
    let g = cfg.n_grid;
    let gi = feature_grid(x, d, i, g);
    let gj = feature_grid(x, d, j, g);
    let xs = strided_subset(x, d, cfg.h_max_points);
    let n_h = xs.len() / d;
    let mut rows = Vec::with_capacity(((g * g + 2 * g + 1) * n + 3 * n_h * n_h) * d);
    for &a in &gi {
        for &b in &gj {
            push_modified(&mut rows, x, d, &[i, j], &[a, b]);
        }
    }
    for &a in &gi {
        push_modified(&mut rows, x, d, &[i], &[a]);
    }
    for &b in &gj {
        push_modified(&mut rows, x, d, &[j], &[b]);
    }
    rows.extend_from_slice(x);
    let grid_rows = rows.len() / d;
    push_h_rows(&mut rows, &xs, d, i, j);
    let out = predict_checked(model, &rows)?;
    let grid_means = block_means(&out[..grid_rows * m], n, m);
    let h_means = block_means(&out[grid_rows * m..], n_h, m);
    let hb = n_h * m;
    let h2 = h_from_blocks(
        &h_means[..hb],
        &h_means[hb..2 * hb],
        &h_means[2 * hb..],
        n_h,
        m,
    );
    let at = |block: usize, o: usize| grid_means[block * m + o];
    Ok((0..m)
        .map(|o| {
            let surface: Vec<f64> = (0..g * g).map(|c| at(c, o)).collect();
            let pd_i: Vec<f64> = (0..g).map(|a| at(g * g + a, o)).collect();
            let pd_j: Vec<f64> = (0..g).map(|b| at(g * g + g + b, o)).collect();
            let f0 = at(g * g + 2 * g, o);
            let mut strength = 0.0;
            for a in 0..g {
                for b in 0..g {
                    strength += (surface[a * g + b] - pd_i[a] - pd_j[b] + f0).abs();
                }
            }
            PairInteraction {
                output: o,
                feature_i: i,
                feature_j: j,
                grid_i: gi.clone(),
                grid_j: gj.clone(),
                surface,
                pd_i,
                pd_j,
                f0,
                strength,
                h_squared: h2[o],
            }
        })
        .collect())
}

/// Paper Algorithm 4: for each output, pick its `cfg.top_k` most important features from
/// `importance` (joints × features, e.g. mean |SHAP| or permutation importance) and
/// compute [`pair_interaction`] for every pair of them. A pair shared by several outputs
/// is evaluated once (one predict call per distinct pair).
pub fn interaction_analysis<M: BatchModel + ?Sized>(
    model: &M,
    x: &[f64],
    importance: &ImportanceMatrix,
    cfg: &InteractionConfig,
) -> Result<InteractionAnalysis> {
    let (d, m) = model_dims(model)?;
    if importance.n_outputs != m || importance.n_features != d {
        return Err(XaiError::Shape(format!(
            "importance matrix is {}×{}, model is {m} outputs × {d} features",
            importance.n_outputs, importance.n_features
        ))
        .into());
    }
    let mut cache: BTreeMap<(usize, usize), Vec<PairInteraction>> = BTreeMap::new();
    let mut top = Vec::with_capacity(m);
    let mut pairs = Vec::with_capacity(m);
    for o in 0..m {
        let t = top_features(importance.row(o), cfg.top_k)?;
        let mut ps = Vec::new();
        for a in 0..t.len() {
            for b in a + 1..t.len() {
                let key = (t[a].min(t[b]), t[a].max(t[b]));
                let entry = match cache.entry(key) {
                    std::collections::btree_map::Entry::Occupied(e) => e.into_mut(),
                    std::collections::btree_map::Entry::Vacant(e) => {
                        e.insert(pair_interaction(model, x, key.0, key.1, cfg)?)
                    }
                };
                ps.push(entry[o].clone());
            }
        }
        top.push(t);
        pairs.push(ps);
    }
    Ok(InteractionAnalysis {
        top_features: top,
        pairs,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::xai::model::{CountingModel, FnModel};
    use crate::xai::shapley_exact::tests::random_matrix;

    #[test]
    fn additive_has_zero_interaction() {
        let model = FnModel::new(3, 1, |x: &[f64]| {
            vec![x[0].sin() + x[1] * x[1] * 2.0 + x[2].exp()]
        });
        let x = random_matrix(71, 80, 3, -1.5, 1.5);
        let p = &pair_interaction(&model, &x, 0, 1, &InteractionConfig::default()).unwrap()[0];
        assert!(p.h_squared < 1e-12, "H² = {}", p.h_squared);
        assert!(p.strength < 1e-10, "eq.9 strength {}", p.strength);
        let h = h_statistic(&model, &x, 1, 2, 200).unwrap();
        assert!(h[0] < 1e-12);
    }

    #[test]
    fn product_interacts() {
        let model = FnModel::new(3, 2, |x: &[f64]| vec![x[0] * x[1], x[0] + x[1]]);
        let x = random_matrix(72, 60, 3, -1.0, 1.0);
        let ps = pair_interaction(&model, &x, 1, 0, &InteractionConfig::default()).unwrap();
        assert_eq!((ps[0].feature_i, ps[0].feature_j), (0, 1));
        assert!(
            ps[0].h_squared > 0.5,
            "pure product should be mostly interaction: {}",
            ps[0].h_squared
        );
        assert!(ps[0].strength > 1.0);
        assert!(ps[1].h_squared < 1e-12);
        // Surface orientation: surface[a*g+b] = PD(grid_i[a], grid_j[b]) = grid_i[a]*grid_j[b].
        let g = 10;
        for a in 0..g {
            for b in 0..g {
                let e = ps[0].grid_i[a] * ps[0].grid_j[b];
                assert!((ps[0].surface[a * g + b] - e).abs() < 1e-12);
            }
        }
        // H² of x0*x1 with independent centred features is 1 in the population.
        let big = random_matrix(73, 200, 3, -1.0, 1.0);
        let h = h_statistic(&model, &big, 0, 1, 200).unwrap();
        assert!((h[0] - 1.0).abs() < 0.15, "{}", h[0]);
    }

    #[test]
    fn analysis_uses_top_features_and_caches_pairs() {
        let model = CountingModel::new(FnModel::new(4, 2, |x: &[f64]| {
            vec![x[0] * x[1] + x[2], x[3] * x[1] + x[0]]
        }));
        let x = random_matrix(74, 30, 4, -1.0, 1.0);
        let imp =
            ImportanceMatrix::new(2, 4, vec![3.0, 2.0, 1.0, 0.0, 2.0, 3.0, 0.0, 1.0]).unwrap();
        let res = interaction_analysis(&model, &x, &imp, &InteractionConfig::default()).unwrap();
        assert_eq!(res.top_features, vec![vec![0, 1, 2], vec![1, 0, 3]]);
        assert_eq!(res.pairs[0].len(), 3);
        // distinct pairs: (0,1), (0,2), (1,2), (1,3), (0,3) -> 5 calls
        assert_eq!(model.calls(), 5);
        let p01 = &res.pairs[0][0];
        assert_eq!((p01.feature_i, p01.feature_j, p01.output), (0, 1, 0));
        assert!(p01.h_squared > 0.5);
    }

    #[test]
    fn top_features_ties_and_errors() {
        assert_eq!(
            top_features(&[1.0, 3.0, 3.0, 0.5], 3).unwrap(),
            vec![1, 2, 0]
        );
        assert_eq!(top_features(&[1.0, 2.0], 5).unwrap(), vec![1, 0]);
        assert!(top_features(&[f64::NAN, 1.0], 1).is_err());
        let model = FnModel::new(2, 1, |x: &[f64]| vec![x[0]]);
        assert!(
            pair_interaction(&model, &[0.0, 1.0], 0, 0, &InteractionConfig::default()).is_err()
        );
        assert!(h_statistic(&model, &[0.0, 1.0], 0, 2, 10).is_err());
    }
}
