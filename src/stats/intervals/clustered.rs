//! Resampling for clustered data (many rows per scene): the cluster (block) bootstrap, which
//! resamples whole clusters with replacement, and the within-cluster permutation test, which
//! shuffles a variable only among rows of the same cluster. Both keep the dependence between rows
//! of one cluster that row-level resampling would destroy.

use rand::seq::SliceRandom;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rayon::prelude::*;

use crate::stats::intervals::bootstrap::{percentile_ci, BootstrapCi, BootstrapConfig};
use crate::stats::validate::err;
use crate::stats::{Result, StatsError};

/// Row indices grouped by cluster label, clusters in order of first appearance.
pub fn clusters_of(labels: &[u64]) -> Vec<Vec<usize>> {
    let mut order: Vec<u64> = Vec::new();
    let mut groups: Vec<Vec<usize>> = Vec::new();
    let mut slot = std::collections::HashMap::new();
    for (i, l) in labels.iter().enumerate() {
        let g = *slot.entry(*l).or_insert_with(|| {
            order.push(*l);
            groups.push(Vec::new());
            groups.len() - 1
        });
        groups[g].push(i);
    }
    groups
}

/// Percentile cluster-bootstrap CI. Each resample draws as many clusters as there are, with
/// replacement, from one `ChaCha8Rng` seeded with `cfg.seed`; `stat(rows, cluster_of_row)` gets
/// the resampled row indices and, per row, the index of its drawn cluster (a cluster drawn twice
/// counts as two clusters, as fixed-effects estimators need). Non-finite replicates are dropped.
pub fn cluster_bootstrap_ci<F>(
    labels: &[u64],
    stat: F,
    cfg: &BootstrapConfig,
) -> Result<BootstrapCi>
where
    F: Fn(&[usize], &[u64]) -> f64 + Sync,
{
    if labels.is_empty() {
        return err(StatsError::Empty);
    }
    if cfg.n_resamples == 0 {
        return err(StatsError::InvalidArgument(
            "n_resamples must be >= 1".into(),
        ));
    }
    crate::stats::validate::level(cfg.level)?;
    let groups = clusters_of(labels);
    let all: Vec<usize> = (0..labels.len()).collect();
    let own: Vec<u64> = labels.to_vec();
    let estimate = stat(&all, &own);
    if !estimate.is_finite() {
        return err(StatsError::Undefined(
            "statistic is not finite on the sample".into(),
        ));
    }
    // The draws come from one generator in order; the statistic is then evaluated in parallel,
    // replicates kept in resample order, so the interval is the same for any thread count.
    let mut rng = ChaCha8Rng::seed_from_u64(cfg.seed);
    let draws: Vec<Vec<u32>> = (0..cfg.n_resamples)
        .map(|_| {
            (0..groups.len())
                .map(|_| rng.random_range(0..groups.len()) as u32)
                .collect()
        })
        .collect();
    let reps: Vec<f64> = draws
        .par_iter()
        .map(|d| {
            let mut rows = Vec::with_capacity(labels.len());
            let mut slots = Vec::with_capacity(labels.len());
            for (draw, &g) in d.iter().enumerate() {
                let g = &groups[g as usize];
                rows.extend_from_slice(g);
                slots.extend(std::iter::repeat_n(draw as u64, g.len()));
            }
            stat(&rows, &slots)
        })
        .collect();
    percentile_ci(estimate, reps, cfg)
}

/// Two-sided permutation p-value of |Σ xᵢ yᵢ| when `x` is shuffled within each cluster
/// (x and y already centred as the design needs, e.g. residuals). (1 + #{|T*| ≥ |T|}) / (1 + B),
/// with a small relative tolerance so ties of the observed statistic count as extreme.
pub fn within_cluster_permutation_p(
    labels: &[u64],
    x: &[f64],
    y: &[f64],
    n_perm: usize,
    seed: u64,
) -> Result<f64> {
    crate::stats::validate::paired(x, y)?;
    crate::stats::validate::paired(x, &vec![0.0; labels.len()])?;
    if n_perm == 0 {
        return err(StatsError::InvalidArgument("n_perm must be >= 1".into()));
    }
    let groups = clusters_of(labels);
    let dot = |a: &[f64]| a.iter().zip(y).map(|(p, q)| p * q).sum::<f64>().abs();
    let observed = dot(x);
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut shuffled = x.to_vec();
    let mut buf = Vec::new();
    let mut extreme = 0usize;
    for _ in 0..n_perm {
        for g in &groups {
            buf.clear();
            buf.extend(g.iter().map(|&i| x[i]));
            buf.shuffle(&mut rng);
            for (&i, v) in g.iter().zip(&buf) {
                shuffled[i] = *v;
            }
        }
        if dot(&shuffled) >= observed * (1.0 - 1e-12) {
            extreme += 1;
        }
    }
    Ok((1 + extreme) as f64 / (1 + n_perm) as f64)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn clusters_keep_first_appearance_order() {
        assert_eq!(
            clusters_of(&[7, 3, 7, 9, 3]),
            vec![vec![0, 2], vec![1, 4], vec![3]]
        );
    }

    /// Clusters of identical rows: the cluster bootstrap of the mean has the spread of the mean of
    /// the cluster values (3 clusters), far wider than a row bootstrap of 300 rows would give.
    #[test]
    fn bootstrap_resamples_whole_clusters() {
        let labels: Vec<u64> = (0..300).map(|i| i / 100).collect();
        let v: Vec<f64> = labels.iter().map(|l| *l as f64).collect();
        let mean =
            |rows: &[usize], _: &[u64]| rows.iter().map(|&i| v[i]).sum::<f64>() / rows.len() as f64;
        let ci = cluster_bootstrap_ci(&labels, mean, &BootstrapConfig::with_seed(1)).unwrap();
        assert_eq!(ci.estimate, 1.0);
        // With 3 clusters {0,1,2} the resampled mean is k/3 for k in 0..=6; its 2.5–97.5% range
        // reaches ≈ 1/3 and 5/3.
        assert!(ci.lower <= 0.34 && ci.upper >= 1.66, "{ci:?}");
        // Every replicate is a multiple of 1/3 (whole clusters): the bounds are too.
        for b in [ci.lower, ci.upper] {
            assert!(((b * 3.0) - (b * 3.0).round()).abs() < 1e-9, "{b}");
        }
    }

    #[test]
    fn permutation_is_within_clusters_only() {
        // Each cluster's x is constant: shuffling within a cluster changes nothing, so every
        // permutation is as extreme as the observation.
        let labels = [0, 0, 1, 1, 2, 2];
        let x = [1.0, 1.0, -1.0, -1.0, 2.0, 2.0];
        let y = [1.0, 2.0, -1.0, -3.0, 0.5, 1.0];
        assert_eq!(
            within_cluster_permutation_p(&labels, &x, &y, 99, 0).unwrap(),
            1.0
        );
        // A real within-cluster association over many clusters is detected.
        let labels: Vec<u64> = (0..200).map(|i| i / 2).collect();
        let x: Vec<f64> = (0..200)
            .map(|i| if i % 2 == 0 { 1.0 } else { -1.0 })
            .collect();
        let y: Vec<f64> = x
            .iter()
            .enumerate()
            .map(|(i, v)| v + 0.8 * ((i * 37 % 11) as f64 - 5.0) / 5.0)
            .collect();
        assert!(within_cluster_permutation_p(&labels, &x, &y, 199, 0).unwrap() <= 0.01);
        assert!(within_cluster_permutation_p(&labels, &x, &y[..5], 9, 0).is_err());
    }
}
