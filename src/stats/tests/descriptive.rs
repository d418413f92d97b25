use super::close;
use crate::stats::{mean, median, p5, p95, quantile, rank_average, sample_std, StatsError};

const A: [f64; 7] = [1.2, 3.4, 2.2, 5.1, 4.4, 0.3, 2.8];

#[test]
fn mean_and_std() {
    // numpy: mean = 2.7714285714285714, std(ddof=1) = 1.701679842307091.
    close(mean(&A).unwrap(), 2.771_428_571_428_571_4, 1e-14);
    close(sample_std(&A).unwrap(), 1.701_679_842_307_091, 1e-14);
}

#[test]
fn quantiles_type7() {
    // numpy default (linear): quantile(A, .3) = 2.0, median 2.8,
    // percentile 5 = 0.57, 95 = 4.89.
    // By hand for q=.3: sorted [0.3,1.2,2.2,2.8,3.4,4.4,5.1], h = 6·0.3 = 1.8,
    // 1.2 + 0.8·(2.2 - 1.2) = 2.0.
    close(quantile(&A, 0.3).unwrap(), 2.0, 1e-14);
    close(median(&A).unwrap(), 2.8, 0.0);
    close(p5(&A).unwrap(), 0.57, 1e-14);
    close(p95(&A).unwrap(), 4.89, 1e-14);
    close(median(&[4.0, 1.0, 3.0, 2.0]).unwrap(), 2.5, 0.0);
    assert_eq!(quantile(&A, 0.0).unwrap(), 0.3);
    assert_eq!(quantile(&A, 1.0).unwrap(), 5.1);
}

#[test]
fn ranks_with_ties() {
    // scipy rankdata([1,2,2,3,4,4,4,5]) = [1, 2.5, 2.5, 4, 6, 6, 6, 8].
    let r = rank_average(&[1.0, 2.0, 2.0, 3.0, 4.0, 4.0, 4.0, 5.0]).unwrap();
    assert_eq!(r, vec![1.0, 2.5, 2.5, 4.0, 6.0, 6.0, 6.0, 8.0]);
    assert_eq!(rank_average(&[3.0, 1.0, 2.0]).unwrap(), vec![3.0, 1.0, 2.0]);
}

#[test]
fn bad_input() {
    assert!(matches!(
        mean(&[]),
        Err(crate::Error::Stats(StatsError::Empty))
    ));
    assert!(matches!(
        mean(&[1.0, f64::NAN]),
        Err(crate::Error::Stats(StatsError::NonFinite { index: 1 }))
    ));
    assert!(matches!(
        sample_std(&[1.0]),
        Err(crate::Error::Stats(StatsError::TooFew { need: 2, got: 1 }))
    ));
    assert!(quantile(&A, 1.5).is_err());
    assert!(quantile(&A, f64::NAN).is_err());
    assert!(rank_average(&[f64::INFINITY]).is_err());
}
