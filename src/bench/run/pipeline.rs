//! The bench pipeline: zoo → accuracy → static and dynamic suites for every solver (`scenes.csv`)
//! → global attributions → the paper2d table → renders, then the report stage, which reads only
//! the files written here (so `merge` of shard folders reports exactly like one run).
use crate::bench::analysis::worst_scenes;
use crate::bench::report::paper2d_table;
use crate::bench::report::{self, StageTimes};
use crate::bench::run::accuracy;
use crate::bench::run::{self, Shard};
use crate::bench::zoo::table;
use crate::bench::zoo::ZooArm;
use crate::bench::{zoo, BenchConfig};
use crate::error::{Context, Error, Result};
use crate::explain::{explain, ExplainConfig};
use crate::kinematics::{ArmChain, ToolFrame};
use crate::robot::RobotModel;
use crate::schema::bench_scenes::{self, SolverIdentity};
use crate::schema::zoo::ZooRow;
use crate::sim::{SimContext, Suite};
use crate::solvers::registry::{default_upstream_path, resolve_on};
use crate::solvers::{ExactIk, IkSolver};
use crate::util::atomic_file::write_bytes_atomically;
use crate::util::csv_rows;
use crate::util::messages::note;
use std::path::Path;
use std::time::Instant;

/// The solver specs of a run: the configured list (where the entry `zoo` stands for every zoo
/// member, trained on demand, or anew when `retrain`), else analytic, DLS, the upstream IKNet
/// (when its weights are there) and the zoo. `arm` is `None` on a robot without a zoo (any arm
/// but the OpenManipulator-X, until its networks exist): there the default is its exact solver
/// `exact` and DLS, and `zoo` is refused.
pub fn solver_specs(
    cfg: &BenchConfig,
    arm: Option<ZooArm>,
    exact: &str,
    retrain: bool,
) -> Result<Vec<String>> {
    let Some(arm) = arm else {
        if cfg.solvers.iter().any(|s| s == "zoo") {
            return Err(Error::Invalid(format!(
                "solver `zoo`: this robot has no zoo yet (the zoo is the OpenManipulator-X's); \
                 pass {exact}, dls or your own model files"
            )));
        }
        return Ok(match cfg.solvers.is_empty() {
            true => vec![exact.to_string(), "dls".to_string()],
            false => cfg.solvers.clone(),
        });
    };
    if !cfg.solvers.is_empty() {
        let mut specs = Vec::new();
        for s in &cfg.solvers {
            if s == "zoo" {
                specs.extend(zoo_members(cfg, arm, retrain)?);
            } else {
                specs.push(s.clone());
            }
        }
        return Ok(specs);
    }
    let mut specs = vec!["analytic".to_string(), "dls".to_string()];
    let upstream = cfg.upstream.clone().unwrap_or_else(default_upstream_path);
    if cfg.upstream.is_none() && upstream.exists() {
        specs.push("upstream".to_string());
    } else if upstream.exists() {
        specs.push(upstream.display().to_string());
    } else {
        note(&format!(
            "note: upstream IKNet weights not found at {} (pass --upstream PATH); skipping it",
            upstream.display()
        ));
    }
    specs.extend(zoo_members(cfg, arm, retrain)?);
    Ok(specs)
}

/// The zoo's member folders (trained when missing, or all of them when `retrain`).
fn zoo_members(cfg: &BenchConfig, arm: ZooArm, retrain: bool) -> Result<Vec<String>> {
    let folders = zoo::ensure_zoo(
        arm,
        &cfg.zoo_dir,
        &cfg.zoo_architectures,
        &cfg.zoo_seeds,
        &zoo::ZooRecipe {
            samples: cfg.zoo_samples,
            epochs: cfg.zoo_epochs,
            input: crate::nets::InputEncoding::parse(&cfg.zoo_input_encoding)
                .map_err(|e| e.context("zoo_input_encoding"))?,
        },
        cfg.threads
            .unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get())),
        retrain,
    )?;
    Ok(folders.iter().map(|f| f.display().to_string()).collect())
}

pub(crate) fn check_writable(out: &Path) -> Result<()> {
    std::fs::create_dir_all(out).map_err(|e| Error::io(out, e))?;
    write_bytes_atomically(&out.join(".write-test"), b"")?;
    std::fs::remove_file(out.join(".write-test")).map_err(|e| Error::io(out, e))
}

/// What the bench has settled before it simulates: solver specs and solvers, and the stage
/// times so far.
struct Setup {
    specs: Vec<String>,
    solvers: Vec<Box<dyn IkSolver>>,
    identities: Vec<SolverIdentity>,
    times: StageTimes,
}

/// The robot of a bench run: its description and the tool frame IK solves for.
#[derive(Debug, Clone)]
pub struct BenchRobot {
    pub model: RobotModel,
    pub tool: ToolFrame,
}

