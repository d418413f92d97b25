//! KernelSHAP (paper Algorithm 1): Shapley values as the solution of a Shapley-kernel
//! weighted least-squares problem over coalitions, with the efficiency constraint
//! imposed exactly.

use crate::error::Result;
use crate::xai::model::BatchModel;
use crate::xai::shapley_exact::{
    binomial, coalition_values, validate_point_and_background, ShapleyExplanation,
};
use crate::xai::util::{check_rows, derive_seed, rng};
use crate::xai::XaiError;
use nalgebra::DMatrix;
use rand::Rng;
use rand_chacha::ChaCha8Rng;
use rayon::prelude::*;
use serde::Serialize;
use std::collections::BTreeMap;

/// KernelSHAP settings.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct KernelShapConfig {
    /// Coalition budget (excluding the empty and full coalitions, which are constraints).
    /// `nsamples >= 2^d - 2` enumerates every coalition (result = exact Shapley).
    pub nsamples: usize,
    /// Seed of the coalition sampler (ChaCha8).
    pub seed: u64,
}

impl KernelShapConfig {
    /// The `shap` library's `nsamples="auto"` budget, `2 d + 2048`. Note that for d = 7
    /// (the IK networks) this exceeds 2^7 − 2 = 126, so the paper's KernelSHAP is in fact
    /// a full enumeration, i.e. exact Shapley values w.r.t. the background.
    pub fn auto(d: usize, seed: u64) -> Self {
        Self {
            nsamples: 2 * d + 2048,
            seed,
        }
    }
}

impl Default for KernelShapConfig {
    fn default() -> Self {
        Self::auto(7, 0)
    }
}

/// KernelSHAP result of one point.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct KernelShapExplanation {
    pub explanation: ShapleyExplanation,
    /// Distinct non-trivial coalitions evaluated.
    pub n_coalitions: usize,
    /// True when every coalition was enumerated (then `phi` equals exact Shapley).
    pub enumerated: bool,
}

/// Paper default sizes for Algorithm 1.
pub const DEFAULT_BACKGROUND: usize = 50;
pub const DEFAULT_TEST: usize = 20;

struct Design {
    masks: Vec<u64>,
    weights: Vec<f64>,
    enumerated: bool,
}

/// Next integer with the same popcount (Gosper's hack).
fn next_combination(v: u64) -> u64 {
    let t = v | (v.wrapping_sub(1));
    let tz = v.trailing_zeros();
    (t.wrapping_add(1)) | (((!t & (!t).wrapping_neg()) - 1) >> (tz + 1))
}

fn all_of_size(d: usize, s: usize) -> Vec<u64> {
    let mut out = Vec::new();
    if s == 0 || s > d {
        return out;
    }
    let mut v: u64 = (1u64 << s) - 1;
    let limit = 1u64 << d;
    while v < limit {
        out.push(v);
        v = next_combination(v);
    }
    out
}

fn random_subset(rng: &mut ChaCha8Rng, d: usize, s: usize) -> u64 {
    let mut idx: Vec<usize> = (0..d).collect();
    let mut mask = 0u64;
    for t in 0..s {
        let k = rng.random_range(t..d);
        idx.swap(t, k);
        mask |= 1u64 << idx[t];
    }
    mask
}

