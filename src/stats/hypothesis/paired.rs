//! Paired comparisons of binary outcomes on the same scenes: the exact McNemar test and Holm's
//! step-down correction for a family of tests.
use crate::stats::validate::err;
use crate::stats::{Result, StatsError};

/// The discordant counts of two paired binary outcomes: `only_a` = A succeeded and B failed,
/// `only_b` = the reverse.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Discordant {
    pub only_a: u64,
    pub only_b: u64,
}

impl Discordant {
    /// Counts the discordant pairs; the slices are paired element by element.
    pub fn count(a: &[bool], b: &[bool]) -> Result<Self> {
        if a.len() != b.len() {
            return err(StatsError::LengthMismatch {
                left: a.len(),
                right: b.len(),
            });
        }
        let only_a = a.iter().zip(b).filter(|(x, y)| **x && !**y).count() as u64;
        let only_b = a.iter().zip(b).filter(|(x, y)| !**x && **y).count() as u64;
        Ok(Discordant { only_a, only_b })
    }
}

/// Exact two-sided McNemar p-value: under H0 the discordant pairs split Binomial(n, ½);
/// p = min(1, 2 · P(X ≤ min(b, c))). No discordant pair gives p = 1.
pub fn mcnemar_exact(d: Discordant) -> f64 {
    let n = d.only_a + d.only_b;
    if n == 0 {
        return 1.0;
    }
    let k = d.only_a.min(d.only_b);
    // Sum C(n, i) / 2^n for i ≤ k in log space (n can be thousands).
    let ln_half_n = n as f64 * std::f64::consts::LN_2;
    let mut ln_choose = 0.0; // ln C(n, 0)
    let mut tail = 0.0;
    for i in 0..=k {
        if i > 0 {
            ln_choose += ((n - i + 1) as f64).ln() - (i as f64).ln();
        }
        tail += (ln_choose - ln_half_n).exp();
    }
    (2.0 * tail).min(1.0)
}

/// Holm's step-down adjusted p-values (same order as the input): the i-th smallest p is
/// multiplied by (m − i), made monotone, capped at 1. Controls the family-wise error rate.
pub fn holm_adjust(p: &[f64]) -> Result<Vec<f64>> {
    let order = crate::stats::hypothesis::multiplicity::ascending_order(p)?;
    let m = p.len();
    let mut adjusted = vec![0.0; m];
    let mut running: f64 = 0.0;
    for (rank, &i) in order.iter().enumerate() {
        running = running.max(((m - rank) as f64 * p[i]).min(1.0));
        adjusted[i] = running;
    }
    Ok(adjusted)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn mcnemar_matches_the_binomial_tail_by_hand() {
        // b = 1, c = 9: 2 · (C(10,0) + C(10,1)) / 2^10 = 22 / 1024.
        let p = mcnemar_exact(Discordant {
            only_a: 1,
            only_b: 9,
        });
        assert!((p - 22.0 / 1024.0).abs() < 1e-15, "{p}");
        // Symmetric in the two solvers, 1 when balanced or without discordant pairs.
        assert_eq!(
            p,
            mcnemar_exact(Discordant {
                only_a: 9,
                only_b: 1
            })
        );
        assert_eq!(
            mcnemar_exact(Discordant {
                only_a: 5,
                only_b: 5
            }),
            1.0
        );
        assert_eq!(
            mcnemar_exact(Discordant {
                only_a: 0,
                only_b: 0
            }),
            1.0
        );
        // scipy.stats.binomtest(0, 20).pvalue = 2 / 2^20.
        let p = mcnemar_exact(Discordant {
            only_a: 0,
            only_b: 20,
        });
        assert!((p - 2.0f64.powi(-19)).abs() < 1e-20);
        // Large n stays finite and tiny.
        let p = mcnemar_exact(Discordant {
            only_a: 100,
            only_b: 1900,
        });
        assert!(p > 0.0 && p < 1e-300 || p == 0.0);
    }

    #[test]
    fn discordant_pairs_are_counted_pairwise() {
        let a = [true, true, false, false, true];
        let b = [true, false, true, false, false];
        assert_eq!(
            Discordant::count(&a, &b).unwrap(),
            Discordant {
                only_a: 2,
                only_b: 1
            }
        );
        assert!(Discordant::count(&a, &b[..3]).is_err());
    }

    #[test]
    fn holm_matches_a_worked_example() {
        // p = (0.01, 0.04, 0.03, 0.005): sorted 0.005·4 = 0.02, 0.01·3 = 0.03, 0.03·2 = 0.06,
        // 0.04·1 = 0.04 → monotone 0.06.
        let adj = holm_adjust(&[0.01, 0.04, 0.03, 0.005]).unwrap();
        let want = [0.03, 0.06, 0.06, 0.02];
        for (a, w) in adj.iter().zip(want) {
            assert!((a - w).abs() < 1e-12, "{adj:?}");
        }
        assert_eq!(holm_adjust(&[0.9, 0.8]).unwrap(), vec![1.0, 1.0]);
        assert!(holm_adjust(&[f64::NAN]).is_err());
    }
}
