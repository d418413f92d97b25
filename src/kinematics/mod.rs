//! Kinematics computed from the parsed robot description: any serial chain, and the 4-DoF arm.
pub mod chain;
pub mod joints;
pub mod pose;
pub mod serial;

pub use chain::{ArmChain, JointFrames};
pub use joints::{Joints, MAX_JOINTS};
pub use pose::{canonical_quaternion, CanonicalPose, Pose, PoseWarning, JOINT_FIELDS, POSE_FIELDS};
pub use serial::{ChainLink, SerialChain, SideJoints, ToolFrame};

/// Number of actuated joints of the OpenManipulator-X (joint1..joint4), whose closed form and
/// networks are 4-DoF.
pub const N_JOINTS: usize = 4;
/// Pose vector length: x, y, z, qx, qy, qz, qw.
pub const POSE_DIM: usize = 7;
