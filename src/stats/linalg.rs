//! Tiny dense symmetric positive-definite solver (Cholesky), enough for the
//! normal equations of a logistic regression with a handful of predictors.

/// Row-major m×m matrix.
#[derive(Debug, Clone)]
pub(crate) struct SymMatrix {
    pub m: usize,
    pub a: Vec<f64>,
}

impl SymMatrix {
    pub fn zeros(m: usize) -> Self {
        Self {
            m,
            a: vec![0.0; m * m],
        }
    }
    pub fn get(&self, i: usize, j: usize) -> f64 {
        self.a[i * self.m + j]
    }
    pub fn add(&mut self, i: usize, j: usize, v: f64) {
        self.a[i * self.m + j] += v;
    }
}

/// Lower-triangular Cholesky factor L with A = L Lᵀ, or `None` if A is not
/// (numerically) positive definite: a pivot below 1e-12 × the largest
/// diagonal entry is treated as singular, which catches collinear
/// predictors and vanishing IRLS weights.
pub(crate) fn cholesky(a: &SymMatrix) -> Option<SymMatrix> {
    let m = a.m;
    let max_diag = (0..m).map(|i| a.get(i, i)).fold(0.0_f64, f64::max);
    // NaN entries make max_diag NaN, which fails `> 0.0` too.
    if max_diag.is_nan() || max_diag <= 0.0 || !max_diag.is_finite() {
        return None;
    }
    let mut l = SymMatrix::zeros(m);
    for j in 0..m {
        let mut d = a.get(j, j);
        for k in 0..j {
            d -= l.get(j, k) * l.get(j, k);
        }
        if d.is_nan() || d <= 1e-12 * max_diag {
            return None;
        }
        let d = d.sqrt();
        l.a[j * m + j] = d;
        for i in (j + 1)..m {
            let mut s = a.get(i, j);
            for k in 0..j {
                s -= l.get(i, k) * l.get(j, k);
            }
            l.a[i * m + j] = s / d;
        }
    }
    Some(l)
}

/// Solve L Lᵀ x = b.
pub(crate) fn cholesky_solve(l: &SymMatrix, b: &[f64]) -> Vec<f64> {
    let m = l.m;
    let mut y = b.to_vec();
    for i in 0..m {
        for k in 0..i {
            y[i] -= l.get(i, k) * y[k];
        }
        y[i] /= l.get(i, i);
    }
    for i in (0..m).rev() {
        for k in (i + 1)..m {
            y[i] -= l.get(k, i) * y[k];
        }
        y[i] /= l.get(i, i);
    }
    y
}

/// Diagonal of A⁻¹ from its Cholesky factor (solve for each unit vector).
pub(crate) fn inverse_diagonal(l: &SymMatrix) -> Vec<f64> {
    (0..l.m)
        .map(|j| {
            let mut e = vec![0.0; l.m];
            e[j] = 1.0;
            cholesky_solve(l, &e)[j]
        })
        .collect()
}
