//! Import of a ROS 2 `ros2 topic echo --csv` recording: `kinematics_pose.csv` (sec, nanosec,
//! frame_id, position_x..orientation_w, …) and `joint_states.csv` (sec, nanosec, frame_id,
//! name0.., position0.., velocity0.., effort0..). Rows are paired by timestamp (mutual nearest
//! neighbours within a tolerance); joint values are looked up by the names in the name columns, so
//! a recording that orders its joints differently still imports correctly.
use super::pose_csv::DatasetRow;
use crate::error::{Error, Result};
use crate::kinematics::{CanonicalPose, Joints, PoseWarning};
use std::path::Path;

#[derive(Debug, Clone, Default)]
pub struct ImportReport {
    pub pose_rows: usize,
    pub joint_rows: usize,
    pub imported: usize,
    pub renormalised: usize,
    /// (reason, count)
    pub dropped: Vec<(String, usize)>,
}

impl ImportReport {
    fn drop(&mut self, reason: &str) {
        match self.dropped.iter_mut().find(|(r, _)| r == reason) {
            Some((_, n)) => *n += 1,
            None => self.dropped.push((reason.to_string(), 1)),
        }
    }
}

/// One row of a recorded topic: its header stamp (ns) and its values.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Stamped<T> {
    pub t_ns: i128,
    pub value: T,
}

fn header_index(path: &Path, headers: &csv::StringRecord, name: &str) -> Result<usize> {
    headers
        .iter()
        .position(|h| h == name)
        .ok_or_else(|| Error::Csv {
            path: path.into(),
            message: format!("missing column `{name}`"),
        })
}

fn parse_field<T: std::str::FromStr>(
    path: &Path,
    rec: &csv::StringRecord,
    col: usize,
    name: &str,
) -> Result<T> {
    let line = rec.position().map(|p| p.line()).unwrap_or(0);
    let text = rec.get(col).unwrap_or("");
    text.parse().map_err(|_| Error::CsvField {
        path: path.into(),
        line,
        field: name.into(),
        message: format!("`{text}` is not a number"),
    })
}

fn reader(path: &Path) -> Result<(csv::Reader<std::fs::File>, csv::StringRecord)> {
    let f = std::fs::File::open(path).map_err(|e| Error::io(path, e))?;
    let mut rdr = csv::ReaderBuilder::new().flexible(true).from_reader(f);
    let headers = rdr
        .headers()
        .map_err(|e| Error::Csv {
            path: path.into(),
            message: e.to_string(),
        })?
        .clone();
    Ok((rdr, headers))
}

fn stamp(path: &Path, rec: &csv::StringRecord, sec: usize, nsec: usize) -> Result<i128> {
    let s: i64 = parse_field(path, rec, sec, "sec")?;
    let n: i64 = parse_field(path, rec, nsec, "nanosec")?;
    Ok(s as i128 * 1_000_000_000 + n as i128)
}

/// The pose columns of `kinematics_pose.csv`, in (x, y, z, qx, qy, qz, qw) order.
const ROS_POSE_COLUMNS: [&str; 7] = [
    "position_x",
    "position_y",
    "position_z",
    "orientation_x",
    "orientation_y",
    "orientation_z",
    "orientation_w",
];

/// Every row of a topic dump in file order: its stamp and `value(columns, row)`, where
/// `columns` is what `locate` found in the header (after the `sec` and `nanosec` columns).
fn read_stamped<C, T>(
    path: &Path,
    locate: impl FnOnce(&csv::StringRecord) -> Result<C>,
    mut value: impl FnMut(&C, &csv::StringRecord) -> Result<T>,
) -> Result<Vec<Stamped<T>>> {
    let (mut rdr, h) = reader(path)?;
    let (sec, nsec) = (
        header_index(path, &h, "sec")?,
        header_index(path, &h, "nanosec")?,
    );
    let columns = locate(&h)?;
    let mut rows = Vec::new();
    for rec in rdr.records() {
        let rec = rec.map_err(|e| Error::Csv {
            path: path.into(),
            message: e.to_string(),
        })?;
        let t_ns = stamp(path, &rec, sec, nsec)?;
        let value = value(&columns, &rec)?;
        rows.push(Stamped { t_ns, value });
    }
    Ok(rows)
}

/// The pose rows of `kinematics_pose.csv` in file order, as recorded (not canonicalised).
pub fn read_poses(path: &Path) -> Result<Vec<Stamped<[f64; 7]>>> {
    read_stamped(
        path,
        |h| {
            ROS_POSE_COLUMNS
                .iter()
                .map(|f| header_index(path, h, f))
                .collect::<Result<Vec<usize>>>()
        },
        |cols, rec| {
            let mut value = [0.0; 7];
            for k in 0..7 {
                value[k] = parse_field(path, rec, cols[k], ROS_POSE_COLUMNS[k])?;
            }
            Ok(value)
        },
    )
}

