//! Neural IK networks for the OpenManipulator-X: the three IKNet architectures of the paper,
//! differentiable FK, the training loss and loop, checkpoints, the upstream IKNet import and
//! TorchScript solvers, all behind the common [`PoseToJoints`] interface.
pub mod architectures;
pub mod import;
pub mod inference;
pub mod training;

#[cfg(test)]
mod tests;

pub use architectures::arch::{ArchSpec, Architecture};
pub use architectures::input_encoding::InputEncoding;
pub use architectures::model::{IkNet, PoseJacobian, PoseToJoints};
pub use architectures::normalization::Normalization;
pub use inference::threads::{
    configure_for_rayon_workers, set_inter_op_threads, set_intra_op_threads,
};
pub use training::torch_fk::{JointSpec, TorchFk};