/// Each solver's identity columns: zoo members (the rows of `zoo.csv`) with their architecture
/// and seed.
fn identities(solvers: &[Box<dyn IkSolver>], zoo_rows: &[ZooRow]) -> Vec<SolverIdentity> {
    solvers
        .iter()
        .map(|s| {
            let name = s.name();
            let member = zoo_rows
                .iter()
                .find(|z| z.solver == name)
                .map(|z| (z.architecture, z.seed));
            SolverIdentity::new(&name, member)
        })
        .collect()
}

/// Runs the whole benchmark into `cfg.out` for the robot `robot`; returns the printed summary.
/// `retrain` trains the configured zoo members anew (`bench --retrain`).
pub fn bench(
    cfg: &BenchConfig,
    robot: &BenchRobot,
    shard: Shard,
    resume: bool,
    progress: bool,
    retrain: bool,
) -> Result<String> {
    let started = Instant::now();
    let out: &Path = &cfg.out;
    for suite in &cfg.suites {
        Suite::parse(suite)?;
    }
    cfg.executor_kinds()?;
    let ctx = SimContext::with_tool(robot.model.clone(), &robot.tool, None)?;
    let cfg = &cfg.clone().with_exact_solver(&ctx.exact.name());
    // The paper's arm: the zoo, upstream IKNet, recording and planar protocol are its.
    let paper_arm = ctx.exact.is_paper_arm();
    // A folder this run creates is removed again if the setup fails (an unknown solver, a zoo
    // member that does not match its manifest, a bad recording path): no output is left behind.
    // Once the simulation has started, partial results stay for `--resume`.
    let created = !out.exists();
    check_writable(out)?;
    let setup = || -> Result<Setup> {
        // libtorch inside rayon workers: one intra-op thread each, so 2 workers use 2 cores.
        crate::nets::configure_for_rayon_workers().context("libtorch threads")?;
        let arm = paper_arm.then_some(ZooArm {
            chain: &ctx.chain,
            urdf: &robot.model.source,
        });
        let specs = solver_specs(cfg, arm, &ctx.exact.name(), retrain)?;
        let zoo_rows = table::rows(&cfg.zoo_dir, &specs)?;
        csv_rows::write_rows(&out.join("zoo.csv"), &zoo_rows)?;
        let solvers: Vec<Box<dyn IkSolver>> = specs
            .iter()
            .map(|s| resolve_on(s, &ctx.exact))
            .collect::<Result<_>>()?;
        let identities = identities(&solvers, &zoo_rows);
        let setup_and_zoo = started.elapsed().as_secs_f64();
        // Accuracy first: it takes seconds, and a bad recording path fails before the simulation.
        let t = Instant::now();
        accuracy_stage(cfg, &ctx.exact, &specs, paper_arm, out)?;
        let times = StageTimes {
            setup_and_zoo,
            accuracy: t.elapsed().as_secs_f64(),
            ..StageTimes::default()
        };
        Ok(Setup {
            specs,
            solvers,
            identities,
            times,
        })
    };
    let Setup {
        specs,
        solvers,
        identities,
        mut times,
    } = setup().inspect_err(|_| {
        if created {
            // Best effort: the setup error is what the user needs to see.
            let _ = std::fs::remove_dir_all(out);
        }
    })?;

    let t = Instant::now();
    let options = run::RunOptions {
        shard,
        resume,
        progress,
    };
    run::run(cfg, &ctx, &solvers, &identities, out, options)?;
    times.simulation_and_local_attribution = t.elapsed().as_secs_f64();

    let t = Instant::now();
    let attributed: Vec<&dyn IkSolver> = solvers
        .iter()
        .map(|s| s.as_ref())
        .filter(|s| run::attributed(&ctx, &s.name()))
        .collect();
    let explains = global_attribution(cfg, &ctx.chain, &attributed, out)?;
    times.global_attribution = t.elapsed().as_secs_f64();

    // The planar paper protocol is the OpenManipulator-X's (its 4 joints drive the 2-D arm).
    let t = Instant::now();
    let mut p2 = Vec::new();
    for &n in cfg.paper2d_scenarios.iter().filter(|_| paper_arm) {
        for s in &solvers {
            p2.push(paper2d_table::evaluate(s.as_ref(), cfg.seed, n)?);
        }
    }
    paper2d_table::attach_top_features(&mut p2, &explains);
    csv_rows::write_rows(&out.join("paper2d.csv"), &p2)?;
    times.paper2d = t.elapsed().as_secs_f64();

    let t = Instant::now();
    render_scenes(cfg, &ctx, &solvers, &identities, out)?;
    times.renders = t.elapsed().as_secs_f64();

    report::report(cfg, out, &specs, shard, &times.to_json(), started)
}

