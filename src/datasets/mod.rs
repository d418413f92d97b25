//! Seeded pose–joint datasets and their CSV format, plus the import of ROS 2 recordings.
pub mod generate;
pub mod pose_csv;
pub mod ros2;

pub use generate::generate;
pub use pose_csv::{read_joint_rows, read_pose_rows, write_dataset, DatasetRow, PoseRows, HEADER};
