//! `nullspace`: tolerance tasks. A 4-joint arm reaching a 3-D position has a 1-D family of
//! solutions (the approach pitch): the position task's null space, q̇ = J⁺ẋ + (I − J⁺J) k ∇h(q),
//! moves along it (`nullspace_step`). The refinement walks the same family in closed form: joint 1
//! and the elbow branch stay the solver's, joints 2–4 come from the planar IK at each pitch
//! (`PitchFamily`), so every candidate puts the tool point exactly where the solver's goal did.
//! Over the pitches within ±Δ reachable from the solver's without leaving the joint limits, a
//! grid finds the local maxima of the minimum clearance h and a golden-section search refines the
//! highest (h is a minimum of smooth pair distances, so its maximum is often a kink where two pairs
//! tie: a bracketing search needs no gradient there, where gradient steps only zig-zag).
use super::branches::{clearest_branch, Approach};
use super::filter::clearance;
use super::self_motion::SelfMotion;
use super::Observation;
use crate::kinematics::{ArmChain, Joints, Pose, N_JOINTS};
use crate::sim::geometry::ArmGeometry;
use crate::solvers::analytic::PlanarGeometry;
use crate::solvers::ExactIk;
use nalgebra::{Matrix3x4, Matrix4, UnitQuaternion, Vector3, Vector4};
use std::f64::consts::TAU;

#[derive(Debug, Clone)]
pub struct NullspaceConfig {
    /// Approach-pitch tolerance ±Δ (rad) of a planar arm: 0 leaves its goal as the solver gave
    /// it (then `nullspace` equals `direct`).
    pub pitch_tolerance: f64,
    /// Grid points on each side of the solver's pitch.
    pub grid: usize,
    /// Width (rad) at which a bracketed maximum is taken as found.
    pub resolution: f64,
    /// Local maxima of the grid refined (the highest first).
    pub peaks: usize,
    /// On a 7-joint arm: how far (rad) the self-motion's driver joint may move from the solver's
    /// goal (the full pose is kept, so no tolerance task is needed; 0 leaves the goal as given).
    pub self_motion_range: f64,
    /// On an arm without a 1-D family (finitely many answers per pose): how much clearer (m) a
    /// branch's approach must be to replace the solver's goal; negative disables branch choice.
    pub branch_margin: f64,
}

impl Default for NullspaceConfig {
    fn default() -> Self {
        NullspaceConfig {
            pitch_tolerance: 0.0,
            grid: 6,
            resolution: 0.1f64.to_radians(),
            peaks: 2,
            self_motion_range: SELF_MOTION_RANGE,
            branch_margin: BRANCH_MARGIN,
        }
    }
}

impl NullspaceConfig {
    /// The tolerance-task mode: ±20° approach pitch.
    pub fn tolerance_task() -> Self {
        NullspaceConfig {
            pitch_tolerance: 20f64.to_radians(),
            ..NullspaceConfig::default()
        }
    }
}

/// The self-motion range of the default configuration (rad): the final segment of a `direct`
/// path swings the arm by about this much beyond the solver's goal, well within the episode.
pub const SELF_MOTION_RANGE: f64 = 0.25;

/// The branch margin of the default configuration (m): a switch must buy clearly more room than
/// the clearance sampling's own error along a segment.
pub const BRANCH_MARGIN: f64 = 0.002;

#[derive(Debug, Clone, PartialEq)]
pub struct Refined {
    pub joints: Joints,
    /// Change along the family from the solver's goal (rad): the approach pitch on a planar arm,
    /// the driver joint on a 7-joint arm's self-motion.
    pub family_change: f64,
    /// Clearance gained (m).
    pub clearance_gain: f64,
}

/// The approach pitch in the arm's plane: joints 2–4 turn about parallel axes, so it is their
/// sum (up to a constant).
pub fn pitch(q: &Joints) -> f64 {
    q[1] + q[2] + q[3]
}

fn position_jacobian(chain: &ArmChain, q: &Joints) -> Matrix3x4<f64> {
    chain.jacobian(q).fixed_view::<3, 4>(0, 0).into_owned()
}

/// J⁺ = Jᵀ(JJᵀ)⁻¹ of the position Jacobian (None at a singularity).
fn pseudo_inverse(j: &Matrix3x4<f64>) -> Option<nalgebra::Matrix4x3<f64>> {
    let jjt = j * j.transpose();
    Some(j.transpose() * jjt.try_inverse()?)
}

/// Newton corrections q += J⁺(x* − FK(q)) until the tool point is within 1e-9 m of `target`.
fn correct_position(chain: &ArmChain, q: &mut Joints, target: &Vector3<f64>) -> bool {
    for _ in 0..10 {
        let e = target - chain.fk(q).position;
        if e.norm() <= 1e-9 {
            return true;
        }
        let Some(pinv) = pseudo_inverse(&position_jacobian(chain, q)) else {
            return false;
        };
        let dq = pinv * e;
        for k in 0..q.len() {
            q[k] += dq[k];
        }
    }
    (target - chain.fk(q).position).norm() <= 1e-9
}

