//! Partial correlation: the association of x and y after removing what covariates explain of
//! each (least-squares residuals with an intercept), and its rank version, partial Spearman
//! (rank every variable first, then residualise the ranks).

use nalgebra::{DMatrix, DVector};

use crate::stats::association::correlation::pearson_unchecked;
use crate::stats::association::ranks::rank_average;
use crate::stats::validate;
use crate::stats::{Result, StatsError};

/// Residuals of `y` after an ordinary least-squares fit on `covariates` plus an intercept.
/// Centring every variable absorbs the intercept; the slopes solve the k × k normal equations
/// by the SVD pseudo-inverse (minimum-norm for collinear covariates). `None` for a failed solve.
pub fn residualise(y: &[f64], covariates: &[&[f64]]) -> Option<Vec<f64>> {
    let n = y.len();
    let centred = |v: &[f64]| {
        let m = v.iter().sum::<f64>() / n as f64;
        v.iter().map(|a| a - m).collect::<Vec<f64>>()
    };
    let cy = centred(y);
    if covariates.is_empty() {
        return Some(cy);
    }
    let cx: Vec<Vec<f64>> = covariates.iter().map(|c| centred(c)).collect();
    let k = cx.len();
    let dot = |a: &[f64], b: &[f64]| a.iter().zip(b).map(|(p, q)| p * q).sum::<f64>();
    let xtx = DMatrix::from_fn(k, k, |i, j| dot(&cx[i], &cx[j]));
    let xty = DVector::from_fn(k, |i, _| dot(&cx[i], &cy));
    let tol = 1e-12 * xtx.diagonal().max().max(f64::MIN_POSITIVE);
    let beta = xtx.svd(true, true).solve(&xty, tol).ok()?;
    Some(
        (0..n)
            .map(|i| cy[i] - (0..k).map(|j| beta[j] * cx[j][i]).sum::<f64>())
            .collect(),
    )
}

fn check(x: &[f64], y: &[f64], covariates: &[&[f64]]) -> Result<()> {
    validate::paired(x, y)?;
    for c in covariates {
        validate::paired(x, c)?;
    }
    validate::at_least(x.len(), covariates.len() + 3)
}

/// Pearson partial correlation of x and y given `covariates`, on raw values.
pub fn partial_pearson(x: &[f64], y: &[f64], covariates: &[&[f64]]) -> Result<f64> {
    check(x, y, covariates)?;
    partial_unchecked(x, y, covariates).ok_or_else(|| {
        StatsError::Undefined("partial correlation: a residual vector is constant".into()).into()
    })
}

/// Partial Spearman: every variable replaced by its average-tie ranks, then the Pearson
/// partial correlation of the ranks.
pub fn partial_spearman(x: &[f64], y: &[f64], covariates: &[&[f64]]) -> Result<f64> {
    check(x, y, covariates)?;
    partial_spearman_unchecked(x, y, covariates).ok_or_else(|| {
        StatsError::Undefined("partial Spearman: a residual vector is constant".into()).into()
    })
}

pub(crate) fn partial_unchecked(x: &[f64], y: &[f64], covariates: &[&[f64]]) -> Option<f64> {
    let ex = residualise(x, covariates)?;
    let ey = residualise(y, covariates)?;
    let scale = x
        .iter()
        .chain(y)
        .fold(0.0_f64, |m, v| m.max(v.abs()))
        .max(1.0);
    // A residual that is rounding noise (x fully explained by the covariates) is constant.
    let tiny = |e: &[f64]| e.iter().all(|v| v.abs() <= 1e-10 * scale);
    if tiny(&ex) || tiny(&ey) {
        return None;
    }
    pearson_unchecked(&ex, &ey)
}

pub(crate) fn partial_spearman_unchecked(
    x: &[f64],
    y: &[f64],
    covariates: &[&[f64]],
) -> Option<f64> {
    let rx = rank_average(x).ok()?;
    let ry = rank_average(y).ok()?;
    let rc: Vec<Vec<f64>> = covariates
        .iter()
        .map(|c| rank_average(c).ok())
        .collect::<Option<_>>()?;
    let refs: Vec<&[f64]> = rc.iter().map(Vec::as_slice).collect();
    partial_unchecked(&rx, &ry, &refs)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::stats::tests::normals;
    use crate::stats::{pearson, spearman};

    /// One covariate: the textbook recursion r_xy·z = (r_xy − r_xz r_yz) / √((1−r_xz²)(1−r_yz²)),
    /// an independent route to the same number.
    #[test]
    fn one_covariate_matches_the_recursion_formula() {
        let z = normals(200, 101);
        let x: Vec<f64> = z
            .iter()
            .zip(normals(200, 102))
            .map(|(a, e)| a + e)
            .collect();
        let y: Vec<f64> = z
            .iter()
            .zip(&x)
            .zip(normals(200, 103))
            .map(|((a, b), e)| 2.0 * a + 0.3 * b + e)
            .collect();
        let rec = |f: fn(&[f64], &[f64]) -> crate::Result<f64>| {
            let (rxy, rxz, ryz) = (f(&x, &y).unwrap(), f(&x, &z).unwrap(), f(&y, &z).unwrap());
            (rxy - rxz * ryz) / ((1.0 - rxz * rxz) * (1.0 - ryz * ryz)).sqrt()
        };
        let p = partial_pearson(&x, &y, &[&z]).unwrap();
        assert!((p - rec(pearson)).abs() < 1e-12, "{p} vs {}", rec(pearson));
        let s = partial_spearman(&x, &y, &[&z]).unwrap();
        assert!(
            (s - rec(spearman)).abs() < 1e-12,
            "{s} vs {}",
            rec(spearman)
        );
    }

    #[test]
    fn a_confounder_is_removed_and_a_direct_effect_survives() {
        let n = 400;
        let z = normals(n, 104);
        let x: Vec<f64> = z
            .iter()
            .zip(normals(n, 105))
            .map(|(a, e)| a + 0.5 * e)
            .collect();
        let confounded: Vec<f64> = z
            .iter()
            .zip(normals(n, 106))
            .map(|(a, e)| a + 0.5 * e)
            .collect();
        assert!(spearman(&x, &confounded).unwrap() > 0.6);
        assert!(partial_spearman(&x, &confounded, &[&z]).unwrap().abs() < 0.12);
        let direct: Vec<f64> = confounded
            .iter()
            .zip(&x)
            .map(|(c, a)| c + 0.5 * a)
            .collect();
        assert!(partial_spearman(&x, &direct, &[&z]).unwrap() > 0.3);
    }

    #[test]
    fn bad_input_is_an_error() {
        let x = [1.0, 2.0, 3.0, 4.0, 5.0];
        assert!(partial_spearman(&x, &x[..4], &[]).is_err());
        assert!(partial_spearman(&x, &[1.0, f64::NAN, 3.0, 4.0, 5.0], &[]).is_err());
        // x is a function of the covariate: nothing left to correlate.
        assert!(partial_spearman(&x, &[2.0, 1.0, 4.0, 3.0, 5.0], &[&x]).is_err());
        assert!(partial_spearman(&x[..3], &x[..3], &[&x[..3]]).is_err());
    }
}
