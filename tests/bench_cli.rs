//! `bench` end to end on a tiny configuration: every results file appears, and scenes.csv and the
//! leaderboard are byte-identical for 1 and 2 threads. Bad flags and configs fail cleanly.
mod common;
use common::bin;

const TINY: &str = "suites = [\"static\", \"dynamic\"]\nscenes = 6\nsolvers = [\"analytic\"]\npaper2d_scenarios = [10]\nbootstrap_resamples = 200\npermutations = 99\nzoo_seeds = []\n";

fn bench_with(
    dir: &std::path::Path,
    config: &str,
    name: &str,
    extra: &[&str],
) -> std::path::PathBuf {
    let cfg = dir.join(format!("{name}.toml"));
    std::fs::write(&cfg, config).unwrap();
    let out = dir.join(name);
    let mut args = vec![
        "bench",
        "--config",
        cfg.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ];
    args.extend_from_slice(extra);
    let o = bin().args(&args).output().unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    out
}

fn bench(dir: &std::path::Path, threads: &str) -> std::path::PathBuf {
    bench_with(
        dir,
        TINY,
        &format!("out-{threads}"),
        &["--threads", threads],
    )
}

const REPORT_FILES: [&str; 6] = [
    "scenes.csv",
    "leaderboard.csv",
    "leaderboard.md",
    "correlation.csv",
    "correlation_models.csv",
    "paper2d.md",
];

#[test]
fn merged_shards_equal_one_run() {
    let dir = tempfile::tempdir().unwrap();
    let whole = bench_with(dir.path(), TINY, "whole", &[]);
    let s0 = bench_with(dir.path(), TINY, "s0", &["--shard", "0/2"]);
    let s1 = bench_with(dir.path(), TINY, "s1", &["--shard", "1/2"]);
    let merged = dir.path().join("merged");
    let cfg = dir.path().join("whole.toml");
    let o = bin()
        .args([
            "merge",
            s1.to_str().unwrap(),
            s0.to_str().unwrap(),
            "--config",
            cfg.to_str().unwrap(),
            "--out",
            merged.to_str().unwrap(),
        ])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let shard_rows = std::fs::read_to_string(s0.join("scenes.csv"))
        .unwrap()
        .lines()
        .count();
    assert_eq!(shard_rows, 1 + 6, "shard 0/2 holds half of the 12 rows");
    for f in REPORT_FILES {
        assert_eq!(
            std::fs::read(whole.join(f)).unwrap(),
            std::fs::read(merged.join(f)).unwrap(),
            "{f}: merge differs from one run"
        );
    }
    // The same shard twice is refused.
    let o = bin()
        .args([
            "merge",
            s0.to_str().unwrap(),
            s0.to_str().unwrap(),
            "--out",
            dir.path().join("bad").to_str().unwrap(),
        ])
        .output()
        .unwrap();
    assert!(
        !o.status.success() && String::from_utf8_lossy(&o.stderr).contains("more than one shard")
    );
}

#[test]
fn resume_after_kill_gives_identical_results() {
    let dir = tempfile::tempdir().unwrap();
    let config = "suites = [\"static\", \"dynamic\"]\nscenes = 40\nsolvers = [\"analytic\"]\npaper2d_scenarios = [10]\nbootstrap_resamples = 200\npermutations = 99\nzoo_seeds = []\n";
    let whole = bench_with(dir.path(), config, "whole", &[]);
    let cfg = dir.path().join("whole.toml");
    let out = dir.path().join("killed");
    let mut child = bin()
        .args([
            "bench",
            "--config",
            cfg.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
        ])
        .stderr(std::process::Stdio::null())
        .spawn()
        .unwrap();
    // Kill (SIGKILL) as soon as the first (suite, solver) unit is on disk.
    let partial = out.join("partial");
    let deadline = std::time::Instant::now() + std::time::Duration::from_secs(120);
    loop {
        let units = std::fs::read_dir(&partial)
            .map(|d| {
                d.filter_map(|e| e.ok())
                    .filter(|e| e.file_name().to_string_lossy().ends_with(".csv"))
                    .count()
            })
            .unwrap_or(0);
        if units >= 1 || std::time::Instant::now() > deadline {
            break;
        }
        std::thread::sleep(std::time::Duration::from_millis(20));
    }
    child.kill().unwrap();
    child.wait().unwrap();
    assert!(
        !out.join("scenes.csv").exists(),
        "killed too late to test resuming"
    );
    let o = bin()
        .args([
            "bench",
            "--config",
            cfg.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
            "--resume",
        ])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    for f in REPORT_FILES {
        assert_eq!(
            std::fs::read(whole.join(f)).unwrap(),
            std::fs::read(out.join(f)).unwrap(),
            "{f}: resumed run differs"
        );
    }
    // Resuming with another configuration is refused.
    let other = dir.path().join("other.toml");
    std::fs::write(&other, config.replace("scenes = 40", "scenes = 41")).unwrap();
    let o = bin()
        .args([
            "bench",
            "--config",
            other.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
            "--resume",
        ])
        .output()
        .unwrap();
    assert!(
        !o.status.success()
            && String::from_utf8_lossy(&o.stderr).contains("different configuration")
    );
}

