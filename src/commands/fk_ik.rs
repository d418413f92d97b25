//! `fk` (joints → 11-column dataset) and `ik` (poses → joints + status).
use crate::datasets::{read_joint_rows, read_pose_rows, write_dataset, DatasetRow};
use crate::error::{Error, Result};
use crate::kinematics::ArmChain;
use crate::robot::load_urdf;
use crate::solvers::IkSolver;
use crate::util::atomic_file::write_atomically;
use std::path::Path;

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

pub fn ik(solver: &dyn IkSolver, input: &Path, out: &Path) -> Result<String> {
    let rows = read_pose_rows(input)?;
    let sols = solver.solve_batch(&rows.poses)?;
    let mut counts = [0usize; 3];
    write_atomically(out, |w| {
        let io = |e| Error::io(out, e);
        writeln!(w, "x,y,z,qx,qy,qz,qw,joint1,joint2,joint3,joint4,status").map_err(io)?;
        for (p, s) in rows.poses.iter().zip(&sols) {
            counts[s.status as usize] += 1;
            let v: Vec<String> = p
                .to_array()
                .iter()
                .chain(s.joints.iter())
                .map(|x| format!("{x:?}"))
                .collect();
            writeln!(w, "{},{}", v.join(","), s.status.as_str()).map_err(io)?;
        }
        Ok(())
    })?;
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
