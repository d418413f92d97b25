//! Permutation feature importance (paper Algorithm 2 / eq. 7).

use crate::error::Result;
use crate::xai::importance::ImportanceMatrix;
use crate::xai::model::{model_dims, predict_checked, BatchModel};
use crate::xai::util::{check_rows, rng};
use crate::xai::XaiError;
use rand::Rng;
use serde::Serialize;

/// Settings for [`permutation_importance`].
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct PermutationConfig {
    /// Independent permutations per feature.
    pub n_repeats: usize,
    pub seed: u64,
}

impl Default for PermutationConfig {
    fn default() -> Self {
        Self {
            n_repeats: 5,
            seed: 0,
        }
    }
}

/// Permutation importance per (feature, output).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PermutationImportance {
    pub n_repeats: usize,
    /// Outputs × features: mean over repeats of `mean_rows |f(X)_j − f(X^i)_j|`.
    pub mean: ImportanceMatrix,
    /// Outputs × features: population standard deviation (ddof = 0, as scikit-learn) over
    /// repeats.
    pub std: ImportanceMatrix,
    /// `[n_repeats × d × m]`: every repeat's value.
    pub raw: Vec<f64>,
}

impl PermutationImportance {
    /// Mean importance of feature `i` for output `j`.
    pub fn mean(&self, i: usize, j: usize) -> f64 {
        self.mean.get(j, i)
    }
    pub fn std(&self, i: usize, j: usize) -> f64 {
        self.std.get(j, i)
    }
}

/// Permutation importance (eq. 7): for each feature `i` and repeat `r`, column `i` of
/// `x` (`[n × d]`) is shuffled with a ChaCha8 stream seeded by `cfg.seed` (Fisher–Yates;
/// permutations drawn in the fixed order r = 0.., i = 0..), and
/// `I_ij^r = (1/n) sum_rows |f(X)_j − f(X^i)_j|`. Reports mean and population std over
/// repeats. All `1 + n_repeats·d` datasets are evaluated in ONE predict call.
/// A feature the model ignores gets exactly 0 (identical outputs).
pub fn permutation_importance<M: BatchModel + ?Sized>(
    model: &M,
    x: &[f64],
    cfg: &PermutationConfig,
) -> Result<PermutationImportance> {
    let (d, m) = model_dims(model)?;
    let n = check_rows("X", x, d)?;
    if cfg.n_repeats == 0 {
        return Err(XaiError::AtLeastOne("n_repeats").into());
    }
    let reps = cfg.n_repeats;
    let mut r = rng(cfg.seed);
    let mut rows = Vec::with_capacity((1 + reps * d) * n * d);
    rows.extend_from_slice(x);
    let mut perm: Vec<usize> = Vec::with_capacity(n);
    for _ in 0..reps {
        for i in 0..d {
            perm.clear();
            perm.extend(0..n);
            for t in (1..n).rev() {
                let k = r.random_range(0..=t);
                perm.swap(t, k);
            }
            for (row, &src) in x.chunks_exact(d).zip(&perm) {
                let start = rows.len();
                rows.extend_from_slice(row);
                rows[start + i] = x[src * d + i];
            }
        }
    }
    let out = predict_checked(model, &rows)?;
    let base = &out[..n * m];
    let mut raw = vec![0.0; reps * d * m];
    for rep in 0..reps {
        for i in 0..d {
            let block = 1 + rep * d + i;
            let pert = &out[block * n * m..(block + 1) * n * m];
            for j in 0..m {
                let s: f64 = (0..n)
                    .map(|k| (base[k * m + j] - pert[k * m + j]).abs())
                    .sum();
                raw[(rep * d + i) * m + j] = s / n as f64;
            }
        }
    }
    let mut mean = vec![0.0; d * m];
    let mut std = vec![0.0; d * m];
    for c in 0..d * m {
        let mu = (0..reps).map(|rep| raw[rep * d * m + c]).sum::<f64>() / reps as f64;
        let var = (0..reps)
            .map(|rep| (raw[rep * d * m + c] - mu).powi(2))
            .sum::<f64>()
            / reps as f64;
        mean[c] = mu;
        std[c] = var.sqrt();
    }
    Ok(PermutationImportance {
        n_repeats: reps,
        mean: ImportanceMatrix::from_feature_major(d, m, &mean)?,
        std: ImportanceMatrix::from_feature_major(d, m, &std)?,
        raw,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::xai::model::{CountingModel, FnModel};
    use crate::xai::shapley_exact::tests::{nonlinear, random_matrix};

    fn config(n_repeats: usize, seed: u64) -> PermutationConfig {
        PermutationConfig { n_repeats, seed }
    }

    #[test]
    fn unused_feature_is_exactly_zero() {
        let model = FnModel::new(4, 2, |x: &[f64]| vec![x[0].sin() * x[1], x[2] * x[2]]);
        let x = random_matrix(51, 200, 4, -1.0, 1.0);
        let pi = permutation_importance(&model, &x, &config(5, 7)).unwrap();
        for j in 0..2 {
            assert_eq!(pi.mean(3, j), 0.0);
            assert_eq!(pi.std(3, j), 0.0);
        }
        assert_eq!(pi.mean(2, 0), 0.0); // output 0 ignores x2
        assert_eq!(pi.mean(0, 1), 0.0); // output 1 ignores x0
        assert!(pi.mean(0, 0) > 0.05 && pi.mean(2, 1) > 0.05);
    }

    #[test]
    fn linear_importance_scales_with_weight() {
        // For f = w x the importance is |w| E|x_k − x_pi(k)|; with identical column
        // distributions it orders by |w|.
        let model = FnModel::new(3, 1, |x: &[f64]| vec![3.0 * x[0] - 1.0 * x[1] + 0.2 * x[2]]);
        let x = random_matrix(52, 500, 3, -1.0, 1.0);
        let pi = permutation_importance(&model, &x, &config(3, 1)).unwrap();
        assert!(pi.mean(0, 0) > pi.mean(1, 0) && pi.mean(1, 0) > pi.mean(2, 0));
        // E|U − U'| = 2/3 for U, U' ~ U(-1, 1).
        assert!(
            (pi.mean(0, 0) / 3.0 - 2.0 / 3.0).abs() < 0.08,
            "{}",
            pi.mean(0, 0)
        );
    }

    #[test]
    fn deterministic_single_call() {
        let model = CountingModel::new(FnModel::new(7, 4, nonlinear));
        let x = random_matrix(53, 100, 7, -1.0, 1.0);
        let cfg = config(4, 42);
        let a = permutation_importance(&model, &x, &cfg).unwrap();
        assert_eq!(model.calls(), 1);
        let b = permutation_importance(&model, &x, &cfg).unwrap();
        let bits =
            |p: &PermutationImportance| p.raw.iter().map(|v| v.to_bits()).collect::<Vec<_>>();
        assert_eq!(bits(&a), bits(&b));
        let c = permutation_importance(&model, &x, &PermutationConfig { seed: 43, ..cfg }).unwrap();
        assert_ne!(bits(&a), bits(&c));
        assert!(a.std.values.iter().any(|s| *s > 0.0));
    }

    #[test]
    fn errors() {
        let model = FnModel::new(2, 1, |x: &[f64]| vec![x[0]]);
        assert!(permutation_importance(&model, &[], &PermutationConfig::default()).is_err());
        assert!(
            permutation_importance(&model, &[1.0, 2.0, 3.0], &PermutationConfig::default())
                .is_err()
        );
        let cfg = config(0, 0);
        assert!(permutation_importance(&model, &[1.0, 2.0], &cfg).is_err());
    }
}
