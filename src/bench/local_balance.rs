//! Local attribution balance per scene: exact interventional Shapley values at the scene's target
//! pose against a small fixed background (seeded), summarised by the balance statistics. Exact
//! rather than sampled so there is no estimator error; the small background keeps 2,000 scenes ×
//! many solvers within the bench budget (2⁷ × background rows per scene, one batched call).
use crate::error::{Context, Result};
use crate::kinematics::ArmChain;
use crate::sim::Scene;
use crate::solvers::IkSolver;
use crate::xai::run::explain_points;
use crate::xai::{self, solver_model::SolverModel};

#[derive(Debug, Clone, Copy)]
pub struct LocalBalance {
    pub entropy: f64,
    pub gini: f64,
    pub max_share: f64,
    pub position_share: f64,
}

impl LocalBalance {
    pub const NAN: LocalBalance = LocalBalance {
        entropy: f64::NAN,
        gini: f64::NAN,
        max_share: f64::NAN,
        position_share: f64::NAN,
    };
}

pub fn local_balances(
    solver: &dyn IkSolver,
    chain: &ArmChain,
    scenes: &[Scene],
    background: usize,
    seed: u64,
) -> Result<Vec<LocalBalance>> {
    let xs: Vec<f64> = scenes.iter().flat_map(|s| s.target.to_array()).collect();
    local_balances_at(solver, chain, &xs, background, seed)
}

/// The local balance at each pose of `xs` (7 values per pose), against `background` seeded rows.
pub fn local_balances_at(
    solver: &dyn IkSolver,
    chain: &ArmChain,
    xs: &[f64],
    background: usize,
    seed: u64,
) -> Result<Vec<LocalBalance>> {
    let (bg, _) = explain_points(chain, background, 1, seed ^ 0x10ca1);
    let model = SolverModel { solver };
    let ex = xai::exact_shapley_many(&model, xs, &bg).context("local attribution")?;
    Ok(ex
        .iter()
        .map(|e| {
            match xai::importance::abs_phi_matrix(e).and_then(|m| xai::balance_matrix(&m)) {
                Ok(b) => LocalBalance {
                    entropy: b.overall.entropy,
                    gini: b.overall.gini,
                    max_share: b.overall.max_share,
                    position_share: b.overall.position_share,
                },
                // A solver whose output does not move at all around this pose has no balance.
                Err(_) => LocalBalance::NAN,
            }
        })
        .collect())
}
