//! Logistic regression by Newton–Raphson (equivalently IRLS) with Wald inference.

use nalgebra::{DMatrix, DVector};
use serde::Serialize;

use crate::stats::regression::linalg::cholesky;
use crate::stats::special::{normal_quantile, normal_sf};
use crate::stats::validate;
use crate::stats::validate::err;
use crate::stats::{Result, StatsError};

/// Fitting options.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct LogisticConfig {
    /// Newton iterations allowed (default 100).
    pub max_iter: usize,
    /// Convergence: relative deviance change |ΔD|/(|D| + 0.1) below `tol`
    /// (R's `glm.fit` criterion; default 1e-10) **and** the largest
    /// coefficient step below 1e-8·(1 + |β|). The second condition is what
    /// keeps quasi-separated data (whose coefficients creep to infinity
    /// while the deviance flattens) from being declared converged.
    pub tol: f64,
    /// Level of the Wald intervals (default 0.95).
    pub level: f64,
}

impl Default for LogisticConfig {
    fn default() -> Self {
        Self {
            max_iter: 100,
            tol: 1e-10,
            level: 0.95,
        }
    }
}

/// A fitted model logit P(y = 1) = β₀ + β₁x₁ + … + β_k x_k.
/// All vectors are indexed like `coefficients`: intercept first, then the
/// predictors in the order given.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct LogisticFit {
    pub n: usize,
    pub coefficients: Vec<f64>,
    /// Wald standard errors sqrt(diag((XᵀWX)⁻¹)) at the MLE.
    pub std_errors: Vec<f64>,
    /// β / SE.
    pub z_values: Vec<f64>,
    /// Two-sided normal p-values 2·(1 - Φ(|z|)).
    pub p_values: Vec<f64>,
    /// β - z_{(1+level)/2}·SE.
    pub ci_lower: Vec<f64>,
    /// β + z_{(1+level)/2}·SE.
    pub ci_upper: Vec<f64>,
    pub level: f64,
    /// Residual deviance -2 log L at the MLE.
    pub deviance: f64,
    /// Deviance of the intercept-only model.
    pub null_deviance: f64,
    pub iterations: usize,
}

/// Fit a logistic regression of `outcome` on `predictors` (each a column of
/// length n; an intercept is added) by Newton–Raphson from β = 0 with step
/// halving whenever the deviance would increase.
///
/// Errors rather than looping or panicking:
/// * [`StatsError::Undefined`] if the outcome is all-false or all-true (the
///   MLE of the intercept is ±∞), or the design matrix is singular
///   (collinear or constant predictors);
/// * [`StatsError::PerfectSeparation`] if the predictors separate the
///   outcome completely or quasi-completely (the MLE does not exist). With
///   one predictor this is checked exactly before fitting; in general it is
///   detected when the deviance goes to ~0, or when the iteration fails to
///   converge while fitted probabilities are numerically 0 or 1;
/// * [`StatsError::NotConverged`] otherwise if `max_iter` is exhausted.
pub fn logistic_regression(
    predictors: &[&[f64]],
    outcome: &[bool],
    cfg: &LogisticConfig,
) -> Result<LogisticFit> {
    let n1 = check_inputs(predictors, outcome, cfg)?;
    let y: Vec<f64> = outcome.iter().map(|&b| if b { 1.0 } else { 0.0 }).collect();
    // Row i of the design matrix is [1, x₁ᵢ, ..., x_kᵢ].
    let row = |i: usize, j: usize| if j == 0 { 1.0 } else { predictors[j - 1][i] };
    let mle = newton(&y, &row, predictors.len() + 1, cfg)?;
    wald_fit(mle, &y, &row, n1, cfg)
}

/// The argument and data errors of [`logistic_regression`], in the order they are reported.
/// Returns the number of positive outcomes.
fn check_inputs(predictors: &[&[f64]], outcome: &[bool], cfg: &LogisticConfig) -> Result<usize> {
    let n = outcome.len();
    if n == 0 {
        return err(StatsError::Empty);
    }
    validate::level(cfg.level)?;
    for col in predictors {
        if col.len() != n {
            return err(StatsError::LengthMismatch {
                left: col.len(),
                right: n,
            });
        }
        validate::finite(col)?;
    }
    let k = predictors.len() + 1;
    validate::at_least(n, k + 1)?;
    let n1 = outcome.iter().filter(|&&b| b).count();
    if n1 == 0 || n1 == n {
        return err(StatsError::Undefined(
            "logistic regression with an all-zero or all-one outcome".into(),
        ));
    }
    if predictors.iter().any(|c| c.iter().all(|v| *v == c[0])) {
        return err(StatsError::Undefined(
            "a predictor is constant (collinear with the intercept)".into(),
        ));
    }
    if predictors.len() == 1 {
        if let Some(detail) = single_predictor_separation(predictors[0], outcome) {
            return err(StatsError::PerfectSeparation {
                iterations: 0,
                detail,
            });
        }
    }
    Ok(n1)
}

