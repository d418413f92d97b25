//! `<net>+mc<N>`: MC-dropout, the mean of N seeded dropout masks (batch norm in eval mode), for
//! the native architectures with dropout. Eval mode stays the default (what PyTorch users get);
//! this variant shows what averaging sub-networks buys, beside it in the accuracy tables.
use super::{IkSolution, IkSolver};
use crate::error::{Error, Result};
use crate::kinematics::Pose;
use crate::nets::IkNet;

/// Master seed of the masks: fixed, so `+mc<N>` names one deterministic solver.
pub const MC_DROPOUT_SEED: u64 = 0;

pub struct McDropout {
    pub net: IkNet,
    pub masks: usize,
    pub seed: u64,
    pub label: String,
}

impl IkSolver for McDropout {
    fn name(&self) -> String {
        format!("{}+mc{}", self.label, self.masks)
    }

    fn inference_path(&self) -> String {
        format!("libtorch, mean of {} seeded dropout masks", self.masks)
    }

    fn solve_batch(&self, poses: &[Pose]) -> Result<Vec<IkSolution>> {
        let raw: Vec<[f64; 7]> = poses.iter().map(|p| p.to_array()).collect();
        let joints = self
            .net
            .predict_mc(&raw, self.masks, self.seed)
            .map_err(|e| Error::Solver {
                solver: self.name(),
                source: Box::new(e),
            })?;
        Ok(super::neural::ok_solutions(joints))
    }
}
