//! The product path through `bench`: several solvers at once — analytic, DLS, two tiny zoo members
//! trained by the zoo in child `train` processes, and a seeded untrained network — ranked on one
//! leaderboard, evaluated for accuracy and correlated across solvers.
mod common;
use common::bin;
use iknet_bench::nets::import::checkpoint::{save_checkpoint, Provenance, Training};
use iknet_bench::nets::{ArchSpec, IkNet, Normalization};

fn untrained_checkpoint(dir: &std::path::Path) -> std::path::PathBuf {
    tch::manual_seed(7);
    let mut net = IkNet::new(
        &ArchSpec::improved(),
        Normalization::identity(4),
        "untrained",
    )
    .unwrap();
    net.finalize().unwrap();
    let path = dir.join("untrained.safetensors");
    let prov = Provenance {
        crate_version: "test".into(),
        training: Training {
            seed: Some(7),
            ..Default::default()
        },
    };
    save_checkpoint(&net, &prov, &path).unwrap();
    path
}

fn read_csv_with_header(path: &std::path::Path) -> (Vec<String>, Vec<csv::StringRecord>) {
    let mut r = csv::Reader::from_path(path).unwrap();
    let header = r.headers().unwrap().iter().map(String::from).collect();
    (header, r.records().map(|r| r.unwrap()).collect())
}

fn read_csv(path: &std::path::Path) -> Vec<csv::StringRecord> {
    let mut r = csv::Reader::from_path(path).unwrap();
    r.records().map(|r| r.unwrap()).collect()
}

