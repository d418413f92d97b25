//! Arm–obstacle clearance over time, outside the physics engine, with rigorous motion bounds so a
//! continuous check needs few distance queries: clearance changes no faster than the arm's links
//! and the obstacles move, so after a query with clearance c the next one can wait until the
//! bounded motion has used up c − floor ("conservative advancement"). Checks never skip more than
//! that, and never less than `MIN_STEP` (1 mm of link motion, 10 ms of obstacle time).
use crate::kinematics::{ArmChain, Joints};
use crate::sim::distance::{signed_distance, Shape};
use crate::sim::geometry::{obstacle_shape, ArmGeometry};
use crate::sim::scenes::scene::Scene;
use nalgebra::{Isometry3, Vector3};

/// Smallest advance between two checks along a path: bounded link + obstacle motion (m).
pub const MIN_STEP: f64 = 0.001;
/// Smallest advance in time between two checks of a fixed configuration (s).
pub const MIN_TIME_STEP: f64 = 0.01;
/// Smallest time step of `clear_at_all_times` (s).
pub const COARSE_TIME_STEP: f64 = 0.05;
/// Beyond this, a bounding-sphere lower bound stands in for the exact distance (m): every margin
/// and reported minimum that matters is far below it.
const FAR: f64 = 0.1;

/// One obstacle as the checks need it.
struct ObstacleProbe {
    shape: Shape,
    bounding_radius: f64,
    max_speed: f64,
    appears_at: Option<f64>,
    /// A sphere holding the obstacle at every time of `SWEPT_SPAN`: one query against it can
    /// clear a configuration of this obstacle for the whole horizon.
    swept: (Vector3<f64>, f64),
}

/// The time span the swept spheres cover (s): the episode horizon and then some.
const SWEPT_SPAN: f64 = 10.0;

/// A bounding sphere of the obstacle's centre over [0, SWEPT_SPAN], widened by its own radius:
/// positions sampled every `dt`, and between samples within `speed · dt / 2` of one.
fn swept_sphere(o: &crate::sim::scenes::scene::Obstacle, speed: f64) -> (Vector3<f64>, f64) {
    let dt = 0.01;
    let samples: Vec<Vector3<f64>> = (0..=(SWEPT_SPAN / dt) as usize)
        .filter_map(|i| o.position(i as f64 * dt))
        .collect();
    if samples.is_empty() {
        return (o.base, 0.0);
    }
    let centre = samples.iter().sum::<Vector3<f64>>() / samples.len() as f64;
    let spread = samples
        .iter()
        .map(|p| (p - centre).norm())
        .fold(0.0, f64::max);
    let slack = if speed.is_finite() {
        0.5 * speed * dt
    } else {
        f64::INFINITY
    };
    (centre, spread + slack + o.shape.bounding_radius())
}

/// A joint-space path with times: the configuration moves linearly between consecutive points.
pub type TimedPath = Vec<(f64, Joints)>;

/// Clearance queries of one scene's obstacles against the arm.
pub struct ClearanceProbe<'a> {
    chain: &'a ArmChain,
    geometry: &'a ArmGeometry,
    scene: &'a Scene,
    obstacles: Vec<ObstacleProbe>,
    /// Per arm shape: its bounding sphere's centre in the shape frame and radius.
    spheres: Vec<(Vector3<f64>, f64)>,
    /// Per joint: an upper bound on the distance of any arm point it moves from its axis (m).
    reach: Joints,
    fastest_obstacle: f64,
}

/// Upper bounds on how far joint k's rotation can swing a point of the arm: the distance from
/// joint k's origin to any collision shape beyond it, by the triangle inequality along the chain
/// (configuration-independent).
pub fn joint_reach(chain: &ArmChain, geometry: &ArmGeometry) -> Joints {
    let origin_len: Vec<f64> = (0..chain.dof())
        .map(|k| chain.joint_origin(k).0.translation.vector.norm())
        .collect();
    let mut reach = chain.zeros();
    for s in &geometry.shapes {
        let link = &chain.links[s.chain_link];
        let (centre, radius) = s.shape.local_bounding_sphere();
        let own = link.offset.translation.vector.norm()
            + (s.local * nalgebra::Point3::from(centre)).coords.norm()
            + radius;
        // Joint k (0-based) moves links attached after it, i.e. attached_after ≥ k + 1.
        for (k, r) in reach.iter_mut().enumerate() {
            if link.attached_after > k {
                let chain_len: f64 = origin_len[k + 1..link.attached_after].iter().sum();
                *r = f64::max(*r, chain_len + own);
            }
        }
    }
    reach
}

impl<'a> ClearanceProbe<'a> {
    pub fn new(chain: &'a ArmChain, geometry: &'a ArmGeometry, scene: &'a Scene) -> Self {
        let obstacles: Vec<ObstacleProbe> = scene
            .obstacles
            .iter()
            .map(|o| ObstacleProbe {
                shape: obstacle_shape(&o.shape),
                bounding_radius: o.shape.bounding_radius(),
                max_speed: o.motion.max_speed(&o.base),
                appears_at: o.motion.appears_at(),
                swept: swept_sphere(o, o.motion.max_speed(&o.base)),
            })
            .collect();
        let spheres = geometry
            .shapes
            .iter()
            .map(|s| s.shape.local_bounding_sphere())
            .collect();
        let fastest_obstacle = obstacles.iter().map(|o| o.max_speed).fold(0.0, f64::max);
        ClearanceProbe {
            chain,
            geometry,
            scene,
            obstacles,
            spheres,
            reach: joint_reach(chain, geometry),
            fastest_obstacle,
        }
    }

