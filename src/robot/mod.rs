//! The robot as the project's own data: links, joints, collision primitives, inertias.
//! urdf-rs types stop at `urdf_loader` (and its parse, kept opaque in `ParsedUrdf` for the
//! simulator's loader); everything downstream speaks these types.
pub mod mesh;
pub mod model;
pub mod registry;
pub mod srdf;
pub mod urdf_loader;

pub use model::*;
pub use registry::{resolve_robot, RobotSource, ShippedRobot, DEFAULT_ROBOT, SHIPPED};
pub use urdf_loader::load_urdf;

use std::path::PathBuf;

/// The project's OpenManipulator-X description (primitive collision geometry), shipped in `robots/`.
pub fn default_urdf_path() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("robots/open_manipulator_x/open_manipulator_x.urdf")
}

/// Loads the default robot description.
pub fn default_robot() -> crate::error::Result<RobotModel> {
    load_urdf(&default_urdf_path())
}
