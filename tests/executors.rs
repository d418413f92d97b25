//! The executors on hand-built scenes with known answers: the null-space step keeps the tool
//! point fixed and finds the clearest approach pitch (checked against a brute-force sweep of the
//! pitch family by the analytic IK); the planner gets around an obstacle that blocks the direct
//! path (a `detour` scene); the safety filter keeps its margin against an obstacle driven into
//! the held arm; the barrier gradient matches finite differences; results do not depend on the
//! thread count; renders show the planned path and the filter's interventions, and recording
//! the trace for them changes no result.
mod common;
use iknet_bench::figures::scene_render;
use iknet_bench::kinematics::{Joints, Pose};
use iknet_bench::schema::scenes::SceneRow;
use iknet_bench::sim::executor::filter::{barriers, clearance};
use iknet_bench::sim::executor::nullspace::{nullspace_step, pitch, refine_goal, NullspaceConfig};
use iknet_bench::sim::executor::Observation;
use iknet_bench::sim::scenes::motion::{Glide, Motion};
use iknet_bench::sim::scenes::waypoints::{
    exact_targets, executor_path, path_at, plan_waypoints_with,
};
use iknet_bench::sim::{
    run_episode, run_scenes, solve_scenes, Executor, Obstacle, ObstacleShape, Scene, SceneResult,
    SimContext, Suite, Trace,
};
use iknet_bench::solvers::AnalyticIk;
use iknet_bench::util::csv_rows;
use nalgebra::{UnitQuaternion, Vector3};

const START: Joints = Joints::from_array([-0.8, -0.3, 0.4, 0.3]);
const GOAL: Joints = Joints::from_array([0.8, -0.3, 0.4, 0.3]);

fn sphere(at: Vector3<f64>, radius: f64, motion: Motion) -> Obstacle {
    Obstacle {
        shape: ObstacleShape::Sphere { radius },
        base: at,
        motion,
    }
}

fn run(ctx: &SimContext, scene: &Scene, executor: Executor) -> (SceneResult, SceneRow) {
    let mut cfg = ctx.config.clone();
    cfg.executor.kind = executor;
    let ik = AnalyticIk::new(ctx.chain.clone()).unwrap();
    let sol = solve_scenes(&ik, &ctx.exact, std::slice::from_ref(scene), cfg.waypoints).unwrap();
    let r = run_episode(&ctx.template, &ctx.exact, scene, &sol[0], &cfg, None).unwrap();
    let row = SceneRow::new(scene, "analytic", &r, cfg.dt, cfg.waypoints);
    (r, row)
}

fn observe(scene: &Scene) -> Observation {
    let mut o = Observation::new(scene);
    o.sense(scene, 0.0, 1.0 / 240.0);
    o
}

/// A pose at `position` with joint 1 at `yaw` and approach `pitch` (the tool's x axis turned
/// down by `pitch` in the arm's plane).
fn pose_with_pitch(position: Vector3<f64>, yaw: f64, pitch: f64) -> Pose {
    Pose {
        position,
        orientation: UnitQuaternion::from_axis_angle(&Vector3::z_axis(), yaw)
            * UnitQuaternion::from_axis_angle(&Vector3::y_axis(), pitch),
    }
}

/// A goal whose gripper has an obstacle just above it: tilting the approach pitch moves the
/// fingers away from or towards it.
fn pitch_scene(ctx: &SimContext) -> (Scene, Joints) {
    let goal: Joints = Joints::from_array([0.0, 0.2, 0.1, -0.3]);
    let frames = ctx.chain.frames(&goal);
    let tool = frames.1.translation.vector;
    let wrist = frames.0[4].translation.vector;
    // Above the segment wrist → tool, off its middle towards the tool.
    let at = wrist + (tool - wrist) * 0.7 + Vector3::new(0.0, 0.0, 0.045);
    let s = common::static_scene(
        &ctx.chain,
        START,
        goal,
        vec![sphere(at, 0.015, Motion::Static)],
    );
    (s, goal)
}

