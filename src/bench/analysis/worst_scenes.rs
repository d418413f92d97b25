//! A solver's worst scenes: the failures a reader should look at first, ranked the same way for
//! the report's tables and for the renders the bench draws of them.
use crate::schema::bench_scenes::BenchSceneRow;
use crate::schema::failure_attribution::failed;
use std::cmp::Ordering;

/// How bad a failed scene is: a diverged episode first, then a collision (deeper penetration
/// first), then a miss (larger final error first).
fn severity(a: &BenchSceneRow, b: &BenchSceneRow) -> Ordering {
    let (sa, sb) = (&a.scene, &b.scene);
    sb.diverged()
        .cmp(&sa.diverged())
        .then(sb.collided.cmp(&sa.collided))
        .then(if sa.collided && sb.collided {
            sb.max_penetration_mm.total_cmp(&sa.max_penetration_mm)
        } else {
            sb.final_error_mm.total_cmp(&sa.final_error_mm)
        })
        .then(sa.suite.name().cmp(sb.suite.name()))
        .then(sa.index.cmp(&sb.index))
}

/// Up to `n` failed rows of `rows` (one solver label's scenes), worst first; ties broken by
/// (suite, index) so the choice does not depend on row order.
pub fn worst<'a>(rows: &[&'a BenchSceneRow], n: usize) -> Vec<&'a BenchSceneRow> {
    let mut failures: Vec<&BenchSceneRow> = rows.iter().copied().filter(|r| failed(r)).collect();
    failures.sort_by(|a, b| severity(a, b));
    failures.truncate(n);
    failures
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sim::Suite;

    fn row(index: u64, success: bool, collided: bool, err: f64, pen: f64) -> BenchSceneRow {
        let mut r = BenchSceneRow::default();
        r.scene.suite = Suite::Static;
        r.scene.index = index;
        r.scene.success_5mm = success;
        r.scene.collided = collided;
        r.scene.final_error_mm = err;
        r.scene.max_penetration_mm = pen;
        r
    }

    #[test]
    fn collisions_rank_before_misses_and_successes_never_appear() {
        let rows = [
            row(0, true, false, 1.0, 0.0),
            row(1, false, false, 50.0, 0.0),
            row(2, false, true, 3.0, 0.4),
            row(3, false, true, 9.0, 1.2),
            row(4, false, false, 80.0, 0.0),
            row(5, false, false, 50.0, 0.0),
        ];
        let refs: Vec<&BenchSceneRow> = rows.iter().collect();
        let order: Vec<u64> = worst(&refs, 10).iter().map(|r| r.scene.index).collect();
        assert_eq!(order, [3, 2, 4, 1, 5]);
        let mut reversed = refs.clone();
        reversed.reverse();
        let again: Vec<u64> = worst(&reversed, 3).iter().map(|r| r.scene.index).collect();
        assert_eq!(again, [3, 2, 4], "the order of the rows does not matter");
    }
}
