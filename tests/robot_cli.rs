//! `--robot` on the command line: every shipped arm through `dataset generate`, `fk` and
//! `ik --solver reference`; a user's URDF by path; clear errors for bad names and missing columns.
mod common;
use common::run;

/// `dataset generate` for `robot` with `samples` and `seed` into `out`; panics with the output on
/// failure.
fn generate(robot: &str, samples: &str, seed: &str, out: &std::path::Path) {
    let (ok, text) = run(&[
        "--robot",
        robot,
        "dataset",
        "generate",
        "--samples",
        samples,
        "--seed",
        seed,
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(ok, "{robot}: {text}");
}

#[test]
fn every_shipped_robot_generates_solves_and_round_trips() {
    let dir = tempfile::tempdir().unwrap();
    for (robot, first_joint) in [
        ("omx", "joint1"),
        ("so101", "shoulder_pan"),
        ("ur5", "shoulder_pan_joint"),
        ("panda", "panda_joint1"),
    ] {
        let data = dir.path().join(format!("{robot}.csv"));
        let (d, ik, fk) = (
            data.to_str().unwrap(),
            dir.path().join("ik.csv"),
            dir.path().join("fk.csv"),
        );
        generate(robot, "50", "0", &data);
        let csv = std::fs::read_to_string(&data).unwrap();
        assert!(
            csv.lines()
                .next()
                .unwrap()
                .contains(&format!("qw,{first_joint},")),
            "{robot}"
        );
        let (ok, text) = run(&[
            "--robot",
            robot,
            "ik",
            "--solver",
            "reference",
            "--input",
            d,
            "--out",
            ik.to_str().unwrap(),
        ]);
        assert!(ok && text.contains("50 ok"), "{robot}: {text}");
        let answers = std::fs::read_to_string(&ik).unwrap();
        let header: Vec<&str> = answers.lines().next().unwrap().split(',').collect();
        let error_col = header.iter().position(|h| *h == "error_mm").unwrap();
        for line in answers.lines().skip(1) {
            let e: f64 = line.split(',').nth(error_col).unwrap().parse().unwrap();
            assert!(e <= 1e-6, "{robot}: {e} mm");
        }
        // FK of the dataset's own joints writes the dataset again, bit for bit.
        let (ok, text) = run(&[
            "--robot",
            robot,
            "fk",
            "--input",
            d,
            "--out",
            fk.to_str().unwrap(),
        ]);
        assert!(ok, "{text}");
        assert_eq!(std::fs::read_to_string(&fk).unwrap(), csv, "{robot}");
    }
}

#[test]
fn generic_joint_columns_are_accepted_and_missing_ones_named() {
    let dir = tempfile::tempdir().unwrap();
    let input = dir.path().join("q.csv");
    std::fs::write(
        &input,
        "joint1,joint2,joint3,joint4,joint5,joint6\n0.1,-1.0,1.2,0.3,0.4,0.5\n",
    )
    .unwrap();
    let out = dir.path().join("p.csv");
    let fk = |robot: &str| {
        run(&[
            "--robot",
            robot,
            "fk",
            "--input",
            input.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
        ])
    };
    let (ok, text) = fk("ur5");
    assert!(ok, "{text}");
    let (ok, text) = fk("panda");
    assert!(
        !ok && text.contains("panda_joint7") && text.contains("joint7") && text.contains("q.csv"),
        "{text}"
    );
    let (ok, text) = fk("kuka");
    assert!(
        !ok && text.contains("kuka") && text.contains("omx, so101, ur5, panda"),
        "{text}"
    );
}

#[test]
fn the_reference_urdfs_load_as_a_users_urdf() {
    let Some(reference) = common::shared_reference(
        "the_reference_urdfs_load_as_a_users_urdf",
        "robots/panda/panda.urdf",
    ) else {
        return;
    };
    let dir = tempfile::tempdir().unwrap();
    for r in &iknet_bench::robot::SHIPPED {
        let ours = dir.path().join(format!("{}.csv", r.name));
        let theirs = dir.path().join(format!("{}-ref.csv", r.name));
        let urdf = reference.join(r.reference_urdf);
        generate(r.name, "200", "0", &ours);
        let (ok, text) = run(&[
            "--robot",
            urdf.to_str().unwrap(),
            "--tool-link",
            r.tool_link,
            "fk",
            "--input",
            ours.to_str().unwrap(),
            "--out",
            theirs.to_str().unwrap(),
        ]);
        assert!(ok, "{}: {text}", r.name);
        // Same columns; poses equal to 1e-9 (the UR5's reference writes π/2 to 12 digits).
        let read = |p: &std::path::Path| -> Vec<Vec<f64>> {
            std::fs::read_to_string(p)
                .unwrap()
                .lines()
                .skip(1)
                .map(|l| l.split(',').map(|v| v.parse().unwrap()).collect())
                .collect()
        };
        for (a, b) in read(&ours).iter().zip(read(&theirs)) {
            let gap = a
                .iter()
                .zip(&b)
                .map(|(x, y)| (x - y).abs())
                .fold(0.0, f64::max);
            assert!(gap <= 1e-9, "{}: {gap}", r.name);
        }
    }
}

/// `simulate` end to end on every shipped arm and on the UR5's reference URDF as a user would
/// bring it (STL meshes, no SRDF beside it): the exact solver's episodes run, one row each, none
/// diverged; naming the OpenManipulator-X's closed form on another arm is a clear error.
#[test]
fn simulate_runs_on_every_arm_and_on_a_users_mesh_urdf() {
    let dir = tempfile::tempdir().unwrap();
    // `robot`: the global flags naming the arm; returns success, output and rows written.
    let simulate = |robot: &[&str], solver: &str| {
        let out = dir.path().join("rows.csv");
        let _ = std::fs::remove_file(&out);
        let mut args = robot.to_vec();
        let out_arg = out.to_str().unwrap();
        args.extend([
            "simulate", "--scenes", "3", "--solver", solver, "--quiet", "--out", out_arg,
        ]);
        let (ok, text) = run(&args);
        let rows = std::fs::read_to_string(&out).map_or(0, |t| t.lines().count().saturating_sub(1));
        (ok, text, rows)
    };
    for robot in ["so101", "ur5", "panda"] {
        let (ok, text, rows) = simulate(&["--robot", robot], "reference");
        assert!(ok, "{robot}: {text}");
        assert_eq!(rows, 3, "{robot}: {text}");
        assert!(text.contains("0 diverged"), "{robot}: {text}");
        let (ok, text, rows) = simulate(&["--robot", robot], "analytic");
        assert!(
            !ok && rows == 0,
            "{robot}: analytic should be refused: {text}"
        );
        assert!(text.contains("`reference`"), "{robot}: {text}");
    }
    let Some(reference) = common::shared_reference(
        "simulate_runs_on_every_arm_and_on_a_users_mesh_urdf",
        "robots/ur5/ur5_robot.urdf",
    ) else {
        return;
    };
    let urdf = reference.join("robots/ur5/ur5_robot.urdf");
    let by_path = ["--robot", urdf.to_str().unwrap(), "--tool-link", "tool0"];
    let (ok, text, rows) = simulate(&by_path, "reference");
    assert!(ok && rows == 3, "{text}");
    assert!(text.contains("0 diverged"), "{text}");
}

/// DLS and `+refine` on N joints: on 300 FK targets of each new arm, DLS (4 deterministic
/// restarts) converges on most, and the written joints reproduce the targets (the error column
/// is recomputed here from the shipped chain's FK, independently of the solver's status).
#[test]
fn dls_and_refine_solve_the_new_arms() {
    use iknet_bench::kinematics::{SerialChain, SideJoints, ToolFrame};
    let dir = tempfile::tempdir().unwrap();
    for robot in ["so101", "ur5", "panda"] {
        let r = iknet_bench::robot::registry::shipped(robot).unwrap();
        let data = dir.path().join("targets.csv");
        generate(robot, "300", "4", &data);
        let model = iknet_bench::robot::load_urdf(&r.urdf_path()).unwrap();
        let tool = ToolFrame::Link(r.tool_link.into());
        let chain = SerialChain::from_model(&model, &tool, SideJoints { opening: 0.0 }).unwrap();
        for solver in ["dls", "dls+refine"] {
            let out = dir.path().join("ik.csv");
            let (ok, text) = run(&[
                "--robot",
                robot,
                "ik",
                "--solver",
                solver,
                "--input",
                data.to_str().unwrap(),
                "--out",
                out.to_str().unwrap(),
            ]);
            assert!(ok, "{robot} {solver}: {text}");
            let table = std::fs::read_to_string(&out).unwrap();
            let mut lines = table.lines();
            let header: Vec<&str> = lines.next().unwrap().split(',').collect();
            let col = |name: &str| header.iter().position(|h| *h == name).unwrap();
            let (status, n) = (col("status"), chain.dof());
            let (mut ok_rows, mut total) = (0, 0);
            for line in lines {
                let cells: Vec<&str> = line.split(',').collect();
                let v = |i: usize| cells[i].parse::<f64>().unwrap();
                let target = nalgebra::Vector3::new(v(0), v(1), v(2));
                let q: Vec<f64> = (7..7 + n).map(v).collect();
                total += 1;
                if cells[status] == "ok" {
                    ok_rows += 1;
                    let miss = (chain.fk(&q).position - target).norm();
                    assert!(
                        miss < 1e-5,
                        "{robot} {solver}: an ok row misses by {miss} m"
                    );
                }
            }
            let rate = ok_rows as f64 / total as f64;
            println!("{robot} {solver}: {ok_rows}/{total} converged");
            assert!(rate >= 0.75, "{robot} {solver}: {rate}");
        }
    }
}

/// `eval` on every new arm: the exact solver's FK error on its own dataset (read by URDF joint
/// names) is nil in the JSON report, and a model answering the OMX's four joints is refused with
/// the arm's joint count.
#[test]
fn eval_measures_a_solver_on_any_arm() {
    let dir = tempfile::tempdir().unwrap();
    for (robot, dof) in [("so101", 5), ("ur5", 6), ("panda", 7)] {
        let data = dir.path().join(format!("{robot}.csv"));
        let json = dir.path().join(format!("{robot}.json"));
        generate(robot, "200", "9", &data);
        let (d, j) = (data.to_str().unwrap(), json.to_str().unwrap());
        let (ok, text) = run(&[
            "--robot",
            robot,
            "eval",
            "--model",
            "reference",
            "--data",
            d,
            "--json",
            j,
        ]);
        assert!(ok, "{robot}: {text}");
        let report: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
        let all = &report["all_rows"];
        assert_eq!(all["rows"], 200, "{robot}");
        assert_eq!(
            all["joint_mae_rad"].as_array().unwrap().len(),
            dof,
            "{robot}"
        );
        let worst = all["position_error_mm"]["max"].as_f64().unwrap();
        assert!(worst < 1e-6, "{robot}: worst position error {worst} mm");
        let (ok, text) = run(&[
            "--robot",
            robot,
            "eval",
            "--model",
            "models/zoo/improved-s2",
            "--data",
            d,
        ]);
        assert!(!ok, "{robot}: a 4-joint model was accepted");
        assert!(
            text.contains(&format!("answers 4 joints per pose; this robot has {dof}")),
            "{robot}: {text}"
        );
    }
}
