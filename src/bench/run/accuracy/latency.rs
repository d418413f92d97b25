//! Latency of each accuracy-stage solver (`bench::run::accuracy::latency`) at batch 1 and batch 1024 (wall clock, machine
//! dependent: kept in `accuracy_latency.csv`, apart from the byte-reproducible `accuracy.csv`).
//! It sits beside the accuracy table so that a `+refine` or `+mc<N>` variant's gain in error can
//! be read against its cost over the raw network.
use super::document::{Block, Table};
use crate::error::Result;
use crate::kinematics::{CanonicalPose, Pose};
use crate::schema::accuracy::LatencyRow;
use crate::solvers::IkSolver;
use std::time::Instant;

/// The two batch sizes reported: one pose per call (a controller loop) and a large batch.
pub const LATENCY_BATCHES: [usize; 2] = [1, 1024];
/// Each timing round runs at least this long; the best of [`ROUNDS`] rounds is reported.
const MIN_ROUND_SECONDS: f64 = 0.02;
const ROUNDS: usize = 3;

const LATENCY_COLUMNS: &str =
    "solver | µs/pose at batch 1 | µs/pose at batch 1024 | inference path";

/// Best-of-rounds wall time per pose (µs) of solving `poses` in calls of `batch` poses.
fn us_per_pose(solver: &dyn IkSolver, poses: &[Pose], batch: usize) -> Result<f64> {
    let calls: Vec<&[Pose]> = poses.chunks(batch).filter(|c| c.len() == batch).collect();
    let mut reps = 1usize;
    let mut best = f64::INFINITY;
    let mut rounds = 0;
    while rounds < ROUNDS {
        let t = Instant::now();
        for r in 0..reps {
            solver.solve_batch(calls[r % calls.len()])?;
        }
        let seconds = t.elapsed().as_secs_f64();
        if seconds < MIN_ROUND_SECONDS && reps < 1 << 20 {
            reps *= 2;
            continue;
        }
        best = best.min(seconds * 1e6 / (reps * batch) as f64);
        rounds += 1;
    }
    Ok(best)
}

/// Latency rows for `solvers`, timed on `poses` (raw rows of an evaluation set, cycled to fill
/// the large batch when there are fewer).
pub fn measure(solvers: &[Box<dyn IkSolver>], poses: &[[f64; 7]]) -> Result<Vec<LatencyRow>> {
    let [small, large] = LATENCY_BATCHES;
    let poses: Vec<Pose> = poses
        .iter()
        .cycle()
        .take(large)
        .map(|p| CanonicalPose::from_array(p).map(|c| c.pose))
        .collect::<std::result::Result<_, _>>()
        .map_err(|m| crate::error::Error::Pose(format!("latency poses: {m}")))?;
    if poses.len() < large {
        return Err(crate::error::Error::Invalid(
            "latency needs at least one pose".into(),
        ));
    }
    solvers
        .iter()
        .map(|s| {
            Ok(LatencyRow {
                solver: s.name(),
                us_per_pose_batch_1: us_per_pose(s.as_ref(), &poses[..large], small)?,
                us_per_pose_batch_1024: us_per_pose(s.as_ref(), &poses[..large], large)?,
                inference_path: s.inference_path(),
            })
        })
        .collect()
}

/// The accuracy-stage latency table, in the report's machine-dependent latency section (not in
/// `accuracy.md`, which stays byte-identical across runs and shards).
pub fn blocks(rows: &[LatencyRow]) -> Vec<Block> {
    let t = Table::with_columns(LATENCY_COLUMNS).with_rows(rows, |r| {
        vec![
            r.solver.clone(),
            format!("{:.3}", r.us_per_pose_batch_1),
            format!("{:.3}", r.us_per_pose_batch_1024),
            r.inference_path.clone(),
        ]
    });
    vec![
        Block::Heading(2, "Latency (wall clock, machine dependent)".into()),
        Block::Paragraph(
            "Best of three timing rounds per solver on the synthetic test poses, one thread \
per call as the solver runs it. +refine = the solver's joints polished by DLS steps on the exact \
FK; +mc<N> = the mean of N seeded dropout masks (eval mode is the plain row)."
                .into(),
        ),
        Block::Table(t),
    ]
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::kinematics::ArmChain;
    use crate::robot::default_robot;
    use crate::solvers::registry::resolve;

    #[test]
    fn latency_rows_cover_both_batches_and_refuse_too_few_poses() {
        let chain = ArmChain::from_model(&default_robot().unwrap(), 0.0).unwrap();
        let poses: Vec<[f64; 7]> = crate::datasets::generate(&chain, 300, 3)
            .iter()
            .map(|r| r.pose)
            .collect();
        let solvers = vec![resolve("analytic", &chain).unwrap()];
        let rows = measure(&solvers, &poses).unwrap();
        assert_eq!(rows.len(), 1);
        assert_eq!(rows[0].solver, "analytic");
        assert!(rows[0].us_per_pose_batch_1 > 0.0 && rows[0].us_per_pose_batch_1.is_finite());
        assert!(rows[0].us_per_pose_batch_1024 > 0.0);
        assert!(measure(&solvers, &[]).is_err());
        let md = crate::bench::report::document::to_markdown(&blocks(&rows));
        assert!(md.contains("| analytic |"), "{md}");
    }
}
