//! `fk` (joints → 11-column dataset) and `ik` (poses → joints, status and errors).
use crate::commands::robot::Robot;
use crate::datasets::chain_csv::{
    has_joint_columns as has_chain_joint_columns, read_chain_joints, write_chain_dataset,
};
use crate::datasets::pose_csv::DatasetCsvRow;
use crate::datasets::{read_joint_rows, read_pose_rows};
use crate::error::{Error, Result};
use crate::kinematics::Pose;
use crate::kinematics::{ArmChain, JOINT_FIELDS};
use crate::robot::load_urdf;
use crate::solvers::numerical::NumericalConfig;
use crate::solvers::reference::{ReferenceAnswer, ReferenceIk};
use crate::solvers::IkSolver;
use crate::solvers::IkStatus;
use crate::util::csv_rows::write_table;
use crate::util::csv_rows::{display, display_opt, write_rows, CsvRow};
use serde::{Deserialize, Serialize};
use std::path::Path;

/// `ik --method SPEC`: `dls` with the DLS settings from the flags, any other solver spec through
/// the registry (analytic, model folders, checkpoints, TorchScript, ONNX, `+refine`, ...).
pub fn ik_with_method(
    urdf: &Path,
    method: &str,
    dls: crate::solvers::DlsConfig,
    input: &Path,
    out: &Path,
) -> Result<String> {
    let chain = ArmChain::from_model(&load_urdf(urdf)?, 0.0)?;
    let solver: Box<dyn IkSolver> = match method {
        "dls" => Box::new(crate::solvers::DlsIk::new(chain.clone(), dls)),
        spec => crate::solvers::registry::resolve(spec, &chain)?,
    };
    ik(solver.as_ref(), &chain, input, out)
}

/// Any robot: reads its joint columns (URDF names, or `joint1..jointN`).
pub fn fk(robot: &Robot, input: &Path, out: &Path) -> Result<String> {
    let names = robot.joint_names();
    let rows: Vec<(Pose, Vec<f64>)> = read_chain_joints(input, &names)?
        .into_iter()
        .map(|q| (robot.chain.fk(&q), q))
        .collect();
    write_chain_dataset(out, &names, &rows)?;
    Ok(format!("wrote {} poses to {}", rows.len(), out.display()))
}

/// One row of `ik`'s output: the (canonical) pose and the solver's joints as in a dataset file,
/// the solver's status (ok | unreachable | not_converged), the error of FK(joints) to the input
/// pose, and, when the input has joint columns, the largest joint difference to them.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct IkRow {
    pub pose_and_joints: DatasetCsvRow,
    pub status: String,
    #[serde(serialize_with = "display")]
    pub error_mm: f64,
    #[serde(serialize_with = "display")]
    pub orientation_error_deg: f64,
    #[serde(serialize_with = "display_opt")]
    pub joint_error_rad: Option<f64>,
}

impl CsvRow for IkRow {
    fn columns() -> Vec<String> {
        let mut c = DatasetCsvRow::columns();
        c.extend(
            [
                "status",
                "error_mm",
                "orientation_error_deg",
                "joint_error_rad",
            ]
            .map(String::from),
        );
        c
    }
}

/// Whether the CSV's header names every joint column (then `ik` reports joint errors).
fn has_joint_columns(path: &Path) -> Result<bool> {
    let mut reader = csv::Reader::from_path(path).map_err(|e| Error::Csv {
        path: path.into(),
        message: e.to_string(),
    })?;
    let header = reader.headers().map_err(|e| Error::Csv {
        path: path.into(),
        message: e.to_string(),
    })?;
    Ok(JOINT_FIELDS
        .iter()
        .all(|f| header.iter().any(|h| h.trim() == *f)))
}

