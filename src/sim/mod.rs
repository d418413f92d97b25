//! The physics stage: the arm in rapier, servo emulation, obstacle scenes, episode execution and
//! measurement (contacts, clearance, task metrics), and SVG renders of episodes.
pub mod arm;
pub mod context;
pub mod convert;
pub mod distance;
pub mod executor;
pub mod geometry;
pub mod hulls;
pub mod measure;
pub mod obstacles;
pub mod planner;
pub mod runner;
pub mod scenes;
pub mod servo;

pub use arm::{ArmTemplate, EngineConfig, FingerModel, SimWorld};
pub use context::SimContext;
pub use executor::{Executor, ExecutorConfig};
pub use geometry::ArmGeometry;
pub use runner::{
    plan_waypoints, run_episode, run_scenes, scene_unreachable_waypoints, solve_scenes,
    PlannedPath, SceneResult, SimConfig, Trace,
};
pub use scenes::certificate::{Certificate, ReferencePath, Stratum};
pub use scenes::certify::{CertConfig, Certifier};
pub use scenes::generate::{GenConfig, SceneGenerator};
pub use scenes::scene::{Obstacle, ObstacleShape, Scene, Suite};
pub use servo::ServoConfig;
