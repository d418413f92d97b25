//! Validation of the physics stage against independent truths. Kept small: few scenes, short episodes.
mod common;
use iknet_bench::kinematics::Joints;
use iknet_bench::schema::scenes;
use iknet_bench::sim::scenes::motion::Motion;
use iknet_bench::sim::{
    run_episode, run_scenes, solve_scenes, Obstacle, ObstacleShape, Scene, SceneResult, SimContext,
    Suite,
};
use iknet_bench::solvers::AnalyticIk;
use nalgebra::Vector3;

fn ctx() -> SimContext {
    let mut c = SimContext::load(None).unwrap();
    c.config.timeout = 1.5;
    c
}

fn scene_with(ctx: &SimContext, start: Joints, goal: Joints, obstacles: Vec<Obstacle>) -> Scene {
    common::static_scene(&ctx.chain, start, goal, obstacles)
}

fn run(ctx: &SimContext, scene: &Scene) -> SceneResult {
    let solver = AnalyticIk::new(ctx.chain.clone()).unwrap();
    let sol = solve_scenes(
        &solver,
        &ctx.exact,
        std::slice::from_ref(scene),
        ctx.config.waypoints,
    )
    .unwrap();
    run_episode(&ctx.template, &ctx.exact, scene, &sol[0], &ctx.config, None).unwrap()
}

const START: Joints = Joints::from_array([-0.8, 0.0, 0.0, 0.0]);
const GOAL: Joints = Joints::from_array([0.8, 0.0, 0.0, 0.0]);

/// Midpoint of the straight end-effector path from START to GOAL.
fn path_midpoint(ctx: &SimContext) -> Vector3<f64> {
    (ctx.chain.fk(&START).position + ctx.chain.fk(&GOAL).position) / 2.0
}

#[test]
fn driving_through_an_obstacle_reports_contact_and_nonpositive_clearance() {
    let ctx = ctx();
    let o = Obstacle {
        shape: ObstacleShape::Sphere { radius: 0.025 },
        base: path_midpoint(&ctx),
        motion: Motion::Static,
    };
    let r = run(&ctx, &scene_with(&ctx, START, GOAL, vec![o]));
    assert!(!r.diverged);
    assert!(r.contact_onsets >= 1, "{r:?}");
    assert!(r.contact_time > 0.0 && r.max_contact_force > 0.0, "{r:?}");
    assert!(r.min_clearance_mm <= 0.0, "{r:?}");
}

#[test]
fn obstacles_out_of_reach_report_no_contact_and_positive_clearance() {
    let ctx = ctx();
    let far = |x: f64, y: f64| Obstacle {
        shape: ObstacleShape::Sphere { radius: 0.04 },
        base: Vector3::new(x, y, 0.15),
        motion: Motion::Static,
    };
    let r = run(
        &ctx,
        &scene_with(&ctx, START, GOAL, vec![far(0.6, 0.0), far(-0.5, 0.4)]),
    );
    assert!(!r.diverged);
    assert_eq!(
        (r.contact_onsets, r.contact_time, r.max_penetration_mm),
        (0, 0.0, 0.0),
        "{r:?}"
    );
    assert!(r.min_clearance_mm > 100.0, "{r:?}");
    assert!(r.final_error_mm < 2.0, "{r:?}");
}

#[test]
fn sudden_obstacle_on_the_path_is_hit_by_the_analytic_policy() {
    let ctx = ctx();
    let o = Obstacle {
        shape: ObstacleShape::Sphere { radius: 0.025 },
        base: path_midpoint(&ctx),
        motion: Motion::Appear { at: 0.1 },
    };
    let r = run(&ctx, &scene_with(&ctx, START, GOAL, vec![o]));
    assert!(r.contact_onsets >= 1, "{r:?}");
    assert!(r.first_contact_time.is_some_and(|t| t >= 0.1), "{r:?}");
    // Before it appears the obstacle is far away: the same scene with a late appearance is clean.
    let late = Obstacle {
        shape: ObstacleShape::Sphere { radius: 0.025 },
        base: path_midpoint(&ctx),
        motion: Motion::Appear { at: 100.0 },
    };
    let r = run(&ctx, &scene_with(&ctx, START, GOAL, vec![late]));
    assert_eq!(r.contact_onsets, 0, "{r:?}");
    assert!(
        r.min_clearance_mm.is_nan(),
        "absent obstacles have no clearance: {r:?}"
    );
}

#[test]
fn a_scene_regenerated_alone_equals_the_same_scene_in_a_batch() {
    let ctx = ctx();
    for suite in [Suite::Static, Suite::Dynamic] {
        let batch: Vec<Scene> = (0..6)
            .map(|i| ctx.generator.generate(suite, 42, i).unwrap())
            .collect();
        let alone = ctx.generator.generate(suite, 42, 4).unwrap();
        assert_eq!(alone, batch[4]);
        assert_ne!(batch[3], batch[4]);
        for s in &batch {
            assert!((2..=5).contains(&s.obstacles.len()));
            let r = s.target.position.norm();
            assert!((0.18..=0.30).contains(&r), "target distance {r}");
            for o in &s.obstacles {
                if let Some(p) = o.position(0.0) {
                    assert!(p.xy().norm() >= 0.09 - 1e-12);
                    assert!(o.shape.signed_distance(&p, &s.target.position) >= 0.018 - 1e-12);
                }
            }
        }
    }
}

#[test]
fn output_is_identical_for_any_thread_count() {
    let mut ctx = ctx();
    ctx.config.timeout = 0.6;
    let scenes: Vec<Scene> = (0..4)
        .map(|i| ctx.generator.generate(Suite::Dynamic, 7, i).unwrap())
        .collect();
    let solver = AnalyticIk::new(ctx.chain.clone()).unwrap();
    let sol = solve_scenes(&solver, &ctx.exact, &scenes, ctx.config.waypoints).unwrap();
    let dir = tempfile::tempdir().unwrap();
    let mut files = Vec::new();
    for threads in [1, 2] {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        let res = run_scenes(
            &ctx.template,
            &ctx.exact,
            &scenes,
            &sol,
            &ctx.config,
            &pool,
            &|| {},
        )
        .unwrap();
        let path = dir.path().join(format!("t{threads}.csv"));
        scenes::write_results(
            &path,
            "analytic",
            &scenes,
            &res,
            ctx.config.dt,
            ctx.config.waypoints,
        )
        .unwrap();
        files.push(std::fs::read(&path).unwrap());
    }
    assert_eq!(files[0], files[1]);
}
