//! Kinematics of the 4-DoF arm, computed from the parsed robot description.
pub mod chain;
pub mod pose;

pub use chain::{ArmChain, ChainLink};
pub use pose::{canonical_quaternion, CanonicalPose, Pose, PoseWarning, JOINT_FIELDS, POSE_FIELDS};

/// Number of actuated arm joints (joint1..joint4).
pub const N_JOINTS: usize = 4;
/// Pose vector length: x, y, z, qx, qy, qz, qw.
pub const POSE_DIM: usize = 7;
pub type Joints = [f64; N_JOINTS];
