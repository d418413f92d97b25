//! Integrated gradients for any differentiable model given its batched Jacobian.

use crate::error::Result;
use crate::xai::util::check_len;
use crate::xai::XaiError;
use serde::Serialize;

/// Quadrature rule along the straight path from baseline to input.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub enum IgRule {
    /// `alpha_k = (k + 1/2) / steps`, k = 0..steps; error O(1/steps²), `steps` gradient rows.
    Midpoint,
    /// `alpha_k = k / steps`, k = 0..=steps, end points half-weighted; `steps + 1` rows.
    Trapezoid,
}

/// Integrated gradients with the midpoint rule (see [`integrated_gradients_with_rule`]).
pub fn integrated_gradients(
    grad: impl Fn(&[f64]) -> crate::Result<Vec<f64>>,
    x: &[f64],
    baseline: &[f64],
    steps: usize,
    n_outputs: usize,
) -> Result<Vec<f64>> {
    integrated_gradients_with_rule(grad, x, baseline, steps, n_outputs, IgRule::Midpoint)
}

/// Integrated gradients `IG_ij = (x_i − x'_i) ∫_0^1 ∂f_j/∂x_i (x' + α (x − x')) dα`,
/// approximated by `rule` over `steps` intervals. `grad` receives all path points in ONE
/// call (rows `[n_rows × d]`) and must return the Jacobians row-major
/// `[n_rows × n_outputs × d]` (`J[r][j][i] = ∂f_j/∂x_i`). Returns `[d × m]`
/// (`ig[i * m + j]`). Completeness, `sum_i IG_ij ≈ f_j(x) − f_j(x')`, holds up to the
/// quadrature error.
pub fn integrated_gradients_with_rule(
    grad: impl Fn(&[f64]) -> crate::Result<Vec<f64>>,
    x: &[f64],
    baseline: &[f64],
    steps: usize,
    n_outputs: usize,
    rule: IgRule,
) -> Result<Vec<f64>> {
    let d = x.len();
    if d == 0 || n_outputs == 0 {
        return Err(
            XaiError::Shape("integrated gradients needs d >= 1 and n_outputs >= 1".into()).into(),
        );
    }
    check_len("x", x, d)?;
    check_len("baseline", baseline, d)?;
    if steps == 0 {
        return Err(XaiError::AtLeastOne("steps").into());
    }
    let (alphas, weights): (Vec<f64>, Vec<f64>) = match rule {
        IgRule::Midpoint => (0..steps)
            .map(|k| ((k as f64 + 0.5) / steps as f64, 1.0 / steps as f64))
            .unzip(),
        IgRule::Trapezoid => (0..=steps)
            .map(|k| {
                let w = if k == 0 || k == steps { 0.5 } else { 1.0 };
                (k as f64 / steps as f64, w / steps as f64)
            })
            .unzip(),
    };
    let mut rows = Vec::with_capacity(alphas.len() * d);
    for &a in &alphas {
        rows.extend((0..d).map(|i| baseline[i] + a * (x[i] - baseline[i])));
    }
    let jac = grad(&rows)?;
    let m = n_outputs;
    check_len("Jacobian", &jac, alphas.len() * m * d)?;
    let mut ig = vec![0.0; d * m];
    for (r, &w) in weights.iter().enumerate() {
        for j in 0..m {
            for i in 0..d {
                ig[i * m + j] += w * jac[(r * m + j) * d + i];
            }
        }
    }
    for i in 0..d {
        for j in 0..m {
            ig[i * m + j] *= x[i] - baseline[i];
        }
    }
    Ok(ig)
}

#[cfg(test)]
mod tests {
    use super::*;

    // f0 = x0² x1 + sin(x2), f1 = exp(x0) + x1 x2
    fn f(x: &[f64]) -> [f64; 2] {
        [x[0] * x[0] * x[1] + x[2].sin(), x[0].exp() + x[1] * x[2]]
    }
    fn jac(rows: &[f64]) -> Result<Vec<f64>> {
        Ok(rows
            .chunks_exact(3)
            .flat_map(|x| {
                [
                    2.0 * x[0] * x[1],
                    x[0] * x[0],
                    x[2].cos(),
                    x[0].exp(),
                    x[2],
                    x[1],
                ]
            })
            .collect())
    }

    #[test]
    fn completeness_and_linear_exactness() {
        let x = [0.8, -1.2, 0.5];
        let b = [0.1, 0.3, -0.4];
        let (fx, fb) = (f(&x), f(&b));
        for (rule, steps, tol) in [
            (IgRule::Midpoint, 64, 1e-3),
            (IgRule::Midpoint, 512, 2e-5),
            (IgRule::Trapezoid, 512, 5e-5),
        ] {
            let ig = integrated_gradients_with_rule(jac, &x, &b, steps, 2, rule).unwrap();
            for j in 0..2 {
                let s: f64 = (0..3).map(|i| ig[i * 2 + j]).sum();
                assert!(
                    (s - (fx[j] - fb[j])).abs() < tol,
                    "{rule:?} {steps}: {s} vs {}",
                    fx[j] - fb[j]
                );
            }
        }
        // Linear f: attributions exact with one step: w_i (x_i − b_i).
        let w = [2.0, -1.0, 0.5];
        let lin = |rows: &[f64]| Ok(rows.chunks_exact(3).flat_map(|_| w).collect());
        let ig = integrated_gradients(lin, &x, &b, 1, 1).unwrap();
        for i in 0..3 {
            assert!((ig[i] - w[i] * (x[i] - b[i])).abs() < 1e-15);
        }
        // Feature with x_i == baseline_i gets 0.
        let ig = integrated_gradients(jac, &[0.8, 0.3, 0.5], &b, 16, 2).unwrap();
        assert_eq!((ig[2], ig[3]), (0.0, 0.0));
    }

    #[test]
    fn errors() {
        assert!(integrated_gradients(jac, &[0.0; 3], &[0.0; 2], 8, 2).is_err());
        assert!(integrated_gradients(jac, &[0.0; 3], &[0.0; 3], 0, 2).is_err());
        assert!(integrated_gradients(jac, &[0.0; 3], &[0.0; 3], 8, 3).is_err()); // wrong Jacobian size
        let nan = |rows: &[f64]| Ok(vec![f64::NAN; rows.len() / 3 * 6]);
        assert!(integrated_gradients(nan, &[0.0; 3], &[1.0; 3], 4, 2).is_err());
    }
}
