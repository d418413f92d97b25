//! Attribution balance: how evenly an attribution spreads over the input features.

use crate::error::Result;
use crate::xai::importance::ImportanceMatrix;
use crate::xai::util::check_finite;
use crate::xai::{XaiError, N_POSITION_FEATURES};
use serde::Serialize;

/// Balance summary of one attribution vector, computed on the shares
/// `p_i = |a_i| / sum_k |a_k|`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Balance {
    /// Normalised Shannon entropy `−sum p_i ln p_i / ln d` (0 ln 0 = 0): 0 when one
    /// feature carries everything, 1 when uniform.
    pub entropy: f64,
    /// Textbook Gini coefficient of the shares, `sum_i sum_k |p_i − p_k| / (2 d)`
    /// (= mean absolute difference / (2 · mean)): 0 uniform, (d−1)/d one-hot. Not rescaled.
    pub gini: f64,
    /// Largest share `max_i p_i`.
    pub max_share: f64,
    /// Share of the position features (the first `n_position`, default 3: x, y, z).
    pub position_share: f64,
    /// Share of the remaining (orientation: qx, qy, qz, qw) features.
    pub orientation_share: f64,
}

/// Row-wise and overall balance of a joints × features matrix.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct MatrixBalance {
    /// One entry per joint (row).
    pub per_row: Vec<Balance>,
    /// Balance of the per-feature totals `sum_j |a_ji|` (all joints pooled).
    pub overall: Balance,
}

/// Shares `p_i = |a_i| / sum |a|`. Errors: fewer than 2 entries, non-finite entries, or
/// an all-zero vector (shares undefined — no attribution to distribute).
pub fn shares(a: &[f64]) -> Result<Vec<f64>> {
    if a.len() < 2 {
        return Err(XaiError::Shape(format!(
            "balance needs at least 2 features, got {}",
            a.len()
        ))
        .into());
    }
    check_finite("attribution", a)?;
    let total: f64 = a.iter().map(|v| v.abs()).sum();
    if total <= 0.0 {
        return Err(
            XaiError::AllZero("attribution vector is all zero: balance undefined".into()).into(),
        );
    }
    Ok(a.iter().map(|v| v.abs() / total).collect())
}

/// [`Balance`] of `a` with the first `n_position` features counted as position.
/// Errors as [`shares`], and if `n_position > a.len()`.
pub fn balance_with_split(a: &[f64], n_position: usize) -> Result<Balance> {
    if n_position > a.len() {
        return Err(
            XaiError::Shape(format!("n_position {n_position} > {} features", a.len())).into(),
        );
    }
    let p = shares(a)?;
    let d = p.len() as f64;
    let h: f64 = -p
        .iter()
        .filter(|&&v| v > 0.0)
        .map(|&v| v * v.ln())
        .sum::<f64>();
    let mut pair_sum = 0.0;
    for &u in &p {
        for &v in &p {
            pair_sum += (u - v).abs();
        }
    }
    let position_share: f64 = p[..n_position].iter().sum();
    Ok(Balance {
        entropy: (h / d.ln()).clamp(0.0, 1.0),
        gini: pair_sum / (2.0 * d),
        max_share: p.iter().cloned().fold(0.0, f64::max),
        position_share,
        orientation_share: p[n_position..].iter().sum(),
    })
}

/// [`Balance`] with the IK split: features 0..3 position, 3.. orientation.
/// The all-zero vector is an error (see [`shares`]).
pub fn balance(a: &[f64]) -> Result<Balance> {
    balance_with_split(a, N_POSITION_FEATURES.min(a.len()))
}

