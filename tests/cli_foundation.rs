//! The user-facing contract of the foundation subcommands: outputs, determinism, and bad input
//! (clear message naming file/line/field, non-zero exit, no panic, no partial output file).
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

fn assert_clean_failure(args: &[&str], out: &Path, expect: &[&str]) {
    let (ok, _, err) = run(args);
    assert!(!ok, "{args:?} should fail");
    assert!(!err.contains("panicked"), "panic: {err}");
    for e in expect {
        assert!(err.contains(e), "stderr lacks `{e}`: {err}");
    }
    assert!(!out.exists(), "partial output left at {}", out.display());
}

#[test]
fn generate_is_deterministic_and_round_trips_through_fk_and_ik() {
    let dir = tempfile::tempdir().unwrap();
    let a = dir.path().join("a.csv");
    let b = dir.path().join("b.csv");
    for p in [&a, &b] {
        let (ok, _, err) = run(&[
            "dataset",
            "generate",
            "--samples",
            "500",
            "--seed",
            "9",
            "--out",
            p.to_str().unwrap(),
        ]);
        assert!(ok, "{err}");
    }
    let text = std::fs::read_to_string(&a).unwrap();
    assert_eq!(
        text,
        std::fs::read_to_string(&b).unwrap(),
        "same seed, different file"
    );
    assert!(text.starts_with("x,y,z,qx,qy,qz,qw,joint1,joint2,joint3,joint4\n"));
    assert_eq!(text.lines().count(), 501);
    let fk = dir.path().join("fk.csv");
    assert!(
        run(&[
            "fk",
            "--input",
            a.to_str().unwrap(),
            "--out",
            fk.to_str().unwrap()
        ])
        .0
    );
    assert_eq!(
        std::fs::read_to_string(&fk).unwrap(),
        text,
        "fk of generated joints must reproduce the file"
    );
    // `--solver`, and the old spelling `--method` kept as a hidden alias.
    for (flag, method) in [("--solver", "analytic"), ("--method", "dls")] {
        let ik = dir.path().join(format!("ik-{method}.csv"));
        let (ok, stdout, err) = run(&[
            "ik",
            flag,
            method,
            "--input",
            a.to_str().unwrap(),
            "--out",
            ik.to_str().unwrap(),
        ]);
        assert!(ok, "{err}");
        assert!(stdout.contains("500 poses"), "{stdout}");
        let out = std::fs::read_to_string(&ik).unwrap();
        let status = status_column(&out);
        let ok_rows = out
            .lines()
            .skip(1)
            .filter(|l| l.split(',').nth(status) == Some("ok"))
            .count();
        assert!(
            ok_rows >= if method == "analytic" { 500 } else { 450 },
            "{method}: {ok_rows} ok"
        );
    }
    // `eval --solver`, and the old spelling `--model`, give the same report.
    let eval = |flag: &str| {
        let (ok, stdout, err) = run(&["eval", flag, "analytic", "--data", a.to_str().unwrap()]);
        assert!(ok, "{err}");
        stdout
    };
    // Latency (µs) differs between runs; everything before it on a line must not.
    let stable = |text: String| -> Vec<String> {
        text.lines()
            .map(|l| l.split("latency").next().unwrap_or(l).to_string())
            .collect()
    };
    let by_solver = stable(eval("--solver"));
    assert!(
        by_solver.iter().any(|l| l.contains("position error")),
        "{by_solver:?}"
    );
    assert_eq!(by_solver, stable(eval("--model")));
}

