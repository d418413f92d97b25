//! Reader for the upstream real-robot recording (ROS 2 `topic echo --csv` dumps), used by
//! tests and by the upstream-reproduction check. Rows of the two files align 1:1 by index.
use anyhow::{bail, Context, Result};
use std::path::Path;

/// Joints (joint1..4) and poses of the same rows.
pub type JointsAndPoses = (Vec<[f64; 4]>, Vec<[f64; 7]>);

/// Default location of the upstream reference files.
pub const UPSTREAM_DIR: &str = "/work/shared/reference/iknet_upstream";

fn read_columns(path: &Path, columns: &[&str]) -> Result<Vec<Vec<f64>>> {
    let mut rdr = csv::ReaderBuilder::new()
        .has_headers(true)
        .from_path(path)
        .with_context(|| format!("opening {}", path.display()))?;
    let headers = rdr
        .headers()
        .with_context(|| format!("reading header of {}", path.display()))?
        .clone();
    let idx: Vec<usize> = columns
        .iter()
        .map(|c| {
            headers
                .iter()
                .position(|h| h == *c)
                .with_context(|| format!("{}: missing column {c}", path.display()))
        })
        .collect::<Result<_>>()?;
    let mut out = Vec::new();
    for (row, rec) in rdr.records().enumerate() {
        let rec = rec.with_context(|| format!("{}: row {row}", path.display()))?;
        let vals = idx
            .iter()
            .zip(columns)
            .map(|(&i, c)| {
                let s = rec.get(i).unwrap_or("");
                s.parse::<f64>()
                    .with_context(|| format!("{}: row {row} column {c}: {s:?}", path.display()))
            })
            .collect::<Result<Vec<f64>>>()?;
        out.push(vals);
    }
    Ok(out)
}

/// Joint positions joint1..joint4 per row of `joint_states.csv`; checks that name0..3 are
/// joint1..joint4 so that a reordered recording is caught instead of silently mismatched.
pub fn read_joint_states(path: &Path) -> Result<Vec<[f64; 4]>> {
    let mut rdr =
        csv::Reader::from_path(path).with_context(|| format!("opening {}", path.display()))?;
    let headers = rdr.headers()?.clone();
    let name_idx: Vec<usize> = (0..4)
        .map(|k| {
            headers
                .iter()
                .position(|h| h == format!("name{k}"))
                .with_context(|| format!("{}: missing column name{k}", path.display()))
        })
        .collect::<Result<_>>()?;
    for (row, rec) in rdr.records().enumerate() {
        let rec = rec?;
        for (k, &i) in name_idx.iter().enumerate() {
            let expected = format!("joint{}", k + 1);
            if rec.get(i) != Some(expected.as_str()) {
                bail!(
                    "{}: row {row} name{k} is {:?}, expected {expected}",
                    path.display(),
                    rec.get(i)
                );
            }
        }
    }
    let cols = read_columns(path, &["position0", "position1", "position2", "position3"])?;
    Ok(cols.into_iter().map(|v| [v[0], v[1], v[2], v[3]]).collect())
}

/// Poses (x, y, z, qx, qy, qz, qw) per row of `kinematics_pose.csv`.
pub fn read_kinematics_pose(path: &Path) -> Result<Vec<[f64; 7]>> {
    let cols = read_columns(
        path,
        &[
            "position_x",
            "position_y",
            "position_z",
            "orientation_x",
            "orientation_y",
            "orientation_z",
            "orientation_w",
        ],
    )?;
    Ok(cols
        .into_iter()
        .map(|v| [v[0], v[1], v[2], v[3], v[4], v[5], v[6]])
        .collect())
}

/// Both files of the recording, checked to have the same number of rows.
pub fn read_recording(dir: &Path) -> Result<JointsAndPoses> {
    let joints = read_joint_states(&dir.join("joint_states.csv"))?;
    let poses = read_kinematics_pose(&dir.join("kinematics_pose.csv"))?;
    if joints.len() != poses.len() {
        bail!(
            "{}: {} joint rows but {} pose rows",
            dir.display(),
            joints.len(),
            poses.len()
        );
    }
    Ok((joints, poses))
}
