//! The run stage: for every suite, generate the scenes once, then for every solver solve all
//! waypoints in one call, simulate every scene in parallel, compute local attribution balance.
//! Each (suite, solver) unit is written atomically to `partial/` as soon as it is done, so a run
//! killed midway continues with `--resume` from the last finished unit; at the end the units are
//! concatenated in canonical order (suite, solver, scene index) into `scenes.csv`. Wall-clock
//! measurements go to `timings.csv`, never into `scenes.csv`, so that file is byte-identical for
//! any thread count. `--shard i/N` keeps the scenes whose index ≡ i (mod N).
use super::local_balance::local_balances;
use super::BenchConfig;
use crate::error::{Error, Result};
use crate::sim::{report, run_scenes, solve_scenes, SimContext, Suite};
use crate::solvers::IkSolver;
use crate::util::atomic_file::{write_atomically, write_bytes_atomically};
use indicatif::{ProgressBar, ProgressStyle};
use rayon::prelude::*;
use std::path::{Path, PathBuf};
use std::time::Instant;

pub const EXTRA_COLUMNS: [&str; 4] = [
    "local_entropy",
    "local_gini",
    "local_max_share",
    "local_position_share",
];

pub fn header() -> Vec<&'static str> {
    report::COLUMNS
        .iter()
        .chain(EXTRA_COLUMNS.iter())
        .copied()
        .collect()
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

#[derive(Debug, Clone)]
pub struct SolverTiming {
    pub solver: String,
    pub suite: String,
    pub ik_us_per_pose: f64,
    pub sim_seconds: f64,
    pub attribution_seconds: f64,
    pub scenes: usize,
}

