//! `bench --robot R` on the arms beside the OpenManipulator-X: the run records its robot, names
//! the robot's exact solver `reference`, runs the classical solvers only (no zoo yet) and keeps
//! the paper arm's protocols out; the scenes give the exact solver a goal clear of the arm itself;
//! and the sanity rule (the exact solver succeeds on the `straight` stratum) per arm.
mod common;
use common::run;
use iknet_bench::kinematics::ToolFrame;
use iknet_bench::robot::{load_urdf, registry::shipped};
use iknet_bench::sim::{SimContext, Suite};
use std::path::Path;

const NEW_ARMS: [&str; 3] = ["so101", "ur5", "panda"];

fn context(robot: &str) -> SimContext {
    let r = shipped(robot).unwrap();
    let model = load_urdf(&r.urdf_path()).unwrap();
    SimContext::with_tool(model, &ToolFrame::Link(r.tool_link.into()), None).unwrap()
}

fn read(path: &Path) -> String {
    std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

/// A small bench: 4 scenes per suite, two executors, a 100-row accuracy set.
fn tiny_config(dir: &Path) -> std::path::PathBuf {
    let cfg = dir.join("tiny.toml");
    std::fs::write(
        &cfg,
        "scenes = 4\naccuracy_test_rows = 100\nexecutors = [\"direct\", \"planned\"]\n\
         bootstrap_resamples = 50\npermutations = 19\n",
    )
    .unwrap();
    cfg
}

#[test]
fn bench_runs_on_every_new_arm_with_its_exact_solver_and_records_the_robot() {
    let dir = tempfile::tempdir().unwrap();
    let cfg = tiny_config(dir.path());
    for robot in NEW_ARMS {
        let out = dir.path().join(robot);
        let (ok, text) = run(&[
            "--robot",
            robot,
            "bench",
            "--config",
            cfg.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
        ]);
        assert!(ok, "{robot}: {text}");
        let summary: serde_json::Value =
            serde_json::from_str(&read(&out.join("summary.json"))).unwrap();
        assert_eq!(summary["config"]["robot"], robot, "{robot}");
        assert_eq!(summary["solvers"], serde_json::json!(["reference", "dls"]));
        let scenes = read(&out.join("scenes.csv"));
        for label in ["reference", "reference+planned", "dls", "dls+planned"] {
            let rows = scenes
                .lines()
                .filter(|l| l.split(',').nth(3) == Some(label))
                .count();
            assert_eq!(rows, 8, "{robot}: {label}");
        }
        assert!(scenes.contains(",reference,"), "{robot}: solver_kind");
        let board = read(&out.join("leaderboard.md"));
        assert!(board.contains("Δ success vs reference"), "{robot}");
        // The summary comes first; the unattributed exact solver shows –, never NaN.
        assert!(
            board.starts_with("Success: final error ≤ 5 mm"),
            "{robot}: {board}"
        );
        assert!(
            board.contains("Sanity rule") && !board.contains("NaN"),
            "{robot}: {board}"
        );
        let accuracy = read(&out.join("accuracy.md"));
        assert!(accuracy.contains("gap to reference"), "{robot}");
        // The exact solver's attributions are skipped (see `bench::run::attributed`); DLS's
        // carry the chain's joint names.
        assert!(!out.join("xai/reference").exists(), "{robot}");
        let chain = context(robot).chain;
        let shap = read(&out.join("xai/dls/shap_importance.csv"));
        for name in &chain.joint_names {
            assert!(shap.contains(&format!("{name},")), "{robot}: {name}");
        }
        // The paper's planar protocol and the zoo are the OpenManipulator-X's: header only.
        assert_eq!(read(&out.join("paper2d.csv")).lines().count(), 1, "{robot}");
        assert_eq!(read(&out.join("zoo.csv")).lines().count(), 1, "{robot}");
        let html = read(&out.join("report.html"));
        assert!(html.contains(&format!("<h1>iknet-bench report: {robot}</h1>")));
        assert!(html.contains("reference+planned"));
        // Without networks the balance study is one line, not a table of undefined effects.
        let no_networks = "No networks in this bench (solvers: reference, dls)";
        let study = read(&out.join("balance_study.md"));
        assert!(study.contains(no_networks), "{robot}: {study}");
        assert!(!study.contains("| design |"), "{robot}: {study}");
        assert!(html.contains(no_networks), "{robot}");
        assert!(!out.join("balance_forest.svg").exists(), "{robot}");
    }
}

/// A user's model for a 6-joint arm runs through the whole bench: its rows are a network's under
/// every configured executor, the balance study runs on it, and the report names it.
#[test]
fn a_users_six_joint_onnx_model_benches_on_the_ur5() {
    let dir = tempfile::tempdir().unwrap();
    let cfg = tiny_config(dir.path());
    let out = dir.path().join("out");
    let model = "tests/fixtures/onnx/affine6.onnx";
    let (ok, text) = run(&[
        "--robot",
        "ur5",
        "bench",
        "--config",
        cfg.to_str().unwrap(),
        "--solvers",
        &format!("reference,{model}"),
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(ok, "{text}");
    let scenes = read(&out.join("scenes.csv"));
    // A user's model runs every configured executor although `executor_solvers` does not list it.
    for label in ["affine6", "affine6+planned"] {
        let rows: Vec<&str> = scenes
            .lines()
            .filter(|l| l.split(',').nth(3) == Some(label))
            .collect();
        assert_eq!(rows.len(), 8, "{label}: one row per scene");
        assert!(
            rows.iter().all(|l| l.contains(",affine6,network,")),
            "{rows:?}"
        );
    }
    let study = read(&out.join("balance_study.md"));
    assert!(!study.contains("No networks"), "{study}");
    assert!(study.contains("| design |"), "{study}");
    assert!(read(&out.join("report.html")).contains("affine6"));
}

#[test]
fn the_zoo_and_analytic_are_refused_on_a_new_arm_and_leave_nothing_behind() {
    let dir = tempfile::tempdir().unwrap();
    let cfg = tiny_config(dir.path());
    for (solvers, expected) in [("zoo", "no zoo"), ("analytic,dls", "reference")] {
        let out = dir.path().join("refused");
        let (ok, text) = run(&[
            "--robot",
            "so101",
            "bench",
            "--config",
            cfg.to_str().unwrap(),
            "--solvers",
            solvers,
            "--out",
            out.to_str().unwrap(),
        ]);
        assert!(!ok && text.contains(expected), "{solvers}: {text}");
        assert!(!out.exists(), "{solvers}: output left behind");
    }
}

/// The scenes' exact goal keeps the start's self-clearance margin on every new arm (the SO-101's
/// straight-stratum failures of the exact solver were all goals of a branch touching the arm).
#[test]
fn the_exact_solvers_goal_is_clear_of_the_arm_itself() {
    for robot in NEW_ARMS {
        let ctx = context(robot);
        let margin = 0.003 * ctx.generator.config.scale;
        for i in 0..30 {
            let scene = ctx.generator.generate(Suite::Static, 0, i).unwrap();
            let goal = ctx.exact.solve_one(&scene.target);
            let poses = ctx.geometry.shape_poses(&ctx.chain, &goal.joints);
            let clearance = ctx.geometry.self_clearance(&poses);
            assert!(
                clearance > margin,
                "{robot} scene {i}: self-clearance {clearance} m"
            );
        }
    }
}

/// The sanity rule on `robot`: on 200 scenes of `suite` the exact solver, executed `direct`,
/// succeeds on ≥ 95% of the `straight` stratum with ≤ 1% collisions.
fn sanity_rule(robot: &str, suite: &str) {
    sanity_rule_on(&["--robot", robot], robot, suite);
}

/// The sanity rule for the robot `robot_args` select (`--robot …`, `--tool-link …`).
fn sanity_rule_on(robot_args: &[&str], robot: &str, suite: &str) {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("static.csv");
    let args = [
        robot_args,
        &[
            "simulate",
            "--suite",
            suite,
            "--scenes",
            "200",
            "--solver",
            "reference",
            "--quiet",
            "--out",
            out.to_str().unwrap(),
        ],
    ]
    .concat();
    let (ok, text) = run(&args);
    assert!(ok, "{robot}: {text}");
    let mut rdr = csv::Reader::from_path(&out).unwrap();
    let header = rdr.headers().unwrap().clone();
    let col = |name: &str| header.iter().position(|h| h == name).unwrap();
    let (stratum, success, collided) = (col("stratum"), col("success_5mm"), col("collided"));
    let straight: Vec<csv::StringRecord> = rdr
        .records()
        .map(Result::unwrap)
        .filter(|r| &r[stratum] == "straight")
        .collect();
    let n = straight.len() as f64;
    let share = |c: usize| straight.iter().filter(|r| &r[c] == "true").count() as f64 / n;
    let (ok_share, hit_share) = (share(success), share(collided));
    eprintln!(
        "{robot} {suite}: straight stratum n = {n}, success {:.1}%, collisions {:.1}%",
        100.0 * ok_share,
        100.0 * hit_share
    );
    assert!(n >= 40.0, "{robot}: {n} straight scenes");
    assert!(ok_share >= 0.95, "{robot}: success {ok_share}");
    assert!(hit_share <= 0.01, "{robot}: collisions {hit_share}");
}

#[test]
fn sanity_rule_so101_static() {
    sanity_rule("so101", "static");
}

#[test]
fn sanity_rule_so101_dynamic() {
    sanity_rule("so101", "dynamic");
}

#[test]
fn sanity_rule_panda_static() {
    sanity_rule("panda", "static");
}

#[test]
fn sanity_rule_panda_dynamic() {
    sanity_rule("panda", "dynamic");
}

#[test]
fn sanity_rule_ur5_static() {
    sanity_rule("ur5", "static");
}

/// The vendor's UR5 as a user brings it: its URDF with STL meshes (convex hulls) and its SRDF
/// found beside it by robot name (measured: 50 straight scenes, 98.0% success, no collisions).
#[test]
fn sanity_rule_reference_ur5_urdf_as_a_users_urdf() {
    let ur5 = shipped("ur5").unwrap();
    let test = "sanity_rule_reference_ur5_urdf_as_a_users_urdf";
    let Some(reference) = common::shared_reference(test, ur5.reference_urdf) else {
        return;
    };
    let urdf = reference.join(ur5.reference_urdf);
    let args = ["--robot", urdf.to_str().unwrap(), "--tool-link", "tool0"];
    sanity_rule_on(&args, "reference ur5", "static");
}

#[test]
fn sanity_rule_ur5_dynamic() {
    sanity_rule("ur5", "dynamic");
}

#[test]
fn bench_robots_writes_one_folder_per_robot_and_the_cross_robot_table() {
    let dir = tempfile::tempdir().unwrap();
    let cfg = tiny_config(dir.path());
    let out = dir.path().join("robots");
    let (ok, text) = run(&[
        "bench",
        "--robots",
        "omx,so101",
        "--config",
        cfg.to_str().unwrap(),
        "--solvers",
        "reference,dls",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(ok, "{text}");
    let robot_of = |name: &str| {
        let s: serde_json::Value =
            serde_json::from_str(&read(&out.join(name).join("summary.json"))).unwrap();
        s["config"]["robot"].clone()
    };
    assert_eq!(robot_of("omx"), serde_json::Value::Null);
    assert_eq!(robot_of("so101"), "so101");
    let mut rdr = csv::Reader::from_path(out.join("robots.csv")).unwrap();
    let header = rdr.headers().unwrap().clone();
    let rows: Vec<csv::StringRecord> = rdr.records().map(Result::unwrap).collect();
    let cell = |r: &csv::StringRecord, name: &str| {
        r[header.iter().position(|h| h == name).unwrap()].to_string()
    };
    assert_eq!(rows.len(), 2);
    assert_eq!(cell(&rows[0], "exact_solver"), "analytic");
    assert_eq!(cell(&rows[1], "exact_solver"), "reference");
    assert_eq!(cell(&rows[1], "dof"), "5");
    // The straight share, recomputed from the robot's own scenes.csv.
    let scenes = read(&out.join("so101/scenes.csv"));
    let mut srdr = csv::Reader::from_reader(scenes.as_bytes());
    let sh = srdr.headers().unwrap().clone();
    let at = |name: &str| sh.iter().position(|h| h == name).unwrap();
    let exact: Vec<csv::StringRecord> = srdr
        .records()
        .map(Result::unwrap)
        .filter(|r| &r[at("solver")] == "reference")
        .collect();
    let straight = exact
        .iter()
        .filter(|r| &r[at("stratum")] == "straight")
        .count() as f64;
    let expected = 100.0 * straight / exact.len() as f64;
    let written: f64 = cell(&rows[1], "straight_pct").parse().unwrap();
    assert!((written - expected).abs() < 0.01, "{written} vs {expected}");
    assert!(read(&out.join("robots.md")).contains("sanity rule"));
    let (ok, text) = run(&["--robot", "ur5", "bench", "--robots", "omx", "--out", "x"]);
    assert!(!ok && text.contains("--robots"), "{text}");
}

/// A certificate on hand-built scenes per new arm: a generated scene's start and target with
/// (a) no obstacle: the straight path is free; (b) a sphere on the target: no branch of the goal
/// is clear, so the scene is infeasible; (c) a sphere on the tool's path halfway: the straight
/// path is not free, the goal is.
#[test]
fn certificates_on_hand_built_scenes_of_every_new_arm() {
    use iknet_bench::sim::runner::plan_waypoints;
    use iknet_bench::sim::scenes::motion::Motion;
    use iknet_bench::sim::{Obstacle, ObstacleShape, Stratum};
    for robot in NEW_ARMS {
        let ctx = context(robot);
        let scale = ctx.generator.config.scale;
        // The first (start, target) pair whose path without obstacles is straight (on the UR5
        // many paths come too close to the arm itself to be).
        let with_obstacles = |index: u64, obstacles: Vec<Obstacle>| {
            let mut scene = ctx.generator.generate(Suite::Static, 0, index).unwrap();
            scene.obstacles = obstacles;
            ctx.generator.certifier.certify(&scene, 0)
        };
        let index = (0..40)
            .find(|&i| with_obstacles(i, vec![]).stratum == Stratum::Straight)
            .unwrap_or_else(|| panic!("{robot}: no straight path among 40 scenes"));
        let certify = |obstacles: Vec<Obstacle>| with_obstacles(index, obstacles);
        let sphere = |at: nalgebra::Vector3<f64>| Obstacle {
            shape: ObstacleShape::Sphere {
                radius: 0.02 * scale,
            },
            base: at,
            motion: Motion::Static,
        };
        let free = certify(vec![]);
        assert!(
            free.feasible && free.straight_path_free,
            "{robot}: {free:?}"
        );
        assert_eq!(free.stratum, Stratum::Straight, "{robot}");
        let scene = ctx.generator.generate(Suite::Static, 0, index).unwrap();
        let blocked_goal = certify(vec![sphere(scene.target.position)]);
        assert!(!blocked_goal.feasible, "{robot}: {blocked_goal:?}");
        assert!(blocked_goal.goal_clearance_mm <= 0.0, "{robot}");
        let k = ctx.config.waypoints;
        let halfway = plan_waypoints(&ctx.exact, &scene, k)[k / 2].position;
        let blocked_path = certify(vec![sphere(halfway)]);
        assert!(
            !blocked_path.straight_path_free,
            "{robot}: {blocked_path:?}"
        );
        assert!(
            blocked_path.goal_clearance_mm > 0.0,
            "{robot}: {blocked_path:?}"
        );
        assert_ne!(blocked_path.stratum, Stratum::Straight, "{robot}");
    }
}
