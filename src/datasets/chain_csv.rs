//! Datasets of any chain: the pose columns `x,y,z,qx,qy,qz,qw`, then one column per degree of
//! freedom named as in the URDF. Readers also accept `joint1..jointN` for a joint whose URDF name
//! is not in the header, so a 4-DoF file reads the same on every arm that has those columns.
use super::pose_csv::{header, read_numeric_columns, DatasetRow};
use crate::error::{Error, Result};
use crate::kinematics::{Joints, Pose, POSE_FIELDS};
use crate::util::csv_rows::write_table;
use std::path::Path;

/// The column each joint is read from in `head`: its URDF name when present, else `joint<k+1>`;
/// `Err((name, generic))` for the first joint with neither.
fn resolve_columns(
    head: &[String],
    joint_names: &[String],
) -> std::result::Result<Vec<String>, (String, String)> {
    joint_names
        .iter()
        .enumerate()
        .map(|(k, name)| {
            let generic = format!("joint{}", k + 1);
            if head.contains(name) {
                Ok(name.clone())
            } else if head.contains(&generic) {
                Ok(generic)
            } else {
                Err((name.clone(), generic))
            }
        })
        .collect()
}

/// The column each joint is read from: its URDF name when the header has it, else `joint<k+1>`.
pub fn joint_columns(path: &Path, joint_names: &[String]) -> Result<Vec<String>> {
    let head = header(path)?;
    resolve_columns(&head, joint_names).map_err(|(name, generic)| Error::Csv {
        path: path.into(),
        message: format!(
            "missing column `{name}` (or `{generic}`) (header is `{}`)",
            head.join(",")
        ),
    })
}

/// Whether the header names every joint (by URDF name or `joint<k>`).
pub fn has_joint_columns(path: &Path, joint_names: &[String]) -> Result<bool> {
    Ok(resolve_columns(&header(path)?, joint_names).is_ok())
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

/// Full rows (pose, then the joints of `joint_names` in chain order); poses as written (the
/// evaluation canonicalises them).
pub fn read_chain_dataset(path: &Path, joint_names: &[String]) -> Result<Vec<DatasetRow>> {
    let columns = joint_columns(path, joint_names)?;
    let wanted: Vec<&str> = POSE_FIELDS
        .iter()
        .copied()
        .chain(columns.iter().map(String::as_str))
        .collect();
    let mut out = Vec::new();
    read_numeric_columns(path, &wanted, |_, v| {
        let (pose, joints) = v.split_at(POSE_FIELDS.len());
        out.push(DatasetRow {
            pose: pose.try_into().expect("seven pose columns"),
            joints: Joints::from_slice(joints),
        });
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
