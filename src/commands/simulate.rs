//! `simulate`: generate a suite's scenes, solve all their waypoints in one solver call, simulate
//! them in parallel and write one CSV row per scene.
use crate::error::{Error, Result};
use crate::kinematics::ToolFrame;
use crate::robot::load_urdf;
use crate::schema::scenes;
use crate::sim::{solve_scenes, Executor, SimContext, Suite};
use crate::solvers::{ExactIk, IkSolver};
use indicatif::{ProgressBar, ProgressStyle};
use rayon::prelude::*;
use std::path::{Path, PathBuf};

/// Flags shared by `simulate` and `scene`.
#[derive(Debug, Clone, clap::Args)]
pub struct SimFlags {
    /// static | dynamic (feasible scenes) | static-unfiltered | dynamic-unfiltered (the raw draws)
    #[arg(long, default_value = "static")]
    pub suite: String,
    /// Master seed: scene i is a pure function of (suite, seed, i).
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
    /// Any solver spec: reference (the robot's exact solver) | analytic (the OMX's) | dls |
    /// upstream | model folder | .safetensors | .pth | TorchScript | .onnx, optionally +mc<N>
    /// and/or +refine
    #[arg(long, default_value = "reference")]
    pub solver: String,
    /// Worker threads (default: all cores).
    #[arg(long)]
    pub threads: Option<usize>,
    /// Physics step (s); default 1/240.
    #[arg(long)]
    pub dt: Option<f64>,
    /// End-effector path waypoints K; default 20.
    #[arg(long)]
    pub waypoints: Option<usize>,
    /// Episode timeout (s); default 3.
    #[arg(long)]
    pub timeout: Option<f64>,
    /// Simulate this description instead (e.g. the reference STL URDF); scenes stay the same.
    #[arg(long)]
    pub sim_urdf: Option<PathBuf>,
    /// How the solver's answers reach the servos: direct | nullspace | planned | filtered | planned+filtered.
    #[arg(long, default_value = "direct")]
    pub executor: String,
    /// The tolerance task: the target's approach pitch may vary by ±--pitch-tolerance-deg (used by the `nullspace` executor). Without it (paper-compatible) the tolerance is 0 and `nullspace` equals `direct` on a planar arm (the OMX); a 7-joint arm's goal moves along its self-motion and other arms' goal to its clearest branch, the full pose kept, either way.
    #[arg(long)]
    pub tolerance_task: bool,
    /// Approach-pitch tolerance ±Δ of the tolerance task (degrees).
    #[arg(long, default_value_t = 20.0)]
    pub pitch_tolerance_deg: f64,
}

impl SimFlags {
    /// The approach-pitch tolerance (degrees) the `nullspace` executor gets: 0 without
    /// `--tolerance-task`.
    pub fn pitch_tolerance(&self) -> f64 {
        if self.tolerance_task {
            self.pitch_tolerance_deg
        } else {
            0.0
        }
    }
}

/// Everything one `simulate` (or `scene`) run needs.
#[derive(Debug, Clone)]
pub struct SimulateArgs {
    pub flags: SimFlags,
    pub scenes: u64,
    /// The robot (the global `--robot`): scenes are generated, solved and measured with it.
    pub urdf: PathBuf,
    /// Its tool frame (the shipped robot's TCP, `--tool-link`, or the default rule).
    pub tool: ToolFrame,
    pub out: PathBuf,
    pub progress: bool,
}

/// The shared solver registry (the robot's exact solver, classical, trained models, upstream,
/// TorchScript, ONNX).
pub fn solver_by_name(name: &str, exact: &ExactIk) -> Result<Box<dyn IkSolver>> {
    crate::solvers::registry::resolve_on(name, exact)
}

pub use crate::util::pool::pool;

/// The simulation context of `a`'s robot and simulated description, each loaded once here.
pub fn load_context(a: &SimulateArgs) -> Result<SimContext> {
    let simulated = a.flags.sim_urdf.as_deref().map(load_urdf).transpose()?;
    SimContext::with_tool(load_urdf(&a.urdf)?, &a.tool, simulated)
}

pub fn configure(ctx: &mut SimContext, a: &SimulateArgs) -> Result<()> {
    if let Some(dt) = a.flags.dt {
        ctx.config.dt = dt;
    }
    if let Some(k) = a.flags.waypoints {
        ctx.config.waypoints = k;
    }
    if let Some(t) = a.flags.timeout {
        ctx.config.timeout = t;
    }
    ctx.config.executor.kind = Executor::parse(&a.flags.executor)?;
    let pitch_tolerance = a.flags.pitch_tolerance();
    if !(pitch_tolerance.is_finite() && (0.0..=90.0).contains(&pitch_tolerance)) {
        return Err(Error::Invalid(format!(
            "--pitch-tolerance-deg must be in [0, 90], got {pitch_tolerance}"
        )));
    }
    ctx.config.executor.nullspace.pitch_tolerance = pitch_tolerance.to_radians();
    ctx.config.validate()
}

pub fn simulate(a: &SimulateArgs) -> Result<String> {
    let suite = Suite::parse(&a.flags.suite)?;
    if a.scenes == 0 {
        return Err(Error::Invalid("--scenes must be at least 1".into()));
    }
    let mut ctx = load_context(a)?;
    configure(&mut ctx, a)?;
    let solver = solver_by_name(&a.flags.solver, &ctx.exact)?;
    let pool = pool(a.flags.threads)?;
    let started = std::time::Instant::now();
    let scenes = pool.install(|| {
        (0..a.scenes)
            .into_par_iter()
            .map(|i| ctx.generator.generate(suite, a.flags.seed, i))
            .collect::<Result<Vec<_>>>()
    })?;
    let solutions = solve_scenes(solver.as_ref(), &ctx.exact, &scenes, ctx.config.waypoints)?;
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
    scenes::write_results(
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
        a.flags.seed,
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
