//! The physics stage: the arm in rapier, servo emulation, obstacle scenes, episode execution and
//! measurement (contacts, clearance, task metrics), and SVG renders of episodes.
pub mod arm;
pub mod certificate;
pub mod context;
pub mod convert;
pub mod distance;
pub mod executor;
pub mod generate;
pub mod geometry;
pub mod measure;
pub mod motion;
pub mod obstacles;
pub mod planner;
pub mod report;
pub mod runner;
pub mod scene;
pub mod scene_json;
pub mod servo;
pub mod timed_clearance;
pub mod waypoints;

pub use arm::{ArmTemplate, FingerModel, SimWorld, SolverConfig};
pub use certificate::{CertConfig, Certificate, Certifier, ReferencePath, Stratum};
pub use context::SimContext;
pub use executor::{Executor, ExecutorConfig};
pub use generate::{GenConfig, SceneGenerator};
pub use geometry::ArmGeometry;
pub use runner::{
    plan_waypoints, run_episode, run_scenes, scene_unreachable_waypoints, solve_scenes,
    PlannedPath, SceneResult, SimConfig, Trace,
};
pub use scene::{Obstacle, ObstacleShape, Scene, Suite};
pub use servo::ServoConfig;
