//! Ranking with average ties.

use crate::stats::validate;
use crate::stats::Result;

/// 1-based ranks where tied values share the average of the ranks they span
/// (scipy `rankdata(method="average")`, R `rank(ties="average")`).
/// Example: [10, 20, 20, 30] → [1, 2.5, 2.5, 4].
pub fn rank_average(x: &[f64]) -> Result<Vec<f64>> {
    validate::finite_nonempty(x)?;
    let mut order: Vec<usize> = (0..x.len()).collect();
    order.sort_by(|&a, &b| x[a].total_cmp(&x[b]));
    let mut ranks = vec![0.0; x.len()];
    let mut i = 0;
    while i < order.len() {
        let mut j = i;
        // `==` rather than total_cmp so that -0.0 and 0.0 count as a tie.
        while j + 1 < order.len() && x[order[j + 1]] == x[order[i]] {
            j += 1;
        }
        // Positions i..=j (0-based) hold ranks i+1..=j+1; their mean:
        let avg = (i + j) as f64 / 2.0 + 1.0;
        for &k in &order[i..=j] {
            ranks[k] = avg;
        }
        i = j + 1;
    }
    Ok(ranks)
}
