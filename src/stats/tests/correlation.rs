use super::close;
use crate::stats::{pearson, point_biserial, spearman, StatsError};

const X: [f64; 8] = [1.0, 2.0, 2.0, 3.0, 4.0, 4.0, 4.0, 5.0];
const Y: [f64; 8] = [2.0, 1.0, 3.0, 3.0, 5.0, 4.0, 6.0, 5.0];

#[test]
fn spearman_with_ties() {
    // scipy spearmanr(X, Y).statistic = 0.8510794409931051 (ties in both).
    close(spearman(&X, &Y).unwrap(), 0.851_079_440_993_105_1, 1e-14);
}

#[test]
fn pearson_value() {
    // scipy pearsonr(X, Y).statistic = 0.8361161327578966.
    close(pearson(&X, &Y).unwrap(), 0.836_116_132_757_896_6, 1e-14);
    // By hand: exact linear relations give ±1.
    close(
        pearson(&[1.0, 2.0, 3.0], &[6.0, 4.0, 2.0]).unwrap(),
        -1.0,
        1e-15,
    );
}

#[test]
fn point_biserial_value() {
    // scipy pointbiserialr([0,0,1,1,1,0,1], x) = 0.8356290217967334.
    let o = [false, false, true, true, true, false, true];
    let x = [1.0, 2.0, 3.5, 4.0, 2.5, 1.5, 5.0];
    close(
        point_biserial(&o, &x).unwrap(),
        0.835_629_021_796_733_4,
        1e-14,
    );
    assert!(matches!(
        point_biserial(&[true, true], &[1.0, 2.0]),
        Err(crate::Error::Stats(StatsError::Undefined(_)))
    ));
    assert!(matches!(
        point_biserial(&[], &[]),
        Err(crate::Error::Stats(StatsError::Empty))
    ));
}

#[test]
fn undefined_and_bad_input() {
    assert!(matches!(
        pearson(&[1.0, 2.0, 3.0], &[0.1, 0.1, 0.1]),
        Err(crate::Error::Stats(StatsError::Undefined(_)))
    ));
    assert!(matches!(
        spearman(&[5.0, 5.0, 5.0], &[1.0, 2.0, 3.0]),
        Err(crate::Error::Stats(StatsError::Undefined(_)))
    ));
    assert!(matches!(
        pearson(&[1.0, 2.0], &[1.0]),
        Err(crate::Error::Stats(StatsError::LengthMismatch {
            left: 2,
            right: 1
        }))
    ));
    assert!(matches!(
        pearson(&[1.0, f64::NAN], &[1.0, 2.0]),
        Err(crate::Error::Stats(StatsError::NonFinite { index: 1 }))
    ));
    assert!(pearson(&[1.0], &[1.0]).is_err());
}
