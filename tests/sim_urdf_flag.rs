//! `simulate`, `scene` and `bench` use the robot named by the global `--urdf` (they used to
//! ignore it).
mod common;
use common::bin;
use std::path::Path;

fn run(args: &[&str]) -> (bool, String, String) {
    let out = bin().args(args).output().unwrap();
    (
        out.status.success(),
        String::from_utf8_lossy(&out.stdout).into(),
        String::from_utf8_lossy(&out.stderr).into(),
    )
}

fn project_urdf() -> String {
    std::fs::read_to_string(iknet_bench::robot::default_urdf_path()).unwrap()
}

fn scene_with(urdf: &Path) -> String {
    let (ok, stdout, stderr) = run(&[
        "--urdf",
        urdf.to_str().unwrap(),
        "scene",
        "--index",
        "0",
        "--threads",
        "1",
    ]);
    assert!(ok, "scene failed: {stderr}");
    stdout
}

#[test]
fn a_missing_robot_file_is_an_error_in_simulate_scene_and_bench() {
    let dir = tempfile::tempdir().unwrap();
    let missing = dir.path().join("no_such_robot.urdf");
    let out = dir.path().join("out");
    let m = missing.to_str().unwrap();
    for args in [
        vec!["--urdf", m, "scene", "--index", "0"],
        vec![
            "--urdf",
            m,
            "simulate",
            "--scenes",
            "1",
            "--out",
            out.to_str().unwrap(),
        ],
        vec![
            "--urdf",
            m,
            "bench",
            "--solvers",
            "analytic",
            "--scenes",
            "1",
            "--out",
            out.to_str().unwrap(),
        ],
    ] {
        let (ok, _, stderr) = run(&args);
        assert!(!ok, "{args:?} should fail");
        assert!(stderr.contains("no_such_robot.urdf"), "{stderr}");
    }
}

/// The project's URDF with a 30 mm longer tool offset: another arm with the same joints.
fn longer_urdf(dir: &Path) -> std::path::PathBuf {
    let text = project_urdf();
    let tool = r#"<origin xyz="0.126 0.0 0.0" rpy="0 0 0"/><parent link="link5"/>"#;
    assert!(
        text.contains(tool),
        "the tool joint's origin moved in the URDF"
    );
    let path = dir.join("longer.urdf");
    std::fs::write(
        &path,
        text.replace(
            tool,
            r#"<origin xyz="0.156 0.0 0.0" rpy="0 0 0"/><parent link="link5"/>"#,
        ),
    )
    .unwrap();
    path
}

/// The `dataset_sha256` a member's `model.json` records: its training data, FK of the arm.
fn dataset_sha256(model_dir: &Path) -> String {
    let meta: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(model_dir.join("model.json")).unwrap())
            .unwrap();
    meta["dataset_sha256"]
        .as_str()
        .unwrap_or_else(|| panic!("{}: no dataset_sha256", model_dir.display()))
        .to_string()
}

/// Trains one tiny member with `train`, for `urdf` (None: the default arm).
fn train_member(urdf: Option<&Path>, arch: &str, out: &Path) -> String {
    let mut args: Vec<String> = Vec::new();
    if let Some(u) = urdf {
        args.extend(["--urdf".into(), u.display().to_string()]);
    }
    let train = [
        "train",
        "--arch",
        arch,
        "--seed",
        "1",
        "--samples",
        "200",
        "--epochs",
        "1",
        "--input-encoding",
        "quaternion",
        "--no-progress",
        "--out",
    ];
    args.extend(train.iter().map(|s| s.to_string()));
    args.push(out.display().to_string());
    let (ok, _, stderr) = run(&args.iter().map(String::as_str).collect::<Vec<_>>());
    assert!(ok, "train failed: {stderr}");
    dataset_sha256(out)
}

/// `bench --urdf`: zoo members trained by child `train` processes (two missing members, two
/// jobs) are trained for the given arm, exactly as `train --urdf` trains them; the default arm
/// gives other training data.
#[test]
fn zoo_members_trained_in_child_processes_use_the_given_urdf() {
    let dir = tempfile::tempdir().unwrap();
    let urdf = longer_urdf(dir.path());
    let zoo = dir.path().join("zoo");
    let config = dir.path().join("tiny.toml");
    std::fs::write(
        &config,
        format!(
            "suites = [\"static\"]\nscenes = 1\nsolvers = [\"zoo\"]\nexecutors = [\"direct\"]\n\
             paper2d_scenarios = [10]\nbootstrap_resamples = 200\npermutations = 99\n\
             accuracy_test_rows = 50\nzoo_dir = {zoo:?}\nzoo_architectures = [\"original\", \"focused\"]\n\
             zoo_seeds = [1]\nzoo_samples = 200\nzoo_epochs = 1\nzoo_input_encoding = \"quaternion\"\n"
        ),
    )
    .unwrap();
    let out = dir.path().join("out");
    let (ok, _, stderr) = run(&[
        "--urdf",
        urdf.to_str().unwrap(),
        "bench",
        "--config",
        config.to_str().unwrap(),
        "--threads",
        "2",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(ok, "bench failed: {stderr}");
    for arch in ["original", "focused"] {
        let member = zoo.join(format!("{arch}-s1"));
        assert!(
            member.join("train.log").exists(),
            "{arch}-s1 was not trained in a child process"
        );
        let given = train_member(Some(&urdf), arch, &dir.path().join(format!("{arch}-given")));
        let default = train_member(None, arch, &dir.path().join(format!("{arch}-default")));
        assert_ne!(given, default, "the two arms gave the same training data");
        assert_eq!(
            dataset_sha256(&member),
            given,
            "{arch}-s1 was trained for another arm than --urdf"
        );
    }
}

#[test]
fn scene_runs_the_robot_it_is_given() {
    let dir = tempfile::tempdir().unwrap();
    let same = dir.path().join("same.urdf");
    std::fs::write(&same, project_urdf()).unwrap();
    let default = run(&["scene", "--index", "0", "--threads", "1"]);
    assert!(default.0, "{}", default.2);
    assert_eq!(scene_with(&same), default.1);

    // A longer tool offset moves the end effector, so the scene's start pose (and with it the
    // metrics) change.
    let longer = longer_urdf(dir.path());
    assert_ne!(scene_with(&longer), default.1);
}
