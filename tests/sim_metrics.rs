//! The per-scene metrics of `scenes.csv` on scripted episodes whose answers are known: an exact
//! IK reaching a free target succeeds; the same arm stopped by an obstacle on its path collides
//! and does not succeed; a solver whose goal is ~15 mm off has exactly that IK error (FK, no
//! physics), ends there, and succeeds at 20 mm only; clearance is clipped at 0 while the signed
//! minimum keeps the penetration, and a scene without obstacles has no clearance at all.
mod common;
use iknet_bench::kinematics::Joints;
use iknet_bench::schema::scenes::SceneRow;
use iknet_bench::sim::scenes::motion::Motion;
use iknet_bench::sim::{
    run_episode, solve_scenes, Obstacle, ObstacleShape, Scene, SceneResult, SimContext,
};
use iknet_bench::solvers::{AnalyticIk, IkSolver};

const START: Joints = Joints::from_array([-0.8, 0.0, 0.0, 0.0]);
const GOAL: Joints = Joints::from_array([0.8, 0.0, 0.0, 0.0]);

fn ctx() -> SimContext {
    let mut c = SimContext::load(None).unwrap();
    c.config.timeout = 2.0;
    c
}

fn scene(ctx: &SimContext, obstacles: Vec<Obstacle>) -> Scene {
    common::static_scene(&ctx.chain, START, GOAL, obstacles)
}

fn episode(ctx: &SimContext, scene: &Scene, solver: &dyn IkSolver) -> (SceneResult, SceneRow) {
    let sol = solve_scenes(
        solver,
        &ctx.exact,
        std::slice::from_ref(scene),
        ctx.config.waypoints,
    )
    .unwrap();
    let r = run_episode(&ctx.template, &ctx.exact, scene, &sol[0], &ctx.config, None).unwrap();
    let row = SceneRow::new(
        scene,
        &solver.name(),
        &r,
        ctx.config.dt,
        ctx.config.waypoints,
    );
    (r, row)
}

#[test]
fn an_exact_ik_on_a_free_scene_succeeds_at_every_radius() {
    let ctx = ctx();
    let solver = AnalyticIk::new(ctx.chain.clone()).unwrap();
    let (r, row) = episode(&ctx, &scene(&ctx, vec![]), &solver);
    assert!(!r.diverged);
    assert!(row.ik_error_mm < 1e-6, "{row:?}");
    assert!(row.final_error_mm < 5.0, "{row:?}");
    assert!(!row.collided && row.success_5mm && row.success_10mm && row.success_20mm);
    let t = row
        .time_to_success_s
        .expect("a successful episode has a time to success");
    assert!(t > 0.0 && t <= row.sim_time_s, "{row:?}");
    // It stayed within 5 mm from then on, so it first passed within 5 mm no later.
    assert!(row.first_within_5mm_s.unwrap() <= t);
}

#[test]
fn a_blocked_arm_collides_and_does_not_succeed() {
    let ctx = ctx();
    let solver = AnalyticIk::new(ctx.chain.clone()).unwrap();
    let midpoint = (ctx.chain.fk(&START).position + ctx.chain.fk(&GOAL).position) / 2.0;
    let wall = Obstacle {
        shape: ObstacleShape::Sphere { radius: 0.03 },
        base: midpoint,
        motion: Motion::Static,
    };
    let (r, row) = episode(&ctx, &scene(&ctx, vec![wall]), &solver);
    assert!(r.contact_onsets >= 1, "{r:?}");
    assert!(row.collided);
    assert!(
        !row.success_5mm && !row.success_10mm && !row.success_20mm,
        "{row:?}"
    );
    assert_eq!(row.time_to_success_s, None);
    // Clipped clearance is 0 at contact; the signed minimum keeps the depth.
    assert_eq!(row.min_clearance_mm, 0.0);
    assert!(row.min_signed_distance_mm <= 0.0, "{row:?}");
    assert!(row.ik_error_mm < 1e-6, "the IK itself was exact");
}

#[test]
fn an_ik_error_is_reported_without_physics_and_sets_the_success_radii() {
    let ctx = ctx();
    let exact = AnalyticIk::new(ctx.chain.clone()).unwrap();
    // About 15 mm of base-yaw error at the target; the expected IK error is the FK distance
    // between the turned and the exact goal joints (the analytic answer for this target is GOAL).
    let delta = 0.06;
    let solver = common::OffsetIk(exact, Joints::from([delta, 0.0, 0.0, 0.0]));
    let (_, row) = episode(&ctx, &scene(&ctx, vec![]), &solver);
    let turned = [GOAL[0] + delta, GOAL[1], GOAL[2], GOAL[3]];
    let chord_mm = (ctx.chain.fk(&turned).position - ctx.chain.fk(&GOAL).position).norm() * 1000.0;
    assert!(
        (row.ik_error_mm - chord_mm).abs() < 1e-6,
        "{row:?} vs {chord_mm}"
    );
    // The servos reach the commanded (wrong) joints, so the final error is the IK error.
    assert!((row.final_error_mm - chord_mm).abs() < 2.0, "{row:?}");
    assert!(!row.collided);
    assert!(
        row.min_clearance_mm.is_nan(),
        "no obstacle: no clearance, not 0"
    );
    assert!(
        !row.success_5mm && !row.success_10mm && row.success_20mm,
        "{row:?}"
    );
}
