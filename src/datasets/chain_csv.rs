//! Datasets of any chain: the pose columns `x,y,z,qx,qy,qz,qw`, then one column per degree of
//! freedom named as in the URDF. Readers also accept `joint1..jointN` for a joint whose URDF name
//! is not in the header, so a 4-DoF file reads the same on every arm that has those columns.
use super::pose_csv::{header, read_numeric_columns};
use crate::error::{Error, Result};
use crate::kinematics::{Pose, POSE_FIELDS};
use crate::util::csv_rows::write_table;
use std::path::Path;

/// The column each joint is read from: its URDF name when the header has it, else `joint<k+1>`.
pub fn joint_columns(path: &Path, joint_names: &[String]) -> Result<Vec<String>> {
    let head = header(path)?;
    joint_names
        .iter()
        .enumerate()
        .map(|(k, name)| {
            let generic = format!("joint{}", k + 1);
            if head.iter().any(|h| h == name) {
                Ok(name.clone())
            } else if head.contains(&generic) {
                Ok(generic)
            } else {
                Err(Error::Csv {
                    path: path.into(),
                    message: format!(
                        "missing column `{name}` (or `{generic}`) (header is `{}`)",
                        head.join(",")
                    ),
                })
            }
        })
        .collect()
}

/// Whether the header names every joint (by URDF name or `joint<k>`).
pub fn has_joint_columns(path: &Path, joint_names: &[String]) -> Result<bool> {
    match joint_columns(path, joint_names) {
        Ok(_) => Ok(true),
        Err(Error::Csv { message, .. }) if message.starts_with("missing column") => Ok(false),
        Err(e) => Err(e),
    }
}

/// One row per line: the joint values of `joint_names`, in chain order.
pub fn read_chain_joints(path: &Path, joint_names: &[String]) -> Result<Vec<Vec<f64>>> {
    let columns = joint_columns(path, joint_names)?;
    let wanted: Vec<&str> = columns.iter().map(String::as_str).collect();
    let mut out = Vec::new();
    read_numeric_columns(path, &wanted, |_, v| {
        out.push(v.to_vec());
        Ok(())
    })?;
    Ok(out)
}

/// Writes `x..qw` then the joints under their URDF names (shortest round-trip floats), atomically.
pub fn write_chain_dataset(
    path: &Path,
    joint_names: &[String],
    rows: &[(Pose, Vec<f64>)],
) -> Result<()> {
    let mut header: Vec<String> = POSE_FIELDS.iter().map(|s| s.to_string()).collect();
    header.extend(joint_names.iter().cloned());
    let cells: Vec<Vec<String>> = rows
        .iter()
        .map(|(pose, q)| {
            pose.to_array()
                .iter()
                .chain(q)
                .map(|v| format!("{v:?}"))
                .collect()
        })
        .collect();
    write_table(path, &header, &cells)
}
