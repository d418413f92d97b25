//! Exact interventional Shapley values (paper eq. 6) by enumerating all 2^d coalitions.

use crate::error::Result;
use crate::xai::model::{model_dims, predict_checked, BatchModel};
use crate::xai::util::{check_len, check_rows};
use crate::xai::XaiError;
use rayon::prelude::*;
use serde::Serialize;

/// Largest input dimension accepted by [`exact_shapley`] (2^16 coalitions × background
/// rows is already hundreds of MB of input rows).
pub const MAX_EXACT_FEATURES: usize = 16;

/// Shapley attribution of one test point.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ShapleyExplanation {
    pub n_inputs: usize,
    pub n_outputs: usize,
    /// `[d × m]` row-major: `phi[i * m + j]` is feature `i`'s attribution to output `j`.
    pub phi: Vec<f64>,
    /// `E_b[f(b)]` over the background rows, per output.
    pub base_value: Vec<f64>,
    /// `f(x)` per output.
    pub fx: Vec<f64>,
}

impl ShapleyExplanation {
    /// Attribution of feature `i` to output `j`.
    pub fn phi(&self, i: usize, j: usize) -> f64 {
        self.phi[i * self.n_outputs + j]
    }

    /// Largest violation of local accuracy, `max_j |sum_i phi_ij + base_j - f(x)_j|`.
    pub fn efficiency_gap(&self) -> f64 {
        (0..self.n_outputs)
            .map(|j| {
                let s: f64 = (0..self.n_inputs).map(|i| self.phi(i, j)).sum();
                (s + self.base_value[j] - self.fx[j]).abs()
            })
            .fold(0.0, f64::max)
    }
}

/// Shapley weights by coalition size: `w[s] = s! (d-s-1)! / d!` for `s = 0..d`,
/// computed as `1 / (d * C(d-1, s))` to avoid factorial overflow.
pub fn shapley_size_weights(d: usize) -> Vec<f64> {
    (0..d)
        .map(|s| 1.0 / (d as f64 * binomial(d - 1, s)))
        .collect()
}

pub(crate) fn binomial(n: usize, k: usize) -> f64 {
    if k > n {
        return 0.0;
    }
    let k = k.min(n - k);
    (0..k).fold(1.0, |acc, t| acc * (n - t) as f64 / (t + 1) as f64)
}

/// Evaluates the interventional value function for each coalition mask in ONE predict
/// call: `v(S)_j = mean_b f(x_S, b_{not S})_j` (bit `i` of the mask set = feature `i`
/// taken from `x`). Every mask, including the full one, is averaged over all
/// background rows the same way, so a feature the model ignores yields bit-identical
/// `v(S ∪ {i})` and `v(S)` and hence exactly zero attribution.
/// Returns (`[n_masks × m]` values, `f(x)` read from the first row of the full-mask block
/// if that mask is present).
pub(crate) fn coalition_values<M: BatchModel + ?Sized>(
    model: &M,
    x: &[f64],
    background: &[f64],
    masks: &[u64],
) -> Result<(Vec<f64>, Option<Vec<f64>>)> {
    let d = x.len();
    let m = model.n_outputs();
    let n_bg = background.len() / d;
    let full: u64 = if d == 64 { u64::MAX } else { (1u64 << d) - 1 };
    let mut rows = Vec::with_capacity(masks.len() * n_bg * d);
    for &mask in masks {
        for b in background.chunks_exact(d) {
            rows.extend((0..d).map(|i| if mask >> i & 1 == 1 { x[i] } else { b[i] }));
        }
    }
    let out = predict_checked(model, &rows)?;
    let mut values = Vec::with_capacity(masks.len() * m);
    let mut fx = None;
    for (t, &mask) in masks.iter().enumerate() {
        let block = &out[t * n_bg * m..(t + 1) * n_bg * m];
        if mask == full && fx.is_none() {
            fx = Some(block[..m].to_vec());
        }
        for j in 0..m {
            let s: f64 = (0..n_bg).map(|r| block[r * m + j]).sum();
            values.push(s / n_bg as f64);
        }
    }
    Ok((values, fx))
}