/// One null-space step from `q` along the clearance gradient `grad` (then back onto `target`):
/// the tool point stays put to the Newton tolerance.
pub fn nullspace_step(
    chain: &ArmChain,
    q: &Joints,
    grad: &Joints,
    gain: f64,
    max_step: f64,
    target: &Vector3<f64>,
) -> Option<Joints> {
    let j = position_jacobian(chain, q);
    let pinv = pseudo_inverse(&j)?;
    let projector = Matrix4::identity() - pinv * j;
    let mut dq = projector * Vector4::from_column_slice(grad) * gain;
    let n = dq.amax();
    if n > max_step {
        dq *= max_step / n;
    }
    let mut next = Joints::from_fn(q.len(), |k| q[k] + dq[k]);
    correct_position(chain, &mut next, target).then_some(next)
}

/// The solutions that put the tool point where `goal` puts it, by approach pitch.
pub struct PitchFamily<'a> {
    chain: &'a ArmChain,
    planar: PlanarGeometry,
    goal: Joints,
    position: Vector3<f64>,
    /// The goal's elbow branch (index into `PlanarGeometry::consistent_candidates`).
    branch: usize,
}

impl<'a> PitchFamily<'a> {
    /// The family through `goal`; `None` if the chain is not planar or neither elbow branch
    /// reproduces the goal (a goal on the yaw axis).
    pub fn through(chain: &'a ArmChain, goal: &Joints) -> Option<Self> {
        let planar = PlanarGeometry::from_chain(chain).ok()?;
        let mut family = PitchFamily {
            chain,
            planar,
            goal: *goal,
            position: chain.fk(goal).position,
            branch: 0,
        };
        let error = |f: &PitchFamily| {
            f.unlimited(pitch(goal))
                .map_or(f64::INFINITY, |q| goal.max_change(&q))
        };
        let e0 = error(&family);
        family.branch = 1;
        let e1 = error(&family);
        family.branch = usize::from(e1 < e0);
        (e0.min(e1) <= 1e-9).then_some(family)
    }

    /// The planar IK's answer at `pitch` on this branch, each angle taken within half a turn of
    /// the goal's (the family moves every joint by less than that within the tolerance), before
    /// the joint limits.
    fn unlimited(&self, pitch: f64) -> Option<Joints> {
        let pose = Pose {
            position: self.position,
            orientation: UnitQuaternion::from_axis_angle(&Vector3::z_axis(), self.goal[0])
                * UnitQuaternion::from_axis_angle(&Vector3::y_axis(), pitch),
        };
        let open = (
            Joints::from([f64::NEG_INFINITY; N_JOINTS]),
            Joints::from([f64::INFINITY; N_JOINTS]),
        );
        let (q, exact) = self.planar.consistent_candidates(&pose, &open.0, &open.1)[self.branch];
        let g = &self.goal;
        exact.then(|| q.zip_map(g, |q, g| q + ((g - q) / TAU).round() * TAU))
    }

    /// The family's member at approach pitch `pitch`, if reachable and within the joint limits.
    pub fn at(&self, pitch: f64) -> Option<Joints> {
        self.unlimited(pitch)
            .filter(|q| self.chain.within_limits(q, 0.0))
    }
}

/// The solver's goal refined for the `nullspace` executor: along its 1-D family where there is
/// one ([`refine_goal`]: a planar or a 7-joint arm), else to the branch of the same pose whose approach from `from` (the
/// previous waypoint's answer) is clearest ([`clearest_branch`]).
pub fn refine(
    chain: &ArmChain,
    geometry: &ArmGeometry,
    observation: &Observation,
    exact: &ExactIk,
    approach: &Approach,
    goal: &Joints,
    cfg: &NullspaceConfig,
) -> Refined {
    let continuous = chain.dof() == 7 || PlanarGeometry::from_chain(chain).is_ok();
    let branch = (!continuous && cfg.branch_margin >= 0.0)
        .then(|| {
            clearest_branch(
                chain,
                geometry,
                observation,
                exact,
                approach,
                goal,
                cfg.branch_margin,
            )
        })
        .flatten();
    match branch {
        Some(b) => Refined {
            joints: b.joints,
            family_change: b.change,
            clearance_gain: b.clearance_gain,
        },
        None => refine_goal(chain, geometry, observation, goal, cfg),
    }
}

/// The 1-D goal family `refine_goal` searches, by its offset from the solver's goal.
enum Family<'a> {
    /// A planar arm's tolerance task, with the goal's pitch.
    Pitch(PitchFamily<'a>, f64),
    /// A 7-joint arm's self-motion.
    SelfMotion(SelfMotion<'a>),
}

impl Family<'_> {
    fn at(&self, offset: f64) -> Option<Joints> {
        match self {
            Family::Pitch(f, p0) => f.at(p0 + offset),
            Family::SelfMotion(f) => f.at(offset),
        }
    }

    /// How far `q` lies along the family from `goal` (rad).
    fn change(&self, goal: &Joints, q: &Joints) -> f64 {
        match self {
            Family::Pitch(_, p0) => pitch(q) - p0,
            Family::SelfMotion(f) => q[f.driver()] - goal[f.driver()],
        }
    }
}

