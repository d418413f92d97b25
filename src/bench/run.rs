//! The run stage: for every suite, generate the scenes once, then for every solver solve all
//! waypoints in one call, simulate every scene in parallel, compute local attribution balance,
//! and append one row per (solver, suite, scene) to `scenes.csv`. Wall-clock measurements go to
//! `timings.csv`, never into `scenes.csv`, so that file is byte-identical for any thread count.
use super::local_balance::local_balances;
use super::BenchConfig;
use crate::error::{Error, Result};
use crate::sim::{report, run_scenes, solve_scenes, SimContext, Suite};
use crate::solvers::IkSolver;
use crate::util::atomic_file::write_atomically;
use indicatif::{ProgressBar, ProgressStyle};
use rayon::prelude::*;
use std::path::Path;
use std::time::Instant;

pub const EXTRA_COLUMNS: [&str; 4] = [
    "local_entropy",
    "local_gini",
    "local_max_share",
    "local_position_share",
];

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

pub fn run(
    cfg: &BenchConfig,
    solvers: &[Box<dyn IkSolver>],
    out: &Path,
    progress: bool,
) -> Result<Vec<SolverTiming>> {
    let ctx = SimContext::load(None)?;
    let pool = crate::commands::simulate::pool(cfg.threads)?;
    let mut rows: Vec<Vec<String>> = Vec::new();
    let mut timings = Vec::new();
    let total = (cfg.suites.len() * solvers.len()) as u64 * cfg.scenes;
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
    for suite_name in &cfg.suites {
        let suite = Suite::parse(suite_name)?;
        let scenes = pool.install(|| {
            (0..cfg.scenes)
                .into_par_iter()
                .map(|i| ctx.generator.generate(suite, cfg.seed, i))
                .collect::<Result<Vec<_>>>()
        })?;
        for solver in solvers {
            bar.set_message(format!("{suite_name}: {}", solver.name()));
            let t = Instant::now();
            let solutions =
                solve_scenes(solver.as_ref(), &ctx.chain, &scenes, ctx.config.waypoints)?;
            let ik = t.elapsed().as_secs_f64();
            let n_poses = scenes.len() * ctx.config.waypoints;
            let t = Instant::now();
            let results = run_scenes(
                &ctx.template,
                &ctx.chain,
                &scenes,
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
                    &scenes,
                    cfg.local_background,
                    cfg.seed,
                )
            })?;
            let attribution_seconds = t.elapsed().as_secs_f64();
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
            timings.push(SolverTiming {
                solver: solver.name(),
                suite: suite_name.clone(),
                ik_us_per_pose: ik * 1e6 / n_poses as f64,
                sim_seconds,
                attribution_seconds,
                scenes: scenes.len(),
            });
        }
    }
    bar.finish_and_clear();
    let path = out.join("scenes.csv");
    write_atomically(&path, |w| {
        let mut csv = csv::Writer::from_writer(w);
        let err = |e: csv::Error| Error::Csv {
            path: path.clone(),
            message: e.to_string(),
        };
        let header: Vec<&str> = report::COLUMNS
            .iter()
            .chain(EXTRA_COLUMNS.iter())
            .copied()
            .collect();
        csv.write_record(&header).map_err(err)?;
        for r in &rows {
            csv.write_record(r).map_err(err)?;
        }
        csv.flush().map_err(|e| Error::io(&path, e))?;
        Ok(())
    })?;
    let tpath = out.join("timings.csv");
    write_atomically(&tpath, |w| {
        writeln!(
            w,
            "solver,suite,scenes,ik_us_per_pose,sim_seconds,attribution_seconds"
        )
        .map_err(|e| Error::io(&tpath, e))?;
        for t in &timings {
            writeln!(
                w,
                "{},{},{},{:.4},{:.3},{:.3}",
                t.solver, t.suite, t.scenes, t.ik_us_per_pose, t.sim_seconds, t.attribution_seconds
            )
            .map_err(|e| Error::io(&tpath, e))?;
        }
        Ok(())
    })?;
    Ok(timings)
}
