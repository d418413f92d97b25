//! Importance matrices (joints × features) and their normalisation (paper eq. 13).

use crate::error::Result;
use crate::xai::shapley_exact::ShapleyExplanation;
use crate::xai::util::check_len;
use crate::xai::XaiError;
use serde::Serialize;

/// A joints × features matrix (row-major `[m × d]`: `values[j * d + i]`).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ImportanceMatrix {
    pub n_outputs: usize,
    pub n_features: usize,
    pub values: Vec<f64>,
}

impl ImportanceMatrix {
    /// Builds a matrix from row-major joints × features values (length and finiteness
    /// checked).
    pub fn new(n_outputs: usize, n_features: usize, values: Vec<f64>) -> Result<Self> {
        if n_outputs == 0 || n_features == 0 {
            return Err(XaiError::Empty("importance matrix").into());
        }
        check_len("importance matrix", &values, n_outputs * n_features)?;
        Ok(Self {
            n_outputs,
            n_features,
            values,
        })
    }

    /// Builds from a feature-major `[d × m]` array (the layout of `phi` and of
    /// permutation importance), transposing to joints × features.
    pub fn from_feature_major(n_features: usize, n_outputs: usize, data: &[f64]) -> Result<Self> {
        check_len("feature-major importance", data, n_outputs * n_features)?;
        let values = (0..n_outputs)
            .flat_map(|j| (0..n_features).map(move |i| data[i * n_outputs + j]))
            .collect();
        Self::new(n_outputs, n_features, values)
    }

    pub fn get(&self, output: usize, feature: usize) -> f64 {
        self.values[output * self.n_features + feature]
    }

    /// Row of one output (joint).
    pub fn row(&self, output: usize) -> &[f64] {
        &self.values[output * self.n_features..(output + 1) * self.n_features]
    }
}

/// Global SHAP importance: `I_ji = mean_points |phi_ij|` as a joints × features matrix.
/// All explanations must have the same shape; an empty list is an error.
pub fn mean_abs_shap(explanations: &[ShapleyExplanation]) -> Result<ImportanceMatrix> {
    let first = explanations
        .first()
        .ok_or(XaiError::Empty("explanations"))?;
    let (d, m) = (first.n_inputs, first.n_outputs);
    let mut acc = vec![0.0; d * m];
    for e in explanations {
        if (e.n_inputs, e.n_outputs) != (d, m) {
            return Err(XaiError::Shape("explanations have different shapes".into()).into());
        }
        for (a, p) in acc.iter_mut().zip(&e.phi) {
            *a += p.abs();
        }
    }
    let n = explanations.len() as f64;
    acc.iter_mut().for_each(|a| *a /= n);
    ImportanceMatrix::from_feature_major(d, m, &acc)
}

/// How to normalise an importance matrix.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub enum Normalisation {
    /// Paper eq. 13, `Ī_{m,i} = I_{m,i} / max_j I_{m,j}`, with `m` the MODEL: every
    /// cell of one model's joints × features matrix divided by that matrix's largest
    /// cell, so the matrix peaks at 1 and joints stay comparable within a model.
    ModelMax,
    /// Eq. 13 applied per joint row (each row divided by its own max).
    RowMax,
    /// Each row divided by its sum (shares; rows sum to 1).
    RowSum,
}

/// Normalises an importance matrix (see [`Normalisation`]). Importances must be
/// non-negative (magnitudes); a matrix (or, for the row modes, a row) that is all zero
/// cannot be normalised and is an error.
pub fn normalise_importance(
    matrix: &ImportanceMatrix,
    mode: Normalisation,
) -> Result<ImportanceMatrix> {
    if let Some(index) = matrix
        .values
        .iter()
        .position(|v| !(*v >= 0.0 && v.is_finite()))
    {
        return Err(XaiError::Invalid(format!(
            "importance value at {index} is negative or not finite"
        ))
        .into());
    }
    let d = matrix.n_features;
    let mut out = matrix.values.clone();
    let zero = |what: String| -> crate::Error {
        XaiError::AllZero(format!("{what} is all zero; cannot normalise")).into()
    };
    match mode {
        Normalisation::ModelMax => {
            let mx = out.iter().cloned().fold(0.0, f64::max);
            if mx <= 0.0 {
                return Err(zero("importance matrix".into()));
            }
            out.iter_mut().for_each(|v| *v /= mx);
        }
        Normalisation::RowMax | Normalisation::RowSum => {
            for (j, row) in out.chunks_exact_mut(d).enumerate() {
                let s = if mode == Normalisation::RowMax {
                    row.iter().cloned().fold(0.0, f64::max)
                } else {
                    row.iter().sum()
                };
                if s <= 0.0 {
                    return Err(zero(format!("row {j}")));
                }
                row.iter_mut().for_each(|v| *v /= s);
            }
        }
    }
    ImportanceMatrix::new(matrix.n_outputs, d, out)
}

/// The joints × features matrix of |φ| of one explanation (a local importance matrix).
pub fn abs_phi_matrix(e: &crate::xai::ShapleyExplanation) -> Result<ImportanceMatrix> {
    let (d, m) = (e.n_inputs, e.n_outputs);
    ImportanceMatrix::new(
        m,
        d,
        (0..m)
            .flat_map(|j| (0..d).map(move |i| (i, j)))
            .map(|(i, j)| e.phi(i, j).abs())
            .collect(),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn eq13_model_max_and_rows() {
        let m = ImportanceMatrix::new(2, 3, vec![1.0, 2.0, 4.0, 0.5, 0.5, 1.0]).unwrap();
        let a = normalise_importance(&m, Normalisation::ModelMax).unwrap();
        assert_eq!(a.values, vec![0.25, 0.5, 1.0, 0.125, 0.125, 0.25]);
        let b = normalise_importance(&m, Normalisation::RowMax).unwrap();
        assert_eq!(b.values, vec![0.25, 0.5, 1.0, 0.5, 0.5, 1.0]);
        let c = normalise_importance(&m, Normalisation::RowSum).unwrap();
        assert!((c.row(1).iter().sum::<f64>() - 1.0).abs() < 1e-15);
        let z = ImportanceMatrix::new(1, 2, vec![0.0, 0.0]).unwrap();
        assert!(normalise_importance(&z, Normalisation::ModelMax).is_err());
        let neg = ImportanceMatrix::new(1, 2, vec![-1.0, 0.0]).unwrap();
        assert!(normalise_importance(&neg, Normalisation::ModelMax).is_err());
    }

    #[test]
    fn mean_abs_and_transpose() {
        let e = |phi: Vec<f64>| ShapleyExplanation {
            n_inputs: 3,
            n_outputs: 2,
            phi,
            base_value: vec![0.0; 2],
            fx: vec![0.0; 2],
        };
        // phi [d × m]: feature 0 -> (1, -2), feature 1 -> (0, 3), feature 2 -> (-4, 0)
        let a = e(vec![1.0, -2.0, 0.0, 3.0, -4.0, 0.0]);
        let b = e(vec![-3.0, 0.0, 0.0, 1.0, 0.0, 0.0]);
        let m = mean_abs_shap(&[a, b]).unwrap();
        assert_eq!((m.n_outputs, m.n_features), (2, 3));
        assert_eq!(m.row(0), &[2.0, 0.0, 2.0]);
        assert_eq!(m.row(1), &[1.0, 2.0, 0.0]);
        assert!(mean_abs_shap(&[]).is_err());
        assert!(ImportanceMatrix::new(2, 2, vec![1.0; 3]).is_err());
    }
}
