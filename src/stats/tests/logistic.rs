use super::close;
use crate::stats::{logistic_regression, LogisticConfig, LogisticFit, StatsError};

/// The fit failed because an outcome class is perfectly separated.
#[track_caller]
fn assert_separation(r: &crate::Result<LogisticFit>) {
    assert!(
        matches!(
            r,
            Err(crate::Error::Stats(StatsError::PerfectSeparation { .. }))
        ),
        "{r:?}"
    );
}

/// The fit failed because the model is not identifiable (constant outcome or inputs).
#[track_caller]
fn assert_undefined(r: &crate::Result<LogisticFit>) {
    assert!(
        matches!(r, Err(crate::Error::Stats(StatsError::Undefined(_)))),
        "{r:?}"
    );
}

/// The "hours studied vs passed" example of the Wikipedia article
/// "Logistic regression", whose published fit is β₀ = -4.0777 (SE 1.7610),
/// β₁ = 1.5046 (SE 0.6287). Full-precision values below from scipy BFGS on
/// the log-likelihood polished by numpy Newton steps.
const HOURS: [f64; 20] = [
    0.5, 0.75, 1.0, 1.25, 1.5, 1.75, 1.75, 2.0, 2.25, 2.5, 2.75, 3.0, 3.25, 3.5, 4.0, 4.25, 4.5,
    4.75, 5.0, 5.5,
];
const PASS: [u8; 20] = [0, 0, 0, 0, 0, 0, 1, 0, 1, 0, 1, 0, 1, 0, 1, 1, 1, 1, 1, 1];

#[test]
fn known_coefficients() {
    let y: Vec<bool> = PASS.iter().map(|&v| v == 1).collect();
    let f = logistic_regression(&[&HOURS], &y, &LogisticConfig::default()).unwrap();
    close(f.coefficients[0], -4.077_713_431_087_631, 1e-8);
    close(f.coefficients[1], 1.504_645_428_373_333_5, 1e-8);
    close(f.std_errors[0], 1.760_994_314_156_469_7, 1e-7);
    close(f.std_errors[1], 0.628_720_845_945_385_2, 1e-7);
    close(f.deviance, 16.059_756_928_689_346, 1e-9);
    // Wald p-values from numpy: 2·norm.sf(|β/SE|) = 0.02058152, 0.01670281.
    close(f.p_values[0], 0.020_581_52, 1e-7);
    close(f.p_values[1], 0.016_702_81, 1e-7);
    // CI = β ± 1.959964·SE.
    close(
        f.ci_lower[1],
        1.504_645_428 - 1.959_963_985 * 0.628_720_846,
        1e-7,
    );
    assert!(f.iterations < 20);
}

#[test]
fn complete_separation_single_predictor() {
    let r = logistic_regression(
        &[&[1.0, 2.0, 3.0, 4.0]],
        &[false, false, true, true],
        &LogisticConfig::default(),
    );
    assert_separation(&r);
    let r = logistic_regression(
        &[&[1.0, 2.0, 2.0, 3.0]],
        &[false, false, true, true],
        &LogisticConfig::default(),
    );
    assert_separation(&r);
}

#[test]
fn separation_with_two_predictors_is_detected_in_iteration() {
    // x1 + x2 > 0 separates perfectly, neither predictor alone does.
    let x1 = [-1.0, 2.0, -3.0, 1.5, 0.5, -2.0, 3.0, -0.5];
    let x2 = [-0.5, -1.0, 4.0, -1.0, 1.0, 1.0, -2.5, -1.0];
    let y: Vec<bool> = x1.iter().zip(&x2).map(|(a, b)| a + b > 0.0).collect();
    let r = logistic_regression(&[&x1, &x2], &y, &LogisticConfig::default());
    assert_separation(&r);
}

#[test]
fn quasi_separation_with_two_predictors() {
    // x1 = 1 ⇒ always true; x1 = 0 mixed and x2 informative only there.
    let x1 = [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0, 1.0, 1.0, 1.0];
    let x2 = [0.3, 1.2, -0.7, 2.0, 0.1, -1.5, 0.4, -0.2, 1.1, 0.9];
    let y = [
        false, true, false, true, true, false, true, true, true, true,
    ];
    let r = logistic_regression(&[&x1, &x2], &y, &LogisticConfig::default());
    assert_separation(&r);
}

#[test]
fn degenerate_outcomes_and_inputs() {
    let x = [1.0, 2.0, 3.0, 4.0];
    for y in [[false; 4], [true; 4]] {
        let r = logistic_regression(&[&x], &y, &LogisticConfig::default());
        assert_undefined(&r);
    }
    let mixed = [false, true, false, true];
    assert!(matches!(
        logistic_regression(&[&[2.0; 4]], &mixed, &LogisticConfig::default()),
        Err(crate::Error::Stats(StatsError::Undefined(_)))
    ));
    assert!(logistic_regression(&[&[1.0, 2.0]], &mixed, &LogisticConfig::default()).is_err());
    assert!(logistic_regression(
        &[&[1.0, f64::NAN, 2.0, 3.0]],
        &mixed,
        &LogisticConfig::default()
    )
    .is_err());
    // Collinear predictors: singular information matrix.
    let x2: Vec<f64> = [1.0, 3.0, 2.0, 4.0].iter().map(|v| 2.0 * v).collect();
    let r = logistic_regression(
        &[&[1.0, 3.0, 2.0, 4.0], &x2],
        &[false, true, true, false],
        &LogisticConfig::default(),
    );
    assert_undefined(&r);
}
