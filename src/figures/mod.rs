//! Every figure the project draws, as SVG (plotters): the episode render of `scene --render` and
//! the bench, the attribution figures of `explain` and the bench's XAI stage, the leaderboard
//! charts and the scatter fit of the correlation stage. `common` holds what they share.
pub mod attribution;
pub mod common;
pub mod failure_profile;
pub mod forest;

pub mod scatter_fit;
pub mod scene_render;
