//! The planar obstacle-avoidance evaluation protocol of
//! "Explainable Neural Inverse Kinematics for Obstacle-Aware Robotic
//! Manipulation: A Comparative Analysis of IKNet Variants", §3.3
//! (Algorithm 6 forward kinematics, eqs. 10–11; Algorithm 7 collision
//! detection, eq. 12; scenario generation, §3.3.4 / Algorithm 9) and the
//! per-model numbers it reports (§4.4.3, Fig. 16 in §5.1).
//!
//! Everything is 2-D, in the paper's unit-less lengths, with the arm base
//! at the origin.

pub mod arm;
pub mod collision;
pub mod evaluate;
pub mod geometry;
pub mod published;
pub mod scenario;

pub use arm::{end_effector, forward_kinematics, forward_kinematics_3d, LINK_LENGTHS};
pub use collision::{check_collisions, CollisionReport};
pub use evaluate::{
    evaluate, network_input, Aggregate, EvalConfig, Evaluation, ScenarioResult, Solver,
};
pub use geometry::{closest_point_on_segment, segment_circle_clearance};
pub use published::{PublishedResult, PUBLISHED};
pub use scenario::{
    generate_scenario, generate_scenarios, scenario_seed, Obstacle, Scenario, ScenarioConfig,
};

#[cfg(test)]
mod tests;
