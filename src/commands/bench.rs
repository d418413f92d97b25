//! `bench`: zoo → static and dynamic suites for every solver → scenes.csv → leaderboard,
//! correlations, attributions, the paper2d table, summary.json and report.html in one folder.
//! The report stage reads only files, so `merge` of shard folders reports exactly like one run.
use crate::bench::run::{self, Shard};
use crate::bench::{
    accuracy, correlate, leaderboard, paper2d_table, report_html, scene_table::SceneTable, zoo,
    BenchConfig,
};
use crate::commands::explain::{explain, ExplainConfig};
use crate::error::{Error, Result};
use crate::kinematics::ArmChain;
use crate::robot::default_robot;
use crate::solvers::registry::{default_upstream_path, resolve};
use crate::solvers::IkSolver;
use crate::util::atomic_file::write_bytes_atomically;
use std::path::{Path, PathBuf};
use std::time::Instant;

pub const RESULTS_README: &str = include_str!("../../results/README.md");

fn git_commit() -> String {
    std::process::Command::new("git")
        .args(["rev-parse", "HEAD"])
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .ok()
        .filter(|o| o.status.success())
        .map(|o| String::from_utf8_lossy(&o.stdout).trim().to_string())
        .unwrap_or_else(|| "unknown".into())
}

pub fn solver_specs(cfg: &BenchConfig, chain: &ArmChain) -> Result<Vec<String>> {
    if !cfg.solvers.is_empty() {
        return Ok(cfg.solvers.clone());
    }
    let mut specs = vec!["analytic".to_string(), "dls".to_string()];
    let upstream = cfg.upstream.clone().unwrap_or_else(default_upstream_path);
    if cfg.upstream.is_none() && upstream.exists() {
        specs.push("upstream".to_string());
    } else if upstream.exists() {
        specs.push(upstream.display().to_string());
    } else {
        eprintln!(
            "note: upstream IKNet weights not found at {} (pass --upstream PATH); skipping it",
            upstream.display()
        );
    }
    for folder in zoo::ensure_zoo(
        chain,
        &cfg.zoo_dir,
        &cfg.zoo_architectures,
        &cfg.zoo_seeds,
        cfg.zoo_samples,
        cfg.zoo_epochs,
        cfg.threads
            .unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get())),
    )? {
        specs.push(folder.display().to_string());
    }
    Ok(specs)
}

fn check_writable(out: &Path) -> Result<()> {
    std::fs::create_dir_all(out).map_err(|e| Error::io(out, e))?;
    write_bytes_atomically(&out.join(".write-test"), b"")?;
    std::fs::remove_file(out.join(".write-test")).map_err(|e| Error::io(out, e))
}

pub fn bench(cfg: &BenchConfig, shard: Shard, resume: bool, progress: bool) -> Result<String> {
    let started = Instant::now();
    let out: &Path = &cfg.out;
    check_writable(out)?;
    // libtorch inside rayon workers: one intra-op thread each, so 2 workers use 2 cores.
    crate::nets::configure_for_rayon_workers()
        .map_err(|e| Error::Invalid(format!("libtorch threads: {e:#}")))?;
    let chain = ArmChain::from_model(&default_robot()?, 0.0)?;
    let specs = solver_specs(cfg, &chain)?;
    let solvers: Vec<Box<dyn IkSolver>> = specs
        .iter()
        .map(|s| resolve(s, &chain))
        .collect::<Result<_>>()?;
    let t_setup = started.elapsed().as_secs_f64();

    // Accuracy first: it takes seconds, and a bad recording path fails before the simulation.
    let t = Instant::now();
    let recording_dir = cfg.recording_dir.clone().unwrap_or_else(|| {
        default_upstream_path()
            .parent()
            .map(Path::to_path_buf)
            .unwrap_or_default()
    });
    let sets = accuracy::eval_sets(
        &chain,
        cfg.seed,
        cfg.accuracy_test_rows,
        &recording_dir,
        cfg.recording_dir.is_some(),
    )?;
    let acc = accuracy::evaluate_all(&solvers, &chain, &sets)?;
    write_bytes_atomically(
        &out.join("accuracy.csv"),
        accuracy::to_csv(&acc)?.as_bytes(),
    )?;
    write_bytes_atomically(
        &out.join("accuracy.md"),
        accuracy::to_markdown(&acc).as_bytes(),
    )?;
    let t_acc = t.elapsed().as_secs_f64();

    let t = Instant::now();
    run::run(cfg, &solvers, out, shard, resume, progress)?;
    let t_run = t.elapsed().as_secs_f64();

    let t = Instant::now();
    let mut explains = Vec::new();
    for s in &solvers {
        let dir = out.join("xai").join(s.name());
        let ecfg = ExplainConfig {
            methods: vec!["exact".into(), "permutation".into(), "pdp".into()],
            background: 50,
            test: 20,
            seed: cfg.seed,
        };
        explains.push((s.name(), explain(s.as_ref(), &chain, &ecfg, &dir)?));
    }
    let t_xai = t.elapsed().as_secs_f64();

    let t = Instant::now();
    let mut p2 = Vec::new();
    for &n in &cfg.paper2d_scenarios {
        for s in &solvers {
            p2.push(paper2d_table::evaluate(s.as_ref(), cfg.seed, n)?);
        }
    }
    write_bytes_atomically(
        &out.join("paper2d.md"),
        paper2d_table::to_markdown(&p2, &explains).as_bytes(),
    )?;
    let t_p2 = t.elapsed().as_secs_f64();

    let t = Instant::now();
    render_scenes(cfg, &solvers, out)?;
    let t_render = t.elapsed().as_secs_f64();

    let stages = serde_json::json!({
        "setup_and_zoo": t_setup, "simulation_and_local_attribution": t_run, "global_attribution": t_xai, "paper2d": t_p2, "accuracy": t_acc, "renders": t_render,
    });
    report(cfg, out, &specs, shard, stages, started)
}