#[test]
fn unreachable_poses_get_a_status() {
    let dir = tempfile::tempdir().unwrap();
    let input = dir.path().join("far.csv");
    std::fs::write(
        &input,
        "x,y,z,qx,qy,qz,qw\n1.0,0,0.2,0,0,0,1\n0.2,0,0.1,0,0.38268343,0,0.92387953\n",
    )
    .unwrap();
    let out = dir.path().join("out.csv");
    let (ok, stdout, err) = run(&[
        "ik",
        "--input",
        input.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(ok, "{err}");
    assert!(stdout.contains("1 unreachable"), "{stdout}");
    let text = std::fs::read_to_string(&out).unwrap();
    let status = status_column(&text);
    assert_eq!(
        text.lines().nth(1).unwrap().split(',').nth(status),
        Some("unreachable")
    );
}

/// The index of the `status` column of an `ik` output (followed by the per-row error columns).
fn status_column(csv: &str) -> usize {
    let header: Vec<&str> = csv.lines().next().unwrap().split(',').collect();
    assert!(header.ends_with(&[
        "status",
        "error_mm",
        "orientation_error_deg",
        "joint_error_rad"
    ]));
    header.iter().position(|c| *c == "status").unwrap()
}

#[test]
fn bad_inputs_fail_cleanly() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out.csv");
    let o = out.to_str().unwrap();
    let write = |name: &str, text: &str| {
        let p = dir.path().join(name);
        std::fs::write(&p, text).unwrap();
        p.to_str().unwrap().to_string()
    };
    assert_clean_failure(
        &["fk", "--input", "/nonexistent/joints.csv", "--out", o],
        &out,
        &["/nonexistent/joints.csv"],
    );
    let missing = write("missing.csv", "joint1,joint2,joint3\n0,0,0\n");
    assert_clean_failure(
        &["fk", "--input", &missing, "--out", o],
        &out,
        &["missing.csv", "missing column `joint4`"],
    );
    let text = write(
        "text.csv",
        "joint1,joint2,joint3,joint4\n0,0,0,0\n0,abc,0,0\n",
    );
    assert_clean_failure(
        &["fk", "--input", &text, "--out", o],
        &out,
        &["text.csv:3", "joint2", "`abc` is not a number"],
    );
    let nan = write(
        "nan.csv",
        "x,y,z,qx,qy,qz,qw\n0.2,0,0.1,0,0,0,1\n0.2,NaN,0.1,0,0,0,1\n",
    );
    assert_clean_failure(
        &["ik", "--input", &nan, "--out", o],
        &out,
        &["nan.csv:3", "field `y`", "not finite"],
    );
    let inf = write("inf.csv", "x,y,z,qx,qy,qz,qw\n0.2,0,inf,0,0,0,1\n");
    assert_clean_failure(
        &["ik", "--input", &inf, "--out", o],
        &out,
        &["inf.csv:2", "field `z`"],
    );
    let zero_q = write("zq.csv", "x,y,z,qx,qy,qz,qw\n0.2,0,0.1,0,0,0,0\n");
    assert_clean_failure(
        &["ik", "--input", &zero_q, "--out", o],
        &out,
        &["zq.csv:2", "zero length"],
    );
    let urdf = write("bad.urdf", "<robot name='r'><link name='a'/><joint name='j' type='fixed'><parent link='a'/><child link='zz'/></joint></robot>");
    let good = write("good.csv", "joint1,joint2,joint3,joint4\n0,0,0,0\n");
    assert_clean_failure(
        &["--urdf", &urdf, "fk", "--input", &good, "--out", o],
        &out,
        &["bad.urdf", "joint `j`", "`zz`"],
    );
    assert_clean_failure(
        &["ik", "--method", "magic", "--input", &good, "--out", o],
        &out,
        &["unknown solver `magic`"],
    );
    // An unwritable destination fails without panicking.
    let (ok, _, err) = run(&[
        "dataset",
        "generate",
        "--samples",
        "3",
        "--out",
        "/nonexistent-dir/x.csv",
    ]);
    assert!(
        !ok && err.contains("/nonexistent-dir/x.csv") && !err.contains("panicked"),
        "{err}"
    );
}

#[test]
fn non_unit_quaternions_are_normalised_with_a_counted_warning() {
    let dir = tempfile::tempdir().unwrap();
    let input = dir.path().join("q.csv");
    std::fs::write(
        &input,
        "x,y,z,qx,qy,qz,qw\n0.2,0,0.1,0,0,0,2\n0.2,0,0.1,0,0,0,1\n0.2,0,0.1,0,0,0,-3\n",
    )
    .unwrap();
    let out = dir.path().join("out.csv");
    let (ok, stdout, err) = run(&[
        "ik",
        "--input",
        input.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(ok, "{err}");
    assert!(
        stdout.contains("warning: 2 quaternions were not unit length"),
        "{stdout}"
    );
}

#[test]
fn every_subcommand_has_help() {
    for args in [
        vec!["--help"],
        vec!["dataset", "--help"],
        vec!["dataset", "generate", "--help"],
        vec!["dataset", "import-ros2", "--help"],
        vec!["fk", "--help"],
        vec!["ik", "--help"],
    ] {
        let (ok, stdout, _) = run(&args);
        assert!(ok && stdout.contains("Usage"), "{args:?}");
    }
}

#[test]
fn import_ros2_reports_rows() {
    let Some(reference) = common::shared_reference(
        "import_ros2_reports_rows",
        "iknet_upstream/joint_states.csv",
    ) else {
        return;
    };
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("rec.csv");
    let r = reference.join("iknet_upstream");
    let (ok, stdout, err) = run(&[
        "dataset",
        "import-ros2",
        "--kinematics-pose",
        r.join("kinematics_pose.csv").to_str().unwrap(),
        "--joint-states",
        r.join("joint_states.csv").to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(ok, "{err}");
    assert!(stdout.contains("8758 rows written"), "{stdout}");
}