#[test]
fn nullspace_step_keeps_the_tool_point_and_raises_clearance() {
    let ctx = SimContext::load(None).unwrap();
    let (scene, goal) = pitch_scene(&ctx);
    let obs = observe(&scene);
    let geometry = &ctx.geometry;
    let c0 = clearance(&ctx.chain, geometry, &obs, &goal);
    assert!(c0 > 0.0 && c0 < 0.05, "scene as intended: clearance {c0}");
    let target = ctx.chain.fk(&goal).position;
    let mut q = goal;
    for _ in 0..5 {
        let b = barriers(&ctx.chain, geometry, &obs, &q, 0.1);
        let closest = b
            .iter()
            .min_by(|a, b| a.distance.total_cmp(&b.distance))
            .unwrap();
        let next = nullspace_step(&ctx.chain, &q, &closest.gradient, 1.0, 0.02, &target).unwrap();
        let moved = (ctx.chain.fk(&next).position - ctx.chain.fk(&q).position).norm();
        assert!(moved <= 1e-6, "tool point moved {moved} m in one step");
        let (cq, cn) = (
            clearance(&ctx.chain, geometry, &obs, &q),
            clearance(&ctx.chain, geometry, &obs, &next),
        );
        assert!(cn > cq, "clearance fell from {cq} to {cn}");
        assert!(
            (pitch(&next) - pitch(&q)).abs() > 1e-4,
            "the step did not turn the pitch"
        );
        q = next;
    }
}

#[test]
fn nullspace_refinement_finds_the_clearest_pitch_of_a_brute_force_sweep() {
    let ctx = SimContext::load(None).unwrap();
    let (scene, goal) = pitch_scene(&ctx);
    let obs = observe(&scene);
    let cfg = NullspaceConfig::tolerance_task();
    let refined = refine_goal(&ctx.chain, &ctx.geometry, &obs, &goal, &cfg);
    let best = brute_force_pitch(&ctx, &obs, &goal, cfg.pitch_tolerance, 0.1f64.to_radians());
    let target = ctx.chain.fk(&goal).position;
    let c0 = clearance(&ctx.chain, &ctx.geometry, &obs, &goal);
    let c = clearance(&ctx.chain, &ctx.geometry, &obs, &refined.joints);
    assert!(
        best.0 > c0 + 0.002,
        "the scene has no better pitch: {best:?} vs {c0}"
    );
    assert!(
        c >= best.0 - 1e-5,
        "refined clearance {c}, brute-force best {best:?}"
    );
    assert!(
        (refined.family_change - best.1).abs() <= 0.2f64.to_radians(),
        "refined pitch change {} vs brute-force {}",
        refined.family_change.to_degrees(),
        best.1.to_degrees()
    );
    assert!((refined.clearance_gain - (c - c0)).abs() < 1e-12);
    let moved = (ctx.chain.fk(&refined.joints).position - target).norm();
    assert!(
        moved <= 1e-6,
        "refined goal moved the tool point by {moved} m"
    );
    // The paper-compatible default (no tolerance) leaves the goal alone.
    let same = refine_goal(
        &ctx.chain,
        &ctx.geometry,
        &obs,
        &goal,
        &NullspaceConfig::default(),
    );
    assert_eq!(same.joints, goal);
}