/// The converged Newton iterate.
struct Mle {
    beta: Vec<f64>,
    deviance: f64,
    iterations: usize,
}

/// Newton–Raphson from β = 0 over `k` coefficients until the `LogisticConfig::tol` criteria
/// hold; separation and non-convergence are errors.
fn newton(
    y: &[f64],
    row: &dyn Fn(usize, usize) -> f64,
    k: usize,
    cfg: &LogisticConfig,
) -> Result<Mle> {
    let n = y.len();
    let mut beta = vec![0.0; k];
    let mut dev = deviance(&beta, y, row);
    for it in 1..=cfg.max_iter {
        let (grad, hess) = gradient_hessian(&beta, y, row);
        let Some(l) = cholesky(hess) else {
            return Err(singular_or_separated(&beta, row, n, it).into());
        };
        let delta = l.solve(&DVector::from_column_slice(&grad));
        let (cand, cand_dev, scale) = halving_step(&beta, &delta, dev, y, row);
        let step_ok = delta
            .iter()
            .zip(&cand)
            .all(|(d, b)| (scale * d).abs() <= 1e-8 * (1.0 + b.abs()));
        let dev_ok = (dev - cand_dev).abs() / (cand_dev.abs() + 0.1) < cfg.tol;
        beta = cand;
        dev = cand_dev;
        if dev < 1e-8 {
            return err(StatsError::PerfectSeparation {
                iterations: it,
                detail: "deviance went to zero (complete separation)".into(),
            });
        }
        if dev_ok && step_ok {
            return Ok(Mle {
                beta,
                deviance: dev,
                iterations: it,
            });
        }
    }
    // Every iteration ran without converging.
    let iterations = cfg.max_iter;
    if extreme_fitted(&beta, row, n, 1e-8) {
        return err(StatsError::PerfectSeparation {
            iterations,
            detail: "no convergence and fitted probabilities numerically 0 or 1 (quasi-complete separation)".into(),
        });
    }
    err(StatsError::NotConverged { iterations })
}

/// The Newton step `delta` from `beta`, halved until the deviance does not exceed `dev` (at
/// most 40 times): the candidate, its deviance and the scale applied. Halving keeps the
/// deviance monotone (a safeguard; the logistic log-likelihood is concave so full steps almost
/// always work).
fn halving_step(
    beta: &[f64],
    delta: &DVector<f64>,
    dev: f64,
    y: &[f64],
    row: &dyn Fn(usize, usize) -> f64,
) -> (Vec<f64>, f64, f64) {
    let mut scale = 1.0;
    let mut halvings = 0;
    loop {
        let cand: Vec<f64> = beta.iter().zip(delta).map(|(b, d)| b + scale * d).collect();
        let cand_dev = deviance(&cand, y, row);
        if cand_dev <= dev * (1.0 + 1e-12) || halvings >= 40 {
            return (cand, cand_dev, scale);
        }
        scale *= 0.5;
        halvings += 1;
    }
}

/// Wald inference at the MLE, and the null deviance from the `n1` positive outcomes.
fn wald_fit(
    mle: Mle,
    y: &[f64],
    row: &dyn Fn(usize, usize) -> f64,
    n1: usize,
    cfg: &LogisticConfig,
) -> Result<LogisticFit> {
    let Mle {
        beta,
        deviance: dev,
        iterations,
    } = mle;
    let n = y.len();
    let (_, hess) = gradient_hessian(&beta, y, row);
    let Some(l) = cholesky(hess) else {
        return Err(singular_or_separated(&beta, row, n, iterations).into());
    };
    let std_errors: Vec<f64> = l.inverse().diagonal().iter().map(|v| v.sqrt()).collect();
    let zc = normal_quantile(0.5 + cfg.level / 2.0)?;
    let z_values: Vec<f64> = beta.iter().zip(&std_errors).map(|(b, s)| b / s).collect();
    let p_values = z_values.iter().map(|z| 2.0 * normal_sf(z.abs())).collect();
    let ci_lower = beta
        .iter()
        .zip(&std_errors)
        .map(|(b, s)| b - zc * s)
        .collect();
    let ci_upper = beta
        .iter()
        .zip(&std_errors)
        .map(|(b, s)| b + zc * s)
        .collect();
    let p1 = n1 as f64 / n as f64;
    let null_deviance = -2.0 * (n1 as f64 * p1.ln() + (n - n1) as f64 * (1.0 - p1).ln());
    Ok(LogisticFit {
        n,
        coefficients: beta,
        std_errors,
        z_values,
        p_values,
        ci_lower,
        ci_upper,
        level: cfg.level,
        deviance: dev,
        null_deviance,
        iterations,
    })
}

