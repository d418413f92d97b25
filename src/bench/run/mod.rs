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
use crate::schema::bench_scenes::{self, BenchSceneRow, LocalBalanceColumns, SolverIdentity};
use crate::schema::scenes::SceneRow;
use crate::schema::timings::SolverTiming;
use crate::sim::executor::planned::PlanStatus;
use crate::sim::{run_scenes, solve_scenes, Executor, Scene, SimContext, Suite};
use crate::solvers::{IkSolution, IkSolver};
use crate::util::atomic_file::write_bytes_atomically;
use crate::util::csv_rows;
use crate::util::messages::note;
use indicatif::{ProgressBar, ProgressStyle};
use rayon::prelude::*;
use std::path::{Path, PathBuf};
use std::time::Instant;

/// Whether `solver`'s attributions (local and global) are computed on `ctx`'s robot: every
/// solver's on the OpenManipulator-X; on the other arms every solver's but the exact one's. Its
/// Shapley coalitions mix features of different poses into targets such an arm mostly cannot
/// reach, where the exact solver's answer is the numerical reference's full multi-start search
/// (about 14 ms a pose on the SO-101, so hours for a bench's attributions); and it is a
/// reference of the balance study, not a subject.
pub fn attributed(ctx: &SimContext, solver: &str) -> bool {
    ctx.exact.is_paper_arm() || solver != ctx.exact.name()
}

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
        "robot": cfg.robot, "local_background": cfg.local_background, "local_plan": format!("{:?}", cfg.local_plan(0)), "shard": shard, "version": env!("CARGO_PKG_VERSION"),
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

/// Checks `--resume` against the interrupted run's identity (or clears `partial/` for a fresh
/// run) and records this run's identity.
fn prepare_partial(partial: &Path, identity: &str, resume: bool) -> Result<()> {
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
            Err(_) => note(&format!(
                "note: nothing to resume in {}; starting afresh",
                partial.display()
            )),
        }
    } else if partial.exists() {
        std::fs::remove_dir_all(partial).map_err(|e| Error::io(partial, e))?;
    }
    std::fs::create_dir_all(partial).map_err(|e| Error::io(partial, e))?;
    write_bytes_atomically(&id_path, identity.as_bytes())
}

fn progress_bar(progress: bool, total: u64) -> ProgressBar {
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
    bar
}

/// What every unit of a run shares.
struct Runner<'a> {
    cfg: &'a BenchConfig,
    ctx: &'a SimContext,
    pool: rayon::ThreadPool,
    bar: ProgressBar,
    partial: PathBuf,
    indices: Vec<u64>,
    resume: bool,
}

/// The rows and timings of finished units, in run order.
#[derive(Default)]
struct Finished {
    rows: Vec<BenchSceneRow>,
    timings: Vec<SolverTiming>,
}

/// One solver's units of one suite: its executors, their row labels and partial files.
struct SolverUnits<'a> {
    suite: Suite,
    suite_name: &'a str,
    solver: &'a dyn IkSolver,
    identity: &'a SolverIdentity,
    executors: Vec<Executor>,
    labels: Vec<String>,
    paths: Vec<PathBuf>,
}

/// A solver's answers and local attributions on a suite's scenes, shared by its executors.
struct SolvedScenes<'a> {
    scenes: &'a [Scene],
    solutions: Vec<Vec<IkSolution>>,
    ik_seconds: f64,
    balances: Vec<LocalBalanceColumns>,
    attribution_seconds: f64,
}

