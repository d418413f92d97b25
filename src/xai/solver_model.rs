//! Any `IkSolver` as a `BatchModel` f: R⁷ → Rᴺ (N joints). Perturbed rows (coalitions mixing a test pose with
//! background poses) generally have non-unit quaternions; like every input in the harness they are
//! canonicalised before the solver sees them, so attributions describe the deployed pipeline.
use crate::solvers::IkSolver;
use crate::xai::BatchModel;

pub struct SolverModel<'a> {
    pub solver: &'a dyn IkSolver,
    /// The solver's joint count.
    pub joints: usize,
}

impl BatchModel for SolverModel<'_> {
    fn n_inputs(&self) -> usize {
        7
    }
    fn n_outputs(&self) -> usize {
        self.joints
    }
    fn predict(&self, rows: &[f64]) -> crate::Result<Vec<f64>> {
        let raw: Vec<[f64; 7]> = rows
            .chunks_exact(7)
            .map(|c| c.try_into().unwrap())
            .collect();
        let sols = self.solver.solve_raw(&raw)?;
        if let Some(s) = sols.iter().find(|s| s.joints.len() != self.joints) {
            return Err(crate::Error::Invalid(format!(
                "solver `{}` answered {} joints, expected {}",
                self.solver.name(),
                s.joints.len(),
                self.joints
            )));
        }
        Ok(sols.iter().flat_map(|s| s.joints.iter().copied()).collect())
    }
}