/// The goal moved along the null space to the pitch within ±Δ that maximises clearance (on a
/// 7-joint arm: along its self-motion, the driver joint within ±`self_motion_range`; "pitch"
/// below stands for the family's offset).
///
/// A grid of `2 grid + 1` pitches, outwards from the solver's on each side until the family leaves
/// the joint limits or the workspace (pitches beyond are not reachable along the null space),
/// locates the local maxima of the minimum clearance h; the `peaks` highest are refined by a
/// golden-section search between their grid neighbours (a neighbour outside the limits still
/// bounds the bracket: the maximum may lie on the limit) down to `resolution`.
pub fn refine_goal(
    chain: &ArmChain,
    geometry: &ArmGeometry,
    observation: &Observation,
    goal: &Joints,
    cfg: &NullspaceConfig,
) -> Refined {
    let unchanged = Refined {
        joints: *goal,
        family_change: 0.0,
        clearance_gain: 0.0,
    };
    let self_motion = SelfMotion::through(chain, goal);
    let tolerance = match self_motion {
        Some(_) => cfg.self_motion_range,
        None => cfg.pitch_tolerance,
    };
    if tolerance <= 0.0 || cfg.grid == 0 {
        return unchanged;
    }
    let start = clearance(chain, geometry, observation, goal);
    let family = match self_motion {
        Some(f) => Some(Family::SelfMotion(f)),
        None => PitchFamily::through(chain, goal).map(|f| Family::Pitch(f, pitch(goal))),
    };
    let Some(family) = family.filter(|_| start.is_finite()) else {
        return unchanged; // no 1-D family here, or no obstacle present: nothing to clear
    };
    let sample = |dp: f64| {
        let q = family.at(dp)?;
        Some((dp, q, clearance(chain, geometry, observation, &q)))
    };
    let step = tolerance / cfg.grid as f64;
    let mut grid = vec![(0.0, *goal, start)];
    let mut ends = [0.0, 0.0];
    for (side, end) in [-1.0, 1.0].into_iter().zip(&mut ends) {
        *end = side * tolerance;
        for i in 1..=cfg.grid {
            match sample(side * i as f64 * step) {
                Some(s) => grid.push(s),
                None => {
                    *end = side * i as f64 * step;
                    break;
                }
            }
        }
    }
    grid.sort_by(|a, b| a.0.total_cmp(&b.0));
    let value = |i: usize| grid[i].2;
    let mut peaks: Vec<usize> = (0..grid.len())
        .filter(|&i| i == 0 || value(i) >= value(i - 1))
        .filter(|&i| i + 1 == grid.len() || value(i) >= value(i + 1))
        .collect();
    peaks.sort_by(|&a, &b| value(b).total_cmp(&value(a)));
    let mut best = grid
        .iter()
        .copied()
        .max_by(|a, b| a.2.total_cmp(&b.2).then(b.0.abs().total_cmp(&a.0.abs())))
        .expect("the goal is sampled");
    let invphi = (5f64.sqrt() - 1.0) / 2.0;
    let h = |dp: f64| sample(dp).map_or((f64::NEG_INFINITY, None), |(_, q, c)| (c, Some(q)));
    for &i in peaks.iter().take(cfg.peaks) {
        let (mut a, mut b) = (
            if i == 0 { ends[0] } else { grid[i - 1].0 },
            if i + 1 == grid.len() {
                ends[1]
            } else {
                grid[i + 1].0
            },
        );
        let (mut x1, mut x2) = (b - invphi * (b - a), a + invphi * (b - a));
        let (mut f1, mut f2) = (h(x1), h(x2));
        for (x, (c, q)) in [(x1, f1), (x2, f2)] {
            if let Some(q) = q.filter(|_| c > best.2) {
                best = (x, q, c);
            }
        }
        while b - a > cfg.resolution {
            if f1.0 >= f2.0 {
                (b, x2, f2) = (x2, x1, f1);
                x1 = b - invphi * (b - a);
                f1 = h(x1);
                if let Some(q) = f1.1.filter(|_| f1.0 > best.2) {
                    best = (x1, q, f1.0);
                }
            } else {
                (a, x1, f1) = (x1, x2, f2);
                x2 = a + invphi * (b - a);
                f2 = h(x2);
                if let Some(q) = f2.1.filter(|_| f2.0 > best.2) {
                    best = (x2, q, f2.0);
                }
            }
        }
    }
    let (dp, q, c) = best;
    if dp == 0.0 {
        return unchanged;
    }
    Refined {
        joints: q,
        family_change: family.change(goal, &q),
        clearance_gain: c - start,
    }
}