/// Builds the coalition design. Full enumeration when the budget allows; otherwise the
/// `shap` KernelExplainer scheme: coalition sizes are paired (s, d−s) and visited from
/// the extremes inwards; a size pair whose expected sample count under the Shapley kernel
/// covers all its subsets is enumerated with exact kernel weights, the remaining budget
/// is spent on i.i.d. kernel-weighted samples (size ∝ (d−1)/(s(d−s)), subset uniform,
/// complement added too), duplicates merged by count, and the sampled block rescaled to
/// the kernel mass of the sizes it represents.
fn design(d: usize, nsamples: usize, rng: &mut ChaCha8Rng) -> Design {
    let full = (1u64 << d) - 1;
    let kernel = |s: usize| (d - 1) as f64 / (binomial(d, s) * s as f64 * (d - s) as f64);
    let n_nontrivial = (1u64 << d) - 2;
    if nsamples as u64 >= n_nontrivial {
        let masks: Vec<u64> = (1..full).collect();
        let weights = masks
            .iter()
            .map(|&k| kernel(k.count_ones() as usize))
            .collect();
        return Design {
            masks,
            weights,
            enumerated: true,
        };
    }
    let num_sizes = d / 2; // ceil((d-1)/2)
    let num_paired = (d - 1) / 2; // floor((d-1)/2)
    let mut weight_vector: Vec<f64> = (1..=num_sizes)
        .map(|s| {
            let w = (d - 1) as f64 / (s * (d - s)) as f64;
            if s <= num_paired {
                2.0 * w
            } else {
                w
            }
        })
        .collect();
    let total: f64 = weight_vector.iter().sum();
    weight_vector.iter_mut().for_each(|w| *w /= total);

    let mut masks = Vec::new();
    let mut weights = Vec::new();
    let mut num_full = 0usize;
    let mut left = nsamples as f64;
    let mut remaining = weight_vector.clone();
    for s in 1..=num_sizes {
        let paired = s <= num_paired;
        let mut nsub = binomial(d, s);
        if paired {
            nsub *= 2.0;
        }
        if left * remaining[s - 1] / nsub >= 1.0 - 1e-8 {
            num_full += 1;
            left -= nsub;
            if remaining[s - 1] < 1.0 {
                let r = 1.0 - remaining[s - 1];
                remaining.iter_mut().for_each(|w| *w /= r);
            }
            let mut w = weight_vector[s - 1] / binomial(d, s);
            if paired {
                w /= 2.0;
            }
            for mask in all_of_size(d, s) {
                masks.push(mask);
                weights.push(w);
                if paired {
                    masks.push(!mask & full);
                    weights.push(w);
                }
            }
        } else {
            break;
        }
    }
    let budget = nsamples.saturating_sub(masks.len());
    if num_full < num_sizes && budget > 0 {
        let probs: Vec<f64> = weight_vector[num_full..].to_vec();
        let psum: f64 = probs.iter().sum();
        let mut sampled: BTreeMap<u64, f64> = BTreeMap::new();
        let max_draws = budget * 4;
        let mut draws = 0;
        while sampled.len() < budget && draws < max_draws {
            draws += 1;
            let u = rng.random::<f64>() * psum;
            let mut acc = 0.0;
            let mut k = probs.len() - 1;
            for (t, p) in probs.iter().enumerate() {
                acc += p;
                if u < acc {
                    k = t;
                    break;
                }
            }
            let s = num_full + k + 1;
            let mask = random_subset(rng, d, s);
            *sampled.entry(mask).or_insert(0.0) += 1.0;
            if s <= num_paired && sampled.len() < budget {
                *sampled.entry(!mask & full).or_insert(0.0) += 1.0;
            }
        }
        let weight_left: f64 = weight_vector[num_full..].iter().sum();
        let count: f64 = sampled.values().sum();
        for (mask, c) in sampled {
            masks.push(mask);
            weights.push(c * weight_left / count);
        }
    }
    Design {
        masks,
        weights,
        enumerated: false,
    }
}

/// Solves min sum_k w_k (y_k − z_k·phi)^2 subject to sum_i phi_i = delta, per output,
/// by eliminating the last feature: phi_{d−1} = delta − sum_{i<d−1} phi_i. Normal
/// equations are solved by Cholesky, falling back to an SVD pseudo-inverse (minimum-norm
/// solution) when the sampled design is rank-deficient.
fn constrained_wls(
    d: usize,
    m: usize,
    masks: &[u64],
    weights: &[f64],
    y: &[f64],
    delta: &[f64],
) -> Result<Vec<f64>> {
    let mut phi = vec![0.0; d * m];
    if d == 1 {
        phi.copy_from_slice(delta);
        return Ok(phi);
    }
    let p = d - 1;
    let last = d - 1;
    let mut ata = DMatrix::<f64>::zeros(p, p);
    let mut atb = DMatrix::<f64>::zeros(p, m);
    let mut a = vec![0.0; p];
    for (k, &mask) in masks.iter().enumerate() {
        let zl = (mask >> last & 1) as f64;
        for (i, ai) in a.iter_mut().enumerate() {
            *ai = (mask >> i & 1) as f64 - zl;
        }
        let w = weights[k];
        for r in 0..p {
            if a[r] == 0.0 {
                continue;
            }
            for c in 0..p {
                ata[(r, c)] += w * a[r] * a[c];
            }
            for j in 0..m {
                atb[(r, j)] += w * a[r] * (y[k * m + j] - zl * delta[j]);
            }
        }
    }
    let sol = match ata.clone().cholesky() {
        Some(ch) => ch.solve(&atb),
        None => ata
            .svd(true, true)
            .solve(&atb, 1e-12)
            .map_err(|e| XaiError::Invalid(format!("KernelSHAP least squares failed: {e}")))?,
    };
    for j in 0..m {
        let mut s = 0.0;
        for i in 0..p {
            phi[i * m + j] = sol[(i, j)];
            s += sol[(i, j)];
        }
        phi[last * m + j] = delta[j] - s;
    }
    Ok(phi)
}

