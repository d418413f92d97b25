//! Local attribution balance per scene: exact interventional Shapley values (2⁷ coalitions, no
//! estimator error) against a small fixed seeded background, summarised by the balance statistics
//! — at the scene's target pose, and averaged over a few evenly spaced waypoints of the plan the
//! simulator actually sends to the solver (what was executed, not only where it ended).
//!
//! Cost control (the stage must stay a small part of the bench): scenes are subsampled by index
//! (`stride`), the same scenes for every solver so within-scene comparisons stay paired, and the
//! baselines (analytic, DLS), which are references only in the balance study, are subsampled far
//! more (`baseline_stride`) and get no path value.
use crate::error::{Context, Result};
use crate::explain::explain_points;
use crate::kinematics::ArmChain;
use crate::schema::bench_scenes::{LocalBalanceColumns, SolverKind};
use crate::sim::runner::plan_waypoints;
use crate::sim::Scene;
use crate::solvers::{ExactIk, IkSolver};
use crate::xai::PoseBalance;
use crate::xai::{self, solver_model::SolverModel};
use rayon::prelude::*;

/// How the per-scene local balance is computed (see the module note).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LocalPlan {
    /// Background rows of the exact Shapley values.
    pub background: usize,
    /// Waypoints averaged for the path value (evenly spaced, the last one the target); 0 = none.
    pub path_points: usize,
    /// Waypoints of the simulator's plan (`SimConfig::waypoints`), so the poses are the ones sent.
    pub sim_waypoints: usize,
    /// Every `stride`-th scene (by index) gets a local balance; the rest are empty.
    pub stride: u64,
    /// The same for the baselines (analytic, DLS), target pose only; 0 = never.
    pub baseline_stride: u64,
    pub seed: u64,
}

/// The indices (into the plan of `k` waypoints) of `points` evenly spaced waypoints ending at the
/// target: k·j/points − 1 for j = 1..=points.
pub fn path_indices(k: usize, points: usize) -> Vec<usize> {
    let points = points.min(k);
    (1..=points).map(|j| (k * j).div_ceil(points) - 1).collect()
}

/// Every scene's local balance columns (empty where the plan skips the scene).
pub fn local_balances(
    solver: &dyn IkSolver,
    exact: &ExactIk,
    scenes: &[Scene],
    plan: &LocalPlan,
) -> Result<Vec<LocalBalanceColumns>> {
    let chain = exact.chain();
    let baseline = SolverKind::of(&solver.name()).is_baseline();
    let (stride, path_points) = if baseline {
        (plan.baseline_stride, 0)
    } else {
        (plan.stride, plan.path_points)
    };
    let picked: Vec<&Scene> = scenes
        .iter()
        .filter(|s| stride > 0 && s.index % stride == 0)
        .collect();
    // Per picked scene: the path poses (the target last) — or the target alone.
    let idx = path_indices(plan.sim_waypoints.max(1), path_points);
    let poses: Vec<Vec<f64>> = picked
        .par_iter()
        .map(|s| {
            if idx.is_empty() {
                return s.target.to_array().to_vec();
            }
            let wp = plan_waypoints(exact, s, plan.sim_waypoints);
            let mut v: Vec<f64> = idx.iter().flat_map(|&i| wp[i].to_array()).collect();
            // The plan's last waypoint is the target; use it exactly.
            let n = v.len();
            v[n - 7..].copy_from_slice(&s.target.to_array());
            v
        })
        .collect();
    let per_scene = poses.first().map_or(1, |p| p.len() / 7);
    let xs: Vec<f64> = poses.concat();
    let b = local_balances_at(solver, chain, &xs, plan.background, plan.seed)?;
    let mut out = vec![LocalBalanceColumns::empty(); scenes.len()];
    let mut chunks = b.chunks(per_scene);
    for (slot, s) in out.iter_mut().zip(scenes) {
        if !(stride > 0 && s.index % stride == 0) {
            continue;
        }
        let Some(c) = chunks.next() else { break };
        let target = c[c.len() - 1];
        let path = (!idx.is_empty()).then(|| mean_balance(c));
        *slot = LocalBalanceColumns::new(&target, path.as_ref());
    }
    Ok(out)
}

/// The mean of several poses' balances (NaN when any pose has none).
fn mean_balance(b: &[PoseBalance]) -> PoseBalance {
    let n = b.len() as f64;
    let avg = |f: fn(&PoseBalance) -> f64| b.iter().map(f).sum::<f64>() / n;
    let mut shares = [0.0; 7];
    for (i, s) in shares.iter_mut().enumerate() {
        *s = b.iter().map(|p| p.shares[i]).sum::<f64>() / n;
    }
    PoseBalance {
        entropy: avg(|p| p.entropy),
        gini: avg(|p| p.gini),
        max_share: avg(|p| p.max_share),
        position_share: avg(|p| p.position_share),
        shares,
    }
}

/// The local balance at each pose of `xs` (7 values per pose), against `background` seeded rows.
pub fn local_balances_at(
    solver: &dyn IkSolver,
    chain: &ArmChain,
    xs: &[f64],
    background: usize,
    seed: u64,
) -> Result<Vec<PoseBalance>> {
    if xs.is_empty() {
        return Ok(Vec::new());
    }
    let (bg, _) = explain_points(chain, background, 1, seed ^ 0x10ca1);
    let model = SolverModel {
        solver,
        joints: chain.dof(),
    };
    let ex = xai::exact_shapley_many(&model, xs, &bg).context("local attribution")?;
    Ok(ex.iter().map(pose_balance).collect())
}

fn pose_balance(e: &xai::ShapleyExplanation) -> PoseBalance {
    let Ok(m) = xai::importance::abs_phi_matrix(e) else {
        return PoseBalance::NAN;
    };
    let totals: Vec<f64> = (0..e.n_inputs)
        .map(|i| (0..e.n_outputs).map(|j| e.phi(i, j).abs()).sum())
        .collect();
    match (xai::balance_matrix(&m), xai::balance::shares(&totals)) {
        (Ok(b), Ok(p)) => PoseBalance {
            entropy: b.overall.entropy,
            gini: b.overall.gini,
            max_share: b.overall.max_share,
            position_share: b.overall.position_share,
            shares: p.try_into().unwrap_or([f64::NAN; 7]),
        },
        // A solver whose output does not move at all around this pose has no balance.
        _ => PoseBalance::NAN,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn path_indices_are_evenly_spaced_and_end_at_the_target() {
        assert_eq!(path_indices(20, 4), vec![4, 9, 14, 19]);
        assert_eq!(path_indices(10, 4), vec![2, 4, 7, 9]);
        assert_eq!(path_indices(3, 4), vec![0, 1, 2]);
        assert_eq!(path_indices(20, 1), vec![19]);
        assert!(path_indices(20, 0).is_empty());
    }
}
