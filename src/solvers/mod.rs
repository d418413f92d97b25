//! IK solvers behind one trait: classical (analytic, DLS) and neural (IKNets, TorchScript, upstream).
//! Every later stage — evaluation, simulation, attribution, bench — takes a `dyn IkSolver`.
pub mod analytic;
pub mod dls;
pub mod mc_dropout;
pub mod neural;
pub mod refine;
pub mod registry;

pub use analytic::AnalyticIk;
pub use dls::{DlsConfig, DlsIk};

use crate::error::Result;
use crate::kinematics::{CanonicalPose, Joints, Pose};

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum IkStatus {
    Ok,
    /// The target is outside the workspace or needs joints outside their limits.
    Unreachable,
    /// A numerical solver stopped before reaching its tolerance.
    NotConverged,
}

impl IkStatus {
    pub fn as_str(&self) -> &'static str {
        match self {
            IkStatus::Ok => "ok",
            IkStatus::Unreachable => "unreachable",
            IkStatus::NotConverged => "not_converged",
        }
    }
}

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct IkSolution {
    /// Always finite: for a failed solve, the solver's best effort (within the joint limits).
    pub joints: Joints,
    pub status: IkStatus,
}

/// pose batch [N,7] → joints [N,4]. Poses arrive canonicalised (unit quaternion, w ≥ 0).
pub trait IkSolver: Send + Sync {
    fn name(&self) -> String;
    fn solve_batch(&self, poses: &[Pose]) -> Result<Vec<IkSolution>>;

    /// Which code computes the solutions (reported with every timing, since latency depends
    /// on it): e.g. `f64 closed form`, `folded f32 (avx512)`, `libtorch eval mode`.
    fn inference_path(&self) -> String {
        "f64 (native Rust)".into()
    }

    /// d joint_j / d input_i for each pose, row-major [N × 4 × 7], for solvers that are
    /// differentiable (neural networks through autograd); `None` for the others.
    fn jacobian(&self, _poses: &[[f64; 7]]) -> Option<Result<Vec<f64>>> {
        None
    }

    /// Canonicalises raw 7-vectors first; a non-finite or degenerate pose is an error naming its row.
    fn solve_raw(&self, raw: &[[f64; 7]]) -> Result<Vec<IkSolution>> {
        let poses = raw
            .iter()
            .enumerate()
            .map(|(i, r)| {
                CanonicalPose::from_array(r)
                    .map(|c| c.pose)
                    .map_err(|m| crate::error::Error::Pose(format!("row {i}: {m}")))
            })
            .collect::<Result<Vec<_>>>()?;
        self.solve_batch(&poses)
    }
}
