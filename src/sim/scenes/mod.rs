//! Scenes as data: obstacles and their motions, seeded generation, the JSON form, and the
//! feasibility certificates (goal, reference path, clearance over time, stratum).
pub mod certificate;
pub mod certify;
pub mod generate;
pub mod motion;
pub mod scene;
pub mod scene_json;
pub mod timed_clearance;
pub mod waypoints;
