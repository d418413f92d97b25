//! SVG render of an episode: top (xy) and side (xz) views plus a close-up (filled in later).
use super::context::SimContext;
use super::runner::{SceneResult, Trace};
use super::scene::Scene;
use crate::error::Result;
use std::path::Path;

pub fn render_episode(
    _out: &Path,
    _ctx: &SimContext,
    _scene: &Scene,
    _trace: &Trace,
    _r: &SceneResult,
) -> Result<()> {
    Ok(())
}