/// Truth for the refinement, independent of its pitch family: the analytic IK's solutions along
/// the pitch, every `step` outwards from the goal's on each side, each the one nearest the previous
/// (the family followed continuously), until none is within the limits or the nearest jumps (the
/// null space cannot be followed further); the clearest one and its pitch change.
fn brute_force_pitch(
    ctx: &SimContext,
    obs: &Observation,
    goal: &Joints,
    tolerance: f64,
    step: f64,
) -> (f64, f64) {
    let ik = AnalyticIk::new(ctx.chain.clone()).unwrap();
    let target = ctx.chain.fk(goal).position;
    let c = |q: &Joints| clearance(&ctx.chain, &ctx.geometry, obs, q);
    let mut best = (c(goal), 0.0);
    let n = (tolerance / step).round() as i64;
    for side in [1.0, -1.0] {
        let mut previous = *goal;
        for i in 1..=n {
            let dp = side * i as f64 * step;
            let pose = pose_with_pitch(target, goal[0], pitch(goal) + dp);
            let gap = |q: &Joints| {
                (0..4)
                    .map(|k| (q[k] - previous[k]).abs())
                    .fold(0.0, f64::max)
            };
            let Some(q) = ik
                .solve_all(&pose)
                .into_iter()
                .filter(|q| ctx.chain.within_limits(q, 0.0))
                .min_by(|a, b| gap(a).total_cmp(&gap(b)))
                .filter(|q| gap(q) < 0.2)
            else {
                break;
            };
            if c(&q) > best.0 {
                best = (c(&q), dp);
            }
            previous = q;
        }
    }
    best
}

#[test]
fn nullspace_refinement_finds_a_kink_between_two_obstacles_to_a_fine_sweep() {
    // Spheres above and below the gripper: the clearest pitch is where both are equally near, a
    // kink of the minimum clearance.
    let ctx = SimContext::load(None).unwrap();
    let goal: Joints = Joints::from_array([0.3, 0.2, 0.1, -0.3]);
    let frames = ctx.chain.frames(&goal);
    let (tool, wrist) = (frames.1.translation.vector, frames.0[4].translation.vector);
    let along = wrist + (tool - wrist) * 0.6;
    let scene = common::static_scene(
        &ctx.chain,
        START,
        goal,
        vec![
            sphere(along + Vector3::new(0.0, 0.0, 0.05), 0.015, Motion::Static),
            sphere(along + Vector3::new(0.0, 0.0, -0.045), 0.01, Motion::Static),
        ],
    );
    let obs = observe(&scene);
    let cfg = NullspaceConfig::tolerance_task();
    let refined = refine_goal(&ctx.chain, &ctx.geometry, &obs, &goal, &cfg);
    let (best, best_dp) =
        brute_force_pitch(&ctx, &obs, &goal, cfg.pitch_tolerance, 0.02f64.to_radians());
    let c0 = clearance(&ctx.chain, &ctx.geometry, &obs, &goal);
    let c = clearance(&ctx.chain, &ctx.geometry, &obs, &refined.joints);
    assert!(best > c0 + 0.001, "no better pitch: {best} vs {c0}");
    assert!(
        best_dp.abs() < cfg.pitch_tolerance - 0.01,
        "the best is on the edge: {best_dp}"
    );
    assert!(c >= best - 2e-5, "refined clearance {c}, sweep best {best}");
    assert!(
        (refined.family_change - best_dp).abs() <= 0.2f64.to_radians(),
        "refined pitch change {}°, sweep {}°",
        refined.family_change.to_degrees(),
        best_dp.to_degrees()
    );
    let moved = (ctx.chain.fk(&refined.joints).position - ctx.chain.fk(&goal).position).norm();
    assert!(moved <= 1e-6, "tool point moved by {moved} m");
}

