//! `bench` end to end on a tiny configuration: every results file appears, and scenes.csv and the
//! leaderboard are byte-identical for 1 and 2 threads. Bad flags and configs fail cleanly.
mod common;
use common::bin;

fn bench(dir: &std::path::Path, threads: &str) -> std::path::PathBuf {
    let cfg = dir.join("bench.toml");
    std::fs::write(
        &cfg,
        "suites = [\"static\", \"dynamic\"]\nscenes = 6\nsolvers = [\"analytic\"]\npaper2d_scenarios = [10]\nbootstrap_resamples = 200\npermutations = 99\nzoo_seeds = []\n",
    )
    .unwrap();
    let out = dir.join(format!("out-{threads}"));
    let o = bin()
        .args([
            "bench",
            "--config",
            cfg.to_str().unwrap(),
            "--threads",
            threads,
            "--out",
            out.to_str().unwrap(),
        ])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    out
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
