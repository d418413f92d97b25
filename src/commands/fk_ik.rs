//! `fk` (joints → 11-column dataset) and `ik` (poses → joints + status).
use crate::datasets::pose_csv::DatasetCsvRow;
use crate::datasets::{read_joint_rows, read_pose_rows, write_dataset, DatasetRow};
use crate::error::Result;
use crate::kinematics::ArmChain;
use crate::robot::load_urdf;
use crate::solvers::IkSolver;
use crate::util::csv_rows::{write_rows, CsvRow};
use serde::{Deserialize, Serialize};
use std::path::Path;

/// `ik --method analytic|dls` with the DLS settings from the flags.
pub fn ik_with_method(
    urdf: &Path,
    method: &str,
    dls: crate::solvers::DlsConfig,
    input: &Path,
    out: &Path,
) -> Result<String> {
    use crate::solvers::{AnalyticIk, DlsIk};
    let chain = ArmChain::from_model(&load_urdf(urdf)?, 0.0)?;
    let solver: Box<dyn IkSolver> = match method {
        "analytic" => Box::new(AnalyticIk::new(chain)?),
        "dls" => Box::new(DlsIk::new(chain, dls)),
        other => {
            return Err(crate::error::Error::unknown_name(
                "IK method",
                other,
                "analytic or dls",
            ))
        }
    };
    ik(solver.as_ref(), input, out)
}

pub fn fk(urdf: &Path, input: &Path, out: &Path) -> Result<String> {
    let chain = ArmChain::from_model(&load_urdf(urdf)?, 0.0)?;
    let joints = read_joint_rows(input)?;
    let rows: Vec<DatasetRow> = joints
        .iter()
        .map(|q| DatasetRow {
            pose: chain.fk(q).to_array(),
            joints: *q,
        })
        .collect();
    write_dataset(out, &rows)?;
    Ok(format!("wrote {} poses to {}", rows.len(), out.display()))
}

/// One row of `ik`'s output: the (canonical) pose and the solver's joints as in a dataset file,
/// then the solver's status (ok | unreachable | not_converged).
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct IkRow {
    pub pose_and_joints: DatasetCsvRow,
    pub status: String,
}

impl CsvRow for IkRow {
    fn columns() -> Vec<String> {
        let mut c = DatasetCsvRow::columns();
        c.push("status".into());
        c
    }
}

pub fn ik(solver: &dyn IkSolver, input: &Path, out: &Path) -> Result<String> {
    let rows = read_pose_rows(input)?;
    let sols = solver.solve_batch(&rows.poses)?;
    let mut counts = [0usize; 3];
    let out_rows: Vec<IkRow> = rows
        .poses
        .iter()
        .zip(&sols)
        .map(|(p, s)| {
            counts[s.status as usize] += 1;
            IkRow {
                pose_and_joints: DatasetCsvRow::new(&p.to_array(), &s.joints),
                status: s.status.as_str().to_string(),
            }
        })
        .collect();
    write_rows(out, &out_rows)?;
    let mut msg = format!(
        "{}: {} poses → {} ok, {} unreachable, {} not converged; wrote {}",
        solver.name(),
        sols.len(),
        counts[0],
        counts[1],
        counts[2],
        out.display()
    );
    if rows.renormalised > 0 {
        msg.push_str(&format!(
            "\nwarning: {} quaternions were not unit length and were normalised",
            rows.renormalised
        ));
    }
    Ok(msg)
}