/// Balance of every joint row of `m` and of the pooled per-feature totals. Any all-zero
/// row is an error naming the row.
pub fn balance_matrix(m: &ImportanceMatrix) -> Result<MatrixBalance> {
    let split = N_POSITION_FEATURES.min(m.n_features);
    let per_row = (0..m.n_outputs)
        .map(|j| balance_with_split(m.row(j), split).map_err(|e| e.context(format!("row {j}"))))
        .collect::<Result<Vec<_>>>()?;
    let totals: Vec<f64> = (0..m.n_features)
        .map(|i| (0..m.n_outputs).map(|j| m.get(j, i).abs()).sum())
        .collect();
    Ok(MatrixBalance {
        per_row,
        overall: balance_with_split(&totals, split)?,
    })
}

/// Balance of one pose's local attribution; `shares` are the per-feature shares of Σ_joints |φ|
/// (x, y, z, qx, qy, qz, qw).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PoseBalance {
    pub entropy: f64,
    pub gini: f64,
    pub max_share: f64,
    pub position_share: f64,
    pub shares: [f64; 7],
}

impl PoseBalance {
    pub const NAN: PoseBalance = PoseBalance {
        entropy: f64::NAN,
        gini: f64::NAN,
        max_share: f64::NAN,
        position_share: f64::NAN,
        shares: [f64::NAN; 7],
    };
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn uniform_and_one_hot() {
        let u = balance(&[2.0; 7]).unwrap();
        assert!((u.entropy - 1.0).abs() < 1e-12);
        assert!(u.gini.abs() < 1e-12);
        assert!((u.max_share - 1.0 / 7.0).abs() < 1e-12);
        assert!((u.position_share - 3.0 / 7.0).abs() < 1e-12);
        assert!((u.orientation_share - 4.0 / 7.0).abs() < 1e-12);
        let h = balance(&[0.0, 0.0, 0.0, 0.0, -5.0, 0.0, 0.0]).unwrap();
        assert_eq!(h.entropy, 0.0);
        assert_eq!(h.max_share, 1.0);
        assert!((h.gini - 6.0 / 7.0).abs() < 1e-12);
        assert_eq!((h.position_share, h.orientation_share), (0.0, 1.0));
    }

    #[test]
    fn textbook_gini() {
        // [1,2,3,4]: sum_{i,k}|x_i − x_k| = 20, 2 n² mean = 2·16·2.5 = 80 → G = 0.25.
        let b = balance_with_split(&[1.0, 2.0, 3.0, 4.0], 2).unwrap();
        assert!((b.gini - 0.25).abs() < 1e-12, "{}", b.gini);
        assert!((b.position_share - 0.3).abs() < 1e-12);
        // [0,0,1]: G = 2/3 = (n−1)/n.
        assert!((balance_with_split(&[0.0, 0.0, 1.0], 0).unwrap().gini - 2.0 / 3.0).abs() < 1e-12);
        // Entropy by hand: p = (0.5, 0.5, 0, 0) → ln 2 / ln 4 = 0.5.
        assert!((balance(&[1.0, -1.0, 0.0, 0.0]).unwrap().entropy - 0.5).abs() < 1e-12);
    }

    #[test]
    fn zero_and_bad_vectors_are_errors() {
        assert!(balance(&[0.0; 7]).is_err());
        assert!(balance(&[1.0]).is_err());
        assert!(balance(&[1.0, f64::NAN]).is_err());
        assert!(balance_with_split(&[1.0, 2.0], 3).is_err());
    }

    #[test]
    fn matrix_rows_and_overall() {
        let m = ImportanceMatrix::new(2, 4, vec![1.0, 0.0, 0.0, 0.0, 0.0, 1.0, 1.0, 1.0]).unwrap();
        let b = balance_matrix(&m).unwrap();
        assert_eq!(b.per_row[0].entropy, 0.0);
        assert!((b.per_row[1].max_share - 1.0 / 3.0).abs() < 1e-12);
        assert!((b.overall.entropy - 1.0).abs() < 1e-12);
        let z = ImportanceMatrix::new(2, 2, vec![1.0, 1.0, 0.0, 0.0]).unwrap();
        assert!(format!("{:#}", balance_matrix(&z).unwrap_err()).contains("row 1"));
    }
}
