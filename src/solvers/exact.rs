//! The exact solver the simulator's own machinery uses — scene generation, certificates, the
//! executor path a certificate reproduces, reachability of waypoints — and the solver the
//! benchmark's sanity rule names `reference`: the OpenManipulator-X's closed form for that arm
//! (results keep its name, `analytic`), else the robot's [`ReferenceIk`].
use super::analytic::AnalyticIk;
use super::numerical::NumericalConfig;
use super::reference::{ReferenceAnswer, ReferenceIk};
use super::{IkSolution, IkSolver, IkStatus};
use crate::error::Result;
use crate::kinematics::{ArmChain, Joints, Pose, SerialChain};
use crate::robot::RobotModel;

/// Redundant arms have a continuum of solutions; certificates look at the first this many
/// distinct ones the reference finds (in its deterministic start order).
pub const MAX_BRANCHES: usize = 16;

#[derive(Debug, Clone)]
pub enum ExactIk {
    /// The OpenManipulator-X's closed form (its preferred branch: nearest the zero configuration).
    Analytic(AnalyticIk),
    /// Any other chain: the branch nearest `preferred` (the zero configuration clamped into the
    /// limits), from the closed form where the chain has one, else the numerical reference.
    Reference {
        ik: Box<ReferenceIk>,
        chain: ArmChain,
        preferred: Joints,
    },
}

impl ExactIk {
    /// The exact solver of `chain` (built from `model`; `serial` is the same chain in general
    /// form, for the reference).
    pub fn new(model: &RobotModel, chain: &ArmChain, serial: SerialChain) -> Self {
        match AnalyticIk::new(chain.clone()) {
            Ok(ik) if chain.dof() == crate::kinematics::N_JOINTS => ExactIk::Analytic(ik),
            _ => ExactIk::Reference {
                ik: Box::new(ReferenceIk::new(model, serial, NumericalConfig::default())),
                preferred: chain.clamp(&chain.zeros()),
                chain: chain.clone(),
            },
        }
    }

    pub fn chain(&self) -> &ArmChain {
        match self {
            ExactIk::Analytic(ik) => ik.chain(),
            ExactIk::Reference { chain, .. } => chain,
        }
    }

    /// The closed form of the OpenManipulator-X, when that is what this is.
    pub fn analytic(&self) -> Option<&AnalyticIk> {
        match self {
            ExactIk::Analytic(ik) => Some(ik),
            ExactIk::Reference { .. } => None,
        }
    }

    /// One answer: `Ok` when it reaches the target, else `Unreachable` with a best effort
    /// within the limits.
    pub fn solve_one(&self, pose: &Pose) -> IkSolution {
        match self {
            ExactIk::Analytic(ik) => ik.solve_one(pose),
            ExactIk::Reference { ik, preferred, .. } => {
                solution(&ik.solve(pose, Some(&preferred[..])))
            }
        }
    }

    /// The answers along a path of `poses` the arm starts at `start` for: on the
    /// OpenManipulator-X each pose's own answer (as [`ExactIk::solve_one`], its preferred
    /// branch); on any other arm each pose's answer nearest the previous one (the start for the
    /// first), so the path stays on one branch (see [`ReferenceIk::solve_near`]). Every executor
    /// path of the exact solver (certificates, scene checks and its episodes) comes from here.
    pub fn solve_path(&self, start: &Joints, poses: &[Pose]) -> Vec<IkSolution> {
        match self {
            ExactIk::Analytic(ik) => poses.iter().map(|p| ik.solve_one(p)).collect(),
            ExactIk::Reference { ik, chain, .. } => {
                let mut seed = chain.clamp(start);
                poses
                    .iter()
                    .map(|p| {
                        let s = solution(&ik.solve_near(p, &seed[..]));
                        seed = s.joints;
                        s
                    })
                    .collect()
            }
        }
    }

    /// Whether this is the OpenManipulator-X's closed form (the paper's arm): the arm whose
    /// zoo, recording, planar protocol and pre-existing scenes the harness keeps.
    pub fn is_paper_arm(&self) -> bool {
        matches!(self, ExactIk::Analytic(_))
    }

    /// Distinct solutions within the limits (at most [`MAX_BRANCHES`] for a redundant arm).
    pub fn solve_all(&self, pose: &Pose) -> Vec<Joints> {
        match self {
            ExactIk::Analytic(ik) => ik.solve_all(pose),
            ExactIk::Reference { ik, .. } => ik
                .branches(pose)
                .iter()
                .take(MAX_BRANCHES)
                .map(|q| Joints::from_slice(q))
                .collect(),
        }
    }
}

/// The reference's answer as a solver's: `Ok` when it reaches the target, else `Unreachable`.
fn solution(a: &ReferenceAnswer) -> IkSolution {
    IkSolution {
        joints: Joints::from_slice(&a.joints),
        status: if a.solved {
            IkStatus::Ok
        } else {
            IkStatus::Unreachable
        },
    }
}

impl IkSolver for ExactIk {
    fn name(&self) -> String {
        match self {
            ExactIk::Analytic(_) => "analytic".into(),
            ExactIk::Reference { .. } => "reference".into(),
        }
    }

    fn inference_path(&self) -> String {
        match self {
            ExactIk::Analytic(ik) => ik.inference_path(),
            ExactIk::Reference { ik, .. } => format!("f64 {}", ik.method()),
        }
    }

    fn solve_batch(&self, poses: &[Pose]) -> Result<Vec<IkSolution>> {
        use rayon::prelude::*;
        match self {
            ExactIk::Analytic(ik) => ik.solve_batch(poses),
            ExactIk::Reference { .. } => Ok(poses.par_iter().map(|p| self.solve_one(p)).collect()),
        }
    }

    fn follows_path(&self) -> bool {
        !self.is_paper_arm()
    }

    fn solve_path(&self, start: &Joints, poses: &[Pose]) -> Result<Vec<IkSolution>> {
        Ok(ExactIk::solve_path(self, start, poses))
    }
}