pub(crate) fn validate_point_and_background<M: BatchModel + ?Sized>(
    model: &M,
    x: &[f64],
    background: &[f64],
) -> Result<(usize, usize)> {
    let (d, m) = model_dims(model)?;
    check_len("test point", x, d)?;
    check_rows("background", background, d)?;
    Ok((d, m))
}

/// Exact interventional Shapley values of one test point `x` (length d) against
/// `background` (row-major `[n_bg × d]`, non-empty):
/// `phi_i = sum_{S ⊆ M\{i}} |S|!(d-|S|-1)!/d! [v(S ∪ {i}) − v(S)]` with
/// `v(S) = mean_b f(x_S, b_{not S})`. Uses one predict call of `2^d · n_bg` rows.
/// Efficiency holds to round-off (`sum_i phi_i + E_b f(b) = f(x)`), an ignored feature
/// gets exactly 0.
pub fn exact_shapley<M: BatchModel + ?Sized>(
    model: &M,
    x: &[f64],
    background: &[f64],
) -> Result<ShapleyExplanation> {
    let (d, m) = validate_point_and_background(model, x, background)?;
    if d > MAX_EXACT_FEATURES {
        return Err(XaiError::TooManyFeatures {
            method: "exact Shapley",
            max: MAX_EXACT_FEATURES,
            got: d,
        }
        .into());
    }
    let n_masks = 1usize << d;
    let masks: Vec<u64> = (0..n_masks as u64).collect();
    let (v, fx) = coalition_values(model, x, background, &masks)?;
    let fx = fx.ok_or_else(|| {
        crate::Error::Invalid("internal error: full coalition not evaluated".into())
    })?;
    let w = shapley_size_weights(d);
    let mut phi = vec![0.0; d * m];
    for i in 0..d {
        let bit = 1usize << i;
        for mask in (0..n_masks).filter(|k| k & bit == 0) {
            let ws = w[mask.count_ones() as usize];
            let with = mask | bit;
            for j in 0..m {
                phi[i * m + j] += ws * (v[with * m + j] - v[mask * m + j]);
            }
        }
    }
    Ok(ShapleyExplanation {
        n_inputs: d,
        n_outputs: m,
        phi,
        base_value: v[..m].to_vec(),
        fx,
    })
}

