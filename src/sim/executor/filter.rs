//! `filtered`: a control-barrier-function safety filter on the commanded joint velocity.
//!
//! With h_i(q, t) = d_i(q, t) − margin for every (arm shape, obstacle) pair closer than
//! `influence` (d_i the signed distance of `sim::distance`), the filter keeps
//! ḣ_i + α h_i ≥ 0, i.e. a_i·q̇ + b_i ≥ 0 with a_i = ∇_q h_i = J_p(q)ᵀ n_i (J_p the positional
//! Jacobian of the arm's witness point, n_i the unit normal from the obstacle to the arm) and
//! b_i = −n_i·v_obs + α h_i (v_obs the obstacle's sensed velocity). One active constraint has the
//! closed form q̇ = q̇_des + max(0, −(a·q̇_des + b)) a/|a|²; several are handled by cyclic
//! projection onto each half-space (`sweeps` passes), which converges to the QP's solution for a
//! feasible intersection. The constraint is evaluated at the set-point the servos are driven to
//! (the PD servo tracks it within about a millimetre), the result rate-limited uniformly so
//! its direction is kept.
use super::{Observation, SensedObstacle};
use crate::kinematics::{ArmChain, Joints, MAX_JOINTS};
use crate::sim::distance::{proximity, signed_distance};
use crate::sim::geometry::{ArmGeometry, ArmShape};
use nalgebra::{Isometry3, Vector3};
use std::sync::Arc;

#[derive(Debug, Clone)]
pub struct FilterConfig {
    /// Clearance the filter keeps (m).
    pub margin: f64,
    /// Barrier rate α (1/s): h may decay at most like e^(−α t).
    pub alpha: f64,
    /// Pairs farther apart than this are left out (m).
    pub influence: f64,
    /// Cyclic projection passes over the active constraints.
    pub sweeps: usize,
}

impl Default for FilterConfig {
    fn default() -> Self {
        FilterConfig {
            margin: 0.005,
            alpha: 20.0,
            influence: 0.05,
            sweeps: 3,
        }
    }
}

/// One barrier constraint a·q̇ + b ≥ 0 before α and the margin are applied.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Barrier {
    /// Signed distance of the pair (m).
    pub distance: f64,
    /// ∇_q d (m/rad).
    pub gradient: Joints,
    /// −n·v_obs: how fast the obstacle's own motion changes d (m/s).
    pub drift: f64,
}

/// The nearest (arm shape, obstacle) pair at shape poses `poses`: (signed distance, shape index,
/// obstacle index); `None` without a present obstacle.
///
/// The pairs are visited nearest first by the gap between their bounding spheres, a lower bound
/// on their signed distance (also when overlapping: moving apart by that gap separates them), so
/// the search stops at the first pair whose bound reaches the best distance found.
fn nearest_pair(
    geometry: &ArmGeometry,
    observation: &Observation,
    poses: &[Isometry3<f64>],
) -> Option<(f64, usize, usize)> {
    let spheres = geometry.shape_spheres(poses);
    let mut pairs = Vec::with_capacity(spheres.len() * observation.obstacles.len());
    for (oi, o) in observation.obstacles.iter().enumerate() {
        let Some(p) = o.position else { continue };
        for (si, (c, r)) in spheres.iter().enumerate() {
            pairs.push(((c - p).norm() - r - o.bounding_radius, si, oi));
        }
    }
    pairs.sort_by(|a, b| a.0.total_cmp(&b.0));
    let mut best: Option<(f64, usize, usize)> = None;
    for (bound, si, oi) in pairs {
        if best.is_some_and(|(d, _, _)| bound >= d) {
            break;
        }
        let o = &observation.obstacles[oi];
        let at = obstacle_pose(o).expect("only present obstacles are paired");
        let d = signed_distance(&poses[si], &geometry.shapes[si].shape, &at, &o.shape);
        if best.is_none_or(|(b, _, _)| d < b) {
            best = Some((d, si, oi));
        }
    }
    best
}

fn obstacle_pose(o: &SensedObstacle) -> Option<Isometry3<f64>> {
    o.position.map(|p| Isometry3::translation(p.x, p.y, p.z))
}

/// Minimum signed distance of the arm at `q` to every present obstacle (∞ without any).
pub fn clearance(
    chain: &ArmChain,
    geometry: &ArmGeometry,
    observation: &Observation,
    q: &Joints,
) -> f64 {
    let poses = geometry.shape_poses(chain, q);
    nearest_pair(geometry, observation, &poses).map_or(f64::INFINITY, |(d, _, _)| d)
}

/// ∂p/∂q for a point `p` rigidly attached to chain link `link`: z_k × (p − o_k) for the joints
/// that move the link, zero for the others.
fn point_jacobian(
    chain: &ArmChain,
    frames: &[Isometry3<f64>],
    link: usize,
    p: &Vector3<f64>,
) -> [Vector3<f64>; MAX_JOINTS] {
    let after = chain.links[link].attached_after;
    std::array::from_fn(|k| {
        if after > k {
            let f = &frames[k + 1];
            let z = f.rotation * chain.joint_origin(k).1.into_inner();
            z.cross(&(p - f.translation.vector))
        } else {
            Vector3::zeros()
        }
    })
}