#[test]
fn nullspace_refinement_matches_a_brute_force_sweep_on_default_suite_scenes() {
    let ctx = SimContext::load(None).unwrap();
    let ik = AnalyticIk::new(ctx.chain.clone()).unwrap();
    let cfg = NullspaceConfig::tolerance_task();
    let (mut improved, mut worst) = (0, 0.0f64);
    for i in 0..30 {
        let scene = ctx.generator.generate(Suite::Static, 0, i).unwrap();
        let goal = ik.solve_one(&scene.target).joints;
        let obs = observe(&scene);
        let refined = refine_goal(&ctx.chain, &ctx.geometry, &obs, &goal, &cfg);
        let c = clearance(&ctx.chain, &ctx.geometry, &obs, &refined.joints);
        let (best, _) =
            brute_force_pitch(&ctx, &obs, &goal, cfg.pitch_tolerance, 0.1f64.to_radians());
        let moved = (ctx.chain.fk(&refined.joints).position - ctx.chain.fk(&goal).position).norm();
        assert!(moved <= 1e-6, "scene {i}: tool point moved by {moved} m");
        assert!(
            (pitch(&refined.joints) - pitch(&goal)).abs() <= cfg.pitch_tolerance + 1e-9,
            "scene {i}: pitch outside the tolerance"
        );
        assert!(ctx.chain.within_limits(&refined.joints, 0.0), "scene {i}");
        if best.is_finite() {
            worst = worst.max(best - c);
            improved += usize::from(refined.clearance_gain > 0.0);
        }
    }
    println!(
        "largest deficit to the sweep: {:.4} mm; {improved} goals improved",
        worst * 1e3
    );
    assert!(
        worst <= 1e-5,
        "refinement {worst} m short of the sweep's best"
    );
    assert!(improved >= 5, "only {improved} of 30 goals improved");
}

#[test]
fn barrier_gradient_matches_finite_differences() {
    let ctx = SimContext::load(None).unwrap();
    let (scene, goal) = pitch_scene(&ctx);
    let obs = observe(&scene);
    let b = barriers(&ctx.chain, &ctx.geometry, &obs, &goal, 0.1);
    let closest = b
        .iter()
        .min_by(|a, b| a.distance.total_cmp(&b.distance))
        .unwrap();
    let c = |q: &Joints| clearance(&ctx.chain, &ctx.geometry, &obs, q);
    assert!((closest.distance - c(&goal)).abs() < 1e-5);
    let h = 1e-4;
    for k in 0..4 {
        let (mut up, mut down) = (goal, goal);
        up[k] += h;
        down[k] -= h;
        let fd = (c(&up) - c(&down)) / (2.0 * h);
        assert!(
            (fd - closest.gradient[k]).abs() <= 2e-3 + 0.02 * fd.abs(),
            "joint {k}: finite difference {fd}, witness gradient {}",
            closest.gradient[k]
        );
    }
}

/// The certificate tests' detour: an obstacle where the end effector passes halfway along the
/// executor's path with an exact IK.
fn detour_scene(ctx: &SimContext) -> Scene {
    let empty = common::static_scene(&ctx.chain, START, GOAL, vec![]);
    let c = &ctx.generator.certifier.config;
    let ik = &ctx.generator.certifier.ik;
    let (wps, _) = plan_waypoints_with(ik, &empty, c.waypoints);
    let (path, _) = executor_path(
        empty.start,
        exact_targets(ik, &empty.start, &wps),
        &c.servo,
        c.dt,
        3.0,
    );
    let mid = ctx
        .chain
        .fk(&path_at(&path, 0.5 * path.last().unwrap().0))
        .position;
    common::static_scene(
        &ctx.chain,
        START,
        GOAL,
        vec![sphere(mid, 0.02, Motion::Static)],
    )
}

#[test]
fn planner_gets_around_an_obstacle_that_blocks_the_direct_path() {
    let ctx = SimContext::load(None).unwrap();
    let scene = detour_scene(&ctx);
    let (_, direct) = run(&ctx, &scene, Executor::Direct);
    assert!(direct.collided, "the scene is not a detour: {direct:?}");
    let (_, planned) = run(&ctx, &scene, Executor::Planned);
    assert_eq!(planned.plan_status.as_str(), "planned");
    assert!(!planned.collided, "{planned:?}");
    assert!(planned.success_5mm, "{planned:?}");
    assert_eq!(planned.replans, 0, "static scenes plan once");
    assert!(!planned.goal_in_collision);
    // `direct`'s columns are those of today's executor.
    assert_eq!(direct.executor.name(), "direct");
    assert_eq!((direct.plan_status.as_str(), direct.replans), ("none", 0));
    assert_eq!(direct.filter_active_s, 0.0);
}