/// The report stage, from the files in `out` alone.
pub fn report(
    cfg: &BenchConfig,
    out: &Path,
    specs: &[String],
    shard: Shard,
    stages: serde_json::Value,
    started: Instant,
) -> Result<String> {
    let table = SceneTable::read(&out.join("scenes.csv"))?;
    let entries = leaderboard::compute(&table, cfg.seed, cfg.bootstrap_resamples)?;
    let archs = leaderboard::per_architecture(&entries);
    let board_md = leaderboard::to_markdown(&entries, &archs);
    write_bytes_atomically(&out.join("leaderboard.md"), board_md.as_bytes())?;
    write_bytes_atomically(
        &out.join("leaderboard.csv"),
        leaderboard::to_csv(&entries).as_bytes(),
    )?;
    let claim = correlate::correlate(
        &table,
        cfg.bootstrap_resamples,
        cfg.permutations,
        cfg.seed,
        out,
    )?;
    let p2_md = std::fs::read_to_string(out.join("paper2d.md")).unwrap_or_default();
    let accuracy_md = std::fs::read_to_string(out.join("accuracy.md")).unwrap_or_default();
    let latency = latency_table(&out.join("timings.csv"));
    write_bytes_atomically(
        &out.join("collision_rate.svg"),
        crate::figures::leaderboard::collision_bars_svg(&entries)?.as_bytes(),
    )?;
    write_bytes_atomically(
        &out.join("clearance_distribution.svg"),
        crate::figures::leaderboard::clearance_distribution_svg(&table, &entries)?.as_bytes(),
    )?;
    let mut figures: Vec<(String, PathBuf)> = vec![
        ("Collision rate".into(), out.join("collision_rate.svg")),
        (
            "Clearance distributions".into(),
            out.join("clearance_distribution.svg"),
        ),
        (
            "Balance vs clearance (one point per solver)".into(),
            out.join("balance_vs_clearance.svg"),
        ),
    ];
    // Step-by-step renders of a few scenes (paper Figs. 10–15), when `bench` produced them.
    if let Ok(dir) = std::fs::read_dir(out.join("renders")) {
        let mut renders: Vec<PathBuf> = dir
            .filter_map(|e| e.ok())
            .map(|e| e.path())
            .filter(|p| p.extension().is_some_and(|x| x == "svg"))
            .collect();
        renders.sort();
        for r in renders {
            figures.push((
                format!(
                    "Scene render: {}",
                    r.file_stem().and_then(|s| s.to_str()).unwrap_or("")
                ),
                r,
            ));
        }
    }
    for e in &entries {
        figures.push((
            format!("{}: normalised SHAP importance", e.solver),
            out.join("xai")
                .join(&e.solver)
                .join("importance_heatmap.svg"),
        ));
    }
    report_html::write_report(
        out,
        &[
            ("Leaderboard".into(), board_md.clone()),
            ("Balance versus safety".into(), claim.clone()),
            ("IK accuracy".into(), accuracy_md.clone()),
            ("Paper protocol (paper2d)".into(), p2_md),
            (
                "Latency and timings (wall clock, machine dependent)".into(),
                latency.clone(),
            ),
        ],
        &figures,
    )?;
    let summary = serde_json::json!({
        "crate_version": env!("CARGO_PKG_VERSION"),
        "git_commit": git_commit(),
        "config": cfg,
        "config_hash": cfg.hash(),
        "shard": shard,
        "solvers": specs,
        "timings_s": stages,
        "total_s": started.elapsed().as_secs_f64(),
        "balance_vs_clearance": claim,
    });
    write_bytes_atomically(
        &out.join("summary.json"),
        serde_json::to_string_pretty(&summary)
            .unwrap_or_default()
            .as_bytes(),
    )?;
    write_bytes_atomically(&out.join("README.md"), RESULTS_README.as_bytes())?;
    Ok(format!(
        "{board_md}\n{accuracy_md}\n{claim}\n\n{latency}\nresults written to {} in {:.1} s",
        out.display(),
        started.elapsed().as_secs_f64()
    ))
}

