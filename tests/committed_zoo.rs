//! The committed zoo (`models/zoo/`): every member is pinned by the manifest, was trained with
//! the default recipe, and its networks reproduce the committed reference run's accuracy rows
//! (`results/reference/accuracy.csv`). The networks and `+refine` must match cell for cell on
//! any CPU (the folded inference sums in one fixed order, see src/nets/gemm.rs); the `+mc<N>`
//! rows run through libtorch, whose kernels round differently per CPU, so they are compared
//! to a relative tolerance.
use iknet_bench::bench::run::accuracy::{self};
use iknet_bench::bench::zoo::manifest::{verify, ZooManifest};
use iknet_bench::bench::zoo::member_name;
use iknet_bench::bench::BenchConfig;
use iknet_bench::kinematics::ArmChain;
use iknet_bench::nets::Architecture;
use iknet_bench::robot::default_robot;
use iknet_bench::schema::accuracy::AccuracyRow;
use iknet_bench::solvers::registry::resolve;
use iknet_bench::solvers::IkSolver;
use iknet_bench::util::csv_rows::{named_fields, read_rows};
use iknet_bench::util::reference::upstream_for_test;
use std::path::{Path, PathBuf};

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn zoo_dir() -> PathBuf {
    root().join(BenchConfig::default().zoo_dir)
}

#[test]
fn every_default_member_is_committed_and_pinned_by_the_manifest() {
    let dir = zoo_dir();
    let manifest = ZooManifest::read(&dir)
        .unwrap()
        .expect("models/zoo/manifest.json is committed");
    let cfg = BenchConfig::default();
    let mut want: Vec<String> = Architecture::ALL
        .iter()
        .flat_map(|a| {
            cfg.zoo_seeds
                .iter()
                .map(move |&s| member_name(a.as_str(), s))
        })
        .collect();
    want.sort();
    let names: Vec<&str> = manifest.members.iter().map(|m| m.name.as_str()).collect();
    assert_eq!(names, want);
    for m in &manifest.members {
        assert_eq!(
            (m.samples, m.max_epochs, m.input_encoding.as_str()),
            (
                cfg.zoo_samples,
                cfg.zoo_epochs,
                cfg.zoo_input_encoding.as_str()
            ),
            "{} was trained with another recipe than the default",
            m.name
        );
        assert_eq!(m.sha256.len(), 3, "{}: weights, metadata and curve", m.name);
        verify(&dir.join(&m.name), m).unwrap();
    }
}

/// Relative closeness of two cells that hold numbers (libtorch rows).
fn close(a: &str, b: &str) -> bool {
    match (a.parse::<f64>(), b.parse::<f64>()) {
        (Ok(x), Ok(y)) => (x - y).abs() <= 1e-4 * (1.0 + x.abs().max(y.abs())),
        _ => a == b,
    }
}

#[test]
fn committed_zoo_reproduces_the_reference_accuracy_rows() {
    let Some(upstream) = upstream_for_test(
        "committed_zoo_reproduces_the_reference_accuracy_rows",
        "kinematics_pose.csv",
    ) else {
        return;
    };
    let chain = ArmChain::from_model(&default_robot().unwrap(), 0.0).unwrap();
    let dir = zoo_dir();
    let manifest = ZooManifest::read(&dir).unwrap().unwrap();
    let mut specs = vec!["analytic".to_string()];
    specs.extend(
        manifest
            .members
            .iter()
            .map(|m| dir.join(&m.name).display().to_string()),
    );
    let solvers: Vec<Box<dyn IkSolver>> = accuracy::specs_with_variants(&specs)
        .iter()
        .map(|s| resolve(s, &chain).unwrap())
        .collect();
    // The reference run's settings: seed 0 and the default synthetic test size.
    let cfg = BenchConfig::default();
    let sets = accuracy::eval_sets(
        &chain,
        cfg.seed,
        cfg.accuracy_test_rows,
        Some(&upstream),
        true,
    )
    .unwrap();
    assert_eq!(sets.len(), 3, "synthetic test and both recording sets");
    let table = accuracy::evaluate_all(&solvers, &chain, &sets).unwrap();
    let got = accuracy::rows(&table);
    let reference: Vec<AccuracyRow> =
        read_rows(&root().join("results/reference/accuracy.csv")).unwrap();
    let mut compared = 0;
    for row in got.iter().filter(|r| r.solver != "analytic") {
        let want = reference
            .iter()
            .find(|r| r.set == row.set && r.solver == row.solver)
            .unwrap_or_else(|| panic!("no reference row for {} on {}", row.solver, row.set));
        let libtorch = row.solver.contains("+mc");
        for ((col, a), (_, b)) in named_fields(row)
            .unwrap()
            .into_iter()
            .zip(named_fields(want).unwrap())
        {
            let same = if libtorch { close(&a, &b) } else { a == b };
            assert!(
                same,
                "{} on {}: {col} = {a}, reference {b}",
                row.solver, row.set
            );
        }
        compared += 1;
    }
    // (The paper's nine networks × (raw, +mc10, +refine) + three dropout-free MLPs × (raw,
    // +refine)) × three sets.
    assert_eq!(compared, (9 * 3 + 3 * 2) * 3);
    assert!(Path::new(&root().join("results/reference/zoo.csv")).is_file());
}