/// KernelSHAP attribution of one test point `x` against `background` (`[n_bg × d]`).
/// Coalition values `v(S) = mean_b f(x_S, b_{not S})` are computed in ONE predict call
/// (empty, full and all design coalitions). The efficiency constraint
/// `sum phi = f(x) − E_b f(b)` holds exactly (up to round-off). With
/// `cfg.nsamples >= 2^d − 2` all coalitions are enumerated and the result equals exact
/// Shapley values; otherwise coalitions are drawn with the Shapley kernel, seeded by
/// `cfg.seed`. No L1 feature pre-selection is done (unlike `shap`'s `l1_reg="auto"`).
pub fn kernel_shap<M: BatchModel + ?Sized>(
    model: &M,
    x: &[f64],
    background: &[f64],
    cfg: &KernelShapConfig,
) -> Result<KernelShapExplanation> {
    let (d, m) = validate_point_and_background(model, x, background)?;
    if d > 62 {
        return Err(XaiError::TooManyFeatures {
            method: "KernelSHAP",
            max: 62,
            got: d,
        }
        .into());
    }
    if cfg.nsamples == 0 && d > 1 {
        return Err(XaiError::AtLeastOne("KernelSHAP nsamples").into());
    }
    let full = (1u64 << d) - 1;
    let mut r = rng(cfg.seed);
    let des = if d == 1 {
        Design {
            masks: vec![],
            weights: vec![],
            enumerated: true,
        }
    } else {
        design(d, cfg.nsamples, &mut r)
    };
    let mut all_masks = Vec::with_capacity(des.masks.len() + 2);
    all_masks.push(0);
    all_masks.push(full);
    all_masks.extend_from_slice(&des.masks);
    let (v, fx) = coalition_values(model, x, background, &all_masks)?;
    let fx = fx.ok_or_else(|| {
        crate::Error::Invalid("internal error: full coalition not evaluated".into())
    })?;
    let base = v[..m].to_vec();
    // The constraint uses v(full) (the background-averaged value, equal to f(x) up to
    // round-off) so that the fitted model is consistent with exact Shapley.
    let delta: Vec<f64> = (0..m).map(|j| v[m + j] - base[j]).collect();
    let y: Vec<f64> = v[2 * m..]
        .chunks_exact(m)
        .flat_map(|row| row.iter().zip(&base).map(|(a, b)| a - b))
        .collect();
    let phi = constrained_wls(d, m, &des.masks, &des.weights, &y, &delta)?;
    Ok(KernelShapExplanation {
        explanation: ShapleyExplanation {
            n_inputs: d,
            n_outputs: m,
            phi,
            base_value: base,
            fx,
        },
        n_coalitions: des.masks.len(),
        enumerated: des.enumerated,
    })
}