/// The rows of `joint_states.csv` in file order: the positions of `joint_names`, looked up by
/// the name columns (`nameI` ↔ `positionI`), or `None` for a row that lacks one of the names.
pub fn read_joint_states(
    path: &Path,
    joint_names: &[String],
) -> Result<Vec<Stamped<Option<Joints>>>> {
    let name_columns = |h: &csv::StringRecord| -> Result<(csv::StringRecord, Vec<usize>)> {
        let cols = h
            .iter()
            .enumerate()
            .filter(|(_, c)| c.starts_with("name"))
            .map(|(i, _)| i)
            .collect();
        Ok((h.clone(), cols))
    };
    read_stamped(path, name_columns, |(h, name_cols), rec| {
        let mut q = Joints::from_fn(joint_names.len(), |_| f64::NAN);
        for (k, want) in joint_names.iter().enumerate() {
            let Some(slot) = name_cols
                .iter()
                .find(|&&c| rec.get(c) == Some(want.as_str()))
            else {
                return Ok(None);
            };
            let position = format!("position{}", &h[*slot]["name".len()..]);
            let pos_col = header_index(path, h, &position)?;
            q[k] = parse_field(path, rec, pos_col, &position)?;
        }
        Ok(Some(q))
    })
}

/// Default largest timestamp gap (ms) when pairing a pose row with a joint_states row: half a
/// sample period of the 100 Hz recording.
pub const DEFAULT_PAIR_TOLERANCE_MS: f64 = 5.0;

/// Imports and pairs the two files. `tolerance_ns`: the largest timestamp gap accepted for a pair.
pub fn import(
    kinematics_pose: &Path,
    joint_states: &Path,
    joint_names: &[String],
    tolerance_ns: i128,
) -> Result<(Vec<DatasetRow>, ImportReport)> {
    let mut report = ImportReport::default();

    let raw_poses = read_poses(kinematics_pose)?;
    report.pose_rows = raw_poses.len();
    let mut poses: Vec<Stamped<[f64; 7]>> = Vec::new();
    for p in raw_poses {
        match CanonicalPose::from_array(&p.value) {
            Ok(c) => {
                if c.warning == Some(PoseWarning::Renormalised) {
                    report.renormalised += 1;
                }
                poses.push(Stamped {
                    t_ns: p.t_ns,
                    value: c.pose.to_array(),
                });
            }
            Err(_) => report.drop("pose not finite or zero quaternion"),
        }
    }

    let raw_joints = read_joint_states(joint_states, joint_names)?;
    report.joint_rows = raw_joints.len();
    let mut joints: Vec<Stamped<Joints>> = Vec::new();
    for j in raw_joints {
        match j.value {
            None => report.drop("joint_states row lacks one of the joint names"),
            Some(q) if q.iter().any(|v| !v.is_finite()) => report.drop("joint position not finite"),
            Some(q) => joints.push(Stamped {
                t_ns: j.t_ns,
                value: q,
            }),
        }
    }

    poses.sort_by_key(|s| s.t_ns);
    joints.sort_by_key(|s| s.t_ns);
    let nearest = |list: &[i128], t: i128| -> Option<usize> {
        let i = list.partition_point(|&x| x < t);
        [i.checked_sub(1), (i < list.len()).then_some(i)]
            .into_iter()
            .flatten()
            .min_by_key(|&j| (list[j] - t).abs())
    };
    let pt: Vec<i128> = poses.iter().map(|p| p.t_ns).collect();
    let jt: Vec<i128> = joints.iter().map(|j| j.t_ns).collect();
    let mut rows = Vec::new();
    for (pi, p) in poses.iter().enumerate() {
        match nearest(&jt, p.t_ns) {
            Some(ji)
                if (jt[ji] - p.t_ns).abs() <= tolerance_ns && nearest(&pt, jt[ji]) == Some(pi) =>
            {
                rows.push(DatasetRow {
                    pose: p.value,
                    joints: joints[ji].value,
                });
            }
            Some(ji) if (jt[ji] - p.t_ns).abs() > tolerance_ns => {
                report.drop("no joint_states row within the time tolerance")
            }
            Some(_) => report.drop("joint_states row is nearer to another pose row"),
            None => report.drop("no joint_states rows"),
        }
    }
    report.imported = rows.len();
    Ok((rows, report))
}
