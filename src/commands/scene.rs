//! `scene`: regenerate one scene alone, run it, print its metrics and optionally render it.
use super::simulate::{configure, load_context, solver_by_name, SimulateArgs};
use crate::error::{Error, Result};
use crate::figures::scene_render;
use crate::schema::scenes::SceneRow;
use crate::sim::scenes::scene_json::scene_json;
use crate::sim::Suite;
use crate::util::csv_rows;
use std::path::{Path, PathBuf};

/// `json_to`: also write the scene itself (with its certificate) as JSON there.
pub fn scene(
    a: &SimulateArgs,
    index: u64,
    render_to: Option<&Path>,
    json_to: Option<&Path>,
) -> Result<String> {
    let suite = Suite::parse(&a.flags.suite)?;
    let mut ctx = load_context(a)?;
    configure(&mut ctx, a)?;
    let solver = solver_by_name(&a.flags.solver, &ctx.exact)?;
    let scene = ctx.generator.generate(suite, a.flags.seed, index)?;
    if let Some(out) = json_to {
        let text = serde_json::to_string_pretty(&scene_json(&scene))
            .map_err(|e| Error::Invalid(format!("scene JSON: {e}")))?;
        std::fs::write(out, text + "\n").map_err(|e| Error::io(out, e))?;
    }
    let (r, trace) = ctx.run_traced(solver.as_ref(), &scene)?;
    let row = SceneRow::new(
        &scene,
        &solver.name(),
        &r,
        ctx.config.dt,
        ctx.config.waypoints,
    );
    let mut msg: String = csv_rows::named_fields(&row)?
        .iter()
        .map(|(c, v)| format!("{c:>28}: {v}\n"))
        .collect();
    if let Some(out) = json_to {
        msg.push_str(&format!("scene written to {}\n", out.display()));
    }
    if let Some(out) = render_to {
        scene_render::render_episode(out, &ctx, &scene, &trace, &r)?;
        msg.push_str(&format!("rendered to {}", out.display()));
    }
    Ok(msg)
}

pub type RenderPath = Option<PathBuf>;
