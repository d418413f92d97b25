//! `<solver>+refine`: another solver's joints seed a few damped-least-squares iterations on the
//! exact FK (the common "learned seed + numerical polish" deployment). One DLS run per pose from
//! the seed, no restarts: a good seed converges in a few steps, and a bad one is not rescued by
//! the classical solver's restarts, so the wrapper measures the seed's quality too.
use super::dls::{DlsConfig, DlsIk, DlsRun};
use super::{IkSolution, IkSolver, IkStatus};
use crate::error::Result;
use crate::kinematics::{ArmChain, Joints, Pose};

/// Largest number of DLS steps after the seed.
pub const REFINE_ITERATIONS: usize = 10;

/// Batches from this size on are polished in parallel (below it the hand-off costs about as
/// much as a few DLS runs).
const PARALLEL_MIN_POSES: usize = 64;

pub struct Refined {
    seed: Box<dyn IkSolver>,
    dls: DlsIk,
    chain: ArmChain,
}

impl Refined {
    /// Wraps `seed` with the DLS step of [`DlsConfig::default`] (its tolerances and damping),
    /// at most `iterations` steps per pose.
    pub fn new(seed: Box<dyn IkSolver>, chain: ArmChain, iterations: usize) -> Self {
        let config = DlsConfig {
            max_iterations: iterations,
            initial_guesses: Vec::new(),
            ..DlsConfig::default()
        };
        Refined {
            seed,
            dls: DlsIk::new(chain.clone(), config),
            chain,
        }
    }

    /// Each pose's seed joints and the DLS run from them (also for analysis of the steps taken).
    /// Large batches polish on rayon's pool, as the folded networks infer them: each pose's run
    /// is independent and the results keep the poses' order, so the answers are the same bits
    /// for any thread count.
    pub fn solve_detailed(&self, poses: &[Pose]) -> Result<Vec<(Joints, DlsRun)>> {
        use rayon::prelude::*;
        let seeds = self.seed.solve_batch(poses)?;
        let polish = |(p, s): (&Pose, &IkSolution)| (s.joints, self.dls.run_from(p, s.joints));
        Ok(
            if poses.len() >= PARALLEL_MIN_POSES && rayon::current_num_threads() > 1 {
                poses.par_iter().zip(&seeds).map(polish).collect()
            } else {
                poses.iter().zip(&seeds).map(polish).collect()
            },
        )
    }
}

impl IkSolver for Refined {
    fn name(&self) -> String {
        format!("{}+refine", self.seed.name())
    }

    fn inference_path(&self) -> String {
        format!(
            "{} + f64 DLS refinement (≤ {} steps)",
            self.seed.inference_path(),
            self.dls.config.max_iterations
        )
    }

    /// Status `ok` when the refinement reached the DLS tolerances, else `not_converged` (the
    /// target is unreachable within the limits, or the seed was too far for the step budget);
    /// then the answer is whichever of the seed and the last iterate is closer in position, so
    /// refining never makes an answer worse.
    fn solve_batch(&self, poses: &[Pose]) -> Result<Vec<IkSolution>> {
        Ok(poses
            .iter()
            .zip(self.solve_detailed(poses)?)
            .map(|(p, (seed, r))| {
                if r.converged {
                    return IkSolution {
                        joints: r.joints,
                        status: IkStatus::Ok,
                    };
                }
                let seed_error = self.chain.fk(&seed).error_to(p).0;
                IkSolution {
                    joints: if seed_error < r.position_error {
                        seed
                    } else {
                        r.joints
                    },
                    status: IkStatus::NotConverged,
                }
            })
            .collect())
    }
}