/// Accuracy on the seeded synthetic set, and on the real-robot recording of the paper's arm.
fn accuracy_stage(
    cfg: &BenchConfig,
    exact: &ExactIk,
    specs: &[String],
    paper_arm: bool,
    out: &Path,
) -> Result<()> {
    let solvers: Vec<Box<dyn IkSolver>> = accuracy::specs_with_variants(specs)
        .iter()
        .map(|s| resolve_on(s, exact))
        .collect::<Result<_>>()?;
    let recording_dir = cfg.recording_dir.clone().unwrap_or_else(|| {
        default_upstream_path()
            .parent()
            .map(Path::to_path_buf)
            .unwrap_or_default()
    });
    let recording = match paper_arm {
        true => Some(recording_dir.as_path()),
        false => None,
    };
    let chain = exact.chain();
    let sets = accuracy::eval_sets(
        chain,
        cfg.seed,
        cfg.accuracy_test_rows,
        recording,
        cfg.recording_dir.is_some(),
    )?;
    let table = accuracy::evaluate_all(&solvers, chain, &sets)?;
    csv_rows::write_rows(&out.join("accuracy.csv"), &accuracy::rows(&table))?;
    let poses: Vec<[f64; 7]> = sets[0].rows.iter().map(|r| r.pose).collect();
    let latency = accuracy::latency::measure(&solvers, &poses)?;
    csv_rows::write_rows(&out.join("accuracy_latency.csv"), &latency)
}

/// Exact Shapley, permutation importance and PDP per solver into `out/xai/<solver>/`.
fn global_attribution(
    cfg: &BenchConfig,
    chain: &ArmChain,
    solvers: &[&dyn IkSolver],
    out: &Path,
) -> Result<Vec<(String, crate::explain::ExplainSummary)>> {
    let ecfg = ExplainConfig {
        methods: vec!["exact".into(), "permutation".into(), "pdp".into()],
        background: 50,
        test: 20,
        seed: cfg.seed,
        data: None,
        background_data: None,
    };
    solvers
        .iter()
        .map(|s| {
            let dir = out.join("xai").join(s.name());
            Ok((s.name(), explain(*s, chain, &ecfg, &dir)?))
        })
        .collect()
}

/// Step-by-step renders (paper Figs. 10–15, in 3-D truth): the first scene of each suite for the
/// analytic solver, the upstream IKNet and the first seed of each architecture, executed
/// `direct`; and for the analytic solver under `planned+filtered` (its planned path and the
/// filter's interventions drawn), named by its leaderboard row; and every solver's worst scene
/// under `direct` (see [`worst_scenes`]).
fn render_scenes(
    cfg: &BenchConfig,
    direct: &SimContext,
    solvers: &[Box<dyn IkSolver>],
    identities: &[SolverIdentity],
    out: &Path,
) -> Result<()> {
    use crate::figures::scene_render;
    use crate::sim::Executor;
    let mut guarded = direct.clone();
    guarded.config.executor.kind = Executor::PlannedFiltered;
    let dir = out.join("renders");
    std::fs::create_dir_all(&dir).map_err(|e| Error::io(&dir, e))?;
    let first_seed = cfg.zoo_seeds.first().copied();
    let exact = direct.exact.name();
    let wanted = |name: &str, id: &SolverIdentity| {
        name == exact
            || name == "upstream"
            || id.training_seed.is_some_and(|s| Some(s) == first_seed)
    };
    for suite_name in &cfg.suites {
        let suite = Suite::parse(suite_name)?;
        let scene = direct.generator.generate(suite, cfg.seed, 0)?;
        for (s, _) in solvers
            .iter()
            .zip(identities)
            .filter(|(s, id)| wanted(&s.name(), id))
        {
            let mut runs = vec![(direct, Executor::Direct)];
            if s.name() == exact {
                runs.push((&guarded, Executor::PlannedFiltered));
            }
            for (ctx, executor) in runs {
                let (r, trace) = ctx.run_traced(s.as_ref(), &scene)?;
                let label = run::row_label(&s.name(), executor);
                scene_render::render_episode(
                    &dir.join(format!("{suite_name}-0-{label}.svg")),
                    ctx,
                    &scene,
                    &trace,
                    &r,
                )?;
            }
        }
    }
    let table = bench_scenes::read(&out.join("scenes.csv"))?;
    for s in solvers {
        let name = s.name();
        let rows = bench_scenes::of_solver(&table, &name);
        let Some(row) = worst_scenes::worst(&rows, 1).first().map(|r| &r.scene) else {
            continue;
        };
        let file = dir.join(format!("{}-{}-{name}.svg", row.suite.name(), row.index));
        if file.is_file() {
            continue;
        }
        let scene = direct.generator.generate(row.suite, cfg.seed, row.index)?;
        let (r, trace) = direct.run_traced(s.as_ref(), &scene)?;
        scene_render::render_episode(&file, direct, &scene, &trace, &r)?;
    }
    Ok(())
}
