//! `eval`: accuracy of any solver on a dataset file, for all rows and for rows within the limits.
use crate::commands::robot::Robot;
use crate::datasets::chain_csv::read_chain_dataset;
use crate::error::Result;
use crate::evaluation::{evaluate, EvalReport};
use crate::kinematics::ArmChain;
use crate::solvers::{ExactIk, IkSolver};
use crate::util::atomic_file::write_bytes_atomically;
use std::path::Path;

pub fn eval(
    solver: &dyn IkSolver,
    chain: &ArmChain,
    data: &Path,
    json: Option<&Path>,
) -> Result<String> {
    let rows = read_chain_dataset(data, &chain.joint_names)?;
    let inside = crate::datasets::rows_within_limits(&rows, chain);
    let all = evaluate(solver, chain, &rows)?;
    let within = if inside.is_empty() {
        None
    } else {
        Some(evaluate(solver, chain, &inside)?)
    };
    if let Some(path) = json {
        #[derive(serde::Serialize)]
        struct Out<'a> {
            data: String,
            all_rows: &'a EvalReport,
            rows_within_limits: Option<&'a EvalReport>,
        }
        let text = serde_json::to_string_pretty(&Out {
            data: data.display().to_string(),
            all_rows: &all,
            rows_within_limits: within.as_ref(),
        })?;
        write_bytes_atomically(path, text.as_bytes())?;
    }
    let mut msg = all.to_text("all rows");
    if let Some(w) = &within {
        msg.push('\n');
        msg.push_str(&w.to_text("rows within the joint limits"));
    }
    Ok(msg)
}

/// `eval --model SPEC`: the solver resolved from its spec on `robot` (any arm).
pub fn eval_spec(robot: &Robot, spec: &str, data: &Path, json: Option<&Path>) -> Result<String> {
    let chain = robot.arm_chain()?;
    let exact = ExactIk::new(&robot.model, &chain, robot.chain.clone());
    let solver = crate::solvers::registry::resolve_on(spec, &exact)?;
    eval(solver.as_ref(), &chain, data, json)
}
