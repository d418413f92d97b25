//! Property tests (few cases, to keep the suite fast).

use proptest::prelude::*;

use crate::stats::{pearson, quantile, rank_average, spearman};

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    #[test]
    fn quantile_is_monotone_and_bounded(v in prop::collection::vec(-1e6f64..1e6, 1..40), a in 0.0f64..1.0, b in 0.0f64..1.0) {
        let (lo, hi) = if a <= b { (a, b) } else { (b, a) };
        let ql = quantile(&v, lo).unwrap();
        let qh = quantile(&v, hi).unwrap();
        prop_assert!(ql <= qh);
        let min = v.iter().cloned().fold(f64::INFINITY, f64::min);
        let max = v.iter().cloned().fold(f64::NEG_INFINITY, f64::max);
        prop_assert!(ql >= min && qh <= max);
    }

    #[test]
    fn ranks_sum_to_triangular(v in prop::collection::vec(-5i32..5, 1..40)) {
        let x: Vec<f64> = v.iter().map(|&i| i as f64).collect();
        let r = rank_average(&x).unwrap();
        let n = x.len() as f64;
        prop_assert!((r.iter().sum::<f64>() - n * (n + 1.0) / 2.0).abs() < 1e-9);
    }

    #[test]
    fn correlations_are_bounded_or_errors(v in prop::collection::vec((-1e3f64..1e3, -1e3f64..1e3), 2..30)) {
        let (x, y): (Vec<f64>, Vec<f64>) = v.into_iter().unzip();
        for r in [pearson(&x, &y), spearman(&x, &y)].into_iter().flatten() {
            prop_assert!((-1.0..=1.0).contains(&r));
        }
    }
}