#[test]
fn a_goal_inside_an_obstacle_is_reported_and_not_replaced() {
    let ctx = SimContext::load(None).unwrap();
    let wrist = ctx.chain.frames(&GOAL).0[4].translation.vector;
    let scene = common::static_scene(
        &ctx.chain,
        START,
        GOAL,
        vec![sphere(wrist, 0.03, Motion::Static)],
    );
    let (_, row) = run(&ctx, &scene, Executor::Planned);
    assert!(row.goal_in_collision);
    assert_eq!(row.plan_status.as_str(), "goal_in_collision");
    assert!(!row.success_5mm);
}

#[test]
fn filter_keeps_its_margin_against_an_obstacle_driven_into_the_arm() {
    let mut ctx = SimContext::load(None).unwrap();
    ctx.config.timeout = 2.5;
    // The arm holds its goal for the whole episode (a settled episode would end at once).
    ctx.config.servo.settle_hold = 10.0;
    let hold: Joints = Joints::from_array([0.0, -0.3, 0.4, 0.3]);
    let wrist = ctx.chain.frames(&hold).0[4].translation.vector;
    // From 15 cm to the side straight through the wrist, at 0.1 m/s.
    let scene = common::static_scene(
        &ctx.chain,
        hold,
        hold,
        vec![sphere(
            wrist + Vector3::new(0.0, 0.15, 0.0),
            0.015,
            Motion::Approach(Glide {
                to: wrist,
                start: 0.2,
                duration: 1.5,
            }),
        )],
    );
    let (_, direct) = run(&ctx, &scene, Executor::Direct);
    assert!(
        direct.collided,
        "the obstacle must hit a held arm: {direct:?}"
    );
    let (r, filtered) = run(&ctx, &scene, Executor::Filtered);
    let margin_mm = ctx.config.executor.filter.margin * 1000.0;
    assert!(!filtered.collided, "{filtered:?}");
    assert!(filtered.filter_active_s > 0.0);
    // The physical arm lags the filtered set-point by the servo's tracking error (< 1 mm).
    assert!(
        r.min_clearance_mm >= margin_mm - 1.0,
        "minimum clearance {} mm below the {margin_mm} mm margin",
        r.min_clearance_mm
    );
}

#[test]
fn executors_are_identical_for_any_thread_count() {
    let mut ctx = SimContext::load(None).unwrap();
    ctx.config.timeout = 1.0;
    ctx.config.executor.kind = Executor::PlannedFiltered;
    let scenes: Vec<Scene> = (0..4)
        .map(|i| ctx.generator.generate(Suite::Dynamic, 7, i).unwrap())
        .collect();
    let ik = AnalyticIk::new(ctx.chain.clone()).unwrap();
    let sol = solve_scenes(&ik, &ctx.exact, &scenes, ctx.config.waypoints).unwrap();
    let run_with = |threads: usize| {
        let pool = iknet_bench::util::pool::pool(Some(threads)).unwrap();
        run_scenes(
            &ctx.template,
            &ctx.exact,
            &scenes,
            &sol,
            &ctx.config,
            &pool,
            &|| {},
        )
        .unwrap()
    };
    let mut outputs = Vec::new();
    for threads in [1, 2] {
        let res = run_with(threads);
        let rows: Vec<SceneRow> = scenes
            .iter()
            .zip(&res)
            .map(|(s, r)| {
                let mut row = SceneRow::new(s, "analytic", r, ctx.config.dt, ctx.config.waypoints);
                // Wall-clock, the one column that may differ.
                row.plan_time_ms = 0.0;
                row
            })
            .collect();
        outputs.push(rows);
    }
    assert_eq!(outputs[0], outputs[1]);
    assert!(outputs[0]
        .iter()
        .all(|r| r.executor.name() == "planned+filtered"));
}

