//! The reference (exact) solver of any chain, under one name: the closed form where the chain
//! has one — the OpenManipulator-X's, a Universal Robots arm's, a yaw + planar + roll arm's (the
//! SO-101) — else the numerical reference.
//! Each closed form is chosen only when it reproduces the chain's own FK (see their `new`), and
//! the numerical reference answers any target the closed form leaves unsolved.
use super::analytic::AnalyticIk;
use super::numerical::{NumericalConfig, NumericalIk};
use super::ur_analytic::{UrAnalytic, UR5_DH};
use super::yaw_planar_roll::YawPlanarRoll;
use crate::kinematics::{ArmChain, Pose, SerialChain};
use crate::robot::RobotModel;

#[derive(Debug, Clone)]
enum ClosedForm {
    OpenManipulatorX(Box<AnalyticIk>),
    UniversalRobots(Box<UrAnalytic>),
    YawPlanarRoll(Box<YawPlanarRoll>),
}

#[derive(Debug, Clone)]
pub struct ReferenceIk {
    closed_form: Option<ClosedForm>,
    numerical: NumericalIk,
}

impl ReferenceIk {
    /// `chain` must have been built from `model`.
    pub fn new(model: &RobotModel, chain: SerialChain, config: NumericalConfig) -> Self {
        let closed_form = omx_closed_form(model, &chain)
            .map(|ik| ClosedForm::OpenManipulatorX(Box::new(ik)))
            .or_else(|| {
                UrAnalytic::new(&chain, UR5_DH).map(|ik| ClosedForm::UniversalRobots(Box::new(ik)))
            })
            .or_else(|| {
                YawPlanarRoll::new(&chain).map(|ik| ClosedForm::YawPlanarRoll(Box::new(ik)))
            });
        ReferenceIk {
            closed_form,
            numerical: NumericalIk::new(chain, config),
        }
    }

    pub fn chain(&self) -> &SerialChain {
        self.numerical.chain()
    }

    /// What computes the answers (reported beside every number the reference produces).
    pub fn method(&self) -> &'static str {
        match self.closed_form {
            Some(ClosedForm::OpenManipulatorX(_)) => "closed form (OpenManipulator-X, 4 branches)",
            Some(ClosedForm::UniversalRobots(_)) => "closed form (UR DH, 8 branches)",
            Some(ClosedForm::YawPlanarRoll(_)) => {
                "closed form (yaw + planar 3-link + roll, 4 branches, numerically polished)"
            }
            None => "numerical (multi-start Levenberg-Marquardt)",
        }
    }

    /// Every distinct solution within the limits: the closed form's branches, or the numerical
    /// reference's when there is no closed form or it finds none.
    pub fn branches(&self, target: &Pose) -> Vec<Vec<f64>> {
        let closed = self.closed_branches(target);
        if closed.is_empty() {
            self.numerical.branches(target)
        } else {
            closed
        }
    }

    fn closed_branches(&self, target: &Pose) -> Vec<Vec<f64>> {
        match &self.closed_form {
            Some(ClosedForm::OpenManipulatorX(ik)) => {
                ik.solve_all(target).iter().map(|q| q.to_vec()).collect()
            }
            Some(ClosedForm::UniversalRobots(ik)) => ik.branches(target),
            Some(ClosedForm::YawPlanarRoll(ik)) => ik.branches(target, &self.numerical),
            None => vec![],
        }
    }

    /// The closed-form branch nearest `hint` (by the largest joint difference; else the first);
    /// without a closed-form branch, the numerical reference's answer (its best effort, within
    /// the limits, when it does not converge).
    pub fn solve(&self, target: &Pose, hint: Option<&[f64]>) -> ReferenceAnswer {
        let d = |q: &[f64], h: &[f64]| self.numerical.joint_distance(q, h);
        let nearest = self
            .closed_branches(target)
            .into_iter()
            .min_by(|a, b| match hint {
                Some(h) => d(a, h).total_cmp(&d(b, h)),
                None => std::cmp::Ordering::Equal,
            });
        if let Some(joints) = nearest {
            return ReferenceAnswer {
                joints,
                solved: true,
            };
        }
        let s = self.numerical.solve(target, hint);
        ReferenceAnswer {
            joints: s.joints,
            solved: s.converged,
        }
    }

    /// The answer nearest `seed` (the arm's configuration before this target, as an IK inside a
    /// controller is seeded): each closed-form branch with every joint moved by whole turns, within
    /// its limits, nearest the seed, and of those the nearest branch (largest joint difference);
    /// without a closed-form branch, the numerical reference's solution nearest the seed (its
    /// descent from the seed when that converges), so consecutive targets of a path stay on one
    /// branch and, on a redundant arm, move little along its self-motion.
    pub fn solve_near(&self, target: &Pose, seed: &[f64]) -> ReferenceAnswer {
        let turned: Vec<Vec<f64>> = self
            .closed_branches(target)
            .iter()
            .map(|q| self.turned_near(q, seed))
            .collect();
        let d = |q: &[f64]| self.numerical.joint_distance(q, seed);
        if let Some(joints) = turned.into_iter().min_by(|a, b| d(a).total_cmp(&d(b))) {
            return ReferenceAnswer {
                joints,
                solved: true,
            };
        }
        let s = self.numerical.solve_nearest(target, seed);
        ReferenceAnswer {
            joints: s.joints,
            solved: s.converged,
        }
    }

    /// `q` with each angle moved by whole turns, staying within its joint's limits, nearest `seed`.
    fn turned_near(&self, q: &[f64], seed: &[f64]) -> Vec<f64> {
        let turn = std::f64::consts::TAU;
        q.iter()
            .zip(seed)
            .zip(&self.chain().dofs)
            .map(|((&v, &s), dof)| {
                let k = ((s - v) / turn).round();
                [k - 1.0, k, k + 1.0]
                    .into_iter()
                    .map(|k| v + k * turn)
                    .filter(|c| *c >= dof.lower && *c <= dof.upper)
                    .min_by(|a, b| (a - s).abs().total_cmp(&(b - s).abs()))
                    .unwrap_or(v)
            })
            .collect()
    }
}

/// The reference's answer to one target.
#[derive(Debug, Clone, PartialEq)]
pub struct ReferenceAnswer {
    /// Within the joint limits.
    pub joints: Vec<f64>,
    /// Whether it reaches the target (exactly, or within the numerical tolerances).
    pub solved: bool,
}

/// The OpenManipulator-X's closed form, when `chain` is a 4-DoF arm it applies to.
fn omx_closed_form(model: &RobotModel, chain: &SerialChain) -> Option<AnalyticIk> {
    let arm = ArmChain::from_model(model, 0.0).ok()?;
    let same_tool = chain.tool_link == crate::kinematics::chain::TOOL_LINK;
    let same_joints = chain
        .dofs
        .iter()
        .map(|d| &d.name)
        .eq(arm.joint_names.iter());
    if !(same_tool && same_joints) {
        return None;
    }
    AnalyticIk::new(arm).ok()
}
