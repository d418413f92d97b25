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

const REPORT_FILES: [&str; 10] = [
    "scenes.csv",
    "leaderboard.csv",
    "leaderboard.md",
    "correlation.csv",
    "correlation_models.csv",
    "paper2d.md",
    "paper2d.csv",
    "accuracy.csv",
    "accuracy.md",
    "collision_rate.svg",
];

fn merge(shards: &[&std::path::Path], out: &std::path::Path) -> std::process::Output {
    let mut args = vec!["merge".to_string()];
    args.extend(shards.iter().map(|s| s.display().to_string()));
    args.extend(["--out".to_string(), out.display().to_string()]);
    bin().args(&args).output().unwrap()
}

#[test]
fn merged_shards_equal_one_run() {
    // A non-default seed: merge must take it (and the bootstrap settings) from the shards'
    // summary.json, with no flag repeated.
    let dir = tempfile::tempdir().unwrap();
    let seed = ["--seed", "9"];
    let whole = bench_with(dir.path(), TINY, "whole", &seed);
    let s0 = bench_with(dir.path(), TINY, "s0", &["--shard", "0/2", "--seed", "9"]);
    let s1 = bench_with(dir.path(), TINY, "s1", &["--shard", "1/2", "--seed", "9"]);
    let merged = dir.path().join("merged");
    let o = merge(&[&s1, &s0], &merged);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let shard_rows = std::fs::read_to_string(s0.join("scenes.csv"))
        .unwrap()
        .lines()
        .count();
    // analytic under the four default executors (direct, planned, filtered, planned+filtered).
    assert_eq!(shard_rows, 1 + 6 * 4, "shard 0/2 holds half of the 48 rows");
    for f in REPORT_FILES {
        assert_eq!(
            std::fs::read(whole.join(f)).unwrap(),
            std::fs::read(merged.join(f)).unwrap(),
            "{f}: merge differs from one run"
        );
    }
    let refused = |shards: &[&std::path::Path], name: &str, wanted: &str| {
        let out = dir.path().join(name);
        let o = merge(shards, &out);
        let err = String::from_utf8_lossy(&o.stderr).to_string();
        assert!(!o.status.success() && err.contains(wanted), "{name}: {err}");
        assert!(
            !out.exists(),
            "{name}: a refused merge must not create --out"
        );
        err
    };
    refused(&[&s0, &s0], "twice", "are both shard 0/2");
    refused(&[&s0], "missing", "shards 1/2 are missing");
    // A shard of another run (other seed) is refused.
    let other = bench_with(dir.path(), TINY, "other", &["--shard", "1/2"]);
    refused(&[&s0, &other], "mixed", "other settings");
    // Folders that are not shards: one clear message, the OS error said once.
    let err = refused(&[dir.path()], "not-shards", "summary.json");
    assert_eq!(err.matches("No such file").count(), 1, "{err}");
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
    // Reused units keep their timing rows: the same (solver, suite) units as the whole run.
    let units = |dir: &std::path::Path| -> Vec<String> {
        std::fs::read_to_string(dir.join("timings.csv"))
            .unwrap()
            .lines()
            .map(|l| l.split(',').take(2).collect::<Vec<_>>().join(","))
            .collect()
    };
    assert_eq!(units(&whole), units(&out), "timings.csv lost reused units");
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
        1 + 12 * 4,
        "one row per solver × executor × suite × scene"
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
    // summary.json names the commit the binary was built from (build.rs) and --out as given.
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(a.join("summary.json")).unwrap()).unwrap();
    assert_eq!(summary["git_commit"], env!("IKNET_BENCH_BUILD_COMMIT"));
    let commit = summary["git_commit"].as_str().unwrap();
    assert!(
        commit == "unknown"
            || (commit.len() == 40 && commit.bytes().all(|b| b.is_ascii_hexdigit())),
        "{commit}"
    );
    assert_eq!(summary["config"]["out"], a.to_str().unwrap());
    // results/README.md documents every file and folder the bench writes.
    let documented = std::fs::read_to_string(
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("results/README.md"),
    )
    .unwrap();
    for entry in std::fs::read_dir(&a).unwrap() {
        let name = entry.unwrap().file_name().to_string_lossy().to_string();
        assert!(
            documented.contains(&format!("`{name}`")) || documented.contains(&format!("`{name}/")),
            "results/README.md does not document {name}"
        );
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
    }
    // Nothing is left behind: the output folders were never created, or removed again.
    for o in ["o1", "o2", "o3"] {
        assert!(!dir.path().join(o).exists(), "{o} left behind");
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
    use iknet_bench::bench::run::local_balance::local_balances_at;
    use iknet_bench::explain::explain_points;
    use iknet_bench::kinematics::ArmChain;
    use iknet_bench::robot::default_robot;
    use iknet_bench::solvers::AnalyticIk;
    let chain = ArmChain::from_model(&default_robot().unwrap(), 0.0).unwrap();
    let solver = AnalyticIk::new(chain.clone()).unwrap();
    let (_, xs) = explain_points(&chain, 1, 100, 99);
    let entropy = |background: usize| -> Vec<f64> {
        local_balances_at(&solver, &chain, &xs, background, 0)
            .unwrap()
            .iter()
            .map(|b| b.entropy)
            .collect()
    };
    let (a, b) = (entropy(8), entropy(50));
    let errs: Vec<f64> = a.iter().zip(&b).map(|(x, y)| (x - y).abs()).collect();
    let mean = errs.iter().sum::<f64>() / errs.len() as f64;
    let max = errs.iter().cloned().fold(0.0, f64::max);
    let rho = iknet_bench::stats::spearman(&a, &b).unwrap();
    eprintln!("local entropy, 8 vs 50 background rows over 100 poses: mean |Δ| {mean:.4}, max |Δ| {max:.4}, Spearman {rho:.3}");
    assert!(mean < 0.1, "mean error {mean}");
}
