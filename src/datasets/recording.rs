//! The upstream real-robot recording (ROS 2 `topic echo --csv` dumps in the reference folder's
//! `iknet_upstream/`), read row by row for tests and the upstream-reproduction check: rows of the
//! two files align 1:1 by index, and the values are kept as recorded. The files are parsed by
//! [`crate::datasets::ros2`], like every other ROS 2 recording.
use crate::datasets::ros2::{read_joint_states, read_poses};
use crate::error::{bail_as, Error, Result};
use crate::kinematics::JOINT_FIELDS;
use std::path::Path;

/// Joints (joint1..4) and poses of the same rows.
pub type JointsAndPoses = (Vec<[f64; 4]>, Vec<[f64; 7]>);

/// Both files of the recording in `dir`, checked to have the same number of rows and every
/// joint row to name all four joints.
pub fn read_recording(dir: &Path) -> Result<JointsAndPoses> {
    let joint_path = dir.join("joint_states.csv");
    let names = JOINT_FIELDS.map(String::from);
    let joints = read_joint_states(&joint_path, &names)?
        .into_iter()
        .enumerate()
        .map(|(row, j)| {
            j.value.ok_or_else(|| Error::Csv {
                path: joint_path.clone(),
                message: format!("row {row} lacks one of the joints {names:?}"),
            })
        })
        .collect::<Result<Vec<_>>>()?;
    let poses: Vec<[f64; 7]> = read_poses(&dir.join("kinematics_pose.csv"))?
        .into_iter()
        .map(|p| p.value)
        .collect();
    if joints.len() != poses.len() {
        bail_as!(
            Invalid,
            "{}: {} joint rows but {} pose rows",
            dir.display(),
            joints.len(),
            poses.len()
        );
    }
    Ok((
        joints
            .iter()
            .map(|q: &crate::kinematics::Joints| q.as4())
            .collect(),
        poses,
    ))
}
