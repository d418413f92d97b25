use super::{close, normals};
use crate::stats::{
    bootstrap_ci, bootstrap_ci_correlation, bootstrap_ci_mean, BootstrapConfig, CorrelationMethod,
    StatsError,
};

#[test]
fn mean_ci_contains_truth_and_has_normal_width() {
    // 2,000 N(3, 1) draws: the 95 % CI must contain 3, and its width must be
    // close to the normal-theory 2·1.96/√2000 ≈ 0.0877 (by hand).
    let x: Vec<f64> = normals(2000, 11).iter().map(|z| 3.0 + z).collect();
    let ci = bootstrap_ci_mean(&x, &BootstrapConfig::with_seed(5)).unwrap();
    assert!(ci.lower < 3.0 && 3.0 < ci.upper, "{ci:?}");
    assert!(ci.lower < ci.estimate && ci.estimate < ci.upper);
    let width = ci.upper - ci.lower;
    assert!((width - 0.0877).abs() < 0.012, "width {width}");
    assert_eq!(ci.n_resamples, 2000);
    assert_eq!(ci.n_valid, 2000);
}

#[test]
fn reproducible_bit_for_bit() {
    let x = normals(300, 1);
    let cfg = BootstrapConfig::with_seed(42);
    let a = bootstrap_ci_mean(&x, &cfg).unwrap();
    let b = bootstrap_ci_mean(&x, &cfg).unwrap();
    assert_eq!(a.lower.to_bits(), b.lower.to_bits());
    assert_eq!(a.upper.to_bits(), b.upper.to_bits());
    let c = bootstrap_ci_mean(&x, &BootstrapConfig::with_seed(43)).unwrap();
    assert_ne!(a.lower.to_bits(), c.lower.to_bits());
}

#[test]
fn correlation_ci_contains_truth() {
    // y = 0.6x + 0.8e with x, e iid N(0,1) ⇒ Pearson ρ = 0.6 (by hand).
    let x = normals(2000, 21);
    let e = normals(2000, 22);
    let y: Vec<f64> = x.iter().zip(&e).map(|(a, b)| 0.6 * a + 0.8 * b).collect();
    // Spearman of a bivariate normal: (6/π) asin(ρ/2) = 0.5821 (by hand).
    for (method, truth) in [
        (CorrelationMethod::Pearson, 0.6),
        (CorrelationMethod::Spearman, 0.5821),
    ] {
        let ci = bootstrap_ci_correlation(&x, &y, method, &BootstrapConfig::with_seed(3)).unwrap();
        assert!(ci.lower < truth && truth < ci.upper, "{method:?}: {ci:?}");
    }
}

#[test]
fn closure_statistic_and_invalid_replicates() {
    // Median via closure on a sample whose median is exactly 2 (by hand).
    let x = [1.0, 2.0, 2.0, 2.0, 3.0];
    let cfg = BootstrapConfig {
        n_resamples: 500,
        level: 0.9,
        seed: 7,
    };
    let med = |s: &[f64]| crate::stats::median(s).unwrap_or(f64::NAN);
    let ci = bootstrap_ci(&x, med, &cfg).unwrap();
    close(ci.estimate, 2.0, 0.0);
    assert!(ci.lower <= 2.0 && ci.upper >= 2.0);
    // With n = 3, many resamples are constant: they are dropped, not fatal.
    let r = bootstrap_ci_correlation(
        &[1.0, 2.0, 3.0],
        &[1.0, 3.0, 2.0],
        CorrelationMethod::Pearson,
        &cfg,
    )
    .unwrap();
    assert!(r.n_valid < r.n_resamples && r.n_valid > 0);
}

#[test]
fn bad_config_and_input() {
    let x = [1.0, 2.0, 3.0];
    let zero = BootstrapConfig {
        n_resamples: 0,
        ..BootstrapConfig::default()
    };
    assert!(matches!(
        bootstrap_ci_mean(&x, &zero),
        Err(crate::Error::Stats(StatsError::InvalidArgument(_)))
    ));
    let bad_level = BootstrapConfig {
        level: 1.0,
        ..BootstrapConfig::default()
    };
    assert!(bootstrap_ci_mean(&x, &bad_level).is_err());
    assert!(matches!(
        bootstrap_ci_mean(&[], &BootstrapConfig::default()),
        Err(crate::Error::Stats(StatsError::Empty))
    ));
    assert!(matches!(
        bootstrap_ci_correlation(
            &x,
            &[1.0, 1.0, 1.0],
            CorrelationMethod::Spearman,
            &BootstrapConfig::default()
        ),
        Err(crate::Error::Stats(StatsError::Undefined(_)))
    ));
}
