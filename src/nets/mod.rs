//! Neural IK networks for the OpenManipulator-X: the three IKNet architectures of the paper,
//! differentiable FK, the training loss and loop, checkpoints, the upstream IKNet import and
//! TorchScript solvers, all behind the common [`PoseToJoints`] interface.
pub mod arch;
pub mod checkpoint;
pub mod focused;
pub mod fold;
pub mod gemm;
pub mod improved;
pub mod input;
pub mod input_encoding;
pub mod loss;
pub mod model;
pub mod normalization;
pub mod onnx;
pub mod original;
pub mod pose_loss_grad;
pub mod pth;
pub mod recording;
pub mod threads;
pub mod torch_fk;
pub mod torchscript;
pub mod train;
pub mod train_model;
pub mod train_step;
pub mod upstream;

#[cfg(test)]
mod tests;

pub use arch::{ArchSpec, Architecture};
pub use input_encoding::InputEncoding;
pub use model::{IkNet, PoseJacobian, PoseToJoints};
pub use normalization::Normalization;
pub use threads::{configure_for_rayon_workers, set_inter_op_threads, set_intra_op_threads};
pub use torch_fk::{JointSpec, TorchFk};
