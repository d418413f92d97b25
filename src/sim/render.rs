//! SVG render of an episode (top, side and close-up views). Not built yet: asking for a render
//! is a clear error rather than a silently missing file.
use super::context::SimContext;
use super::runner::{SceneResult, Trace};
use super::scene::Scene;
use crate::error::{Error, Result};
use std::path::Path;

pub fn render_episode(
    out: &Path,
    _ctx: &SimContext,
    _scene: &Scene,
    _trace: &Trace,
    _r: &SceneResult,
) -> Result<()> {
    Err(Error::Invalid(format!(
        "{}: SVG rendering is not available yet in this build",
        out.display()
    )))
}