/// [`exact_shapley`] for many test points (`xs` row-major `[n × d]`), parallel over
/// points with rayon; results are in input order and independent of the thread count.
pub fn exact_shapley_many<M: BatchModel + ?Sized>(
    model: &M,
    xs: &[f64],
    background: &[f64],
) -> Result<Vec<ShapleyExplanation>> {
    let (d, _) = model_dims(model)?;
    check_rows("test points", xs, d)?;
    xs.par_chunks(d)
        .map(|x| exact_shapley(model, x, background))
        .collect()
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;
    use crate::xai::model::{BatchFnModel, CountingModel, FnModel};
    use rand::{Rng, SeedableRng};

    pub(crate) fn random_matrix(seed: u64, n: usize, d: usize, lo: f64, hi: f64) -> Vec<f64> {
        let mut r = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
        (0..n * d).map(|_| r.random_range(lo..hi)).collect()
    }

    /// A nonlinear 7-input, 4-output test function (products, sin, exp).
    pub(crate) fn nonlinear(x: &[f64]) -> Vec<f64> {
        vec![
            x[0] * x[1] + (x[2] * x[3]).sin(),
            (x[4] + x[5] * x[6]).exp() * 0.1 + x[0],
            x[0] * x[1] * x[2] - x[6].cos(),
            (x[3] - x[4]).powi(2) + x[5],
        ]
    }

    /// Deliberately naive reference: Shapley as the average marginal contribution over
    /// all d! orderings, with a separate predict call for every coalition value.
    pub(crate) fn naive_permutation_shapley<M: BatchModel>(
        model: &M,
        x: &[f64],
        bg: &[f64],
    ) -> Vec<f64> {
        let d = x.len();
        let m = model.n_outputs();
        let value = |set: &[bool]| -> Vec<f64> {
            let mut acc = vec![0.0; m];
            let mut n = 0.0;
            for b in bg.chunks_exact(d) {
                let row: Vec<f64> = (0..d).map(|i| if set[i] { x[i] } else { b[i] }).collect();
                let y = model.predict(&row).unwrap();
                for j in 0..m {
                    acc[j] += y[j];
                }
                n += 1.0;
            }
            acc.iter().map(|a| a / n).collect()
        };
        let mut perm: Vec<usize> = (0..d).collect();
        let mut phi = vec![0.0; d * m];
        let mut count = 0.0;
        // Heap's algorithm over all d! orderings.
        let mut c = vec![0usize; d];
        let visit = |perm: &[usize], phi: &mut [f64]| {
            let mut set = vec![false; d];
            let mut prev = value(&set);
            for &i in perm {
                set[i] = true;
                let cur = value(&set);
                for j in 0..m {
                    phi[i * m + j] += cur[j] - prev[j];
                }
                prev = cur;
            }
        };
        visit(&perm, &mut phi);
        count += 1.0;
        let mut k = 0;
        while k < d {
            if c[k] < k {
                if k % 2 == 0 {
                    perm.swap(0, k);
                } else {
                    perm.swap(c[k], k);
                }
                visit(&perm, &mut phi);
                count += 1.0;
                c[k] += 1;
                k = 0;
            } else {
                c[k] = 0;
                k += 1;
            }
        }
        phi.iter().map(|p| p / count).collect()
    }

    #[test]
    fn weights_sum_to_one_over_coalitions() {
        for d in 1..10 {
            let w = shapley_size_weights(d);
            // sum over S ⊆ M\{i} of w(|S|) = sum_s C(d-1,s) w(s) = 1
            let total: f64 = (0..d).map(|s| binomial(d - 1, s) * w[s]).sum();
            assert!((total - 1.0).abs() < 1e-12, "d={d} total={total}");
        }
    }

    #[test]
    fn efficiency_nonlinear() {
        let model = FnModel::new(7, 4, nonlinear);
        let bg = random_matrix(1, 50, 7, -1.0, 1.0);
        let xs = random_matrix(2, 20, 7, -1.0, 1.0);
        let ex = exact_shapley_many(&model, &xs, &bg).unwrap();
        assert_eq!(ex.len(), 20);
        for (k, e) in ex.iter().enumerate() {
            assert!(
                e.efficiency_gap() <= 1e-9,
                "point {k}: gap {}",
                e.efficiency_gap()
            );
            let direct = nonlinear(&xs[k * 7..k * 7 + 7]);
            assert_eq!(e.fx, direct);
        }
    }

    #[test]
    fn symmetry_and_dummy() {
        // f = x0*x1 + sin(x0 + x1) + x2^2 ; x0 and x1 symmetric, x3 unused.
        let model = FnModel::new(4, 1, |x: &[f64]| {
            vec![x[0] * x[1] + (x[0] + x[1]).sin() + x[2] * x[2]]
        });
        // Symmetry needs the background to be exchangeable in (x0, x1) and x0 == x1 at the point.
        let mut bg = random_matrix(3, 10, 4, -1.0, 1.0);
        let swapped: Vec<f64> = bg
            .chunks_exact(4)
            .flat_map(|r| [r[1], r[0], r[2], r[3]])
            .collect();
        bg.extend(swapped);
        let e = exact_shapley(&model, &[0.7, 0.7, -0.3, 5.0], &bg).unwrap();
        assert!((e.phi(0, 0) - e.phi(1, 0)).abs() < 1e-12, "{:?}", e.phi);
        assert!(e.phi(0, 0).abs() > 1e-3);
        assert_eq!(e.phi(3, 0), 0.0, "dummy feature must get exactly 0");
    }

    #[test]
    fn linear_closed_form() {
        let w = [[1.5, -2.0, 0.5, 0.0, 3.0], [0.1, 0.2, -0.3, 0.4, -0.5]];
        let c = [0.3, -1.0];
        let model = FnModel::new(5, 2, move |x: &[f64]| {
            (0..2)
                .map(|j| c[j] + (0..5).map(|i| w[j][i] * x[i]).sum::<f64>())
                .collect()
        });
        let bg = random_matrix(4, 30, 5, -2.0, 2.0);
        let mean = crate::xai::util::column_means(&bg, 5);
        let x = [0.9, -0.4, 1.2, 0.0, -1.7];
        let e = exact_shapley(&model, &x, &bg).unwrap();
        for i in 0..5 {
            for (j, wj) in w.iter().enumerate() {
                let expect = wj[i] * (x[i] - mean[i]);
                assert!((e.phi(i, j) - expect).abs() < 1e-12, "i={i} j={j}");
            }
        }
    }

    #[test]
    fn exact_matches_naive_permutation_definition() {
        let model = FnModel::new(7, 4, nonlinear);
        let bg = random_matrix(5, 6, 7, -1.0, 1.0);
        let x = [0.3, -0.8, 0.5, 0.9, -0.2, 0.4, -0.6];
        let e = exact_shapley(&model, &x, &bg).unwrap();
        let naive = naive_permutation_shapley(&model, &x, &bg);
        let max = e
            .phi
            .iter()
            .zip(&naive)
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max);
        assert!(max < 1e-10, "max deviation {max}");
    }

    #[test]
    fn one_predict_call_per_point() {
        let model = CountingModel::new(FnModel::new(7, 4, nonlinear));
        let bg = random_matrix(6, 50, 7, -1.0, 1.0);
        exact_shapley(&model, &bg[..7], &bg).unwrap();
        assert_eq!(model.calls(), 1);
        assert_eq!(model.rows(), 128 * 50);
    }

    #[test]
    fn parallel_result_independent_of_threads() {
        let model = FnModel::new(7, 4, nonlinear);
        let bg = random_matrix(7, 20, 7, -1.0, 1.0);
        let xs = random_matrix(8, 8, 7, -1.0, 1.0);
        let run = |threads| {
            rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()
                .unwrap()
                .install(|| exact_shapley_many(&model, &xs, &bg).unwrap())
        };
        assert_eq!(run(1), run(3));
    }

    #[test]
    fn bad_inputs_are_errors() {
        let model = FnModel::new(3, 1, |x: &[f64]| vec![x[0]]);
        assert!(exact_shapley(&model, &[1.0, 2.0], &[0.0; 3]).is_err());
        assert!(exact_shapley(&model, &[1.0, 2.0, 3.0], &[]).is_err());
        assert!(exact_shapley(&model, &[1.0, 2.0, 3.0], &[0.0; 4]).is_err());
        assert!(exact_shapley(&model, &[f64::NAN, 2.0, 3.0], &[0.0; 3]).is_err());
        let nan = FnModel::new(3, 1, |x: &[f64]| {
            vec![if x[0] > 0.5 { f64::NAN } else { 0.0 }]
        });
        let err = exact_shapley(&nan, &[1.0, 2.0, 3.0], &[0.0; 3]).unwrap_err();
        assert!(matches!(
            err,
            crate::Error::Xai(XaiError::NonFiniteOutput { .. })
        ));
        let short = BatchFnModel {
            n_inputs: 3,
            n_outputs: 2,
            f: |_: &[f64]| Ok(vec![0.0]),
        };
        assert!(exact_shapley(&short, &[1.0, 2.0, 3.0], &[0.0; 3]).is_err());
    }

    mod prop {
        use super::*;
        use proptest::prelude::*;

        proptest! {
            #![proptest_config(ProptestConfig::with_cases(48))]
            /// Efficiency on random linear + quadratic functions.
            #[test]
            fn efficiency_random_quadratic(
                d in 2usize..7,
                seed in any::<u64>(),
                n_bg in 1usize..8,
            ) {
                let coef = random_matrix(seed, 1 + d + d * d, 1, -2.0, 2.0);
                let model = FnModel::new(d, 1, move |x: &[f64]| {
                    let mut y = coef[0];
                    for i in 0..d {
                        y += coef[1 + i] * x[i];
                        for k in 0..d {
                            y += coef[1 + d + i * d + k] * x[i] * x[k];
                        }
                    }
                    vec![y]
                });
                let bg = random_matrix(seed ^ 1, n_bg, d, -2.0, 2.0);
                let x = random_matrix(seed ^ 2, 1, d, -2.0, 2.0);
                let e = exact_shapley(&model, &x, &bg).unwrap();
                prop_assert!(e.efficiency_gap() <= 1e-9, "gap {}", e.efficiency_gap());
            }
        }
    }
}
