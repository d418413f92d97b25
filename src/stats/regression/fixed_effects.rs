//! Fixed-effects (within) regression: outcome ~ x + covariates + one intercept per cluster,
//! estimated by demeaning every variable within its cluster and fitting least squares without an
//! intercept (Frisch–Waugh–Lovell). Anything constant within a cluster — the scene, its stratum,
//! its obstacles — is absorbed, so the slope of x is identified only by differences between rows
//! of the same cluster (e.g. models on the same scene).

use crate::stats::association::correlation::pearson_unchecked;
use crate::stats::association::partial::residualise;
use crate::stats::intervals::bootstrap::{BootstrapCi, BootstrapConfig};
use crate::stats::intervals::clustered::{
    cluster_bootstrap_ci, clusters_of, within_cluster_permutation_p,
};
use crate::stats::validate;
use crate::stats::{Result, StatsError};

/// The within-cluster fit of the first regressor.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WithinFit {
    /// Least-squares slope of x (outcome units per x unit), holding covariates and the cluster fixed.
    pub slope: f64,
    /// Partial correlation of x and the outcome within clusters (given the covariates): the
    /// slope on a unit-free scale, comparable across outcomes.
    pub partial_r: f64,
    /// Rows in clusters of at least two rows (single-row clusters carry no within information).
    pub n_informative: usize,
    pub n_clusters: usize,
}

fn demean(v: &[f64], groups: &[Vec<usize>], rows: &[usize]) -> Vec<f64> {
    let mut out = vec![0.0; rows.len()];
    for g in groups {
        let m = g.iter().map(|&i| v[rows[i]]).sum::<f64>() / g.len() as f64;
        for &i in g {
            out[i] = v[rows[i]] - m;
        }
    }
    out
}

/// Residualised, within-demeaned x and y of the rows `rows` whose clusters are `labels`.
fn within_residuals(
    y: &[f64],
    x: &[f64],
    covariates: &[&[f64]],
    rows: &[usize],
    labels: &[u64],
) -> Option<(Vec<f64>, Vec<f64>, usize, usize)> {
    let groups = clusters_of(labels);
    let dy = demean(y, &groups, rows);
    let dx = demean(x, &groups, rows);
    let dc: Vec<Vec<f64>> = covariates
        .iter()
        .map(|c| demean(c, &groups, rows))
        .collect();
    let refs: Vec<&[f64]> = dc.iter().map(Vec::as_slice).collect();
    // Demeaned variables have mean 0, so the intercept `residualise` adds is inert.
    let ex = residualise(&dx, &refs)?;
    let ey = residualise(&dy, &refs)?;
    let informative = groups.iter().filter(|g| g.len() > 1).map(Vec::len).sum();
    Some((ex, ey, informative, groups.len()))
}

fn fit_rows(
    y: &[f64],
    x: &[f64],
    covariates: &[&[f64]],
    rows: &[usize],
    labels: &[u64],
) -> Option<WithinFit> {
    let (ex, ey, n_informative, n_clusters) = within_residuals(y, x, covariates, rows, labels)?;
    let sxx: f64 = ex.iter().map(|v| v * v).sum();
    let scale = rows
        .iter()
        .map(|&i| x[i].abs())
        .fold(0.0_f64, f64::max)
        .max(1e-300);
    if sxx <= 1e-20 * scale * scale * rows.len() as f64 {
        return None;
    }
    let slope = ex.iter().zip(&ey).map(|(a, b)| a * b).sum::<f64>() / sxx;
    let partial_r = pearson_unchecked(&ex, &ey).unwrap_or(f64::NAN);
    Some(WithinFit {
        slope,
        partial_r,
        n_informative,
        n_clusters,
    })
}

fn check(y: &[f64], x: &[f64], covariates: &[&[f64]], labels: &[u64]) -> Result<()> {
    validate::paired(y, x)?;
    validate::finite(y)?;
    validate::finite(x)?;
    for c in covariates {
        validate::paired(y, c)?;
        validate::finite(c)?;
    }
    validate::paired(y, &vec![0.0; labels.len()])?;
    validate::at_least(y.len(), covariates.len() + 3)
}

/// The within fit on all rows. Errors when x has no within-cluster variation left after the
/// covariates.
pub fn within_fit(
    y: &[f64],
    x: &[f64],
    covariates: &[&[f64]],
    labels: &[u64],
) -> Result<WithinFit> {
    check(y, x, covariates, labels)?;
    let rows: Vec<usize> = (0..y.len()).collect();
    fit_rows(y, x, covariates, &rows, labels).ok_or_else(|| {
        StatsError::Undefined("no within-cluster variation of x left after the covariates".into())
            .into()
    })
}

/// The within fit with a cluster-bootstrap CI for the slope and for the partial r, and a
/// within-cluster permutation p-value (Kennedy: the residualised x is permuted within clusters).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WithinStudy {
    pub fit: WithinFit,
    pub slope_ci: BootstrapCi,
    pub partial_r_ci: BootstrapCi,
    pub p_perm: f64,
}

