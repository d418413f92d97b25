//! `nullspace`: tolerance tasks. A 4-joint arm reaching a 3-D position has a 1-D family of
//! solutions (the approach pitch). Starting from the solver's goal, the refinement moves along
//! the position task's null space, q̇ = J⁺ẋ + (I − J⁺J) k ∇h(q), with h the minimum clearance
//! (parry witness points, `filter::barriers`) and ẋ the correction back onto the target position,
//! keeping the pitch within ±Δ of the solver's and every joint within its limits; each step is
//! kept only if it raises the clearance.
use super::filter::{barriers, clearance};
use super::Observation;
use crate::kinematics::{ArmChain, Joints, N_JOINTS};
use crate::sim::geometry::ArmGeometry;
use nalgebra::{Matrix3x4, Matrix4, Vector3, Vector4};

#[derive(Debug, Clone)]
pub struct NullspaceConfig {
    /// Approach-pitch tolerance ±Δ (rad): 0 leaves the goal as the solver gave it (then
    /// `nullspace` equals `direct`).
    pub pitch_tolerance: f64,
    /// Null-space gain k (rad per metre of clearance gradient, per step).
    pub gain: f64,
    /// Largest null-space step (rad).
    pub max_step: f64,
    pub steps: usize,
}

impl Default for NullspaceConfig {
    fn default() -> Self {
        NullspaceConfig {
            pitch_tolerance: 0.0,
            gain: 1.0,
            max_step: 0.05,
            steps: 30,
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

#[derive(Debug, Clone, PartialEq)]
pub struct Refined {
    pub joints: Joints,
    /// Pitch change from the solver's goal (rad).
    pub pitch_change: f64,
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
        for k in 0..N_JOINTS {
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
    let mut next: Joints = std::array::from_fn(|k| q[k] + dq[k]);
    correct_position(chain, &mut next, target).then_some(next)
}

/// The gradient of the minimum clearance at `q` (the closest pair's), with that clearance.
fn clearance_gradient(
    chain: &ArmChain,
    geometry: &ArmGeometry,
    observation: &Observation,
    q: &Joints,
) -> Option<Joints> {
    barriers(chain, geometry, observation, q, 0.1)
        .into_iter()
        .min_by(|a, b| a.distance.total_cmp(&b.distance))
        .map(|b| b.gradient)
}

/// A null-space step scaled by `scale`, shortened to end on the edge of the pitch tolerance;
/// `None` if it leaves the joint limits or the tool point cannot be held.
fn step_within_tolerance(
    chain: &ArmChain,
    q: &Joints,
    grad: &Joints,
    goal: &Joints,
    cfg: &NullspaceConfig,
    scale: f64,
    target: &Vector3<f64>,
) -> Option<Joints> {
    let (gain, max_step) = (cfg.gain * scale, cfg.max_step * scale);
    let mut next = nullspace_step(chain, q, grad, gain, max_step, target)?;
    let (now, turn) = (pitch(q) - pitch(goal), pitch(&next) - pitch(q));
    if (now + turn).abs() > cfg.pitch_tolerance && turn.abs() > 1e-12 {
        // End on the tolerance's edge (the pitch is nearly linear along a short step).
        let edge = cfg.pitch_tolerance.copysign(now + turn);
        let r = ((edge - now) / turn).clamp(0.0, 1.0);
        next = nullspace_step(chain, q, grad, gain * r, max_step * r, target)?;
    }
    let inside = chain.within_limits(&next, 0.0)
        && (pitch(&next) - pitch(goal)).abs() <= cfg.pitch_tolerance + 1e-3;
    inside.then_some(next)
}

/// The goal moved along the null space to the pitch within ±Δ that maximises clearance.
pub fn refine_goal(
    chain: &ArmChain,
    geometry: &ArmGeometry,
    observation: &Observation,
    goal: &Joints,
    cfg: &NullspaceConfig,
) -> Refined {
    let unchanged = Refined {
        joints: *goal,
        pitch_change: 0.0,
        clearance_gain: 0.0,
    };
    if cfg.pitch_tolerance <= 0.0 {
        return unchanged;
    }
    let target = chain.fk(goal).position;
    let start_clearance = clearance(chain, geometry, observation, goal);
    let (mut q, mut c) = (*goal, start_clearance);
    for _ in 0..cfg.steps {
        let Some(grad) = clearance_gradient(chain, geometry, observation, &q) else {
            break; // nothing within reach of the gradient: already clear
        };
        // A backtracking line search along the null-space direction.
        let improved = [1.0, 0.5, 0.25, 0.125].into_iter().find_map(|scale| {
            let next = step_within_tolerance(chain, &q, &grad, goal, cfg, scale, &target)?;
            let cn = clearance(chain, geometry, observation, &next);
            (cn > c).then_some((next, cn))
        });
        match improved {
            Some(better) => (q, c) = better,
            None => break,
        }
    }
    if q == *goal {
        return unchanged;
    }
    Refined {
        joints: q,
        pitch_change: pitch(&q) - pitch(goal),
        clearance_gain: c - start_clearance,
    }
}
