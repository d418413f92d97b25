//! Damped-least-squares numerical IK: Δq = Jᵀ (J Jᵀ + λ² I)⁻¹ W e (solved as the equal
//! (JᵀJ + λ² I)⁻¹ Jᵀ W e), with e the 6-D pose error (position; orientation as the rotation
//! vector of R* Rᵀ) weighted by W = diag(1,1,1,w,w,w).
//! A 4-DoF arm cannot realise arbitrary orientations, so orientation is weighted below position and
//! convergence asks for the position tolerance and an orientation tolerance. Any number of joints:
//! the step solves an N×N system.
use super::{IkSolution, IkSolver, IkStatus};
use crate::error::Result;
use crate::kinematics::{ArmChain, Joints, Pose};
use nalgebra::{DMatrix, Vector6};
use rand::{Rng, SeedableRng};

#[derive(Debug, Clone)]
pub struct DlsConfig {
    pub damping: f64,
    pub max_iterations: usize,
    /// Position tolerance (m).
    pub position_tolerance: f64,
    /// Orientation tolerance (rad).
    pub orientation_tolerance: f64,
    pub orientation_weight: f64,
    /// Largest joint change per iteration (rad); keeps steps inside the linearisation's validity.
    pub max_step: f64,
    /// Initial guesses tried in order until one converges (deterministic restarts). The
    /// default's are the OpenManipulator-X's; a chain they do not fit gets
    /// [`DlsConfig::guesses_for`] instead (see [`DlsIk::new`]).
    pub initial_guesses: Vec<Joints>,
}

impl Default for DlsConfig {
    fn default() -> Self {
        DlsConfig {
            damping: 0.01,
            max_iterations: 100,
            position_tolerance: 1e-6,
            orientation_tolerance: 1e-4,
            orientation_weight: 0.2,
            max_step: 0.3,
            initial_guesses: vec![
                Joints::from([0.0, 0.0, 0.0, 0.0]),
                Joints::from([0.0, -0.8, 0.6, 0.5]),
                Joints::from([0.0, 0.6, -0.4, 0.8]),
                Joints::from([0.0, 0.3, 0.9, -0.9]),
            ],
        }
    }
}

impl DlsConfig {
    /// Four guesses for any chain: the middle of the joint ranges, then three seeded draws from
    /// the middle 60% of each range (ChaCha8, seed 0: the same guesses on every run).
    pub fn guesses_for(chain: &ArmChain) -> Vec<Joints> {
        let mid = chain.lower.zip_map(&chain.upper, |l, u| 0.5 * (l + u));
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(0);
        let mut guesses = vec![mid];
        for _ in 0..3 {
            guesses.push(mid.zip_map(&chain.upper, |m, u| {
                let half = 0.6 * (u - m);
                m + half * rng.random_range(-1.0..=1.0)
            }));
        }
        guesses
    }

    /// Whether every guess has the chain's joint count and lies within its limits.
    fn fits(&self, chain: &ArmChain) -> bool {
        self.initial_guesses
            .iter()
            .all(|q| q.len() == chain.dof() && chain.within_limits(q, 0.0))
    }
}

#[derive(Debug, Clone)]
pub struct DlsIk {
    chain: ArmChain,
    pub config: DlsConfig,
}

/// Outcome of one DLS run with its final errors and iteration count.
#[derive(Debug, Clone, Copy)]
pub struct DlsRun {
    pub joints: Joints,
    pub position_error: f64,
    pub orientation_error: f64,
    pub iterations: usize,
    pub converged: bool,
}

impl DlsIk {
    /// `config`'s guesses are replaced by [`DlsConfig::guesses_for`] the chain when they do
    /// not fit it (another joint count, or outside its limits).
    pub fn new(chain: ArmChain, mut config: DlsConfig) -> Self {
        if !config.fits(&chain) {
            config.initial_guesses = DlsConfig::guesses_for(&chain);
        }
        DlsIk { chain, config }
    }

