//! The run stage: for every suite, generate the scenes once, then for every solver solve all
//! waypoints in one call, simulate every scene in parallel, compute local attribution balance.
//! Each (suite, solver) unit is written atomically to `partial/` as soon as it is done, so a run
//! killed midway continues with `--resume` from the last finished unit; at the end the units are
//! concatenated in canonical order (suite, solver, scene index) into `scenes.csv`. Wall-clock
//! measurements go to `timings.csv`, never into `scenes.csv`, so that file is byte-identical for
//! any thread count. `--shard i/N` keeps the scenes whose index ≡ i (mod N).
pub mod accuracy;
pub mod config;
pub mod local_balance;
pub mod pipeline;
use crate::bench::run::local_balance::local_balances;
use crate::bench::BenchConfig;
use crate::error::{Error, Result};
use crate::schema::bench_scenes::{self, BenchSceneRow, SolverIdentity};
use crate::schema::scenes::SceneRow;
use crate::sim::executor::planned::PlanStatus;
use crate::sim::{run_scenes, solve_scenes, Executor, SimContext, Suite};
use crate::solvers::IkSolver;
use crate::util::atomic_file::write_bytes_atomically;
use crate::util::csv_rows::{self, fixed};
use indicatif::{ProgressBar, ProgressStyle};
use rayon::prelude::*;
use std::path::{Path, PathBuf};
use std::time::Instant;

/// A deterministic slice of the scenes: index ≡ `index` (mod `count`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub struct Shard {
    pub index: u64,
    pub count: u64,
}

impl Shard {
    pub const ALL: Shard = Shard { index: 0, count: 1 };

    pub fn parse(text: &str) -> Result<Shard> {
        let bad = || {
            Error::Invalid(format!(
                "--shard `{text}`: expected i/N with 0 ≤ i < N, e.g. 0/4"
            ))
        };
        let (i, n) = text.split_once('/').ok_or_else(bad)?;
        let (index, count): (u64, u64) = (
            i.trim().parse().map_err(|_| bad())?,
            n.trim().parse().map_err(|_| bad())?,
        );
        if count == 0 || index >= count {
            return Err(bad());
        }
        Ok(Shard { index, count })
    }

    pub fn indices(&self, scenes: u64) -> Vec<u64> {
        (0..scenes)
            .filter(|i| i % self.count == self.index)
            .collect()
    }
}

/// The leaderboard row of `solver` under `executor`: the solver's own name for `direct` (so
/// the paper-compatible rows keep their names), else `solver+executor`, e.g. `analytic+planned`.
pub fn row_label(solver: &str, executor: Executor) -> String {
    match executor {
        Executor::Direct => solver.to_string(),
        e => format!("{solver}+{}", e.name()),
    }
}

/// One row of `timings.csv`: wall-clock cost of one (suite, solver) unit (machine dependent, so
/// kept out of `scenes.csv`).
#[derive(Debug, Clone, Default, serde::Serialize, serde::Deserialize)]
pub struct SolverTiming {
    pub solver: String,
    pub suite: String,
    pub scenes: usize,
    #[serde(serialize_with = "fixed::<4, _>")]
    pub ik_us_per_pose: f64,
    #[serde(serialize_with = "fixed::<3, _>")]
    pub sim_seconds: f64,
    #[serde(serialize_with = "fixed::<3, _>")]
    pub attribution_seconds: f64,
    /// The code that computed the solutions (`IkSolver::inference_path`).
    pub inference_path: String,
    /// Median wall-clock planning time per planned episode (ms; empty without planning): kept
    /// here, `scenes.csv` leaves its `plan_time_ms` empty.
    #[serde(with = "crate::util::csv_rows::finite3")]
    pub plan_ms_median: f64,
}

crate::flat_csv_row!(SolverTiming);

/// The one-row `timings.csv` of a finished unit, beside its scene rows in `partial/`.
fn timing_path(unit: &Path) -> PathBuf {
    unit.with_extension("timing.csv")
}

fn unit_path(dir: &Path, suite: &str, solver: &str) -> PathBuf {
    let safe: String = solver
        .chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || c == '-' || c == '_' {
                c
            } else {
                '_'
            }
        })
        .collect();
    dir.join(format!("{suite}__{safe}.csv"))
}

