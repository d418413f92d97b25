//! `bench` and `merge`: configuration from file/flags → the bench pipeline → its printed summary.
use crate::bench::run::pipeline::BenchRobot;
use crate::bench::{self, run::Shard, BenchConfig, BenchOverrides};
use crate::error::Error;
use crate::error::Result;
use crate::kinematics::{ArmChain, SideJoints, ToolFrame};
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
    /// Comma-separated solver specs (default: analytic, dls, upstream, the zoo; on another arm
    /// reference, dls). `reference` names the robot's exact solver on every arm.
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
    /// Comma-separated robots (omx, so101, ur5, panda or URDF paths): one bench per robot into
    /// OUT/<robot>/, then the cross-robot table OUT/robots.md and robots.csv.
    #[arg(long, value_name = "R1,R2,…", conflicts_with = "shard")]
    pub robots: Option<String>,
}

/// `robot`: the global `--robot` (else the configuration's `robot`, else the OMX); `tool_link`:
/// the global `--tool-link`. With `--robots`, one bench per robot and the cross-robot table.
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
    let cfg = BenchConfig::load(a.config.as_deref(), a.quick)?.with_overrides(&overrides);
    let shard = match &a.shard {
        Some(s) => Shard::parse(s)?,
        None => Shard::ALL,
    };
    let Some(list) = &a.robots else {
        let spec = robot.map(str::to_string).or(cfg.robot.clone());
        let (cfg, robot) = for_robot(cfg, spec.as_deref(), tool_link)?;
        return bench::run::pipeline::bench(&cfg, &robot, shard, a.resume, true, a.retrain);
    };
    if robot.is_some() || tool_link.is_some() {
        return Err(Error::Invalid(
            "--robots runs each robot with its own tool frame: drop --robot / --tool-link".into(),
        ));
    }
    let root = cfg.out.clone();
    let mut rows = Vec::new();
    let mut printed = String::new();
    for spec in list.split(',').map(str::trim) {
        let (mut one, robot) = for_robot(cfg.clone(), Some(spec), None)?;
        let name = resolve_robot(spec)?.name;
        one.out = root.join(&name);
        printed += &format!("# {name}\n");
        printed += &bench::run::pipeline::bench(&one, &robot, shard, a.resume, true, a.retrain)?;
        let dof = ArmChain::new(&robot.model, &robot.tool, SideJoints { opening: 0.0 })?.dof();
        rows.push(bench::report::robots::row(&name, dof, &one.out)?);
    }
    let table = bench::report::robots::write(&root, &rows)?;
    Ok(format!(
        "{printed}\n{table}\ncross-robot table written to {}",
        root.join("robots.md").display()
    ))
}

/// `cfg` on the robot `spec` (default the OMX, recorded as absent so its configuration hashes
/// as before robots were data) and that robot's description and tool frame.
fn for_robot(
    mut cfg: BenchConfig,
    spec: Option<&str>,
    tool_link: Option<&str>,
) -> Result<(BenchConfig, BenchRobot)> {
    let source = resolve_robot(spec.unwrap_or(DEFAULT_ROBOT))?;
    cfg.robot = spec
        .filter(|_| source.name != DEFAULT_ROBOT)
        .map(str::to_string);
    let tool = match tool_link.or(source.tool_link.as_deref()) {
        Some(name) => ToolFrame::Link(name.into()),
        None => ToolFrame::Default,
    };
    let robot = BenchRobot {
        model: load_urdf(&source.urdf)?,
        tool,
    };
    Ok((cfg, robot))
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
