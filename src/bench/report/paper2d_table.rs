//! The paper's planar protocol (suite `paper2d`, Fig. 16 table) for every solver, beside the
//! published values: mean clearance, mean target error and collisions over 10 and over N scenarios,
//! with the top SHAP and permutation features per joint from the global attribution analysis.
use crate::bench::report::document::{Block, Table};
use crate::error::{Context, Result};
use crate::explain::ExplainSummary;
use crate::paper2d::{self, EvalConfig, ScenarioConfig, PUBLISHED};
use crate::schema::paper2d::Paper2dRow;
use crate::solvers::IkSolver;

/// Columns of the measured table in `paper2d.md`.
const MEASURED_COLUMNS: &str =
    "solver | scenarios | mean clearance | worst clearance | mean target error | collisions | top SHAP feature per joint | top permutation feature per joint";

pub fn evaluate(solver: &dyn IkSolver, seed: u64, scenarios: usize) -> Result<Paper2dRow> {
    let sc = paper2d::generate_scenarios(seed, scenarios as u64, &ScenarioConfig::default())
        .context("paper2d")?;
    let f = |poses: &[[f64; 7]]| -> Result<Vec<[f64; 4]>> {
        Ok(solver
            .solve_raw(poses)?
            .into_iter()
            .map(|s| s.joints.as4())
            .collect())
    };
    let ev = paper2d::evaluate(&f, &sc, &EvalConfig::default()).context("paper2d")?;
    Ok(Paper2dRow {
        solver: solver.name(),
        scenarios,
        mean_clearance: ev.aggregate.mean_clearance,
        worst_clearance: ev.aggregate.worst_clearance,
        mean_target_error: ev.aggregate.mean_target_error,
        collisions: ev.aggregate.collision_count,
        top_shap_features: String::new(),
        top_permutation_features: String::new(),
    })
}

/// Attaches each solver's top SHAP and permutation features from its global attribution run.
pub fn attach_top_features(rows: &mut [Paper2dRow], explains: &[(String, ExplainSummary)]) {
    for r in rows {
        if let Some((_, e)) = explains.iter().find(|(n, _)| *n == r.solver) {
            r.top_shap_features = e
                .top_shap_features
                .as_ref()
                .map(|v| v.join(", "))
                .unwrap_or_default();
            r.top_permutation_features = e
                .top_permutation_features
                .as_ref()
                .map(|v| v.join(", "))
                .unwrap_or_default();
        }
    }
}

/// `paper2d.md` as report blocks: the published values, then the rows of `paper2d.csv`.
pub fn blocks(rows: &[Paper2dRow]) -> Vec<Block> {
    let published = Table::with_columns("model | clearance | target error | collisions").with_rows(
        PUBLISHED,
        |p| {
            vec![
                p.model.to_string(),
                format!("{:.4}", p.clearance),
                format!("{:.4}", p.target_error),
                if p.collision { "yes" } else { "no" }.to_string(),
            ]
        },
    );
    let measured = Table::with_columns(MEASURED_COLUMNS).with_rows(rows, |r| {
        vec![
            r.solver.clone(),
            r.scenarios.to_string(),
            format!("{:.4}", r.mean_clearance),
            format!("{:.4}", r.worst_clearance),
            format!("{:.4}", r.mean_target_error),
            r.collisions.to_string(),
            r.top_shap_features.clone(),
            r.top_permutation_features.clone(),
        ]
    });
    let mut blocks = vec![
        Block::Paragraph(
            "Published (paper §5.1, Fig. 16; 10 scenarios, one obstacle set shown):".into(),
        ),
        Block::Table(published),
    ];
    if rows.is_empty() {
        blocks.push(Block::Paragraph(NOT_MEASURED.into()));
    } else {
        blocks.push(Block::Paragraph(
            "Measured here (same protocol: links [2.0, 1.8, 1.5, 1.0], cumulative-angle FK, target fed as (x, y, 0) with the identity quaternion):".into(),
        ));
        blocks.push(Block::Table(measured));
    }
    blocks
}

/// What `paper2d.md` says when no solver ran the protocol (another arm, or no scenario counts).
const NOT_MEASURED: &str = "Not measured in this run: the planar protocol feeds the paper's \
     4-joint arm, so it runs on the OpenManipulator-X only, with the `paper2d_scenarios` counts \
     of the bench configuration.";

#[cfg(test)]
mod tests {
    use super::*;
    use crate::bench::report::document::to_markdown;

    #[test]
    fn an_empty_run_says_why_instead_of_an_empty_table() {
        let text = to_markdown(&blocks(&[]));
        assert!(text.contains("Not measured in this run"), "{text}");
        assert!(!text.contains("Measured here"), "{text}");
        let row = Paper2dRow {
            solver: "analytic".into(),
            scenarios: 10,
            mean_clearance: 1.0,
            worst_clearance: 0.5,
            mean_target_error: 0.0,
            collisions: 0,
            top_shap_features: String::new(),
            top_permutation_features: String::new(),
        };
        let text = to_markdown(&blocks(&[row]));
        assert!(text.contains("| analytic | 10 | 1.0000 |"), "{text}");
        assert!(!text.contains("Not measured"), "{text}");
    }
}
