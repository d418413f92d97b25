//! Benjamini–Hochberg false-discovery-rate adjustment (Holm's family-wise version is
//! `paired::holm_adjust`).

use crate::stats::validate::err;
use crate::stats::{Result, StatsError};

/// The indices of finite p-values from the smallest up (ties in input order); the step-wise
/// adjustments (Holm, BH) walk this order.
pub(crate) fn ascending_order(p: &[f64]) -> Result<Vec<usize>> {
    if let Some(index) = p.iter().position(|v| !v.is_finite()) {
        return err(StatsError::NonFinite { index });
    }
    let mut order: Vec<usize> = (0..p.len()).collect();
    order.sort_by(|&a, &b| p[a].total_cmp(&p[b]).then(a.cmp(&b)));
    Ok(order)
}

/// BH adjusted p-values (same order as the input; R `p.adjust(p, "BH")`): the i-th smallest p
/// times m / i, made monotone from the largest down, capped at 1.
pub fn bh_adjust(p: &[f64]) -> Result<Vec<f64>> {
    let order = ascending_order(p)?;
    let m = p.len();
    let mut adjusted = vec![0.0; m];
    let mut running: f64 = 1.0;
    for (rank, &i) in order.iter().enumerate().rev() {
        running = running.min(p[i] * m as f64 / (rank + 1) as f64);
        adjusted[i] = running;
    }
    Ok(adjusted)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn matches_a_worked_example() {
        // Sorted 0.005·4/1 = 0.02, 0.01·4/2 = 0.02, 0.03·4/3 = 0.04, 0.04·4/4 = 0.04.
        let adj = bh_adjust(&[0.01, 0.04, 0.03, 0.005]).unwrap();
        for (a, w) in adj.iter().zip([0.02, 0.04, 0.04, 0.02]) {
            assert!((a - w).abs() < 1e-12, "{adj:?}");
        }
        // Monotonicity: 0.04·3/2 = 0.06 would exceed the next one's 0.05·3/3 = 0.05.
        let adj = bh_adjust(&[0.001, 0.04, 0.05]).unwrap();
        for (a, w) in adj.iter().zip([0.003, 0.05, 0.05]) {
            assert!((a - w).abs() < 1e-12, "{adj:?}");
        }
        assert_eq!(bh_adjust(&[]).unwrap(), Vec::<f64>::new());
        assert!(bh_adjust(&[0.1, f64::NAN]).is_err());
    }
}
