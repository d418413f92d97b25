//! A collision-free joint-space path for the feasibility certificate, from openrr's RRT-Connect
//! (`rrt` crate). The planner itself is time-blind, so a configuration counts as free only if it
//! clears every obstacle at every time of the horizon; the certifier then times the path at the
//! servo speed limit and re-checks it continuously against the obstacles' motion.
use crate::kinematics::{ArmChain, Joints};
use crate::sim::geometry::ArmGeometry;
use crate::sim::scenes::timed_clearance::{joint_reach, ClearanceProbe, TimedPath, MIN_STEP};
use crate::sim::servo::ServoConfig;
use rand::Rng;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use std::cell::RefCell;

#[derive(Debug, Clone)]
pub struct PlannerConfig {
    /// RRT step in joint space (rad, Euclidean).
    pub extend_length: f64,
    /// Sampling rounds before giving up.
    pub max_tries: usize,
    /// Smallest distance between non-adjacent links of the arm along the path (m).
    pub self_margin: f64,
}

impl PlannerConfig {
    /// The executor's planner for a chain of `dof` joints: the sampling rounds double per joint
    /// beyond four (the OpenManipulator-X's 500). With 500 the planned executor found no path to
    /// the exact solver's goal in 9 of 200 static UR5 scenes and 23 of 200 Panda scenes that
    /// have one; with 2,000 and 4,000 in 0 and 2 (docs/executors.md).
    pub fn for_dof(dof: usize) -> Self {
        PlannerConfig {
            max_tries: 500 << dof.saturating_sub(4).min(6),
            ..PlannerConfig::default()
        }
    }
}

impl Default for PlannerConfig {
    fn default() -> Self {
        PlannerConfig {
            extend_length: 0.05,
            max_tries: 500,
            self_margin: 0.001,
        }
    }
}

/// Plans start → goal with clearance ≥ `margin` to every obstacle over [0, horizon] at every tree
/// vertex. Deterministic for a given `seed`.
#[allow(clippy::too_many_arguments)]
pub fn plan_path(
    chain: &ArmChain,
    geometry: &ArmGeometry,
    probe: &ClearanceProbe,
    start: &Joints,
    goal: &Joints,
    margin: f64,
    horizon: f64,
    cfg: &PlannerConfig,
    seed: u64,
) -> Option<Vec<Joints>> {
    let rng = RefCell::new(ChaCha8Rng::seed_from_u64(seed));
    let sample = || -> Vec<f64> {
        let mut r = rng.borrow_mut();
        (0..chain.dof())
            .map(|k| r.random_range(chain.lower[k]..=chain.upper[k]))
            .collect()
    };
    let is_free = |q: &[f64]| -> bool {
        let q = Joints::from_slice(q);
        if !chain.within_limits(&q, 0.0) {
            return false;
        }
        if !probe.clear_at_all_times(&q, 0.0, horizon, margin) {
            return false;
        }
        geometry.self_clear(&geometry.shape_poses(chain, &q), cfg.self_margin)
    };
    let path = rrt::dual_rrt_connect(
        start,
        goal,
        is_free,
        sample,
        cfg.extend_length,
        cfg.max_tries,
    )
    .ok()?;
    let mut out: Vec<Joints> = path.iter().map(|q| Joints::from_slice(q)).collect();
    // The crate's path runs root to root; make sure both ends are exactly ours.
    if out.first() != Some(start) {
        out.insert(0, *start);
    }
    if out.last() != Some(goal) {
        out.push(*goal);
    }
    let shortcut = Shortcut {
        chain,
        geometry,
        probe,
        margin,
        self_margin: cfg.self_margin,
        horizon,
        reach: joint_reach(chain, geometry),
        self_pairs: self_pairs(chain, geometry),
    };
    shortcut.apply(out)
}