/// The identity of a run's units: configuration that changes scene rows. A resumed run must match.
fn run_identity(cfg: &BenchConfig, solvers: &[String], shard: Shard) -> String {
    serde_json::json!({
        "suites": cfg.suites, "scenes": cfg.scenes, "seed": cfg.seed, "solvers": solvers,
        "executors": cfg.executors, "executor_solvers": cfg.executor_solvers,
        "local_background": cfg.local_background, "local_plan": format!("{:?}", cfg.local_plan(0)), "shard": shard, "version": env!("CARGO_PKG_VERSION"),
    })
    .to_string()
}

/// How `run` goes through the units: which scenes, whether finished units are reused, whether a
/// progress bar is drawn.
#[derive(Debug, Clone, Copy)]
pub struct RunOptions {
    pub shard: Shard,
    pub resume: bool,
    pub progress: bool,
}

/// Simulates every (suite, solver × executor) unit into `out` (`scenes.csv`, `timings.csv`,
/// `partial/`); `identities[i]` is `solvers[i]`'s identity columns.
pub fn run(
    cfg: &BenchConfig,
    robot: &crate::robot::RobotModel,
    solvers: &[Box<dyn IkSolver>],
    identities: &[SolverIdentity],
    out: &Path,
    options: RunOptions,
) -> Result<Vec<SolverTiming>> {
    let RunOptions {
        shard,
        resume,
        progress,
    } = options;
    let ctx = SimContext::new(robot.clone(), None)?;
    let executors = cfg.executor_kinds()?;
    let pool = crate::util::pool::pool(cfg.threads)?;
    let partial = out.join("partial");
    let names: Vec<String> = solvers.iter().map(|s| s.name()).collect();
    let identity = run_identity(cfg, &names, shard);
    let id_path = partial.join("run.json");
    if resume {
        match std::fs::read_to_string(&id_path) {
            Ok(prev) if prev == identity => {}
            Ok(_) => {
                return Err(Error::Invalid(format!(
                    "{}: --resume with a different configuration than the interrupted run",
                    id_path.display()
                )))
            }
            Err(_) => eprintln!(
                "note: nothing to resume in {}; starting afresh",
                partial.display()
            ),
        }
    } else if partial.exists() {
        std::fs::remove_dir_all(&partial).map_err(|e| Error::io(&partial, e))?;
    }
    std::fs::create_dir_all(&partial).map_err(|e| Error::io(&partial, e))?;
    write_bytes_atomically(&id_path, identity.as_bytes())?;

    let indices = shard.indices(cfg.scenes);
    let episodes_per_suite: usize = solvers
        .iter()
        .map(|s| {
            executors
                .iter()
                .filter(|&&e| cfg.runs_executor(&s.name(), e))
                .count()
        })
        .sum();
    let total = (cfg.suites.len() * episodes_per_suite * indices.len()) as u64;
    let bar = if progress {
        ProgressBar::new(total)
    } else {
        ProgressBar::hidden()
    };
    bar.set_style(
        ProgressStyle::with_template(
            "{msg:28} {bar:40} {pos}/{len} scene-episodes {per_sec} eta {eta}",
        )
        .unwrap_or_else(|_| ProgressStyle::default_bar()),
    );
    let mut timings = Vec::new();
    let mut all_rows: Vec<BenchSceneRow> = Vec::new();
    for suite_name in &cfg.suites {
        let suite = Suite::parse(suite_name)?;
        let mut scenes = None;
        for (solver, identity) in solvers.iter().zip(identities) {
            let wanted: Vec<Executor> = executors
                .iter()
                .copied()
                .filter(|&e| cfg.runs_executor(&solver.name(), e))
                .collect();
            let labels: Vec<String> = wanted
                .iter()
                .map(|&e| row_label(&solver.name(), e))
                .collect();
            let paths: Vec<PathBuf> = labels
                .iter()
                .map(|l| unit_path(&partial, suite_name, l))
                .collect();
            let timing_paths: Vec<PathBuf> = paths.iter().map(|p| timing_path(p)).collect();
            if resume && paths.iter().chain(&timing_paths).all(|p| p.exists()) {
                for (p, t) in paths.iter().zip(&timing_paths) {
                    all_rows.extend(bench_scenes::read(p)?);
                    timings.extend(csv_rows::read_rows::<SolverTiming>(t)?);
                }
                bar.inc((paths.len() * indices.len()) as u64);
                continue;
            }
            if scenes.is_none() {
                scenes = Some(pool.install(|| {
                    indices
                        .par_iter()
                        .map(|&i| ctx.generator.generate(suite, cfg.seed, i))
                        .collect::<Result<Vec<_>>>()
                })?);
            }
            let scenes = scenes.as_ref().expect("generated above");
            let t = Instant::now();
            let solutions =
                solve_scenes(solver.as_ref(), &ctx.chain, scenes, ctx.config.waypoints)?;
            let ik = t.elapsed().as_secs_f64();
            let n_poses = scenes.len() * ctx.config.waypoints;
            // Local attributions depend on the solver only: computed once for all executors.
            let t = Instant::now();
            let balances = pool.install(|| {
                local_balances(
                    solver.as_ref(),
                    &ctx.chain,
                    scenes,
                    &cfg.local_plan(ctx.config.waypoints),
                )
            })?;
            let attribution_seconds = t.elapsed().as_secs_f64();
            for ((&executor, label), path) in wanted.iter().zip(&labels).zip(&paths) {
                bar.set_message(format!("{suite_name}: {label}"));
                let mut sim = ctx.config.clone();
                sim.executor.kind = executor;
                let t = Instant::now();
                let results = run_scenes(
                    &ctx.template,
                    &ctx.chain,
                    scenes,
                    &solutions,
                    &sim,
                    &pool,
                    &|| bar.inc(1),
                )?;
                let sim_seconds = t.elapsed().as_secs_f64();
                let plan_ms: Vec<f64> = results
                    .iter()
                    .filter(|r| r.execution.plan_status != PlanStatus::NotPlanned)
                    .map(|r| r.execution.plan_time_ms)
                    .collect();
                let plan_ms_median = crate::stats::median(&plan_ms).unwrap_or(f64::NAN);
                let rows: Vec<BenchSceneRow> = scenes
                    .iter()
                    .zip(&results)
                    .zip(&balances)
                    .map(|((s, r), b)| BenchSceneRow {
                        scene: SceneRow {
                            // Wall-clock: in timings.csv, so scenes.csv stays byte-identical.
                            plan_time_ms: f64::NAN,
                            ..SceneRow::new(s, label, r, sim.dt, sim.waypoints)
                        },
                        local: b.clone(),
                        identity: identity.clone(),
                    })
                    .collect();
                bench_scenes::write(path, &rows)?;
                all_rows.extend(rows);
                let timing = SolverTiming {
                    solver: label.clone(),
                    suite: suite_name.clone(),
                    ik_us_per_pose: ik * 1e6 / n_poses.max(1) as f64,
                    sim_seconds,
                    attribution_seconds: if executor == Executor::Direct {
                        attribution_seconds
                    } else {
                        0.0
                    },
                    scenes: scenes.len(),
                    inference_path: solver.inference_path(),
                    plan_ms_median,
                };
                // Kept beside the unit's rows, so a resumed run reports the reused unit's cost.
                csv_rows::write_rows(&timing_path(path), std::slice::from_ref(&timing))?;
                timings.push(timing);
            }
        }
    }
    bar.finish_and_clear();
    bench_scenes::write(&out.join("scenes.csv"), &all_rows)?;
    csv_rows::write_rows(&out.join("timings.csv"), &timings)?;
    Ok(timings)
}

/// Merges the `scenes.csv` of several shard folders into the exact rows one unsharded run writes:
/// canonical order = suite (first appearance), solver (first appearance), scene index.
pub fn merge_scene_rows(shard_dirs: &[PathBuf]) -> Result<Vec<BenchSceneRow>> {
    let mut rows = Vec::new();
    for d in shard_dirs {
        rows.extend(bench_scenes::read(&d.join("scenes.csv"))?);
    }
    let suites = bench_scenes::first_appearance(&rows, |r| r.scene.suite.name());
    let solvers = bench_scenes::solvers(&rows);
    let key = |r: &BenchSceneRow| {
        (
            suites.iter().position(|s| s == r.scene.suite.name()),
            solvers.iter().position(|s| *s == r.scene.solver),
            r.scene.index,
        )
    };
    rows.sort_by_key(key);
    for w in rows.windows(2) {
        if key(&w[0]) == key(&w[1]) {
            return Err(Error::Merge(format!(
                "scene {}/{}/{} appears in more than one shard",
                w[0].scene.suite.name(),
                w[0].scene.solver,
                w[0].scene.index
            )));
        }
    }
    Ok(rows)
}
