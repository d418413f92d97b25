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
    let longer = dir.path().join("longer.urdf");
    let text = project_urdf();
    let tool = r#"<origin xyz="0.126 0.0 0.0" rpy="0 0 0"/><parent link="link5"/>"#;
    assert!(
        text.contains(tool),
        "the tool joint's origin moved in the URDF"
    );
    std::fs::write(
        &longer,
        text.replace(
            tool,
            r#"<origin xyz="0.156 0.0 0.0" rpy="0 0 0"/><parent link="link5"/>"#,
        ),
    )
    .unwrap();
    assert_ne!(scene_with(&longer), default.1);
}