/// [`kernel_shap`] for many test points (`xs` row-major `[n × d]`), parallel over
/// points; point `k` uses seed `derive(cfg.seed, k)`, so results are identical for any
/// thread count.
pub fn kernel_shap_many<M: BatchModel + ?Sized>(
    model: &M,
    xs: &[f64],
    background: &[f64],
    cfg: &KernelShapConfig,
) -> Result<Vec<KernelShapExplanation>> {
    let d = model.n_inputs();
    check_rows("test points", xs, d)?;
    xs.par_chunks(d)
        .enumerate()
        .map(|(k, x)| {
            let c = KernelShapConfig {
                seed: derive_seed(cfg.seed, k as u64),
                ..*cfg
            };
            kernel_shap(model, x, background, &c)
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::xai::model::FnModel;
    use crate::xai::shapley_exact::tests::{nonlinear, random_matrix};
    use crate::xai::shapley_exact::{exact_shapley, exact_shapley_many};

    fn budget(nsamples: usize, seed: u64) -> KernelShapConfig {
        KernelShapConfig { nsamples, seed }
    }

    fn max_abs_diff(a: &[f64], b: &[f64]) -> f64 {
        a.iter()
            .zip(b)
            .map(|(x, y)| (x - y).abs())
            .fold(0.0, f64::max)
    }

    #[test]
    fn gosper_enumerates_binomial_counts() {
        for d in 1..10 {
            for s in 1..=d {
                let v = all_of_size(d, s);
                assert_eq!(v.len() as f64, binomial(d, s));
                assert!(v
                    .iter()
                    .all(|m| m.count_ones() as usize == s && *m < 1 << d));
            }
        }
    }

    #[test]
    fn full_enumeration_equals_exact() {
        let model = FnModel::new(7, 4, nonlinear);
        let bg = random_matrix(11, 50, 7, -1.0, 1.0);
        let xs = random_matrix(12, 20, 7, -1.0, 1.0);
        let cfg = budget(126, 1);
        let ks = kernel_shap_many(&model, &xs, &bg, &cfg).unwrap();
        let ex = exact_shapley_many(&model, &xs, &bg).unwrap();
        for (k, e) in ks.iter().zip(&ex) {
            assert!(k.enumerated);
            assert_eq!(k.n_coalitions, 126);
            let diff = max_abs_diff(&k.explanation.phi, &e.phi);
            assert!(diff < 1e-6, "diff {diff}");
            assert!(k.explanation.efficiency_gap() < 1e-9);
        }
        // The default budget (shap's "auto") also enumerates for d = 7.
        let k = kernel_shap(&model, &xs[..7], &bg, &KernelShapConfig::default()).unwrap();
        assert!(k.enumerated);
    }

    #[test]
    fn sampling_converges() {
        // d = 9: 510 non-trivial coalitions, so budgets below that really sample.
        let f = |x: &[f64]| {
            vec![x[0] * x[1] + (x[2] + x[3] * x[8]).sin() + x[4] * x[5] * x[6] + x[7].exp() * x[1]]
        };
        let model = FnModel::new(9, 1, f);
        let bg = random_matrix(21, 20, 9, -1.0, 1.0);
        let x = random_matrix(22, 1, 9, -1.0, 1.0);
        let exact = exact_shapley(&model, &x, &bg).unwrap();
        let mean_err = |ns: usize| -> f64 {
            (0..12)
                .map(|s| {
                    let k = kernel_shap(&model, &x, &bg, &budget(ns, s)).unwrap();
                    assert!(k.explanation.efficiency_gap() < 1e-9);
                    max_abs_diff(&k.explanation.phi, &exact.phi)
                })
                .sum::<f64>()
                / 12.0
        };
        let (e1, e2, e3) = (mean_err(24), mean_err(120), mean_err(400));
        assert!(e1 > e2 && e2 > e3, "errors not shrinking: {e1} {e2} {e3}");
        assert!(e3 < 0.5 * e1, "{e1} {e3}");
    }

    #[test]
    fn same_seed_same_bits_and_thread_independent() {
        let f = |x: &[f64]| vec![x[0] * x[1] + x[2].sin() * x[7], x[3] * x[4] * x[5] - x[6]];
        let model = FnModel::new(8, 2, f);
        let bg = random_matrix(31, 15, 8, -1.0, 1.0);
        let xs = random_matrix(32, 5, 8, -1.0, 1.0);
        let cfg = budget(60, 99);
        let run = |threads| {
            rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()
                .unwrap()
                .install(|| kernel_shap_many(&model, &xs, &bg, &cfg).unwrap())
        };
        let (a, b) = (run(1), run(2));
        let bits = |v: &[KernelShapExplanation]| -> Vec<u64> {
            v.iter()
                .flat_map(|e| e.explanation.phi.iter().map(|p| p.to_bits()))
                .collect()
        };
        assert_eq!(bits(&a), bits(&b));
        let other =
            kernel_shap_many(&model, &xs, &bg, &KernelShapConfig { seed: 100, ..cfg }).unwrap();
        assert_ne!(
            bits(&a),
            bits(&other),
            "different seeds should sample differently"
        );
    }

    #[test]
    fn linear_model_is_exact_even_when_sampled() {
        // For an additive model every coalition is fit perfectly, so any design gives exact phi.
        let model = FnModel::new(8, 1, |x: &[f64]| {
            vec![(0..8).map(|i| (i as f64 - 3.0) * x[i]).sum()]
        });
        let bg = random_matrix(41, 10, 8, -1.0, 1.0);
        let x = random_matrix(42, 1, 8, -1.0, 1.0);
        let k = kernel_shap(&model, &x, &bg, &budget(40, 3)).unwrap();
        let e = exact_shapley(&model, &x, &bg).unwrap();
        assert!(!k.enumerated);
        assert!(max_abs_diff(&k.explanation.phi, &e.phi) < 1e-9);
    }
}