/// The checked shape pairs of `geometry`, each with the joints between the two shapes' links
/// (those that move one relative to the other).
fn self_pairs(
    chain: &ArmChain,
    geometry: &ArmGeometry,
) -> Vec<((usize, usize), std::ops::Range<usize>)> {
    let after = |shape: usize| chain.links[geometry.shapes[shape].chain_link].attached_after;
    geometry
        .checked_shape_pairs()
        .into_iter()
        .map(|(i, j)| {
            let (x, y) = (after(i), after(j));
            ((i, j), x.min(y)..x.max(y))
        })
        .collect()
}

/// What a shortcut must keep: the obstacles at every time of the horizon, and the arm's own
/// checked link pairs, both continuously along the new segment.
struct Shortcut<'a> {
    chain: &'a ArmChain,
    geometry: &'a ArmGeometry,
    probe: &'a ClearanceProbe<'a>,
    margin: f64,
    self_margin: f64,
    horizon: f64,
    /// Per joint: how far its rotation can swing any point of the arm (m).
    reach: Joints,
    /// The checked shape pairs, each with the joints that move one shape relative to the other.
    self_pairs: Vec<((usize, usize), std::ops::Range<usize>)>,
}

impl Shortcut<'_> {
    /// Greedy deterministic shortcutting: from each kept vertex jump to the farthest of a few
    /// later vertices (the last, then halving the span) whose straight joint-space segment stays
    /// clear. Logarithmically many segment checks per vertex. `None` when a tree edge kept
    /// instead passes through the arm's own links: the tree checked only its vertices against
    /// them (the callers check the obstacles along the whole path).
    fn apply(&self, path: Vec<Joints>) -> Option<Vec<Joints>> {
        let mut out = vec![path[0]];
        let mut i = 0;
        while i + 1 < path.len() {
            let mut candidates = Vec::new();
            let mut span = path.len() - 1 - i;
            while span >= 2 {
                candidates.push(i + span);
                span /= 2;
            }
            let shortcut = candidates.into_iter().find(|&j| {
                self.clear_always(&path[i], &path[j]) && self.self_clear(&path[i], &path[j])
            });
            let next = match shortcut {
                Some(j) => j,
                None if !self.self_clear(&path[i], &path[i + 1]) => return None,
                None => i + 1,
            };
            out.push(path[next]);
            i = next;
        }
        Some(out)
    }

    /// A joint-space segment clear of every obstacle at every time, checked continuously: the
    /// clearance over the whole horizon (a lower bound for every time, exact to the time
    /// sampling) lets the check skip the link motion it leaves above the margin, and at least
    /// 1 mm.
    fn clear_always(&self, a: &Joints, b: &Joints) -> bool {
        let (probe, margin) = (self.probe, self.margin);
        let dq = b.sub(a);
        let length = probe.arm_motion_bound(&dq);
        let mut u = 0.0;
        loop {
            let q = a.zip_map(&dq, |a, d| a + d * u);
            // An infinite cap: no time is skipped above the running minimum, so the value bounds
            // the clearance at every time.
            let c = probe.min_over_time(&q, 0.0, self.horizon, f64::INFINITY, margin);
            if c < margin {
                return false;
            }
            if u >= 1.0 || length <= 0.0 {
                return true;
            }
            u = (u + (c - margin).max(MIN_STEP) / length).min(1.0);
        }
    }

    /// A joint-space segment along which the checked link pairs stay `self_margin` apart,
    /// checked continuously. Seen from one link, another moves only with the joints between
    /// them, by at most their reach times their change (joint 1 moves only pairs with the base),
    /// so after a check each pair may wait until that motion has used up its distance above the
    /// margin (and at least 1 mm).
    fn self_clear(&self, a: &Joints, b: &Joints) -> bool {
        let dq = b.sub(a);
        let pairs: Vec<((usize, usize), f64)> = self
            .self_pairs
            .iter()
            .map(|(pair, between)| {
                let motion = between.clone().map(|k| self.reach[k] * dq[k].abs()).sum();
                (*pair, motion)
            })
            .collect();
        let mut u: f64 = 0.0;
        loop {
            let q = a.zip_map(&dq, |a, d| a + d * u);
            let poses = self.geometry.shape_poses(self.chain, &q);
            let spheres = self.geometry.shape_spheres(&poses);
            let mut step = f64::INFINITY;
            for &(pair, motion) in &pairs {
                // Exact wherever the rest of the segment could bring the pair below the margin.
                let left = motion * (1.0 - u);
                let d = self
                    .geometry
                    .shape_gap(&poses, &spheres, pair, self.self_margin + left);
                if d < self.self_margin {
                    return false;
                }
                if motion > 0.0 {
                    step = step.min((d - self.self_margin).max(MIN_STEP) / motion);
                }
            }
            if u >= 1.0 || !step.is_finite() {
                return true;
            }
            u = (u + step).min(1.0);
        }
    }
}

