//! A collision-free joint-space path for the feasibility certificate, from openrr's RRT-Connect
//! (`rrt` crate). The planner itself is time-blind, so a configuration counts as free only if it
//! clears every obstacle at every time of the horizon; the certifier then times the path at the
//! servo speed limit and re-checks it continuously against the obstacles' motion.
use crate::kinematics::{ArmChain, Joints};
use crate::sim::geometry::ArmGeometry;
use crate::sim::scenes::timed_clearance::{ClearanceProbe, TimedPath, MIN_STEP};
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
    Some(shortcut(probe, out, margin, horizon))
}

/// Greedy deterministic shortcutting: from each kept vertex jump to the farthest of a few later
/// vertices (the last, then halving the span) whose straight joint-space segment stays clear
/// (checked continuously over the horizon). Logarithmically many segment checks per vertex.
fn shortcut(probe: &ClearanceProbe, path: Vec<Joints>, margin: f64, horizon: f64) -> Vec<Joints> {
    let mut out = vec![path[0]];
    let mut i = 0;
    while i + 1 < path.len() {
        let mut next = i + 1;
        let mut candidates = Vec::new();
        let mut span = path.len() - 1 - i;
        while span >= 2 {
            candidates.push(i + span);
            span /= 2;
        }
        for j in candidates {
            if segment_clear_always(probe, &path[i], &path[j], margin, horizon) {
                next = j;
                break;
            }
        }
        out.push(path[next]);
        i = next;
    }
    out
}

/// A joint-space segment clear of every obstacle at every time, checked continuously: the
/// clearance over the whole horizon (a lower bound for every time, exact to the time sampling)
/// lets the check skip the link motion it leaves above the margin, and at least 1 mm.
fn segment_clear_always(
    probe: &ClearanceProbe,
    a: &Joints,
    b: &Joints,
    margin: f64,
    horizon: f64,
) -> bool {
    let dq = b.sub(a);
    let length = probe.arm_motion_bound(&dq);
    let mut u = 0.0;
    loop {
        let q = a.zip_map(&dq, |a, d| a + d * u);
        // An infinite cap: no time is skipped above the running minimum, so the value bounds
        // the clearance at every time.
        let c = probe.min_over_time(&q, 0.0, horizon, f64::INFINITY, margin);
        if c < margin {
            return false;
        }
        if u >= 1.0 || length <= 0.0 {
            return true;
        }
        u = (u + (c - margin).max(MIN_STEP) / length).min(1.0);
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