/// One (arm shape at `pose`, obstacle) pair as a barrier, if closer than `prediction` (m), with
/// the gradient of its distance from the witness point on the arm.
fn pair_barrier(
    chain: &ArmChain,
    frames: &[Isometry3<f64>],
    shape: &ArmShape,
    pose: &Isometry3<f64>,
    o: &SensedObstacle,
    prediction: f64,
) -> Option<Barrier> {
    let contact = proximity(pose, &shape.shape, &obstacle_pose(o)?, &o.shape, prediction)?;
    let witness = contact.point1;
    // normal1 points from the arm to the obstacle; n from the obstacle to the arm.
    let n = -contact.normal1;
    let jac = point_jacobian(chain, frames, shape.chain_link, &witness);
    Some(Barrier {
        distance: contact.distance,
        gradient: Joints::from_fn(chain.dof(), |k| n.dot(&jac[k])),
        drift: -n.dot(&o.velocity),
    })
}

/// Every (arm shape, obstacle) pair of the arm at `q` closer than `influence`, with the
/// gradient of its distance from the witness point on the arm.
pub fn barriers(
    chain: &ArmChain,
    geometry: &ArmGeometry,
    observation: &Observation,
    q: &Joints,
    influence: f64,
) -> Vec<Barrier> {
    let poses = geometry.shape_poses(chain, q);
    let spheres = geometry.shape_spheres(&poses);
    let frames = chain.frames(q).0;
    let mut out = Vec::new();
    for o in &observation.obstacles {
        let Some(p) = o.position else { continue };
        for ((s, pose), (c, r)) in geometry.shapes.iter().zip(&poses).zip(&spheres) {
            if (c - p).norm() - r - o.bounding_radius > influence {
                continue;
            }
            out.extend(pair_barrier(chain, &frames, s, pose, o, influence));
        }
    }
    out
}

fn dot(a: &Joints, b: &Joints) -> f64 {
    (0..a.len()).map(|k| a[k] * b[k]).sum()
}

/// The closed-form CBF projection of `desired` onto every barrier's half-space, `sweeps` times.
pub fn project(desired: &Joints, barriers: &[Barrier], cfg: &FilterConfig) -> Joints {
    let mut v = *desired;
    for _ in 0..cfg.sweeps {
        for b in barriers {
            let norm2 = dot(&b.gradient, &b.gradient);
            if norm2 < 1e-12 {
                // No joint moves this point (the base): nothing the command can change.
                continue;
            }
            let residual = dot(&b.gradient, &v) + b.drift + cfg.alpha * (b.distance - cfg.margin);
            if residual < 0.0 {
                let s = -residual / norm2;
                for (x, g) in v.iter_mut().zip(&b.gradient) {
                    *x += s * g;
                }
            }
        }
    }
    v
}

/// The filter's state over one episode: its own set-point, moved by the filtered velocity.
pub struct SafetyFilter {
    chain: ArmChain,
    geometry: Arc<ArmGeometry>,
    cfg: FilterConfig,
    setpoint: Joints,
    /// Time during which the command was modified (s).
    pub active_time: f64,
    /// The last step's command was modified (what renders mark).
    last_modified: bool,
}

impl SafetyFilter {
    pub fn new(
        chain: &ArmChain,
        geometry: Arc<ArmGeometry>,
        start: Joints,
        cfg: &FilterConfig,
    ) -> Self {
        SafetyFilter {
            chain: chain.clone(),
            geometry,
            cfg: cfg.clone(),
            setpoint: start,
            active_time: 0.0,
            last_modified: false,
        }
    }

    pub fn setpoint(&self) -> Joints {
        self.setpoint
    }

    /// Whether the last step's command was modified.
    pub fn last_modified(&self) -> bool {
        self.last_modified
    }

    /// One control step: the desired set-point `desired` becomes a desired velocity from the
    /// filter's set-point (rate-limited), which the barriers then modify minimally.
    pub fn filter(
        &mut self,
        observation: &Observation,
        desired: &Joints,
        dt: f64,
        max_velocity: f64,
    ) -> (Joints, Joints) {
        let s = self.setpoint;
        let wanted = desired.zip_map(&s, |d, s| ((d - s) / dt).clamp(-max_velocity, max_velocity));
        let barriers = barriers(
            &self.chain,
            &self.geometry,
            observation,
            &s,
            self.cfg.influence,
        );
        let mut v = project(&wanted, &barriers, &self.cfg);
        let fastest = v.iter().fold(0.0f64, |m, x| m.max(x.abs()));
        if fastest > max_velocity {
            v = v.map(|x| x * max_velocity / fastest);
        }
        let modified = v != wanted;
        let reachable = (0..s.len()).all(|k| (desired[k] - s[k]).abs() <= max_velocity * dt);
        self.setpoint = if !modified && reachable {
            // Land exactly on the desired set-point, as the follower lands on its waypoints.
            *desired
        } else {
            s.zip_map(&v, |s, v| s + v * dt)
        };
        if modified {
            self.active_time += dt;
        }
        self.last_modified = modified;
        (self.setpoint, v)
    }
}
