//! `bench` and `merge`: configuration from file/flags → the bench pipeline → its printed summary.
use crate::bench::run::pipeline::BenchRobot;
use crate::bench::{self, run::Shard, BenchConfig, BenchOverrides};
use crate::error::Result;
use crate::kinematics::ToolFrame;
use crate::robot::{load_urdf, resolve_robot, DEFAULT_ROBOT};
use std::path::{Path, PathBuf};

/// The `bench` flags that override configuration fields (None = keep the configured value).
#[derive(Debug, Clone, Default, clap::Args)]
pub struct OverrideArgs {
    /// Comma-separated suites (static, dynamic).
    #[arg(long = "suite", value_name = "SUITE")]
    pub suites: Option<String>,
    /// Scenes per suite.
    #[arg(long)]
    pub scenes: Option<u64>,
    /// Master seed: a scene is a pure function of (suite, seed, index).
    #[arg(long)]
    pub seed: Option<u64>,
    /// Worker threads (default: every core); results are byte-identical for any count.
    #[arg(long)]
    pub threads: Option<usize>,
    /// Comma-separated solver specs (default: analytic, dls, upstream, the zoo).
    #[arg(long)]
    pub solvers: Option<String>,
    /// Upstream IKNet weights (.pth); default ../shared/reference/iknet_upstream/iknet.pth.
    #[arg(long)]
    pub upstream: Option<PathBuf>,
    /// Output folder (default: results).
    #[arg(long)]
    pub out: Option<PathBuf>,
}

#[derive(Debug, Clone, clap::Args)]
pub struct BenchArgs {
    /// Small sizes that finish in about a minute.
    #[arg(long)]
    pub quick: bool,
    /// TOML file with any BenchConfig fields (flags override it).
    #[arg(long)]
    pub config: Option<PathBuf>,
    #[command(flatten)]
    pub overrides: OverrideArgs,
    /// Run a deterministic slice of the scenes: i/N keeps scene indices ≡ i (mod N).
    #[arg(long)]
    pub shard: Option<String>,
    /// Continue an interrupted run in the same --out folder from its last finished (suite, solver) unit.
    #[arg(long)]
    pub resume: bool,
    /// Comma-separated executors (direct, nullspace, planned, filtered, planned+filtered); default direct, planned, filtered, planned+filtered for the config's `executor_solvers`.
    #[arg(long)]
    pub executor: Option<String>,
    /// Train the configured zoo members anew (overwriting them and their manifest entries)
    /// instead of using the committed or cached checkpoints.
    #[arg(long)]
    pub retrain: bool,
}

/// `robot`: the global `--robot` (else the configuration's `robot`, else the OMX); `tool_link`:
/// the global `--tool-link`.
pub fn bench(robot: Option<&str>, tool_link: Option<&str>, a: &BenchArgs) -> Result<String> {
    let o = &a.overrides;
    let overrides = BenchOverrides {
        suites: o.suites.clone(),
        scenes: o.scenes,
        seed: o.seed,
        threads: o.threads,
        solvers: o.solvers.clone(),
        upstream: o.upstream.clone(),
        out: o.out.clone(),
        executors: a.executor.clone(),
    };
    let mut cfg = BenchConfig::load(a.config.as_deref(), a.quick)?.with_overrides(&overrides);
    let spec = robot.map(str::to_string).or(cfg.robot.clone());
    let source = resolve_robot(spec.as_deref().unwrap_or(DEFAULT_ROBOT))?;
    // The OMX is recorded as absent, so its configuration hashes as before robots were data.
    cfg.robot = spec.filter(|_| source.name != DEFAULT_ROBOT);
    let tool = match tool_link.or(source.tool_link.as_deref()) {
        Some(name) => ToolFrame::Link(name.into()),
        None => ToolFrame::Default,
    };
    let robot = BenchRobot {
        model: load_urdf(&source.urdf)?,
        tool,
    };
    let shard = match &a.shard {
        Some(s) => Shard::parse(s)?,
        None => Shard::ALL,
    };
    bench::run::pipeline::bench(&cfg, &robot, shard, a.resume, true, a.retrain)
}

pub fn merge(shards: &[PathBuf], out: &Path) -> Result<String> {
    bench::report::merge::merge(shards, out)
}

/// `correlate`: the balance-versus-safety tables from a `scenes.csv` alone.
pub fn correlate(
    scenes: &Path,
    bootstrap: usize,
    permutations: usize,
    seed: u64,
    out: &Path,
) -> Result<String> {
    let rows = crate::schema::bench_scenes::read(scenes)?;
    let study = bench::analysis::balance_analysis::balance_analysis(
        &rows,
        bootstrap,
        permutations,
        seed,
        out,
    )?;
    Ok(format!(
        "{}\ncorrelation tables written to {}",
        study.summary,
        out.display()
    ))
}
