//! The project CSV format: header `x,y,z,qx,qy,qz,qw,joint1,joint2,joint3,joint4`.
//! Readers accept any column order and extra columns; they need only the columns they use and
//! report missing columns, non-numeric and non-finite fields with file, line and field name.
use crate::error::{Error, Result};
use crate::kinematics::{CanonicalPose, Joints, Pose, PoseWarning, JOINT_FIELDS, POSE_FIELDS};
use crate::util::csv_rows::{debug, write_rows, CsvRow};
use std::path::Path;

/// The pose columns then the joint columns.
pub const HEADER: [&str; 11] = {
    let mut header = [""; 11];
    let mut i = 0;
    while i < POSE_FIELDS.len() {
        header[i] = POSE_FIELDS[i];
        i += 1;
    }
    while i < header.len() {
        header[i] = JOINT_FIELDS[i - POSE_FIELDS.len()];
        i += 1;
    }
    header
};

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DatasetRow {
    pub pose: [f64; 7],
    pub joints: Joints,
}

/// Poses read from a file, canonicalised, with the number normalised (counted as warnings).
#[derive(Debug, Clone)]
pub struct PoseRows {
    pub poses: Vec<Pose>,
    pub renormalised: usize,
}

fn open(path: &Path) -> Result<csv::Reader<std::fs::File>> {
    let file = std::fs::File::open(path).map_err(|e| Error::io(path, e))?;
    Ok(csv::ReaderBuilder::new()
        .trim(csv::Trim::All)
        .from_reader(file))
}

fn column_indices(
    path: &Path,
    rdr: &mut csv::Reader<std::fs::File>,
    wanted: &[&str],
) -> Result<Vec<usize>> {
    let headers = rdr.headers().map_err(|e| Error::Csv {
        path: path.into(),
        message: format!("header: {e}"),
    })?;
    wanted
        .iter()
        .map(|w| {
            headers
                .iter()
                .position(|h| h == *w)
                .ok_or_else(|| Error::Csv {
                    path: path.into(),
                    message: format!(
                        "missing column `{w}` (header is `{}`)",
                        headers.iter().collect::<Vec<_>>().join(",")
                    ),
                })
        })
        .collect()
}

/// Reads numeric columns `wanted` from every row; calls `row` with (line number, values).
fn read_columns<const N: usize>(
    path: &Path,
    wanted: &[&str; N],
    mut row: impl FnMut(u64, [f64; N]) -> Result<()>,
) -> Result<()> {
    read_numeric_columns(path, wanted, |line, v| {
        row(line, v.try_into().expect("one value per wanted column"))
    })
}

/// The header of a CSV file, trimmed (for callers that choose among column names).
pub(crate) fn header(path: &Path) -> Result<Vec<String>> {
    let mut rdr = open(path)?;
    let headers = rdr.headers().map_err(|e| Error::Csv {
        path: path.into(),
        message: format!("header: {e}"),
    })?;
    Ok(headers.iter().map(String::from).collect())
}

/// Reads numeric columns `wanted` from every row; calls `row` with (line number, values).
pub(crate) fn read_numeric_columns(
    path: &Path,
    wanted: &[&str],
    mut row: impl FnMut(u64, &[f64]) -> Result<()>,
) -> Result<()> {
    let mut rdr = open(path)?;
    let idx = column_indices(path, &mut rdr, wanted)?;
    let mut record = csv::StringRecord::new();
    let mut vals = vec![0.0; wanted.len()];
    loop {
        let more = rdr.read_record(&mut record).map_err(|e| Error::Csv {
            path: path.into(),
            message: e.to_string(),
        })?;
        if !more {
            break;
        }
        let line = record.position().map(|p| p.line()).unwrap_or(0);
        for (k, &c) in idx.iter().enumerate() {
            let field = |message: String| Error::CsvField {
                path: path.into(),
                line,
                field: wanted[k].into(),
                message,
            };
            let text = record.get(c).ok_or_else(|| field("missing value".into()))?;
            let v: f64 = text
                .parse()
                .map_err(|_| field(format!("`{text}` is not a number")))?;
            if !v.is_finite() {
                return Err(field(format!("`{text}` is not finite")));
            }
            vals[k] = v;
        }
        row(line, &vals)?;
    }
    Ok(())
}

/// Reads and canonicalises the pose columns.
pub fn read_pose_rows(path: &Path) -> Result<PoseRows> {
    let mut poses = Vec::new();
    let mut renormalised = 0;
    read_columns(path, &POSE_FIELDS, |line, v| {
        let c = CanonicalPose::from_array(&v).map_err(|m| Error::CsvField {
            path: path.into(),
            line,
            field: "qx,qy,qz,qw".into(),
            message: m,
        })?;
        if c.warning == Some(PoseWarning::Renormalised) {
            renormalised += 1;
        }
        poses.push(c.pose);
        Ok(())
    })?;
    Ok(PoseRows {
        poses,
        renormalised,
    })
}

/// Reads the joint columns.
pub fn read_joint_rows(path: &Path) -> Result<Vec<Joints>> {
    let mut out = Vec::new();
    read_columns(path, &JOINT_FIELDS, |_, v| {
        out.push(Joints::from(v));
        Ok(())
    })?;
    Ok(out)
}

/// Reads full dataset rows (all 11 columns).
pub fn read_dataset(path: &Path) -> Result<Vec<DatasetRow>> {
    let mut out = Vec::new();
    read_columns(path, &HEADER, |_, v| {
        out.push(DatasetRow {
            pose: [v[0], v[1], v[2], v[3], v[4], v[5], v[6]],
            joints: Joints::from([v[7], v[8], v[9], v[10]]),
        });
        Ok(())
    })?;
    Ok(out)
}

/// Writes rows atomically. Floats use Rust's shortest round-trip formatting, so a file read back
/// gives the identical numbers and the same seed gives an identical file.
/// One row of a dataset file: the pose, then the joints (Rust's shortest round-trip `Debug` form).
#[derive(Debug, Clone, Default, serde::Serialize, serde::Deserialize)]
pub struct DatasetCsvRow {
    #[serde(serialize_with = "debug")]
    x: f64,
    #[serde(serialize_with = "debug")]
    y: f64,
    #[serde(serialize_with = "debug")]
    z: f64,
    #[serde(serialize_with = "debug")]
    qx: f64,
    #[serde(serialize_with = "debug")]
    qy: f64,
    #[serde(serialize_with = "debug")]
    qz: f64,
    #[serde(serialize_with = "debug")]
    qw: f64,
    #[serde(serialize_with = "debug")]
    joint1: f64,
    #[serde(serialize_with = "debug")]
    joint2: f64,
    #[serde(serialize_with = "debug")]
    joint3: f64,
    #[serde(serialize_with = "debug")]
    joint4: f64,
}

crate::flat_csv_row!(DatasetCsvRow);

impl DatasetCsvRow {
    pub fn new(pose: &[f64; 7], joints: &Joints) -> Self {
        let [x, y, z, qx, qy, qz, qw] = *pose;
        let [joint1, joint2, joint3, joint4] = joints.as4();
        DatasetCsvRow {
            x,
            y,
            z,
            qx,
            qy,
            qz,
            qw,
            joint1,
            joint2,
            joint3,
            joint4,
        }
    }
}

pub fn write_dataset(path: &Path, rows: &[DatasetRow]) -> Result<()> {
    let rows: Vec<DatasetCsvRow> = rows
        .iter()
        .map(|r| DatasetCsvRow::new(&r.pose, &r.joints))
        .collect();
    debug_assert_eq!(DatasetCsvRow::columns(), HEADER);
    write_rows(path, &rows)
}