    /// One DLS run from `q0` (no restarts): at most `max_iterations` steps, each joint clamped
    /// to its limits. Also the polish step of `+refine` solvers, seeded by another solver.
    pub fn run_from(&self, target: &Pose, q0: Joints) -> DlsRun {
        let c = &self.config;
        let mut q = q0;
        let w = c.orientation_weight;
        let weights = Vector6::new(1.0, 1.0, 1.0, w, w, w);
        let mut it = 0;
        // Stagnation: an unreachable target (or a local minimum against the limits) stops improving;
        // give up on this start after `STALL` iterations without a 0.1% gain in weighted error.
        const STALL: usize = 20;
        let (mut best, mut since_best) = (f64::INFINITY, 0);
        loop {
            let (tool, mut j) = self.chain.tool_and_jacobian(&q);
            let dp = target.position - tool.translation.vector;
            // The rotation vector does not depend on the quaternion's sign (nalgebra takes |w|).
            let dr = (target.orientation * tool.rotation.inverse()).scaled_axis();
            let (pe, oe) = (dp.norm(), dr.norm());
            let converged = pe <= c.position_tolerance && oe <= c.orientation_tolerance;
            let err = pe + w * oe;
            if err < best * 0.999 {
                best = err;
                since_best = 0;
            } else {
                since_best += 1;
            }
            if converged || it >= c.max_iterations || since_best >= STALL {
                return DlsRun {
                    joints: q,
                    position_error: pe,
                    orientation_error: oe,
                    iterations: it,
                    converged,
                };
            }
            let e = Vector6::new(dp.x, dp.y, dp.z, dr.x, dr.y, dr.z).component_mul(&weights);
            for r in 0..6 {
                j.row_mut(r).scale_mut(weights[r]);
            }
            // Jᵀ (J Jᵀ + λ² I)⁻¹ e = (Jᵀ J + λ² I)⁻¹ Jᵀ e: the same step from an N×N system
            // instead of a 6×6 one.
            let n = q.len();
            let jtj = j.transpose() * &j + DMatrix::identity(n, n) * (c.damping * c.damping);
            let Some(chol) = jtj.cholesky() else {
                return DlsRun {
                    joints: q,
                    position_error: pe,
                    orientation_error: oe,
                    iterations: it,
                    converged: false,
                };
            };
            let dq = chol.solve(&(j.transpose() * e));
            let scale = (c.max_step / dq.amax()).min(1.0);
            for k in 0..n {
                q[k] = (q[k] + dq[k] * scale).clamp(self.chain.lower[k], self.chain.upper[k]);
            }
            it += 1;
        }
    }

    /// Runs from each initial guess until one converges; otherwise returns the run with the
    /// smallest position error.
    pub fn solve_detailed(&self, target: &Pose) -> DlsRun {
        let mut best: Option<DlsRun> = None;
        for q0 in &self.config.initial_guesses {
            let run = self.run_from(target, *q0);
            if run.converged {
                return run;
            }
            if best.is_none_or(|b| run.position_error < b.position_error) {
                best = Some(run);
            }
        }
        best.unwrap_or(DlsRun {
            joints: self.chain.zeros(),
            position_error: f64::INFINITY,
            orientation_error: f64::INFINITY,
            iterations: 0,
            converged: false,
        })
    }
}

impl IkSolver for DlsIk {
    fn inference_path(&self) -> String {
        "f64 damped least squares".into()
    }

    fn name(&self) -> String {
        "dls".into()
    }

    fn solve_batch(&self, poses: &[Pose]) -> Result<Vec<IkSolution>> {
        Ok(poses
            .iter()
            .map(|p| {
                let r = self.solve_detailed(p);
                IkSolution {
                    joints: r.joints,
                    status: if r.converged {
                        IkStatus::Ok
                    } else {
                        IkStatus::NotConverged
                    },
                }
            })
            .collect())
    }
}
