//! `dataset generate` and `dataset import-ros2`.
use crate::commands::robot::Robot;
use crate::datasets::chain_csv::write_chain_dataset;
use crate::datasets::{self, ros2};
use crate::error::Result;
use crate::kinematics::ArmChain;
use crate::robot::load_urdf;
use std::path::Path;

/// Any robot: joints named as in its URDF (the OpenManipulator-X's are `joint1..joint4`).
pub fn generate(robot: &Robot, samples: usize, seed: u64, out: &Path) -> Result<String> {
    let rows = datasets::generate::generate_chain(&robot.chain, samples, seed);
    write_chain_dataset(out, &robot.joint_names(), &rows)?;
    Ok(format!(
        "wrote {} rows to {} (seed {seed})",
        rows.len(),
        out.display()
    ))
}

pub fn import_ros2(
    urdf: &Path,
    kinematics_pose: &Path,
    joint_states: &Path,
    tolerance_ms: f64,
    out: &Path,
) -> Result<String> {
    let chain = ArmChain::from_model(&load_urdf(urdf)?, 0.0)?;
    let tol = (tolerance_ms * 1e6) as i128;
    let (rows, rep) = ros2::import(kinematics_pose, joint_states, &chain.joint_names, tol)?;
    datasets::write_dataset(out, &rows)?;
    let inside = datasets::rows_within_limits(&rows, &chain).len();
    let mut msg = format!(
        "{} pose rows, {} joint_states rows → {} rows written to {} ({} within the joint limits)",
        rep.pose_rows,
        rep.joint_rows,
        rep.imported,
        out.display(),
        inside
    );
    if rep.renormalised > 0 {
        msg.push_str(&format!(
            "\nwarning: {} quaternions were not unit length and were normalised",
            rep.renormalised
        ));
    }
    for (reason, n) in &rep.dropped {
        msg.push_str(&format!("\ndropped {n} rows: {reason}"));
    }
    Ok(msg)
}