/// The scene run with a recorded trace (`run` without one): result and trace.
fn run_traced(ctx: &SimContext, scene: &Scene, executor: Executor) -> (SceneResult, Trace) {
    let mut cfg = ctx.config.clone();
    cfg.executor.kind = executor;
    let ik = AnalyticIk::new(ctx.chain.clone()).unwrap();
    let sol = solve_scenes(&ik, &ctx.exact, std::slice::from_ref(scene), cfg.waypoints).unwrap();
    let mut trace = Trace::default();
    let r = run_episode(
        &ctx.template,
        &ctx.exact,
        scene,
        &sol[0],
        &cfg,
        Some(&mut trace),
    )
    .unwrap();
    (r, trace)
}

/// The render's planned-path strokes and filter markers, by their colours (plotters writes
/// `#RRGGBB`): dashes are stroked in the plan colour, markers are circles filled in the filter
/// colour (the legend's swatches are filled rectangles, not counted).
fn overlay_elements(svg: &str) -> (usize, usize) {
    let plan = svg
        .lines()
        .filter(|l| l.contains("stroke=\"#54278F\""))
        .count();
    let marks = svg
        .lines()
        .filter(|l| l.starts_with("<circle") && l.contains("fill=\"#C800A0\""))
        .count();
    (plan, marks)
}

#[test]
fn renders_show_the_planned_path_and_the_filter_only_when_the_executor_has_them() {
    let ctx = SimContext::load(None).unwrap();
    let scene = detour_scene(&ctx);
    let dir = tempfile::tempdir().unwrap();
    let mut elements = Vec::new();
    for executor in [Executor::PlannedFiltered, Executor::Direct] {
        let (r, trace) = run_traced(&ctx, &scene, executor);
        assert_eq!(trace.filter_active.len(), trace.times.len());
        let out = dir.path().join(format!("{}.svg", executor.name()));
        scene_render::render_episode(&out, &ctx, &scene, &trace, &r).unwrap();
        let svg = std::fs::read_to_string(&out).unwrap();
        elements.push((
            overlay_elements(&svg),
            svg.contains("planned path"),
            svg.contains("filter active"),
            trace,
        ));
    }
    let ((plan, marks), plan_legend, filter_legend, trace) = &elements[0];
    // A static scene plans once; the plan ends on the solver's goal.
    assert_eq!(trace.plans.len(), 1);
    assert_eq!(trace.plans[0].time, 0.0);
    assert_eq!(trace.plans[0].joints[0], scene.start);
    let active = trace.filter_active.iter().filter(|a| **a).count();
    assert!(active > 0, "the filter never acted on the detour");
    assert!(*plan > 0 && *plan_legend, "no planned path drawn");
    // Every active step is marked in the top and the side view.
    assert_eq!(*marks, 2 * active);
    assert!(*filter_legend);
    let ((plan, marks), plan_legend, filter_legend, trace) = &elements[1];
    assert!(trace.plans.is_empty() && trace.filter_active.iter().all(|a| !a));
    assert_eq!(
        (*plan, *marks, *plan_legend, *filter_legend),
        (0, 0, false, false)
    );
}

#[test]
fn recording_a_trace_changes_no_result() {
    let mut ctx = SimContext::load(None).unwrap();
    ctx.config.timeout = 1.5;
    let mut scenes = vec![detour_scene(&ctx)];
    scenes.extend((0..3).map(|i| ctx.generator.generate(Suite::Dynamic, 0, i).unwrap()));
    for scene in &scenes {
        for executor in Executor::ALL {
            let (_, mut untraced) = run(&ctx, scene, executor);
            let (r, trace) = run_traced(&ctx, scene, executor);
            assert_eq!(trace.joints.len(), r.steps + 1);
            let mut traced =
                SceneRow::new(scene, "analytic", &r, ctx.config.dt, ctx.config.waypoints);
            // Wall-clock, the one column that may differ; compared as the CSV writes them (NaN
            // columns are equal there).
            (untraced.plan_time_ms, traced.plan_time_ms) = (0.0, 0.0);
            assert_eq!(
                csv_rows::named_fields(&untraced).unwrap(),
                csv_rows::named_fields(&traced).unwrap(),
                "{} scene {}",
                executor.name(),
                scene.index
            );
        }
    }
}
