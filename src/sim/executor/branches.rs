//! The `nullspace` executor on an arm with finitely many answers per pose (the UR5's eight
//! branches; the SO-101's, of which its joint limits usually leave one): the goal becomes the
//! branch of the solver's own pose whose final approach stays clearest. Every candidate reaches
//! the pose the solver's goal reaches, so the solver's accuracy is kept; only the arm's shape
//! changes.
//!
//! A branch is scored by the smallest obstacle clearance along the straight joint-space segment
//! from the previous waypoint's answer to it (the segment the waypoint follower's set-point
//! takes), minus infinity when the segment's configurations touch themselves: a branch that is
//! clear at the goal but swings the arm through an obstacle to get there is no better.
use super::filter::clearance;
use super::Observation;
use crate::kinematics::{ArmChain, Joints};
use crate::sim::geometry::ArmGeometry;
use crate::solvers::ExactIk;

/// Largest joint change (rad) between two scored configurations of a segment.
const SEGMENT_STEP: f64 = 0.02;
/// Self-clearance (m) every scored configuration keeps.
const SELF_MARGIN: f64 = 0.0;
/// Share of the episode's timeout a branch's segment may take at the set-point speed limit: a
/// switch that turns a joint most of a full turn would not settle in time (UR5 static scenes 12
/// and 29 of seed 0 timed out after 345° and 325° switches when any span was allowed).
pub const SEGMENT_TIME_SHARE: f64 = 0.4;

/// The branch chosen for the goal.
#[derive(Debug, Clone, PartialEq)]
pub struct Branch {
    pub joints: Joints,
    /// Its largest joint change from the solver's goal (rad).
    pub change: f64,
    /// Obstacle clearance gained at the goal (m).
    pub clearance_gain: f64,
}

/// Where the goal's final segment starts, and how far it may go.
#[derive(Debug, Clone, Copy)]
pub struct Approach {
    /// The previous waypoint's answer (the start for a single waypoint).
    pub from: Joints,
    /// The largest change of any joint (rad) along the segment.
    pub max_span: f64,
}

impl Approach {
    /// The segment from `from` that takes at most [`SEGMENT_TIME_SHARE`] of `timeout` (s) at
    /// `max_velocity` (rad/s).
    pub fn within(from: Joints, max_velocity: f64, timeout: f64) -> Self {
        Approach {
            from,
            max_span: max_velocity * timeout * SEGMENT_TIME_SHARE,
        }
    }
}

/// The branch of `goal`'s pose whose approach keeps the largest clearance, among those within
/// the approach's span, when it beats the goal's own approach by more than `margin` (m); `None`
/// when no branch does or nothing is near (no obstacle).
pub fn clearest_branch(
    chain: &ArmChain,
    geometry: &ArmGeometry,
    observation: &Observation,
    exact: &ExactIk,
    approach: &Approach,
    goal: &Joints,
    margin: f64,
) -> Option<Branch> {
    let from = &approach.from;
    let own = approach_clearance(chain, geometry, observation, from, goal);
    if own == f64::INFINITY {
        return None; // no obstacle in the scene
    }
    let pose = chain.fk(goal);
    let (best, score) = exact
        .solve_all(&pose)
        .into_iter()
        .filter(|q| from.max_change(q) <= approach.max_span)
        .map(|q| {
            let s = approach_clearance(chain, geometry, observation, from, &q);
            (q, s)
        })
        .fold(None, |best: Option<(Joints, f64)>, (q, s)| match best {
            Some((_, b)) if b >= s => best,
            _ => Some((q, s)),
        })?;
    (score > own + margin).then(|| Branch {
        joints: best,
        change: goal.max_change(&best),
        clearance_gain: clearance(chain, geometry, observation, &best)
            - clearance(chain, geometry, observation, goal),
    })
}

/// The smallest obstacle clearance (m) along the straight joint-space segment `from` → `to`,
/// both ends included; −∞ if any of its configurations collides with itself.
pub fn approach_clearance(
    chain: &ArmChain,
    geometry: &ArmGeometry,
    observation: &Observation,
    from: &Joints,
    to: &Joints,
) -> f64 {
    let steps = (from.max_change(to) / SEGMENT_STEP).ceil().max(1.0) as usize;
    let mut lowest = f64::INFINITY;
    for i in 0..=steps {
        let u = i as f64 / steps as f64;
        let q = from.zip_map(to, |a, b| a + u * (b - a));
        if !geometry.self_clear(&geometry.shape_poses(chain, &q), SELF_MARGIN) {
            return f64::NEG_INFINITY;
        }
        lowest = lowest.min(clearance(chain, geometry, observation, &q));
    }
    lowest
}