    /// Bound on how far any arm point moves when the joints move by `dq` (m).
    pub fn arm_motion_bound(&self, dq: &Joints) -> f64 {
        (0..dq.len()).map(|k| self.reach[k] * dq[k].abs()).sum()
    }

    /// Times at which an obstacle materialises (clearance may drop there without warning).
    pub fn appear_times(&self) -> Vec<f64> {
        self.obstacles.iter().filter_map(|o| o.appears_at).collect()
    }

    fn poses(&self, q: &Joints) -> Vec<Isometry3<f64>> {
        self.geometry.shape_poses(self.chain, q)
    }

    /// Distance of obstacle `i` at `centre` to the arm placed at `poses` (negative = overlap).
    /// Exact up to `FAR`; beyond it a bounding-sphere lower bound.
    fn obstacle_distance(&self, poses: &[Isometry3<f64>], i: usize, centre: &Vector3<f64>) -> f64 {
        let o = &self.obstacles[i];
        let mut lower: Vec<(f64, usize)> = poses
            .iter()
            .zip(&self.spheres)
            .enumerate()
            .map(|(s, (p, (c, r)))| ((p * nalgebra::Point3::from(*c)).coords - centre, s, *r))
            .map(|(d, s, r)| (d.norm() - r - o.bounding_radius, s))
            .collect();
        lower.sort_by(|a, b| a.0.total_cmp(&b.0));
        if lower.first().is_none_or(|l| l.0 > FAR) {
            return lower.first().map_or(f64::INFINITY, |l| l.0);
        }
        let at = Isometry3::translation(centre.x, centre.y, centre.z);
        let mut best = f64::INFINITY;
        for (lb, s) in lower {
            if lb >= best {
                break;
            }
            let d = signed_distance(&poses[s], &self.geometry.shapes[s].shape, &at, &o.shape);
            best = best.min(d);
        }
        best
    }

    /// Lower bound on the distance from the arm at `poses` to anything inside `sphere`.
    fn swept_lower_bound(&self, poses: &[Isometry3<f64>], sphere: &(Vector3<f64>, f64)) -> f64 {
        poses
            .iter()
            .zip(&self.spheres)
            .map(|(p, (c, r))| ((p * nalgebra::Point3::from(*c)).coords - sphere.0).norm() - r)
            .fold(f64::INFINITY, f64::min)
            - sphere.1
    }

    /// Clearance of configuration `q` to every obstacle present at time `t` (∞ without any).
    pub fn clearance(&self, q: &Joints, t: f64) -> f64 {
        let poses = self.poses(q);
        (0..self.obstacles.len())
            .filter_map(|i| {
                let p = self.scene.obstacles[i].position(t)?;
                Some(self.obstacle_distance(&poses, i, &p))
            })
            .fold(f64::INFINITY, f64::min)
    }

    /// Smallest clearance of the fixed configuration `q` over the times [t0, t1].
    /// Exact (to the sampling) below `cap`; stops as soon as it falls below `stop_below`.
    pub fn min_over_time(&self, q: &Joints, t0: f64, t1: f64, cap: f64, stop_below: f64) -> f64 {
        let poses = self.poses(q);
        let mut best = f64::INFINITY;
        // Still obstacles first: they give a low running minimum that lets moving ones skip ahead.
        let mut order: Vec<usize> = (0..self.obstacles.len()).collect();
        order.sort_by(|&a, &b| {
            self.obstacles[a]
                .max_speed
                .total_cmp(&self.obstacles[b].max_speed)
        });
        for i in order {
            let o = &self.obstacles[i];
            let motion = &self.scene.obstacles[i];
            let single = |t: f64| {
                motion
                    .position(t)
                    .map(|p| self.obstacle_distance(&poses, i, &p))
            };
            let floor = stop_below.max(best.min(cap));
            let swept_lower = self.swept_lower_bound(&poses, &o.swept);
            if swept_lower >= floor && t1 <= SWEPT_SPAN {
                // Clear of this obstacle at every time by more than matters.
                best = best.min(swept_lower);
            } else if let Some(at) = o.appears_at {
                if at <= t1 {
                    best = best.min(single(at.max(t0)).unwrap_or(f64::INFINITY));
                }
            } else if o.max_speed == 0.0 {
                best = best.min(single(t0).unwrap_or(f64::INFINITY));
            } else {
                let mut t = t0;
                loop {
                    let c = single(t).unwrap_or(f64::INFINITY);
                    best = best.min(c);
                    if best < stop_below || t >= t1 {
                        break;
                    }
                    let floor = stop_below.max(best.min(cap));
                    let step = ((c - floor) / o.max_speed).max(MIN_TIME_STEP);
                    t = (t + step).min(t1);
                }
            }
            if best < stop_below {
                return best;
            }
        }
        best
    }