/// Times a joint-space polyline at the servo speed limit (every joint ≤ `max_velocity`).
pub fn time_path(path: &[Joints], max_velocity: f64) -> TimedPath {
    let mut t = 0.0;
    let mut out = Vec::with_capacity(path.len());
    for (i, q) in path.iter().enumerate() {
        if i > 0 {
            let p = &path[i - 1];
            let longest = (0..q.len())
                .map(|k| (q[k] - p[k]).abs())
                .fold(0.0, f64::max);
            t += longest / max_velocity;
        }
        out.push((t, *q));
    }
    out
}

/// Times a joint-space polyline as `servo`'s set-points can follow it: at its speed limit, and
/// within its acceleration limits when it has them.
pub fn time_path_for(path: &[Joints], servo: &ServoConfig) -> TimedPath {
    match &servo.max_acceleration {
        None => time_path(path, servo.max_velocity),
        Some(acc) => time_path_accelerated(path, servo.max_velocity, acc),
    }
}

/// Sample spacing of an accelerated timing (s); the set-point interpolates linearly between.
const PROFILE_STEP: f64 = 0.01;

/// Times a joint-space polyline so that a set-point following it stays on it: each segment
/// starts and ends at rest, with a trapezoidal (or triangular) speed profile along it that keeps
/// every joint within `max_velocity` and its own acceleration limit; sampled every
/// [`PROFILE_STEP`] or closer.
pub fn time_path_accelerated(
    path: &[Joints],
    max_velocity: f64,
    max_acceleration: &Joints,
) -> TimedPath {
    let Some(first) = path.first() else {
        return vec![];
    };
    let mut out = vec![(0.0, *first)];
    let mut t0 = 0.0;
    for w in path.windows(2) {
        let (a, b) = (&w[0], &w[1]);
        // Along the segment's parameter s ∈ [0, 1], the binding joint sets each limit.
        let limit = |per_joint: &dyn Fn(usize) -> f64| {
            (0..a.len())
                .map(|k| per_joint(k) / (b[k] - a[k]).abs())
                .fold(f64::INFINITY, f64::min)
        };
        let speed = limit(&|_| max_velocity);
        let accel = limit(&|k| max_acceleration[k]);
        if !speed.is_finite() {
            continue; // a repeated point
        }
        let Profile { ramp, total } = Profile::new(speed, accel);
        let steps = (total / PROFILE_STEP).ceil().max(1.0) as usize;
        for i in 1..steps {
            let t = total * i as f64 / steps as f64;
            let s = progress(t, ramp, total, accel);
            out.push((t0 + t, a.zip_map(b, |x, y| x + (y - x) * s)));
        }
        out.push((t0 + total, *b));
        t0 += total;
    }
    out
}

/// A rest-to-rest move over unit length at acceleration `accel` and top speed `speed`: the
/// length of each ramp and the whole move (s).
struct Profile {
    ramp: f64,
    total: f64,
}

impl Profile {
    fn new(speed: f64, accel: f64) -> Self {
        if speed * speed / accel >= 1.0 {
            // Triangular: top speed is never reached.
            let ramp = (1.0 / accel).sqrt();
            Profile {
                ramp,
                total: 2.0 * ramp,
            }
        } else {
            let ramp = speed / accel;
            Profile {
                ramp,
                total: 1.0 / speed + ramp,
            }
        }
    }
}