fn fmt(x: f64) -> String {
    if x.is_finite() {
        format!("{x:.6}")
    } else {
        String::new()
    }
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

fn write_rows(path: &Path, rows: &[Vec<String>]) -> Result<()> {
    write_atomically(path, |w| {
        let mut csv = csv::Writer::from_writer(w);
        let err = |e: csv::Error| Error::Csv {
            path: path.to_path_buf(),
            message: e.to_string(),
        };
        csv.write_record(header()).map_err(err)?;
        for r in rows {
            csv.write_record(r).map_err(err)?;
        }
        csv.flush().map_err(|e| Error::io(path, e))?;
        Ok(())
    })
}

fn read_rows(path: &Path) -> Result<Vec<Vec<String>>> {
    let f = std::fs::File::open(path).map_err(|e| Error::io(path, e))?;
    let mut rdr = csv::Reader::from_reader(f);
    let h: Vec<String> = rdr
        .headers()
        .map_err(|e| Error::Csv {
            path: path.into(),
            message: e.to_string(),
        })?
        .iter()
        .map(String::from)
        .collect();
    if h != header() {
        return Err(Error::Csv {
            path: path.into(),
            message: "unexpected header (written by another version?)".into(),
        });
    }
    rdr.records()
        .map(|r| {
            r.map(|r| r.iter().map(String::from).collect())
                .map_err(|e| Error::Csv {
                    path: path.into(),
                    message: e.to_string(),
                })
        })
        .collect()
}

/// The identity of a run's units: configuration that changes scene rows. A resumed run must match.
fn run_identity(cfg: &BenchConfig, solvers: &[String], shard: Shard) -> String {
    serde_json::json!({
        "suites": cfg.suites, "scenes": cfg.scenes, "seed": cfg.seed, "solvers": solvers,
        "local_background": cfg.local_background, "shard": shard, "version": env!("CARGO_PKG_VERSION"),
    })
    .to_string()
}

pub fn run(
    cfg: &BenchConfig,
    solvers: &[Box<dyn IkSolver>],
    out: &Path,
    shard: Shard,
    resume: bool,
    progress: bool,
) -> Result<Vec<SolverTiming>> {
    let ctx = SimContext::load(None)?;
    let pool = crate::commands::simulate::pool(cfg.threads)?;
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
    let total = (cfg.suites.len() * solvers.len() * indices.len()) as u64;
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
    let mut all_rows: Vec<Vec<String>> = Vec::new();
    for suite_name in &cfg.suites {
        let suite = Suite::parse(suite_name)?;
        let mut scenes = None;
        for solver in solvers {
            let path = unit_path(&partial, suite_name, &solver.name());
            if resume && path.exists() {
                all_rows.extend(read_rows(&path)?);
                bar.inc(indices.len() as u64);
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
            bar.set_message(format!("{suite_name}: {}", solver.name()));
            let t = Instant::now();
            let solutions =
                solve_scenes(solver.as_ref(), &ctx.chain, scenes, ctx.config.waypoints)?;
            let ik = t.elapsed().as_secs_f64();
            let n_poses = scenes.len() * ctx.config.waypoints;
            let t = Instant::now();
            let results = run_scenes(
                &ctx.template,
                &ctx.chain,
                scenes,
                &solutions,
                &ctx.config,
                &pool,
                &|| bar.inc(1),
            )?;
            let sim_seconds = t.elapsed().as_secs_f64();
            let t = Instant::now();
            let balances = pool.install(|| {
                local_balances(
                    solver.as_ref(),
                    &ctx.chain,
                    scenes,
                    cfg.local_background,
                    cfg.seed,
                )
            })?;
            let attribution_seconds = t.elapsed().as_secs_f64();
            let mut rows = Vec::with_capacity(scenes.len());
            for ((s, r), b) in scenes.iter().zip(&results).zip(&balances) {
                let mut row =
                    report::row(s, &solver.name(), r, ctx.config.dt, ctx.config.waypoints);
                row.extend([
                    fmt(b.entropy),
                    fmt(b.gini),
                    fmt(b.max_share),
                    fmt(b.position_share),
                ]);
                rows.push(row);
            }
            write_rows(&path, &rows)?;
            all_rows.extend(rows);
            timings.push(SolverTiming {
                solver: solver.name(),
                suite: suite_name.clone(),
                ik_us_per_pose: ik * 1e6 / n_poses.max(1) as f64,
                sim_seconds,
                attribution_seconds,
                scenes: scenes.len(),
            });
        }
    }
    bar.finish_and_clear();
    write_rows(&out.join("scenes.csv"), &all_rows)?;
    write_timings(&out.join("timings.csv"), &timings)?;
    Ok(timings)
}

pub fn write_timings(path: &Path, timings: &[SolverTiming]) -> Result<()> {
    write_atomically(path, |w| {
        writeln!(
            w,
            "solver,suite,scenes,ik_us_per_pose,sim_seconds,attribution_seconds"
        )
        .map_err(|e| Error::io(path, e))?;
        for t in timings {
            writeln!(
                w,
                "{},{},{},{:.4},{:.3},{:.3}",
                t.solver, t.suite, t.scenes, t.ik_us_per_pose, t.sim_seconds, t.attribution_seconds
            )
            .map_err(|e| Error::io(path, e))?;
        }
        Ok(())
    })
}

/// Merges the `scenes.csv` of several shard folders into the exact rows one unsharded run writes:
/// canonical order = suite (first appearance), solver (first appearance), scene index.
pub fn merge_scene_rows(shard_dirs: &[PathBuf]) -> Result<Vec<Vec<String>>> {
    let mut rows = Vec::new();
    for d in shard_dirs {
        rows.extend(read_rows(&d.join("scenes.csv"))?);
    }
    let (suite_c, solver_c, index_c) = (0usize, 3usize, 2usize);
    let order = |col: usize| {
        let mut seen: Vec<String> = Vec::new();
        for r in &rows {
            if !seen.contains(&r[col]) {
                seen.push(r[col].clone());
            }
        }
        seen
    };
    let (suites, solvers) = (order(suite_c), order(solver_c));
    let key = |r: &Vec<String>| {
        (
            suites
                .iter()
                .position(|s| *s == r[suite_c])
                .unwrap_or(usize::MAX),
            solvers
                .iter()
                .position(|s| *s == r[solver_c])
                .unwrap_or(usize::MAX),
            r[index_c].parse::<u64>().unwrap_or(u64::MAX),
        )
    };
    rows.sort_by_key(key);
    for w in rows.windows(2) {
        if key(&w[0]) == key(&w[1]) {
            return Err(Error::Invalid(format!(
                "merge: scene {}/{}/{} appears in more than one shard",
                w[0][suite_c], w[0][solver_c], w[0][index_c]
            )));
        }
    }
    Ok(rows)
}

pub fn write_scene_rows(path: &Path, rows: &[Vec<String>]) -> Result<()> {
    write_rows(path, rows)
}