    /// Whether the fixed configuration `q` clears every obstacle by `margin` at every time of
    /// [t0, t1], at a coarser sampling than `min_over_time` (for the planner, which asks this of
    /// every tree vertex): samples `COARSE_TIME_STEP` apart at least, each required to clear the
    /// margin plus the distance the obstacle can move in half a step, which covers the times
    /// between samples.
    pub fn clear_at_all_times(&self, q: &Joints, t0: f64, t1: f64, margin: f64) -> bool {
        let poses = self.poses(q);
        for (i, o) in self.obstacles.iter().enumerate() {
            if t1 <= SWEPT_SPAN && self.swept_lower_bound(&poses, &o.swept) >= margin {
                continue;
            }
            let motion = &self.scene.obstacles[i];
            let at = |t: f64| {
                motion
                    .position(t)
                    .map_or(f64::INFINITY, |p| self.obstacle_distance(&poses, i, &p))
            };
            if let Some(appear) = o.appears_at {
                if appear <= t1 && at(appear.max(t0)) < margin {
                    return false;
                }
                continue;
            }
            if o.max_speed == 0.0 {
                if at(t0) < margin {
                    return false;
                }
                continue;
            }
            let required = margin + 0.5 * o.max_speed * COARSE_TIME_STEP;
            let mut t = t0;
            loop {
                let c = at(t);
                if c < required {
                    return false;
                }
                if t >= t1 {
                    break;
                }
                t = (t + ((c - required) / o.max_speed).max(COARSE_TIME_STEP)).min(t1);
            }
        }
        true
    }

    /// Smallest clearance along a timed path, checked continuously: between two checks the bounded
    /// link and obstacle motion never exceeds the clearance above the floor (or `MIN_STEP`), and
    /// every appearance inside the path's time span is checked at its instant. Exact (to the
    /// sampling) below `cap`; stops as soon as it falls below `stop_below`.
    pub fn path_min_clearance(&self, path: &[(f64, Joints)], cap: f64, stop_below: f64) -> f64 {
        let path = split_at_times(path, &self.appear_times());
        if path.is_empty() {
            return f64::INFINITY;
        }
        let rate: Vec<f64> = path
            .windows(2)
            .map(|w| {
                let dq = w[1].1.sub(&w[0].1);
                self.arm_motion_bound(&dq) + self.fastest_obstacle * (w[1].0 - w[0].0)
            })
            .collect();
        let appear = self.appear_times();
        let mandatory = |j: usize| appear.contains(&path[j].0);
        let (mut j, mut u) = (0usize, 0.0f64);
        let mut best = f64::INFINITY;
        loop {
            let (t, q) = interpolate(&path, j, u);
            let c = self.clearance(&q, t);
            best = best.min(c);
            if best < stop_below || j + 1 >= path.len() {
                return best;
            }
            let floor = stop_below.max(best.min(cap));
            let mut budget = (c - floor).max(MIN_STEP);
            while budget > 0.0 && j + 1 < path.len() {
                let remaining = (1.0 - u) * rate[j];
                if remaining <= budget {
                    budget -= remaining;
                    j += 1;
                    u = 0.0;
                    if mandatory(j) {
                        break;
                    }
                } else {
                    u += budget / rate[j];
                    budget = 0.0;
                }
            }
        }
    }
}

fn interpolate(path: &[(f64, Joints)], j: usize, u: f64) -> (f64, Joints) {
    if j + 1 >= path.len() || u <= 0.0 {
        return path[j.min(path.len() - 1)];
    }
    let (a, b) = (&path[j], &path[j + 1]);
    (
        a.0 + (b.0 - a.0) * u,
        a.1.zip_map(&b.1, |a, b| a + (b - a) * u),
    )
}

/// The path with a point inserted at each of `times` that falls strictly inside it.
fn split_at_times(path: &[(f64, Joints)], times: &[f64]) -> TimedPath {
    let mut out: TimedPath = Vec::with_capacity(path.len() + times.len());
    for (j, p) in path.iter().enumerate() {
        if j > 0 {
            let a = path[j - 1];
            let mut inside: Vec<f64> = times
                .iter()
                .copied()
                .filter(|&t| t > a.0 && t < p.0)
                .collect();
            inside.sort_by(f64::total_cmp);
            for t in inside {
                let u = (t - a.0) / (p.0 - a.0);
                out.push((t, a.1.zip_map(&p.1, |a, b| a + (b - a) * u)));
            }
        }
        out.push(*p);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn split_inserts_only_interior_times() {
        let path = vec![
            (0.0, Joints::zeros(4)),
            (1.0, Joints::from([1.0, 0.0, 0.0, 0.0])),
        ];
        let out = split_at_times(&path, &[0.25, 1.0, 2.0]);
        assert_eq!(out.len(), 3);
        assert_eq!(out[1].0, 0.25);
        assert!((out[1].1[0] - 0.25).abs() < 1e-12);
    }
}