#[test]
fn bench_ranks_classical_trained_and_untrained_solvers_together() {
    let dir = tempfile::tempdir().unwrap();
    let untrained = untrained_checkpoint(dir.path());
    let zoo = dir.path().join("zoo");
    let config = format!(
        "suites = [\"static\"]\nscenes = 8\nsolvers = [\"analytic\", \"dls\", \"zoo\", {:?}]\n\
         zoo_dir = {:?}\nzoo_architectures = [\"improved\"]\nzoo_seeds = [1, 2]\nzoo_samples = 300\n\
         zoo_epochs = 1\npaper2d_scenarios = [10]\nbootstrap_resamples = 100\npermutations = 49\n\
         accuracy_test_rows = 200\nlocal_stride = 1\nbaseline_local_stride = 1\n",
        untrained.display().to_string(),
        zoo.display().to_string()
    );
    let cfg = dir.path().join("bench.toml");
    std::fs::write(&cfg, config).unwrap();
    let out = dir.path().join("out");
    let o = bin()
        .args([
            "bench",
            "--config",
            cfg.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
        ])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    // The zoo trained its two members in child processes, which left their logs.
    let member = zoo.join("improved-s2");
    assert!(member.join("model.safetensors").is_file());
    assert!(
        member.join("train.log").is_file(),
        "zoo members train in child processes"
    );

    let (header, board) = read_csv_with_header(&out.join("leaderboard.csv"));
    let col = |name: &str| header.iter().position(|h| h == name).unwrap();
    let mut solvers: Vec<&str> = board.iter().map(|r| &r[col("solver")]).collect();
    solvers.sort();
    // analytic, DLS and the first seed of each zoo architecture also run the default executors
    // (config `executor_solvers`), and so does the user's model (the untrained checkpoint).
    assert_eq!(
        solvers,
        [
            "analytic",
            "analytic+filtered",
            "analytic+planned",
            "analytic+planned+filtered",
            "dls",
            "dls+filtered",
            "dls+planned",
            "dls+planned+filtered",
            "improved-s1",
            "improved-s1+filtered",
            "improved-s1+planned",
            "improved-s1+planned+filtered",
            "improved-s2",
            "untrained",
            "untrained+filtered",
            "untrained+planned",
            "untrained+planned+filtered"
        ]
    );
    // The ranking rule, checked on the file: success ascending in rank means success
    // descending, then collision rate ascending, then median final error ascending.
    let num = |r: &csv::StringRecord, name: &str| -> f64 { r[col(name)].parse().unwrap() };
    let key = |r: &csv::StringRecord| -> (f64, f64, f64) {
        (
            -num(r, "success_5mm_pct"),
            num(r, "collision_pct"),
            num(r, "final_error_mm_median"),
        )
    };
    for w in board.windows(2) {
        assert!(
            key(&w[0]) <= key(&w[1]),
            "rank order broken: {:?} before {:?}",
            &w[0],
            &w[1]
        );
        assert!(num(&w[0], "rank_group") <= num(&w[1], "rank_group"));
    }
    let analytic = board
        .iter()
        .find(|r| &r[col("solver")] == "analytic")
        .unwrap();
    assert_eq!(num(analytic, "success_diff_vs_analytic_pp"), 0.0);
    let md = std::fs::read_to_string(out.join("leaderboard.md")).unwrap();
    assert!(md.contains("Per architecture"), "{md}");
    // The summary names every other solver's gap to the exact one.
    assert!(md.contains("Every other solver against analytic"), "{md}");
    assert!(md.contains("| improved | 2 |"), "{md}");

    // Accuracy: the exact solver is exact; the untrained net is far off.
    let acc = read_csv(&out.join("accuracy.csv"));
    let median = |solver: &str| -> f64 {
        acc.iter()
            .find(|r| &r[0] == "synthetic test" && &r[1] == solver)
            .map(|r| r[8].parse().unwrap())
            .unwrap()
    };
    assert!(median("analytic") < 1e-6);
    assert!(median("untrained") > 10.0 * median("improved-s1").min(1.0));
    assert!(median("untrained") > median("analytic"));

    // Correlation across solvers: one point per solver, and the pooled scope holds all rows.
    let models = read_csv(&out.join("correlation_models.csv"));
    // One point per solver: the study reads the `direct` rows only (executor rows reuse their
    // solver's attributions), so the 9 executor rows of the 5 solvers are not points.
    assert_eq!(models.len(), 5);
    let corr = read_csv(&out.join("correlation.csv"));
    let marginal = corr
        .iter()
        .filter(|r| r[3].starts_with("marginal") && &r[1] == "collided")
        .count();
    assert_eq!(marginal, 5, "one marginal row per solver");
    let within = corr
        .iter()
        .find(|r| &r[3] == "within_scene" && &r[0] == "networks" && &r[1] == "collided")
        .unwrap();
    assert_eq!(
        &within[2], "24",
        "8 scenes × 3 networks (baselines excluded)"
    );
    let html = std::fs::read_to_string(out.join("report.html")).unwrap();
    assert!(html.contains("<h2>IK accuracy</h2>") && !html.contains("<p># "));

    // The user's model (the untrained checkpoint) is marked and compared pairwise with the
    // exact solver and both zoo members, on the same 8 scenes.
    assert!(md.contains("| untrained (yours) |"), "{md}");
    assert!(md.contains("untrained (yours, direct): "), "{md}");
    for other in ["analytic", "improved-s1", "improved-s2"] {
        assert!(
            md.contains(&format!("| untrained | {other} | ")),
            "no comparison with {other}: {md}"
        );
    }
    assert!(html.contains("<h2>Your models compared</h2>"));
    // Figures sit in the leaderboard's section (before the next section), every table sorts.
    let leaderboard = &html[html.find("<h2>Leaderboard</h2>").unwrap()..];
    let leaderboard = &leaderboard[..leaderboard[5..].find("<h2>").unwrap() + 5];
    for figure in [
        "strata.svg",
        "executor_effect.svg",
        "accuracy_vs_success.svg",
    ] {
        assert!(out.join(figure).is_file(), "{figure}");
    }
    assert!(leaderboard.matches("<figure").count() >= 7, "{leaderboard}");
    assert!(html.contains("<table class=\"sortable\">") && html.contains("<script>"));
    // A section per solver, with the worst scene of each solver that failed one rendered.
    let solvers_md = std::fs::read_to_string(out.join("solvers.md")).unwrap();
    for solver in ["analytic", "dls", "improved-s1", "improved-s2", "untrained"] {
        assert!(
            solvers_md.contains(&format!("**{solver}: ")),
            "{solver}: {solvers_md}"
        );
    }
    let renders: Vec<String> = std::fs::read_dir(out.join("renders"))
        .unwrap()
        .map(|e| e.unwrap().file_name().into_string().unwrap())
        .collect();
    assert!(
        renders.iter().any(|f| f.ends_with("-untrained.svg")),
        "the untrained net's worst scene is drawn: {renders:?}"
    );
}
