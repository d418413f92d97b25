//! Cholesky factorization (nalgebra's) of the small symmetric positive-definite
//! information matrices of a logistic regression, with the rule for when such a
//! matrix counts as singular.

use nalgebra::{Cholesky, DMatrix, Dyn};

/// Cholesky factorization A = L Lᵀ, or `None` if A is not (numerically)
/// positive definite: a pivot (L_jj²) below 1e-12 × the largest diagonal entry
/// is treated as singular, which catches collinear predictors and vanishing
/// IRLS weights long before nalgebra's own test (a pivot <= 0) would.
pub(crate) fn cholesky(a: DMatrix<f64>) -> Option<Cholesky<f64, Dyn>> {
    let max_diag = a.diagonal().iter().copied().fold(0.0_f64, f64::max);
    // NaN entries make max_diag NaN, which fails `> 0.0` too.
    if max_diag.is_nan() || max_diag <= 0.0 || !max_diag.is_finite() {
        return None;
    }
    let factor = Cholesky::new(a)?;
    let min_pivot = 1e-12 * max_diag;
    let singular = |l: &f64| {
        let pivot = l * l;
        pivot.is_nan() || pivot <= min_pivot
    };
    if factor.l_dirty().diagonal().iter().any(singular) {
        return None;
    }
    Some(factor)
}
