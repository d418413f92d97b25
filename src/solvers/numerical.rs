//! The numerical reference IK for any serial chain: Levenberg–Marquardt on the full pose error from
//! a fixed, seeded set of starts within the joint limits (projected back into them after every
//! step). The starts are drawn once per solver, so a solution is a pure function of (chain, seed,
//! target) — the same on every thread. `branches` returns every distinct solution the starts
//! reach; for a redundant arm these are samples of its self-motion.
use crate::kinematics::{Pose, SerialChain};
use nalgebra::{DMatrix, DVector, Vector6};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

#[derive(Debug, Clone, PartialEq)]
pub struct NumericalConfig {
    /// Starts tried in order (the first is the middle of the limits).
    pub starts: usize,
    /// LM iterations per start (a rejected step counts as one).
    pub max_iterations: usize,
    /// Converged when the position error (m) and orientation error (rad) are both below these.
    pub position_tolerance: f64,
    pub orientation_tolerance: f64,
    /// Metres per radian in the error vector: how much one radian of orientation error weighs
    /// against position error while descending (the tolerances decide convergence).
    pub rotation_scale: f64,
    pub seed: u64,
    /// Two solutions are distinct branches when some joint differs by more than this (rad or m).
    pub distinct: f64,
}

impl Default for NumericalConfig {
    fn default() -> Self {
        NumericalConfig {
            starts: 128,
            max_iterations: 200,
            // 1e-10 m = 1e-7 mm, a decade below the 1e-6 mm the reference must reach.
            position_tolerance: 1e-10,
            orientation_tolerance: 1e-10,
            rotation_scale: 0.1,
            seed: 0,
            distinct: 1e-3,
        }
    }
}

/// One descent's end point.
#[derive(Debug, Clone, PartialEq)]
pub struct NumericalSolution {
    /// Always within the joint limits (the best point reached when not converged).
    pub joints: Vec<f64>,
    pub converged: bool,
    /// m and rad.
    pub position_error: f64,
    pub orientation_error: f64,
    /// Index of the start that produced it (0 = the hint when one was given).
    pub start: usize,
}

#[derive(Debug, Clone)]
pub struct NumericalIk {
    chain: SerialChain,
    config: NumericalConfig,
    starts: Vec<Vec<f64>>,
}

impl NumericalIk {
    pub fn new(chain: SerialChain, config: NumericalConfig) -> Self {
        let mut rng = ChaCha8Rng::seed_from_u64(config.seed);
        let middle: Vec<f64> = chain
            .dofs
            .iter()
            .map(|d| 0.5 * (d.lower + d.upper))
            .collect();
        let mut starts = vec![middle];
        while starts.len() < config.starts.max(1) {
            starts.push(
                chain
                    .dofs
                    .iter()
                    .map(|d| rng.random_range(d.lower..=d.upper))
                    .collect(),
            );
        }
        NumericalIk {
            chain,
            config,
            starts,
        }
    }

    pub fn chain(&self) -> &SerialChain {
        &self.chain
    }

    pub fn config(&self) -> &NumericalConfig {
        &self.config
    }

    /// The first converged solution, trying `hint` (if any) before the seeded starts; when none
    /// converges, the end point with the smallest error.
    pub fn solve(&self, target: &Pose, hint: Option<&[f64]>) -> NumericalSolution {
        let mut best: Option<NumericalSolution> = None;
        for (i, start) in hint
            .into_iter()
            .chain(self.starts.iter().map(Vec::as_slice))
            .enumerate()
        {
            let s = self.descend(target, start, i, self.config.max_iterations);
            if s.converged {
                return s;
            }
            if best.as_ref().is_none_or(|b| self.cost(&s) < self.cost(b)) {
                best = Some(s);
            }
        }
        best.expect("at least one start")
    }

    /// The converged solution nearest `seed`: the descent from the seed when it converges, else
    /// the nearest of every branch the seeded starts reach (largest joint difference); when none
    /// converges, the end point with the smallest error.
    pub fn solve_nearest(&self, target: &Pose, seed: &[f64]) -> NumericalSolution {
        let first = self.descend(target, seed, 0, self.config.max_iterations);
        if first.converged {
            return first;
        }
        let mut best: Option<NumericalSolution> = None;
        let mut fallback = first;
        for (i, start) in self.starts.iter().enumerate() {
            let s = self.descend(target, start, i + 1, self.config.max_iterations);
            if s.converged {
                let nearer = best.as_ref().is_none_or(|b| {
                    self.joint_distance(&s.joints, seed) < self.joint_distance(&b.joints, seed)
                });
                if nearer {
                    best = Some(s);
                }
            } else if self.cost(&s) < self.cost(&fallback) {
                fallback = s;
            }
        }
        best.unwrap_or(fallback)
    }

