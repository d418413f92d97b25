//! IK solvers behind one trait: classical (analytic, DLS) and neural (IKNets, TorchScript, upstream).
//! Every later stage — evaluation, simulation, attribution, bench — takes a `dyn IkSolver`.
pub mod analytic;
pub mod dls;
pub mod exact;
pub mod mc_dropout;
pub mod neural;
pub mod numerical;
pub mod reference;
pub mod refine;
pub mod registry;
pub mod ur_analytic;
pub mod yaw_planar_roll;

pub use analytic::AnalyticIk;
pub use dls::{DlsConfig, DlsIk};
pub use exact::ExactIk;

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

    /// `solve_batch`, checked to answer every pose (one solution each, in order).
    fn solve_all(&self, poses: &[Pose]) -> Result<Vec<IkSolution>> {
        let sols = self.solve_batch(poses)?;
        if sols.len() != poses.len() {
            return Err(crate::error::Error::Invalid(format!(
                "solver `{}` returned {} solutions for {} poses",
                self.name(),
                sols.len(),
                poses.len()
            )));
        }
        Ok(sols)
    }

    /// Whether the solver answers an episode's waypoints from the arm's start configuration
    /// ([`IkSolver::solve_path`]) rather than each pose on its own: the exact solver on every arm
    /// but the OpenManipulator-X (whose closed form keeps its preferred branch). Networks, DLS
    /// and user models are stateless: a pose in, joints out.
    fn follows_path(&self) -> bool {
        false
    }

    /// One episode's waypoint answers, the arm starting at `start`; by default each pose on its
    /// own (`solve_all`).
    fn solve_path(&self, _start: &Joints, poses: &[Pose]) -> Result<Vec<IkSolution>> {
        self.solve_all(poses)
    }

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
        self.solve_batch(&canonical_poses(raw)?)
    }
}

/// Raw 7-vectors (position, quaternion) → canonical poses (unit quaternion, w ≥ 0); a non-finite
/// or degenerate pose is an error naming its row.
pub fn canonical_poses<'a>(raw: impl IntoIterator<Item = &'a [f64; 7]>) -> Result<Vec<Pose>> {
    raw.into_iter()
        .enumerate()
        .map(|(i, r)| {
            CanonicalPose::from_array(r)
                .map(|c| c.pose)
                .map_err(|m| crate::error::Error::Pose(format!("row {i}: {m}")))
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Answers every batch with one solution fewer than asked.
    struct DropsOne;

    impl IkSolver for DropsOne {
        fn name(&self) -> String {
            "drops-one".into()
        }
        fn solve_batch(&self, poses: &[Pose]) -> Result<Vec<IkSolution>> {
            let one = IkSolution {
                joints: crate::kinematics::Joints::zeros(4),
                status: IkStatus::Unreachable,
            };
            Ok(vec![one; poses.len().saturating_sub(1)])
        }
    }

    #[test]
    fn canonical_poses_normalise_and_name_the_bad_row() {
        let raw = [
            [0.1, 0.0, 0.2, 0.0, 0.0, 0.0, -2.0],
            [0.1, f64::NAN, 0.2, 0.0, 0.0, 0.0, 1.0],
        ];
        let first = canonical_poses(&raw[..1]).unwrap();
        // (0, 0, 0, -2) normalised to w ≥ 0 is the identity rotation.
        assert_eq!(first[0].to_array(), [0.1, 0.0, 0.2, 0.0, 0.0, 0.0, 1.0]);
        let e = canonical_poses(&raw).unwrap_err().to_string();
        assert!(e.contains("row 1"), "{e}");
    }

    #[test]
    fn solve_all_rejects_a_short_answer() {
        let poses = canonical_poses(&[[0.1, 0.0, 0.2, 0.0, 0.0, 0.0, 1.0]; 3]).unwrap();
        assert_eq!(DropsOne.solve_batch(&poses).unwrap().len(), 2);
        let e = DropsOne.solve_all(&poses).unwrap_err().to_string();
        assert!(
            e.contains("drops-one") && e.contains("2 solutions for 3 poses"),
            "{e}"
        );
    }
}