/// Step-by-step renders (paper Figs. 10–15, in 3-D truth): the first scene of each suite for the
/// analytic solver, the upstream IKNet and the first seed of each architecture.
fn render_scenes(cfg: &BenchConfig, solvers: &[Box<dyn IkSolver>], out: &Path) -> Result<()> {
    use crate::figures::scene_render;
    use crate::sim::{SimContext, Suite};
    let ctx = SimContext::load(None)?;
    let dir = out.join("renders");
    std::fs::create_dir_all(&dir).map_err(|e| Error::io(&dir, e))?;
    let wanted = |name: &str| name == "analytic" || name == "upstream" || name.ends_with("-s1");
    for suite_name in &cfg.suites {
        let suite = Suite::parse(suite_name)?;
        let scene = ctx.generator.generate(suite, cfg.seed, 0)?;
        for s in solvers.iter().filter(|s| wanted(&s.name())) {
            let (r, trace) = ctx.run_traced(s.as_ref(), &scene)?;
            scene_render::render_episode(
                &dir.join(format!("{suite_name}-0-{}.svg", s.name())),
                &ctx,
                &scene,
                &trace,
                &r,
            )?;
        }
    }
    Ok(())
}

fn latency_table(timings: &Path) -> String {
    let mut s = String::from("| solver | suite | scenes | IK µs/pose (batched) | simulation s | local attribution s |\n|---|---|---|---|---|---|\n");
    if let Ok(text) = std::fs::read_to_string(timings) {
        for line in text.lines().skip(1) {
            s.push_str(&format!("| {} |\n", line.replace(',', " | ")));
        }
    }
    s
}

/// `merge`: combines shard folders into what one unsharded run writes.
pub fn merge(cfg: &BenchConfig, shard_dirs: &[PathBuf]) -> Result<String> {
    let started = Instant::now();
    if shard_dirs.is_empty() {
        return Err(Error::Invalid(
            "merge needs at least one shard folder".into(),
        ));
    }
    let out: &Path = &cfg.out;
    check_writable(out)?;
    let rows = run::merge_scene_rows(shard_dirs)?;
    run::write_scene_rows(&out.join("scenes.csv"), &rows)?;
    let mut timings = String::new();
    for (k, d) in shard_dirs.iter().enumerate() {
        let t = std::fs::read_to_string(d.join("timings.csv"))
            .map_err(|e| Error::io(d.join("timings.csv"), e))?;
        timings.extend(
            t.lines()
                .skip(if k == 0 { 0 } else { 1 })
                .map(|l| format!("{l}\n")),
        );
    }
    write_bytes_atomically(&out.join("timings.csv"), timings.as_bytes())?;
    // Attributions and the paper2d table do not depend on the shard: take the first shard's.
    let first = &shard_dirs[0];
    let p2 = std::fs::read(first.join("paper2d.md"))
        .map_err(|e| Error::io(first.join("paper2d.md"), e))?;
    write_bytes_atomically(&out.join("paper2d.md"), &p2)?;
    // Accuracy does not depend on the shard either. A first shard without it (written before
    // the accuracy stage existed) must not leave an older run's files in `out` to be reported.
    for f in ["accuracy.csv", "accuracy.md"] {
        match std::fs::read(first.join(f)) {
            Ok(bytes) => write_bytes_atomically(&out.join(f), &bytes)?,
            Err(_) => {
                let _ = std::fs::remove_file(out.join(f));
            }
        }
    }
    copy_tree(&first.join("xai"), &out.join("xai"))?;
    let summary: serde_json::Value = std::fs::read_to_string(first.join("summary.json"))
        .ok()
        .and_then(|t| serde_json::from_str(&t).ok())
        .unwrap_or_default();
    let specs: Vec<String> = summary["solvers"]
        .as_array()
        .map(|a| {
            a.iter()
                .filter_map(|v| v.as_str().map(String::from))
                .collect()
        })
        .unwrap_or_default();
    report(
        cfg,
        out,
        &specs,
        Shard::ALL,
        serde_json::json!({ "merged_from": shard_dirs }),
        started,
    )
}

fn copy_tree(from: &Path, to: &Path) -> Result<()> {
    if !from.exists() {
        return Ok(());
    }
    std::fs::create_dir_all(to).map_err(|e| Error::io(to, e))?;
    for entry in std::fs::read_dir(from).map_err(|e| Error::io(from, e))? {
        let entry = entry.map_err(|e| Error::io(from, e))?;
        let (src, dst) = (entry.path(), to.join(entry.file_name()));
        if src.is_dir() {
            copy_tree(&src, &dst)?;
        } else {
            let bytes = std::fs::read(&src).map_err(|e| Error::io(&src, e))?;
            write_bytes_atomically(&dst, &bytes)?;
        }
    }
    Ok(())
}