    /// One descent of at most `iterations` from `start` (a closed form's seed, say), without
    /// other starts.
    pub fn polish(&self, target: &Pose, start: &[f64], iterations: usize) -> NumericalSolution {
        self.descend(target, start, 0, iterations)
    }

    /// Every distinct converged solution the starts reach, in start order.
    pub fn branches(&self, target: &Pose) -> Vec<Vec<f64>> {
        let mut found: Vec<Vec<f64>> = Vec::new();
        for (i, start) in self.starts.iter().enumerate() {
            self.keep_distinct(
                &mut found,
                self.descend(target, start, i, self.config.max_iterations),
            );
        }
        found
    }

    /// Adds `s`'s joints to `found` when it converged to a branch not already there.
    pub fn keep_distinct(&self, found: &mut Vec<Vec<f64>>, s: NumericalSolution) {
        let new = found
            .iter()
            .all(|f| self.joint_distance(f, &s.joints) > self.config.distinct);
        if s.converged && new {
            found.push(s.joints);
        }
    }

    /// Largest joint difference, a full turn apart counting as none for continuous joints.
    pub fn joint_distance(&self, a: &[f64], b: &[f64]) -> f64 {
        a.iter()
            .zip(b)
            .zip(&self.chain.dofs)
            .map(|((x, y), d)| {
                let diff = (x - y).abs();
                if d.continuous {
                    let turn = std::f64::consts::TAU;
                    let r = diff % turn;
                    r.min(turn - r)
                } else {
                    diff
                }
            })
            .fold(0.0, f64::max)
    }

    fn cost(&self, s: &NumericalSolution) -> f64 {
        s.position_error + self.config.rotation_scale * s.orientation_error
    }

    /// Weighted pose error (position m; orientation as a world-frame rotation vector × scale).
    fn error(&self, target: &Pose, q: &[f64]) -> (Vector6<f64>, DMatrix<f64>) {
        let (tool, mut jac) = self.chain.tool_and_jacobian(q);
        let dp = target.position - tool.translation.vector;
        let dr = (target.orientation * tool.rotation.inverse()).scaled_axis();
        let s = self.config.rotation_scale;
        for r in 3..6 {
            for c in 0..jac.ncols() {
                jac[(r, c)] *= s;
            }
        }
        let e = Vector6::new(dp.x, dp.y, dp.z, s * dr.x, s * dr.y, s * dr.z);
        (e, jac)
    }

    fn descend(
        &self,
        target: &Pose,
        start: &[f64],
        index: usize,
        iterations: usize,
    ) -> NumericalSolution {
        let n = self.chain.dof();
        let mut q = start.to_vec();
        self.project(&mut q);
        let (mut e, mut jac) = self.error(target, &q);
        let mut lambda = 1e-3;
        for _ in 0..iterations {
            if self.within_tolerance(&e) {
                break;
            }
            let jt = jac.transpose();
            let mut normal = &jt * &jac;
            for k in 0..n {
                normal[(k, k)] += lambda;
            }
            let rhs: DVector<f64> = &jt * DVector::from_column_slice(e.as_slice());
            let Some(step) = normal.cholesky().map(|c| c.solve(&rhs)) else {
                lambda *= 10.0;
                continue;
            };
            let mut trial: Vec<f64> = q.iter().zip(step.iter()).map(|(a, b)| a + b).collect();
            self.project(&mut trial);
            let (te, tj) = self.error(target, &trial);
            if te.norm_squared() < e.norm_squared() {
                (q, e, jac) = (trial, te, tj);
                lambda = (lambda / 3.0).max(1e-12);
            } else {
                lambda = (lambda * 4.0).min(1e9);
            }
        }
        let s = self.config.rotation_scale;
        let position_error = e.fixed_rows::<3>(0).norm();
        let orientation_error = e.fixed_rows::<3>(3).norm() / s;
        NumericalSolution {
            converged: self.within_tolerance(&e),
            joints: q,
            position_error,
            orientation_error,
            start: index,
        }
    }

    fn within_tolerance(&self, e: &Vector6<f64>) -> bool {
        e.fixed_rows::<3>(0).norm() <= self.config.position_tolerance
            && e.fixed_rows::<3>(3).norm() / self.config.rotation_scale
                <= self.config.orientation_tolerance
    }

    /// Into the limits: clamped, or wrapped into one turn for continuous joints.
    fn project(&self, q: &mut [f64]) {
        for (v, d) in q.iter_mut().zip(&self.chain.dofs) {
            *v = if d.continuous {
                wrap_angle(*v)
            } else {
                v.clamp(d.lower, d.upper)
            };
        }
    }
}

/// An angle into (−π, π].
pub fn wrap_angle(angle: f64) -> f64 {
    use std::f64::consts::{PI, TAU};
    let w = (angle + PI).rem_euclid(TAU) - PI;
    if w <= -PI {
        w + TAU
    } else {
        w
    }
}