pub fn within_study(
    y: &[f64],
    x: &[f64],
    covariates: &[&[f64]],
    labels: &[u64],
    cfg: &BootstrapConfig,
    n_perm: usize,
) -> Result<WithinStudy> {
    let fit = within_fit(y, x, covariates, labels)?;
    let slope = |rows: &[usize], l: &[u64]| {
        fit_rows(y, x, covariates, rows, l).map_or(f64::NAN, |f| f.slope)
    };
    let partial = |rows: &[usize], l: &[u64]| {
        fit_rows(y, x, covariates, rows, l).map_or(f64::NAN, |f| f.partial_r)
    };
    let slope_ci = cluster_bootstrap_ci(labels, slope, cfg)?;
    let partial_r_ci = cluster_bootstrap_ci(labels, partial, cfg)?;
    let rows: Vec<usize> = (0..y.len()).collect();
    let (ex, ey, _, _) = within_residuals(y, x, covariates, &rows, labels)
        .ok_or_else(|| StatsError::Undefined("within residuals".into()))?;
    let p_perm = within_cluster_permutation_p(labels, &ex, &ey, n_perm, cfg.seed ^ 0x9e37)?;
    Ok(WithinStudy {
        fit,
        slope_ci,
        partial_r_ci,
        p_perm,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::stats::tests::normals;
    use nalgebra::{DMatrix, DVector};

    /// 60 scenes × 5 models: a scene effect a drives both x and y (the confounder); `beta` is
    /// the planted within-scene effect of x on y.
    fn panel(beta: f64, seed: u64) -> (Vec<f64>, Vec<f64>, Vec<f64>, Vec<u64>) {
        let (scenes, models) = (60usize, 5usize);
        let a = normals(scenes, seed);
        let u = normals(scenes * models, seed + 1);
        let e = normals(scenes * models, seed + 2);
        let w = normals(scenes * models, seed + 3);
        let labels: Vec<u64> = (0..scenes * models).map(|i| (i / models) as u64).collect();
        let x: Vec<f64> = (0..scenes * models)
            .map(|i| 2.0 * a[i / models] + u[i])
            .collect();
        let cov: Vec<f64> = (0..scenes * models).map(|i| w[i] + 0.5 * u[i]).collect();
        let y: Vec<f64> = (0..scenes * models)
            .map(|i| 5.0 * a[i / models] + beta * x[i] + 0.7 * cov[i] + 0.5 * e[i])
            .collect();
        (y, x, cov, labels)
    }

    /// Brute force: least squares with one dummy column per cluster gives the same slope.
    #[test]
    fn slope_equals_the_dummy_variable_regression() {
        let (y, x, cov, labels) = panel(0.4, 10);
        let fit = within_fit(&y, &x, &[&cov], &labels).unwrap();
        let g = 60;
        let design = DMatrix::from_fn(y.len(), 2 + g, |i, j| match j {
            0 => x[i],
            1 => cov[i],
            _ => (labels[i] as usize == j - 2) as u8 as f64,
        });
        let beta = design
            .svd(true, true)
            .solve(&DVector::from_column_slice(&y), 1e-12)
            .unwrap();
        assert!(
            (fit.slope - beta[0]).abs() < 1e-9,
            "{} vs {}",
            fit.slope,
            beta[0]
        );
        assert_eq!((fit.n_informative, fit.n_clusters), (300, 60));
    }

    #[test]
    fn scene_confounding_is_removed_and_a_planted_effect_is_found() {
        let cfg = BootstrapConfig {
            n_resamples: 500,
            level: 0.95,
            seed: 2,
        };
        // No within-scene effect: the pooled correlation is strong, the within fit is not.
        let (y, x, cov, labels) = panel(0.0, 20);
        assert!(crate::stats::spearman(&x, &y).unwrap() > 0.8);
        let null = within_study(&y, &x, &[&cov], &labels, &cfg, 199).unwrap();
        assert!(
            null.slope_ci.lower < 0.0 && null.slope_ci.upper > 0.0,
            "{null:?}"
        );
        assert!(null.p_perm > 0.05, "{null:?}");
        // A planted within-scene effect is detected.
        let (y, x, cov, labels) = panel(0.3, 30);
        let hit = within_study(&y, &x, &[&cov], &labels, &cfg, 199).unwrap();
        assert!(
            hit.slope_ci.lower > 0.15 && hit.slope_ci.upper < 0.45,
            "{hit:?}"
        );
        assert!(
            hit.partial_r_ci.lower > 0.0 && hit.p_perm <= 0.01,
            "{hit:?}"
        );
    }

    #[test]
    fn bad_input_is_an_error() {
        let labels = [0, 0, 1, 1];
        assert!(within_fit(&[1.0, 2.0, 3.0, 4.0], &[1.0, 2.0, 3.0], &[], &labels).is_err());
        // x constant within every cluster: nothing identifies the slope.
        assert!(within_fit(&[1.0, 2.0, 3.0, 4.0], &[1.0, 1.0, 5.0, 5.0], &[], &labels).is_err());
        assert!(within_fit(
            &[1.0, f64::NAN, 3.0, 4.0],
            &[1.0, 2.0, 3.0, 4.0],
            &[],
            &labels
        )
        .is_err());
    }
}
