//! Accuracy and latency of any `IkSolver` on a pose–joint dataset: per-joint MAE, end-effector
//! position error through FK, orientation error, joint-limit violations, failures, latency.
use crate::datasets::DatasetRow;
use crate::error::{Error, Result};
use crate::kinematics::{ArmChain, Joints};
use crate::solvers::{canonical_poses, IkSolver, IkStatus};
use serde::Serialize;
use std::time::Instant;

#[derive(Debug, Clone, Serialize)]
pub struct ErrorSummary {
    pub mean: f64,
    pub median: f64,
    pub p95: f64,
    pub max: f64,
}

impl ErrorSummary {
    fn of(values: &[f64]) -> ErrorSummary {
        let q = |p| crate::stats::quantile(values, p).unwrap_or(f64::NAN);
        ErrorSummary {
            mean: crate::stats::mean(values).unwrap_or(f64::NAN),
            median: q(0.5),
            p95: q(0.95),
            max: values.iter().cloned().fold(f64::NAN, f64::max),
        }
    }
}

#[derive(Debug, Clone, Serialize)]
pub struct EvalReport {
    pub solver: String,
    pub rows: usize,
    /// Mean absolute error per joint against the dataset's joints (one per chain joint).
    pub joint_mae_rad: Joints,
    pub position_error_mm: ErrorSummary,
    pub orientation_error_deg: ErrorSummary,
    /// Share of predictions with at least one joint outside its limits (%).
    pub limit_violation_pct: f64,
    /// Rows whose solver status is not `ok` (unreachable / not converged).
    pub failures: usize,
    /// Wall time of one batched call over all rows, per row (µs).
    pub latency_us_per_pose_batched: f64,
}

/// Evaluates `solver` on `rows` (poses canonicalised first; a bad pose is an error naming its row).
pub fn evaluate(
    solver: &dyn IkSolver,
    chain: &ArmChain,
    rows: &[DatasetRow],
) -> Result<EvalReport> {
    if rows.is_empty() {
        return Err(Error::Invalid("evaluation needs at least one row".into()));
    }
    let poses = canonical_poses(rows.iter().map(|r| &r.pose))?;
    let t0 = Instant::now();
    let sols = solver.solve_all(&poses)?;
    let elapsed = t0.elapsed().as_secs_f64();
    let mut mae = Joints::zeros(chain.dof());
    let mut pos = Vec::with_capacity(rows.len());
    let mut ori = Vec::with_capacity(rows.len());
    let mut violations = 0;
    let mut failures = 0;
    for ((row, pose), sol) in rows.iter().zip(&poses).zip(&sols) {
        for (m, (a, b)) in mae.iter_mut().zip(sol.joints.iter().zip(&row.joints)) {
            *m += (a - b).abs() / rows.len() as f64;
        }
        let (dp, dq) = chain.fk(&sol.joints).error_to(pose);
        pos.push(dp * 1e3);
        ori.push(dq.to_degrees());
        violations += (!chain.within_limits(&sol.joints, 1e-9)) as usize;
        failures += (sol.status != IkStatus::Ok) as usize;
    }
    Ok(EvalReport {
        solver: solver.name(),
        rows: rows.len(),
        joint_mae_rad: mae,
        position_error_mm: ErrorSummary::of(&pos),
        orientation_error_deg: ErrorSummary::of(&ori),
        limit_violation_pct: 100.0 * violations as f64 / rows.len() as f64,
        failures,
        latency_us_per_pose_batched: elapsed * 1e6 / rows.len() as f64,
    })
}

impl EvalReport {
    pub fn to_text(&self, label: &str) -> String {
        format!(
            "{label}: {} on {} rows\n  joint MAE (rad): {}\n  position error (mm): mean {:.3}, median {:.3}, p95 {:.3}, max {:.3}\n  orientation error (deg): mean {:.3}, median {:.3}, p95 {:.3}, max {:.3}\n  joint-limit violations: {:.2}%   failures: {}   latency: {:.3} µs/pose (batched)",
            self.solver,
            self.rows,
            self.joint_mae_rad
                .iter()
                .map(|m| format!("{m:.4}"))
                .collect::<Vec<_>>()
                .join(" "),
            self.position_error_mm.mean,
            self.position_error_mm.median,
            self.position_error_mm.p95,
            self.position_error_mm.max,
            self.orientation_error_deg.mean,
            self.orientation_error_deg.median,
            self.orientation_error_deg.p95,
            self.orientation_error_deg.max,
            self.limit_violation_pct,
            self.failures,
            self.latency_us_per_pose_batched
        )
    }
}
