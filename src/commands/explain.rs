//! `explain`: attributions of one solver into a folder.
use crate::error::Result;
use crate::explain::{explain as run_explain, ExplainConfig};
use crate::kinematics::ArmChain;
use crate::robot::load_urdf;
use crate::solvers::registry::resolve;
use std::path::Path;

pub struct ExplainArgs<'a> {
    pub solver: &'a str,
    /// `all` or comma-separated methods.
    pub methods: &'a str,
    pub background: usize,
    pub test: usize,
    pub seed: u64,
    /// Poses to explain (dataset CSV) instead of generated ones.
    pub data: Option<&'a Path>,
    /// Background poses (dataset CSV) instead of generated ones.
    pub background_data: Option<&'a Path>,
    pub out: &'a Path,
}

pub fn explain(urdf: &Path, a: &ExplainArgs) -> Result<String> {
    let chain = ArmChain::from_model(&load_urdf(urdf)?, 0.0)?;
    let solver = resolve(a.solver, &chain)?;
    let cfg = ExplainConfig {
        methods: ExplainConfig::parse_methods(a.methods),
        background: a.background,
        test: a.test,
        seed: a.seed,
        data: a.data.map(Path::to_path_buf),
        background_data: a.background_data.map(Path::to_path_buf),
    };
    let s = run_explain(solver.as_ref(), &chain, &cfg, a.out)?;
    Ok(format!(
        "{}: attributions written to {} (points used: points.csv, background.csv) ({:?})",
        s.solver,
        a.out.display(),
        s.seconds
    ))
}
