//! `bench`: zoo → static and dynamic suites for every solver → scenes.csv → leaderboard,
//! correlations, attributions, the paper2d table, summary.json and report.html in one folder.
use crate::bench::{
    correlate, leaderboard, paper2d_table, report_html, run, scene_table::SceneTable, zoo,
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
        &cfg.zoo_seeds,
        cfg.zoo_samples,
        cfg.zoo_epochs,
    )? {
        specs.push(folder.display().to_string());
    }
    Ok(specs)
}

pub fn bench(cfg: &BenchConfig, progress: bool) -> Result<String> {
    let started = Instant::now();
    let out: &Path = &cfg.out;
    std::fs::create_dir_all(out).map_err(|e| Error::io(out, e))?;
    write_bytes_atomically(&out.join(".write-test"), b"")?;
    let _ = std::fs::remove_file(out.join(".write-test"));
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

    let t = Instant::now();
    let timings = run::run(cfg, &solvers, out, progress)?;
    let t_run = t.elapsed().as_secs_f64();

    let t = Instant::now();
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
    let t_report = t.elapsed().as_secs_f64();

    let t = Instant::now();
    let xai_dir = out.join("xai");
    let mut explains = Vec::new();
    let mut figures: Vec<(String, PathBuf)> = vec![(
        "Balance vs clearance".into(),
        out.join("balance_vs_clearance.svg"),
    )];
    for s in &solvers {
        let dir = xai_dir.join(s.name());
        let ecfg = ExplainConfig {
            methods: vec!["exact".into(), "permutation".into(), "pdp".into()],
            background: 50,
            test: 20,
            seed: cfg.seed,
        };
        let summary = explain(s.as_ref(), &chain, &ecfg, &dir)?;
        figures.push((
            format!("{}: SHAP importance heatmap", s.name()),
            dir.join("importance_heatmap.svg"),
        ));
        explains.push((s.name(), summary));
    }
    let t_xai = t.elapsed().as_secs_f64();

    let t = Instant::now();
    let mut p2 = Vec::new();
    for &n in &cfg.paper2d_scenarios {
        for s in &solvers {
            p2.push(paper2d_table::evaluate(s.as_ref(), cfg.seed, n)?);
        }
    }
    let p2_md = paper2d_table::to_markdown(&p2, &explains);
    write_bytes_atomically(&out.join("paper2d.md"), p2_md.as_bytes())?;
    let t_p2 = t.elapsed().as_secs_f64();

    let mut latency = String::from("| solver | suite | IK µs/pose (batched) | simulation s | local attribution s |\n|---|---|---|---|---|\n");
    for t in &timings {
        latency.push_str(&format!(
            "| {} | {} | {:.3} | {:.2} | {:.2} |\n",
            t.solver, t.suite, t.ik_us_per_pose, t.sim_seconds, t.attribution_seconds
        ));
    }
    report_html::write_report(
        out,
        &[
            ("Leaderboard".into(), board_md.clone()),
            ("Balance versus safety".into(), claim.clone()),
            ("Paper protocol (paper2d)".into(), p2_md.clone()),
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
        "solvers": specs,
        "timings_s": { "setup_and_zoo": t_setup, "simulation_and_local_attribution": t_run, "leaderboard_and_correlation": t_report, "global_attribution": t_xai, "paper2d": t_p2, "total": started.elapsed().as_secs_f64() },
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
        "{board_md}\n{claim}\n\n{latency}\nresults written to {} in {:.1} s",
        out.display(),
        started.elapsed().as_secs_f64()
    ))
}