pub fn ik(solver: &dyn IkSolver, chain: &ArmChain, input: &Path, out: &Path) -> Result<String> {
    let rows = read_pose_rows(input)?;
    let given = if has_joint_columns(input)? {
        Some(read_joint_rows(input)?)
    } else {
        None
    };
    let sols = solver.solve_batch(&rows.poses)?;
    let mut counts = [0usize; 3];
    let out_rows: Vec<IkRow> = rows
        .poses
        .iter()
        .zip(&sols)
        .enumerate()
        .map(|(i, (p, s))| {
            counts[s.status as usize] += 1;
            let (dp, dr) = chain.fk(&s.joints).error_to(p);
            IkRow {
                pose_and_joints: DatasetCsvRow::new(&p.to_array(), &s.joints),
                status: s.status.as_str().to_string(),
                error_mm: dp * 1e3,
                orientation_error_deg: dr.to_degrees(),
                joint_error_rad: given.as_ref().map(|g| {
                    (0..4)
                        .map(|k| (s.joints[k] - g[i][k]).abs())
                        .fold(0.0, f64::max)
                }),
            }
        })
        .collect();
    write_rows(out, &out_rows)?;
    let errors: Vec<f64> = out_rows.iter().map(|r| r.error_mm).collect();
    let median = crate::stats::descriptive::median(&errors).unwrap_or(f64::NAN);
    let mut msg = format!(
        "{}: {} poses → {} ok, {} unreachable, {} not converged; median FK error {median:.4} mm; wrote {}",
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

/// `ik --solver reference` on any robot: the robot's exact solver (closed form where it has
/// one, else the numerical reference). Columns as [`write_chain_ik`] writes them; `status` is ok
/// or not_converged.
pub fn ik_reference(robot: &Robot, input: &Path, out: &Path) -> Result<String> {
    let reference = ReferenceIk::new(
        &robot.model,
        robot.chain.clone(),
        NumericalConfig::default(),
    );
    let rows = read_pose_rows(input)?;
    let answers: Vec<(Vec<f64>, IkStatus)> = rows
        .poses
        .iter()
        .map(|p| {
            let a: ReferenceAnswer = reference.solve(p, None);
            let status = if a.solved {
                IkStatus::Ok
            } else {
                IkStatus::NotConverged
            };
            (a.joints, status)
        })
        .collect();
    let label = format!(
        "reference IK of {} ({})",
        robot.source.name,
        reference.method()
    );
    write_chain_ik(robot, &label, input, &rows.poses, &answers, out)
}

/// `ik --solver SPEC` on an arm other than the OpenManipulator-X: `dls` (with the flags'
/// settings), any registry spec (`+refine` polishes on this chain), columns as
/// [`write_chain_ik`] writes them.
pub fn ik_chain(
    robot: &Robot,
    spec: &str,
    dls: crate::solvers::DlsConfig,
    input: &Path,
    out: &Path,
) -> Result<String> {
    let chain = robot.arm_chain()?;
    let solver: Box<dyn IkSolver> = match spec {
        "dls" => Box::new(crate::solvers::DlsIk::new(chain.clone(), dls)),
        spec => crate::solvers::registry::resolve(spec, &chain)?,
    };
    let rows = read_pose_rows(input)?;
    let sols = solver.solve_all(&rows.poses)?;
    if let Some(s) = sols.iter().find(|s| s.joints.len() != chain.dof()) {
        return Err(Error::Invalid(format!(
            "solver `{}` answers {} joints; {} has {}",
            solver.name(),
            s.joints.len(),
            robot.source.name,
            chain.dof()
        )));
    }
    let answers: Vec<(Vec<f64>, IkStatus)> =
        sols.iter().map(|s| (s.joints.to_vec(), s.status)).collect();
    write_chain_ik(robot, &solver.name(), input, &rows.poses, &answers, out)
}

/// Writes one row per pose: the pose, the joints under their URDF names, `status`, `error_mm`,
/// `orientation_error_deg` and, when the input has joint columns, `joint_error_rad`.
fn write_chain_ik(
    robot: &Robot,
    label: &str,
    input: &Path,
    poses: &[Pose],
    answers: &[(Vec<f64>, IkStatus)],
    out: &Path,
) -> Result<String> {
    let names = robot.joint_names();
    let given = if has_chain_joint_columns(input, &names)? {
        Some(read_chain_joints(input, &names)?)
    } else {
        None
    };
    let mut errors = Vec::with_capacity(answers.len());
    let mut counts = [0usize; 3];
    let table: Vec<Vec<String>> = poses
        .iter()
        .zip(answers)
        .enumerate()
        .map(|(i, (p, (joints, status)))| {
            counts[*status as usize] += 1;
            let (dp, dr) = robot.chain.fk(joints).error_to(p);
            errors.push(dp * 1e3);
            let joint_error = given.as_ref().map(|g| {
                let diff = g[i].iter().zip(joints).map(|(x, y)| (x - y).abs());
                diff.fold(0.0, f64::max).to_string()
            });
            let mut cells: Vec<String> = p
                .to_array()
                .iter()
                .chain(joints)
                .map(|v| format!("{v:?}"))
                .collect();
            cells.extend([
                status.as_str().to_string(),
                (dp * 1e3).to_string(),
                dr.to_degrees().to_string(),
                joint_error.unwrap_or_default(),
            ]);
            cells
        })
        .collect();
    let mut header: Vec<String> = crate::kinematics::POSE_FIELDS
        .iter()
        .map(|s| s.to_string())
        .collect();
    header.extend(names.iter().cloned());
    header.extend(
        [
            "status",
            "error_mm",
            "orientation_error_deg",
            "joint_error_rad",
        ]
        .map(String::from),
    );
    write_table(out, &header, &table)?;
    let median = crate::stats::descriptive::median(&errors).unwrap_or(f64::NAN);
    Ok(format!(
        "{label}: {} poses → {} ok, {} unreachable, {} not converged; median FK error {median:.2e} mm; wrote {}",
        answers.len(),
        counts[0],
        counts[1],
        counts[2],
        out.display()
    ))
}
