//! Neural solvers (trained IKNets, the upstream IKNet, TorchScript modules) behind `IkSolver`.
//! Networks output joints only, so every solution's status is `ok`; their accuracy is what the
//! evaluation and the simulator measure.
use super::{IkSolution, IkSolver, IkStatus};
use crate::error::{Error, Result};
use crate::kinematics::{ArmChain, Joints, Pose};
use crate::nets::{PoseJacobian, PoseToJoints, TorchFk};

/// A network's forward pass, with input gradients where its runtime has them.
pub enum Network<'a> {
    Differentiable(Box<dyn PoseJacobian + 'a>),
    /// A network without input gradients (an ONNX model run by tract): attribution reports it
    /// as not differentiable.
    ForwardOnly(Box<dyn PoseToJoints + 'a>),
}

pub struct NeuralSolver<'a> {
    pub net: Network<'a>,
    pub label: String,
}

impl<'a> NeuralSolver<'a> {
    pub fn new(net: impl PoseJacobian + 'a, label: impl Into<String>) -> Self {
        NeuralSolver {
            net: Network::Differentiable(Box::new(net)),
            label: label.into(),
        }
    }

    pub fn forward_only(net: impl PoseToJoints + 'a, label: impl Into<String>) -> Self {
        NeuralSolver {
            net: Network::ForwardOnly(Box::new(net)),
            label: label.into(),
        }
    }

    fn forward(&self) -> &dyn PoseToJoints {
        match &self.net {
            Network::Differentiable(n) => n.as_ref(),
            Network::ForwardOnly(n) => n.as_ref(),
        }
    }
}

/// A borrowed network, so a freshly trained net can be evaluated before it is saved.
pub struct NetRef<'a>(pub &'a crate::nets::IkNet);

impl crate::nets::PoseToJoints for NetRef<'_> {
    fn predict(&self, poses: &[[f64; 7]]) -> Result<Vec<Joints>> {
        self.0.predict(poses)
    }
    fn outputs(&self) -> usize {
        crate::nets::PoseToJoints::outputs(self.0)
    }
    fn name(&self) -> String {
        crate::nets::PoseToJoints::name(self.0)
    }
    fn inference_path(&self) -> String {
        self.0.inference_path()
    }
}

impl PoseJacobian for NetRef<'_> {
    fn jacobian(&self, poses: &[[f64; 7]]) -> Result<Vec<f64>> {
        self.0.jacobian(poses)
    }
}

impl IkSolver for NeuralSolver<'_> {
    fn name(&self) -> String {
        self.label.clone()
    }

    fn inference_path(&self) -> String {
        self.forward().inference_path()
    }

    fn solve_batch(&self, poses: &[Pose]) -> Result<Vec<IkSolution>> {
        solve_with(self.forward(), &self.label, poses)
    }

    fn jacobian(&self, poses: &[[f64; 7]]) -> Option<Result<Vec<f64>>> {
        let Network::Differentiable(net) = &self.net else {
            return None;
        };
        Some(net.jacobian(poses).map_err(|e| Error::Solver {
            solver: self.label.clone(),
            source: Box::new(e),
        }))
    }
}

/// Joints from a network for every pose, status `ok`; a wrong output count is an error.
fn solve_with(net: &dyn PoseToJoints, label: &str, poses: &[Pose]) -> Result<Vec<IkSolution>> {
    let raw: Vec<[f64; 7]> = poses.iter().map(|p| p.to_array()).collect();
    let joints = net.predict(&raw).map_err(|e| Error::Solver {
        solver: label.to_string(),
        source: Box::new(e),
    })?;
    if joints.len() != poses.len() {
        return Err(Error::Model(format!(
            "{label}: {} outputs for {} poses",
            joints.len(),
            poses.len()
        )));
    }
    Ok(ok_solutions(joints))
}

/// A network's joints as solutions: networks output joints only, so every status is `ok`.
pub(crate) fn ok_solutions(joints: Vec<Joints>) -> Vec<IkSolution> {
    joints
        .into_iter()
        .map(|joints| IkSolution {
            joints,
            status: IkStatus::Ok,
        })
        .collect()
}

/// The differentiable FK for training, built from the parsed chain (never hard-coded).
pub fn torch_fk(chain: &ArmChain) -> Result<TorchFk> {
    TorchFk::from_chain(chain)
}

/// A seeded random initialisation of an architecture (answering the OpenManipulator-X's
/// joints) as a solver: for benchmarks, whose cost depends on the architecture and not on
/// trained weights.
pub fn seeded_untrained(
    spec: &crate::nets::ArchSpec,
    name: &str,
    seed: i64,
) -> Result<Box<dyn IkSolver>> {
    tch::manual_seed(seed);
    let mut n = crate::nets::IkNet::new(
        spec,
        crate::nets::Normalization::identity(crate::kinematics::N_JOINTS),
        name,
    )
    .map_err(|e| Error::Solver {
        solver: name.into(),
        source: Box::new(e),
    })?;
    n.finalize().map_err(|e| Error::Solver {
        solver: name.into(),
        source: Box::new(e),
    })?;
    Ok(Box::new(NeuralSolver::new(n, name)))
}
