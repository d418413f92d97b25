//! The paper's planar protocol (suite `paper2d`, Fig. 16 table) for every solver, beside the
//! published values: mean clearance, mean target error and collisions over 10 and over N scenarios,
//! with the top SHAP and permutation features per joint from the global attribution analysis.
use crate::commands::explain::ExplainSummary;
use crate::error::{Error, Result};
use crate::paper2d::{self, EvalConfig, ScenarioConfig, PUBLISHED};
use crate::solvers::IkSolver;
use std::fmt::Write as _;

pub struct Paper2dRow {
    pub solver: String,
    pub scenarios: usize,
    pub mean_clearance: f64,
    pub worst_clearance: f64,
    pub mean_target_error: f64,
    pub collisions: usize,
}

pub fn evaluate(solver: &dyn IkSolver, seed: u64, scenarios: usize) -> Result<Paper2dRow> {
    let sc = paper2d::generate_scenarios(seed, scenarios as u64, &ScenarioConfig::default())
        .map_err(|e| Error::Invalid(format!("paper2d: {e:#}")))?;
    let f = |poses: &[[f64; 7]]| -> anyhow::Result<Vec<[f64; 4]>> {
        Ok(solver
            .solve_raw(poses)?
            .into_iter()
            .map(|s| s.joints)
            .collect())
    };
    let ev = paper2d::evaluate(&f, &sc, &EvalConfig::default())
        .map_err(|e| Error::Invalid(format!("paper2d: {e:#}")))?;
    Ok(Paper2dRow {
        solver: solver.name(),
        scenarios,
        mean_clearance: ev.aggregate.mean_clearance,
        worst_clearance: ev.aggregate.worst_clearance,
        mean_target_error: ev.aggregate.mean_target_error,
        collisions: ev.aggregate.collision_count,
    })
}

pub fn to_markdown(rows: &[Paper2dRow], explains: &[(String, ExplainSummary)]) -> String {
    let mut s = String::from("Published (paper §5.1, Fig. 16; 10 scenarios, one obstacle set shown):\n\n| model | clearance | target error | collisions |\n|---|---|---|---|\n");
    for p in PUBLISHED {
        let _ = writeln!(
            s,
            "| {} | {:.4} | {:.4} | {} |",
            p.model,
            p.clearance,
            p.target_error,
            if p.collision { "yes" } else { "no" }
        );
    }
    s.push_str("\nMeasured here (same protocol: links [2.0, 1.8, 1.5, 1.0], cumulative-angle FK, target fed as (x, y, 0) with the identity quaternion):\n\n| solver | scenarios | mean clearance | worst clearance | mean target error | collisions | top SHAP feature per joint | top permutation feature per joint |\n|---|---|---|---|---|---|---|---|\n");
    for r in rows {
        let ex = explains
            .iter()
            .find(|(n, _)| *n == r.solver)
            .map(|(_, e)| e);
        let shap = ex
            .and_then(|e| e.top_shap_features.as_ref())
            .map(|v| v.join(", "))
            .unwrap_or_default();
        let perm = ex
            .and_then(|e| e.top_permutation_features.as_ref())
            .map(|v| v.join(", "))
            .unwrap_or_default();
        let _ = writeln!(
            s,
            "| {} | {} | {:.4} | {:.4} | {:.4} | {} | {shap} | {perm} |",
            r.solver,
            r.scenarios,
            r.mean_clearance,
            r.worst_clearance,
            r.mean_target_error,
            r.collisions
        );
    }
    s
}
