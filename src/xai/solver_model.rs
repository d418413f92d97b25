//! Any `IkSolver` as a `BatchModel` f: R⁷ → R⁴. Perturbed rows (coalitions mixing a test pose with
//! background poses) generally have non-unit quaternions; like every input in the harness they are
//! canonicalised before the solver sees them, so attributions describe the deployed pipeline.
use crate::solvers::IkSolver;
use crate::xai::BatchModel;

pub struct SolverModel<'a> {
    pub solver: &'a dyn IkSolver,
}

impl BatchModel for SolverModel<'_> {
    fn n_inputs(&self) -> usize {
        7
    }
    fn n_outputs(&self) -> usize {
        4
    }
    fn predict(&self, rows: &[f64]) -> crate::Result<Vec<f64>> {
        let raw: Vec<[f64; 7]> = rows
            .chunks_exact(7)
            .map(|c| c.try_into().unwrap())
            .collect();
        let sols = self.solver.solve_raw(&raw)?;
        Ok(sols.iter().flat_map(|s| s.joints).collect())
    }
}
