use crate::stats::{permutation_test, CorrelationMethod, StatsError};

use super::normals;

#[test]
fn independent_data_is_not_significant() {
    let x = normals(60, 100);
    let y = normals(60, 200);
    let t = permutation_test(&x, &y, CorrelationMethod::Spearman, 2000, 9).unwrap();
    assert!(t.p_value > 0.05, "{t:?}");
}

#[test]
fn monotone_data_hits_the_floor() {
    // Perfectly monotone: |rho| = 1 is reached only by 2 of 20! orderings,
    // so no shuffle matches and p = (0 + 1)/(n_perm + 1) exactly (by hand).
    let x: Vec<f64> = (0..20).map(|i| i as f64).collect();
    let y: Vec<f64> = x.iter().map(|v| v.powi(3)).collect();
    let t = permutation_test(&x, &y, CorrelationMethod::Spearman, 999, 1).unwrap();
    assert_eq!(t.observed, 1.0);
    assert_eq!(t.n_extreme, 0);
    assert_eq!(t.p_value, 1.0 / 1000.0);
}

#[test]
fn reproducible_and_bad_input() {
    let x = normals(30, 1);
    let y = normals(30, 2);
    let a = permutation_test(&x, &y, CorrelationMethod::Pearson, 500, 3).unwrap();
    let b = permutation_test(&x, &y, CorrelationMethod::Pearson, 500, 3).unwrap();
    assert_eq!(a, b);
    assert!(permutation_test(&x, &y, CorrelationMethod::Pearson, 0, 3).is_err());
    assert!(matches!(
        permutation_test(
            &[1.0, 1.0, 1.0],
            &[1.0, 2.0, 3.0],
            CorrelationMethod::Pearson,
            10,
            0
        ),
        Err(crate::Error::Stats(StatsError::Undefined(_)))
    ));
}
