use super::close;
use crate::stats::special::{ln_gamma, regularized_beta};
use crate::stats::{normal_cdf, normal_quantile, t_cdf, t_quantile, StatsError};

/// `(p, df, scipy t.ppf(p, df), tolerance)`.
const T_QUANTILES: [(f64, f64, f64, f64); 7] = [
    // Brief / scipy: t.ppf(0.975, 9) = 2.262157162798205, and its mirror image.
    (0.975, 9.0, 2.262_157_162_798_205, 1e-10),
    (0.025, 9.0, -2.262_157_162_798_205, 1e-10),
    (0.975, 2.5, 3.574_654_842_003_681_7, 1e-9),
    (0.001, 30.0, -3.385_184_866_829_305, 1e-9),
    (0.9, 1.0, 3.077_683_537_175_254_4, 1e-12),
    (0.95, 2.0, 2.919_985_580_353_724_2, 1e-12),
    (0.975, 1000.0, 1.962_339_080_826_408_3, 1e-9),
];

#[test]
fn t_quantile_matches_scipy() {
    for (p, df, want, tol) in T_QUANTILES {
        close(t_quantile(p, df).unwrap(), want, tol);
    }
    assert_eq!(t_quantile(0.5, 5.0).unwrap(), 0.0);
}

#[test]
fn t_cdf_values() {
    // scipy t.cdf(1.5, 7), t.cdf(-3.2, 4.5).
    close(t_cdf(1.5, 7.0).unwrap(), 0.911_350_756_505_015, 1e-12);
    close(t_cdf(-3.2, 4.5).unwrap(), 0.013_922_339_715_871_432, 1e-13);
}

#[test]
fn normal_values() {
    // scipy norm.ppf: (p, quantile, tolerance).
    for (p, want, tol) in [
        (0.975, 1.959_963_984_540_054, 1e-13),
        (1e-10, -6.361_340_902_404_056, 1e-11),
        (0.3, -0.524_400_512_708_040_9, 1e-13),
    ] {
        close(normal_quantile(p).unwrap(), want, tol);
    }
    // scipy norm.cdf.
    close(normal_cdf(1.0), 0.841_344_746_068_542_9, 1e-14);
    close(normal_cdf(0.1), 0.539_827_837_277_029, 1e-14);
    // Far tail: relative accuracy.
    close(normal_cdf(-8.0) / 6.220_960_574_271_74e-16, 1.0, 1e-10);
}

#[test]
fn gamma_and_beta() {
    // scipy gammaln, betainc.
    close(ln_gamma(4.5), 2.453_736_570_842_442_3, 1e-13);
    close(ln_gamma(0.3), 1.095_797_994_818_075_6, 1e-13);
    close(ln_gamma(100.0), 359.134_205_369_575_4, 1e-10);
    close(
        regularized_beta(2.5, 0.5, 0.3, 0.7),
        0.018_927_124_071_945_658,
        1e-14,
    );
}

#[test]
fn bad_arguments_error() {
    for (p, df) in [(1.0, 3.0), (0.5, 0.0), (f64::NAN, 3.0)] {
        let r = t_quantile(p, df);
        assert!(
            matches!(r, Err(crate::Error::Stats(StatsError::InvalidArgument(_)))),
            "t_quantile({p}, {df}): {r:?}"
        );
    }
    assert!(normal_quantile(0.0).is_err());
    assert!(t_cdf(f64::NAN, 3.0).is_err());
}