impl Runner<'_> {
    fn units<'b>(
        &self,
        suite: Suite,
        suite_name: &'b str,
        solver: &'b dyn IkSolver,
        identity: &'b SolverIdentity,
        executors: &[Executor],
    ) -> SolverUnits<'b> {
        let executors: Vec<Executor> = executors
            .iter()
            .copied()
            .filter(|&e| self.cfg.runs_executor(identity, e))
            .collect();
        let labels: Vec<String> = executors
            .iter()
            .map(|&e| row_label(&solver.name(), e))
            .collect();
        let paths = labels
            .iter()
            .map(|l| unit_path(&self.partial, suite_name, l))
            .collect();
        SolverUnits {
            suite,
            suite_name,
            solver,
            identity,
            executors,
            labels,
            paths,
        }
    }

    /// With `--resume`, the units' rows and timings from `partial/` when all of them finished.
    fn reuse(&self, units: &SolverUnits, done: &mut Finished) -> Result<bool> {
        let timing_paths: Vec<PathBuf> = units.paths.iter().map(|p| timing_path(p)).collect();
        if !self.resume || !units.paths.iter().chain(&timing_paths).all(|p| p.exists()) {
            return Ok(false);
        }
        for (p, t) in units.paths.iter().zip(&timing_paths) {
            done.rows.extend(bench_scenes::read(p)?);
            done.timings.extend(csv_rows::read_rows::<SolverTiming>(t)?);
        }
        self.bar
            .inc((units.paths.len() * self.indices.len()) as u64);
        Ok(true)
    }

    fn generate(&self, suite: Suite) -> Result<Vec<Scene>> {
        self.pool.install(|| {
            self.indices
                .par_iter()
                .map(|&i| self.ctx.generator.generate(suite, self.cfg.seed, i))
                .collect::<Result<Vec<_>>>()
        })
    }

    fn solve<'s>(&self, solver: &dyn IkSolver, scenes: &'s [Scene]) -> Result<SolvedScenes<'s>> {
        let ctx = self.ctx;
        let t = Instant::now();
        let solutions = solve_scenes(solver, &ctx.exact, scenes, ctx.config.waypoints)?;
        let ik_seconds = t.elapsed().as_secs_f64();
        // Local attributions depend on the solver only: computed once for all executors.
        let t = Instant::now();
        let plan = self.cfg.local_plan(ctx.config.waypoints);
        let balances = match attributed(ctx, &solver.name()) {
            true => self
                .pool
                .install(|| local_balances(solver, &ctx.exact, scenes, &plan))?,
            false => vec![LocalBalanceColumns::empty(); scenes.len()],
        };
        Ok(SolvedScenes {
            scenes,
            solutions,
            ik_seconds,
            balances,
            attribution_seconds: t.elapsed().as_secs_f64(),
        })
    }

    /// Simulates unit `k` of `units` and writes its partial files.
    fn simulate(
        &self,
        units: &SolverUnits,
        k: usize,
        solved: &SolvedScenes,
        done: &mut Finished,
    ) -> Result<()> {
        let (executor, label, path) = (units.executors[k], &units.labels[k], &units.paths[k]);
        self.bar
            .set_message(format!("{}: {label}", units.suite_name));
        let mut sim = self.ctx.config.clone();
        sim.executor.kind = executor;
        let scenes = solved.scenes;
        let t = Instant::now();
        let results = run_scenes(
            &self.ctx.template,
            &self.ctx.exact,
            scenes,
            &solved.solutions,
            &sim,
            &self.pool,
            &|| self.bar.inc(1),
        )?;
        let sim_seconds = t.elapsed().as_secs_f64();
        let plan_ms: Vec<f64> = results
            .iter()
            .filter(|r| r.execution.plan_status != PlanStatus::NotPlanned)
            .map(|r| r.execution.plan_time_ms)
            .collect();
        let rows: Vec<BenchSceneRow> = scenes
            .iter()
            .zip(&results)
            .zip(&solved.balances)
            .map(|((s, r), b)| BenchSceneRow {
                scene: SceneRow {
                    // Wall-clock: in timings.csv, so scenes.csv stays byte-identical.
                    plan_time_ms: f64::NAN,
                    ..SceneRow::new(s, label, r, sim.dt, sim.waypoints)
                },
                local: b.clone(),
                identity: units.identity.clone(),
            })
            .collect();
        bench_scenes::write(path, &rows)?;
        done.rows.extend(rows);
        let n_poses = scenes.len() * self.ctx.config.waypoints;
        let timing = SolverTiming {
            solver: label.clone(),
            suite: units.suite,
            ik_us_per_pose: solved.ik_seconds * 1e6 / n_poses.max(1) as f64,
            sim_seconds,
            attribution_seconds: if executor == Executor::Direct {
                solved.attribution_seconds
            } else {
                0.0
            },
            scenes: scenes.len(),
            inference_path: units.solver.inference_path(),
            plan_ms_median: crate::stats::median(&plan_ms).unwrap_or(f64::NAN),
        };
        // Kept beside the unit's rows, so a resumed run reports the reused unit's cost.
        csv_rows::write_rows(&timing_path(path), std::slice::from_ref(&timing))?;
        done.timings.push(timing);
        Ok(())
    }
}

/// Simulates every (suite, solver × executor) unit of `ctx`'s robot into `out` (`scenes.csv`,
/// `timings.csv`, `partial/`); `identities[i]` is `solvers[i]`'s identity columns.
pub fn run(
    cfg: &BenchConfig,
    ctx: &SimContext,
    solvers: &[Box<dyn IkSolver>],
    identities: &[SolverIdentity],
    out: &Path,
    options: RunOptions,
) -> Result<Vec<SolverTiming>> {
    let executors = cfg.executor_kinds()?;
    let partial = out.join("partial");
    let names: Vec<String> = solvers.iter().map(|s| s.name()).collect();
    prepare_partial(
        &partial,
        &run_identity(cfg, &names, options.shard),
        options.resume,
    )?;
    let indices = options.shard.indices(cfg.scenes);
    let episodes_per_suite: usize = identities
        .iter()
        .map(|id| {
            executors
                .iter()
                .filter(|&&e| cfg.runs_executor(id, e))
                .count()
        })
        .sum();
    let total = (cfg.suites.len() * episodes_per_suite * indices.len()) as u64;
    let runner = Runner {
        cfg,
        ctx,
        pool: crate::util::pool::pool(cfg.threads)?,
        bar: progress_bar(options.progress, total),
        partial,
        indices,
        resume: options.resume,
    };
    let mut done = Finished::default();
    for suite_name in &cfg.suites {
        let suite = Suite::parse(suite_name)?;
        let mut scenes = None;
        for (solver, identity) in solvers.iter().zip(identities) {
            let units = runner.units(suite, suite_name, solver.as_ref(), identity, &executors);
            if runner.reuse(&units, &mut done)? {
                continue;
            }
            if scenes.is_none() {
                scenes = Some(runner.generate(suite)?);
            }
            let solved =
                runner.solve(solver.as_ref(), scenes.as_deref().expect("generated above"))?;
            for k in 0..units.executors.len() {
                runner.simulate(&units, k, &solved, &mut done)?;
            }
        }
    }
    runner.bar.finish_and_clear();
    bench_scenes::write(&out.join("scenes.csv"), &done.rows)?;
    csv_rows::write_rows(&out.join("timings.csv"), &done.timings)?;
    Ok(done.timings)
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