#[test]
fn bench_is_deterministic_across_thread_counts() {
    let dir = tempfile::tempdir().unwrap();
    let a = bench(dir.path(), "1");
    let b = bench(dir.path(), "2");
    for f in [
        "scenes.csv",
        "leaderboard.csv",
        "leaderboard.md",
        "correlation.csv",
        "paper2d.md",
    ] {
        let x = std::fs::read(a.join(f)).unwrap();
        assert_eq!(
            x,
            std::fs::read(b.join(f)).unwrap(),
            "{f} differs between 1 and 2 threads"
        );
    }
    let scenes = std::fs::read_to_string(a.join("scenes.csv")).unwrap();
    assert_eq!(
        scenes.lines().count(),
        1 + 12,
        "one row per solver × suite × scene"
    );
    for f in [
        "summary.json",
        "report.html",
        "timings.csv",
        "README.md",
        "xai/analytic/shap_importance.csv",
    ] {
        assert!(a.join(f).exists(), "{f} missing");
    }
}

#[test]
fn bad_bench_input_fails_cleanly() {
    let dir = tempfile::tempdir().unwrap();
    let bad = dir.path().join("bad.toml");
    std::fs::write(&bad, "scenes = \"many\"\n").unwrap();
    for args in [
        vec![
            "bench",
            "--config",
            bad.to_str().unwrap(),
            "--out",
            dir.path().join("o1").to_str().unwrap(),
        ],
        vec![
            "bench",
            "--solvers",
            "no-such-solver",
            "--scenes",
            "2",
            "--out",
            dir.path().join("o2").to_str().unwrap(),
        ],
        vec![
            "bench",
            "--suite",
            "sideways",
            "--solvers",
            "analytic",
            "--out",
            dir.path().join("o3").to_str().unwrap(),
        ],
        vec!["bench", "--scenes", "two"],
    ] {
        let o = bin().args(&args).output().unwrap();
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(
            !o.status.success() && !err.contains("panicked") && !err.is_empty(),
            "{args:?}: {err}"
        );
        assert!(!dir.path().join("o1/scenes.csv").exists());
    }
}

#[test]
fn correlate_reads_only_the_scenes_file() {
    let dir = tempfile::tempdir().unwrap();
    let a = bench(dir.path(), "2");
    let out = dir.path().join("corr");
    let o = bin()
        .args([
            "correlate",
            "--scenes",
            a.join("scenes.csv").to_str().unwrap(),
            "--bootstrap",
            "200",
            "--permutations",
            "99",
            "--out",
            out.to_str().unwrap(),
        ])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert_eq!(
        std::fs::read(out.join("correlation.csv")).unwrap(),
        std::fs::read(a.join("correlation.csv")).unwrap()
    );
}

#[test]
fn local_balance_background_error_is_small() {
    // The bench's per-scene balance uses 8 background rows (cost); compare it with 50 rows on a
    // sample of poses for the analytic solver and report the error (entropy is in [0, 1]).
    use iknet_bench::commands::explain::explain_points;
    use iknet_bench::kinematics::ArmChain;
    use iknet_bench::robot::default_robot;
    use iknet_bench::solvers::AnalyticIk;
    use iknet_bench::xai::{self, solver_model::SolverModel};
    let chain = ArmChain::from_model(&default_robot().unwrap(), 0.0).unwrap();
    let solver = AnalyticIk::new(chain.clone()).unwrap();
    let model = SolverModel { solver: &solver };
    let (_, xs) = explain_points(&chain, 1, 100, 99);
    let entropy = |bg: &[f64]| -> Vec<f64> {
        xai::exact_shapley_many(&model, &xs, bg)
            .unwrap()
            .iter()
            .map(|e| {
                let m = xai::importance::abs_phi_matrix(e).unwrap();
                xai::balance_matrix(&m).unwrap().overall.entropy
            })
            .collect()
    };
    let (bg8, _) = explain_points(&chain, 8, 1, 0x10ca1);
    let (bg50, _) = explain_points(&chain, 50, 1, 0x10ca1);
    let (a, b) = (entropy(&bg8), entropy(&bg50));
    let errs: Vec<f64> = a.iter().zip(&b).map(|(x, y)| (x - y).abs()).collect();
    let mean = errs.iter().sum::<f64>() / errs.len() as f64;
    let max = errs.iter().cloned().fold(0.0, f64::max);
    let rho = iknet_bench::stats::spearman(&a, &b).unwrap();
    eprintln!("local entropy, 8 vs 50 background rows over 100 poses: mean |Δ| {mean:.4}, max |Δ| {max:.4}, Spearman {rho:.3}");
    assert!(mean < 0.1, "mean error {mean}");
}
