//! Seeded pose–joint datasets and their CSV format, plus the import of ROS 2 recordings.
pub mod chain_csv;
pub mod generate;
pub mod pose_csv;
pub mod recording;
pub mod ros2;

pub use generate::generate;
pub use pose_csv::{read_joint_rows, read_pose_rows, write_dataset, DatasetRow, PoseRows, HEADER};

/// The rows whose recorded joints lie inside the chain's limits (no tolerance): the
/// "within limits" subset every accuracy report gives beside all rows.
pub fn rows_within_limits(
    rows: &[DatasetRow],
    chain: &crate::kinematics::ArmChain,
) -> Vec<DatasetRow> {
    rows.iter()
        .copied()
        .filter(|r| chain.within_limits(&r.joints, 0.0))
        .collect()
}