/// ln(1 + eˣ) without overflow.
fn softplus(x: f64) -> f64 {
    if x > 0.0 {
        x + (-x).exp().ln_1p()
    } else {
        x.exp().ln_1p()
    }
}

fn linear_predictor(beta: &[f64], row: &dyn Fn(usize, usize) -> f64, i: usize) -> f64 {
    beta.iter().enumerate().map(|(j, b)| b * row(i, j)).sum()
}

/// -2 log L, using log p = -softplus(-η) and log(1-p) = -softplus(η) so
/// extreme η do not produce log(0).
fn deviance(beta: &[f64], y: &[f64], row: &dyn Fn(usize, usize) -> f64) -> f64 {
    2.0 * (0..y.len())
        .map(|i| {
            let eta = linear_predictor(beta, row, i);
            if y[i] > 0.5 {
                softplus(-eta)
            } else {
                softplus(eta)
            }
        })
        .sum::<f64>()
}

/// Score Xᵀ(y - p) and information XᵀWX with W = diag(p(1-p)).
fn gradient_hessian(
    beta: &[f64],
    y: &[f64],
    row: &dyn Fn(usize, usize) -> f64,
) -> (Vec<f64>, DMatrix<f64>) {
    let k = beta.len();
    let mut g = vec![0.0; k];
    let mut h = DMatrix::zeros(k, k);
    for (i, yi) in y.iter().enumerate() {
        let eta = linear_predictor(beta, row, i);
        let p = 1.0 / (1.0 + (-eta).exp());
        let w = p * (1.0 - p);
        for (a, ga) in g.iter_mut().enumerate() {
            let xa = row(i, a);
            *ga += xa * (yi - p);
            for b in 0..k {
                h[(a, b)] += w * xa * row(i, b);
            }
        }
    }
    (g, h)
}

fn extreme_fitted(beta: &[f64], row: &dyn Fn(usize, usize) -> f64, n: usize, eps: f64) -> bool {
    (0..n).any(|i| {
        let p = 1.0 / (1.0 + (-linear_predictor(beta, row, i)).exp());
        p < eps || p > 1.0 - eps
    })
}

/// A singular information matrix either means collinear predictors, or that
/// the weights p(1-p) have collapsed because the fit is running off to
/// infinity under separation.
fn singular_or_separated(
    beta: &[f64],
    row: &dyn Fn(usize, usize) -> f64,
    n: usize,
    it: usize,
) -> StatsError {
    if extreme_fitted(beta, row, n, 1e-8) {
        StatsError::PerfectSeparation {
            iterations: it,
            detail: "information matrix singular with fitted probabilities numerically 0 or 1"
                .into(),
        }
    } else {
        StatsError::Undefined("design matrix is singular (constant or collinear predictors)".into())
    }
}

/// Exact check for one predictor: the MLE fails to exist iff some threshold
/// c puts every positive on one side (x >= c) and every negative on the
/// other (x <= c) — complete if strict, quasi-complete if they touch.
fn single_predictor_separation(x: &[f64], outcome: &[bool]) -> Option<String> {
    let (mut min1, mut max1, mut min0, mut max0) = (
        f64::INFINITY,
        f64::NEG_INFINITY,
        f64::INFINITY,
        f64::NEG_INFINITY,
    );
    for (v, &o) in x.iter().zip(outcome) {
        if o {
            min1 = min1.min(*v);
            max1 = max1.max(*v);
        } else {
            min0 = min0.min(*v);
            max0 = max0.max(*v);
        }
    }
    if max0 < min1 || max1 < min0 {
        Some("the predictor completely separates the outcome".into())
    } else if max0 <= min1 || max1 <= min0 {
        Some("the predictor quasi-completely separates the outcome".into())
    } else {
        None
    }
}