/// How far along a [`Profile`] (0..1) the move is at time `t`.
fn progress(t: f64, ramp: f64, total: f64, accel: f64) -> f64 {
    let s = if t <= ramp {
        0.5 * accel * t * t
    } else if t >= total - ramp {
        let r = total - t;
        1.0 - 0.5 * accel * r * r
    } else {
        0.5 * accel * ramp * ramp + accel * ramp * (t - ramp)
    };
    s.clamp(0.0, 1.0)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn j(a: [f64; 3]) -> Joints {
        Joints::from(a)
    }

    /// The accelerated timing against the polyline it times: every sample lies on its segment,
    /// each segment's vertices are reached at rest, and finite differences of a finely resampled
    /// path keep every joint within its speed and acceleration limits; each segment's duration
    /// is the rest-to-rest minimum of its binding joint, computed here by stepping a bang-bang
    /// move until it stops (no formula shared with the code).
    #[test]
    fn accelerated_timing_stays_on_the_path_within_its_limits() {
        let path = vec![
            j([0.0, 0.0, 0.0]),
            j([1.5, -0.2, 0.3]),
            j([1.5, 0.1, 0.3]),
            j([0.2, 0.1, -0.9]),
        ];
        let (vmax, acc) = (3.0, j([10.0, 4.0, 25.0]));
        let timed = time_path_accelerated(&path, vmax, &acc);
        let vertex_times: Vec<f64> = path
            .iter()
            .map(|v| {
                timed
                    .iter()
                    .find(|(_, q)| q == v)
                    .expect("every vertex is a sample")
                    .0
            })
            .collect();
        for (i, w) in path.windows(2).enumerate() {
            // Brute force: the binding joint accelerates until it must brake, at 1 µs steps.
            let dt = 1e-6;
            let minimum = (0..3)
                .filter(|&k| w[1][k] != w[0][k])
                .map(|k| {
                    let (d, a) = ((w[1][k] - w[0][k]).abs(), acc[k]);
                    let (mut x, mut v, mut t) = (0.0, 0.0, 0.0);
                    while x < d {
                        let brake = v * v / (2.0 * a) >= d - x;
                        v = if brake {
                            (v - a * dt).max(1e-3)
                        } else {
                            (v + a * dt).min(vmax)
                        };
                        x += v * dt;
                        t += dt;
                    }
                    t
                })
                .fold(0.0, f64::max);
            let took = vertex_times[i + 1] - vertex_times[i];
            assert!(
                (took - minimum).abs() < 1e-3,
                "segment {i}: {took} s vs {minimum} s"
            );
        }
        let fine: Vec<Joints> = (0..=4000)
            .map(|i| {
                crate::sim::scenes::waypoints::path_at(
                    &timed,
                    timed.last().unwrap().0 * i as f64 / 4000.0,
                )
            })
            .collect();
        let h = timed.last().unwrap().0 / 4000.0;
        for w in fine.windows(3) {
            for k in 0..3 {
                let v = (w[2][k] - w[0][k]) / (2.0 * h);
                let a = (w[2][k] - 2.0 * w[1][k] + w[0][k]) / (h * h);
                assert!(v.abs() <= vmax * 1.001, "joint {k}: {v} rad/s");
                // Linear interpolation between samples concentrates acceleration at them.
                assert!(
                    a.abs() <= acc[k] * (PROFILE_STEP / h) * 1.01 + 1e-9,
                    "joint {k}: {a}"
                );
            }
        }
        for (t, q) in &timed {
            let i = vertex_times
                .partition_point(|v| v < t)
                .clamp(1, path.len() - 1);
            let (a, b) = (&path[i - 1], &path[i]);
            let along = (0..3).find(|&k| a[k] != b[k]).unwrap();
            let u = (q[along] - a[along]) / (b[along] - a[along]);
            for k in 0..3 {
                assert!(
                    (q[k] - (a[k] + u * (b[k] - a[k]))).abs() < 1e-12,
                    "off the segment at {t}"
                );
            }
        }
    }
}
