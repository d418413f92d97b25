//! `simulate`: generate a suite's scenes, solve all their waypoints in one solver call, simulate
//! them in parallel and write one CSV row per scene.
use crate::error::{Error, Result};
use crate::kinematics::ArmChain;
use crate::robot::load_urdf;
use crate::sim::{report, solve_scenes, Executor, SimContext, Suite};
use crate::solvers::IkSolver;
use indicatif::{ProgressBar, ProgressStyle};
use rayon::prelude::*;
use std::path::{Path, PathBuf};

#[derive(Debug, Clone)]
pub struct SimulateArgs {
    pub suite: String,
    pub scenes: u64,
    pub seed: u64,
    pub solver: String,
    pub threads: Option<usize>,
    pub dt: Option<f64>,
    pub waypoints: Option<usize>,
    pub timeout: Option<f64>,
    /// The robot (the global `--urdf`): scenes are generated, solved and measured with it.
    pub urdf: PathBuf,
    /// Simulate this description instead (`--sim-urdf`).
    pub sim_urdf: Option<PathBuf>,
    pub out: PathBuf,
    pub progress: bool,
    /// `--executor`: direct | nullspace | planned | filtered | planned+filtered.
    pub executor: String,
    /// `--pitch-tolerance-deg`: the `nullspace` executor's approach-pitch tolerance ±Δ.
    pub pitch_tolerance_deg: f64,
}

/// The shared solver registry (classical, trained models, upstream, TorchScript).
pub fn solver_by_name(name: &str, chain: &ArmChain) -> Result<Box<dyn IkSolver>> {
    crate::solvers::registry::resolve(name, chain)
}

pub use crate::util::pool::pool;

/// The simulation context of `a`'s robot and simulated description, each loaded once here.
pub fn load_context(a: &SimulateArgs) -> Result<SimContext> {
    let simulated = a.sim_urdf.as_deref().map(load_urdf).transpose()?;
    SimContext::new(load_urdf(&a.urdf)?, simulated)
}

pub fn configure(ctx: &mut SimContext, a: &SimulateArgs) -> Result<()> {
    if let Some(dt) = a.dt {
        ctx.config.dt = dt;
    }
    if let Some(k) = a.waypoints {
        ctx.config.waypoints = k;
    }
    if let Some(t) = a.timeout {
        ctx.config.timeout = t;
    }
    ctx.config.executor.kind = Executor::parse(&a.executor)?;
    if !(a.pitch_tolerance_deg.is_finite() && (0.0..=90.0).contains(&a.pitch_tolerance_deg)) {
        return Err(Error::Invalid(format!(
            "--pitch-tolerance-deg must be in [0, 90], got {}",
            a.pitch_tolerance_deg
        )));
    }
    ctx.config.executor.nullspace.pitch_tolerance = a.pitch_tolerance_deg.to_radians();
    ctx.config.validate()
}

pub fn simulate(a: &SimulateArgs) -> Result<String> {
    let suite = Suite::parse(&a.suite)?;
    if a.scenes == 0 {
        return Err(Error::Invalid("--scenes must be at least 1".into()));
    }
    let mut ctx = load_context(a)?;
    configure(&mut ctx, a)?;
    let solver = solver_by_name(&a.solver, &ctx.chain)?;
    let pool = pool(a.threads)?;
    let started = std::time::Instant::now();
    let scenes = pool.install(|| {
        (0..a.scenes)
            .into_par_iter()
            .map(|i| ctx.generator.generate(suite, a.seed, i))
            .collect::<Result<Vec<_>>>()
    })?;
    let solutions = solve_scenes(solver.as_ref(), &ctx.chain, &scenes, ctx.config.waypoints)?;
    let bar = if a.progress {
        ProgressBar::new(a.scenes)
    } else {
        ProgressBar::hidden()
    };
    bar.set_style(
        ProgressStyle::with_template("{bar:40} {pos}/{len} scenes {per_sec} eta {eta}")
            .unwrap_or_else(|_| ProgressStyle::default_bar()),
    );
    let sim_started = std::time::Instant::now();
    let results = ctx.run_scenes(&scenes, &solutions, &pool, &|| bar.inc(1))?;
    let sim_secs = sim_started.elapsed().as_secs_f64();
    bar.finish_and_clear();
    report::write_results(
        &a.out,
        &solver.name(),
        &scenes,
        &results,
        ctx.config.dt,
        ctx.config.waypoints,
    )?;
    let steps: usize = results.iter().map(|r| r.steps).sum();
    let diverged = results.iter().filter(|r| r.diverged).count();
    Ok(format!(
        "{} {} scenes (seed {}, solver {}, executor {}) → {} in {:.2} s ({:.1} scenes/s, {:.0} steps/s over {} threads; {} diverged; total {:.2} s)",
        scenes.len(),
        suite.name(),
        a.seed,
        solver.name(),
        ctx.config.executor.kind.name(),
        display(&a.out),
        sim_secs,
        scenes.len() as f64 / sim_secs,
        steps as f64 / sim_secs,
        pool.current_num_threads(),
        diverged,
        started.elapsed().as_secs_f64()
    ))
}

fn display(p: &Path) -> String {
    p.display().to_string()
}
