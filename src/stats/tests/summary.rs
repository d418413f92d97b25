use super::{close, normals};
use crate::stats::{correlation_summary, pearson, spearman};

#[test]
fn correlate_fields_and_reproducibility() {
    let x = normals(200, 5);
    let e = normals(200, 6);
    let y: Vec<f64> = x.iter().zip(&e).map(|(a, b)| 0.6 * a + 0.8 * b).collect();
    let s = correlation_summary(&x, &y, 2000, 999, 77).unwrap();
    assert_eq!(s.n, 200);
    close(s.pearson_r, pearson(&x, &y).unwrap(), 0.0);
    close(s.spearman_rho, spearman(&x, &y).unwrap(), 0.0);
    assert!(s.pearson_ci[0] < s.pearson_r && s.pearson_r < s.pearson_ci[1]);
    assert!(s.spearman_ci[0] < s.spearman_rho && s.spearman_rho < s.spearman_ci[1]);
    // ρ ≈ 0.6 with n = 200 is overwhelmingly significant: the floor 1/1000.
    assert_eq!(s.p_perm_spearman, 0.001);
    assert_eq!(s.p_perm_pearson, 0.001);
    let t = correlation_summary(&x, &y, 2000, 999, 77).unwrap();
    assert_eq!(s, t);
}

#[test]
fn correlate_rejects_bad_input() {
    assert!(correlation_summary(&[1.0, 2.0, 3.0], &[1.0, 1.0, 1.0], 100, 100, 0).is_err());
    assert!(correlation_summary(&[1.0, 2.0], &[1.0, 2.0, 3.0], 100, 100, 0).is_err());
    assert!(correlation_summary(&[], &[], 100, 100, 0).is_err());
}
