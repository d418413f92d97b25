//! Feasibility certificates on hand-built scenes with known answers, and the certificates of the
//! generated suites (every default-suite scene feasible, strata consistent with the rule).
mod common;
use iknet_bench::kinematics::Joints;
use iknet_bench::sim::scenes::motion::Motion;
use iknet_bench::sim::scenes::timed_clearance::ClearanceProbe;
use iknet_bench::sim::scenes::waypoints::{
    exact_targets, executor_path, path_at, plan_waypoints_with,
};
use iknet_bench::sim::{
    scene_unreachable_waypoints, Obstacle, ObstacleShape, ReferencePath, Scene, SimContext,
    Stratum, Suite,
};
use nalgebra::Vector3;

const START: Joints = Joints::from_array([-0.8, -0.3, 0.4, 0.3]);
const GOAL: Joints = Joints::from_array([0.8, -0.3, 0.4, 0.3]);

fn scene(ctx: &SimContext, obstacles: Vec<Obstacle>) -> Scene {
    common::static_scene(&ctx.chain, START, GOAL, obstacles)
}

fn sphere(at: Vector3<f64>, radius: f64) -> Obstacle {
    Obstacle {
        shape: ObstacleShape::Sphere { radius },
        base: at,
        motion: Motion::Static,
    }
}

/// Where the end effector is halfway through the executor's path with an exact IK.
fn executor_midpoint(ctx: &SimContext, s: &Scene) -> Vector3<f64> {
    let c = &ctx.generator.certifier.config;
    let ik = &ctx.generator.certifier.ik;
    let (wps, _) = plan_waypoints_with(ik, s, c.waypoints);
    let (path, arrives) = executor_path(
        s.start,
        exact_targets(ik, &s.start, &wps),
        &c.servo,
        c.dt,
        3.0,
    );
    assert!(arrives);
    let t_mid = 0.5 * path.last().unwrap().0;
    ctx.chain.fk(&path_at(&path, t_mid)).position
}

#[test]
fn empty_scene_is_straight() {
    let ctx = SimContext::load(None).unwrap();
    let c = ctx.generator.certifier.certify(&scene(&ctx, vec![]), 1);
    assert!(c.feasible && c.straight_path_free, "{c:?}");
    assert_eq!(c.reference_path, ReferencePath::Straight);
    assert_eq!(c.stratum, Stratum::Straight);
    assert_eq!(c.goal_clearance_mm, f64::INFINITY);
}

#[test]
fn goal_inside_an_obstacle_is_infeasible() {
    let ctx = SimContext::load(None).unwrap();
    // Around the wrist (joint 4): every branch of a pose puts the wrist at the same point. (A
    // sphere around the tool point can sit between the open fingers without touching them.)
    let wrist = ctx.chain.frames(&GOAL).0[4].translation.vector;
    let c = ctx
        .generator
        .certifier
        .certify(&scene(&ctx, vec![sphere(wrist, 0.03)]), 1);
    assert!(!c.feasible, "{c:?}");
    assert!(c.goal_clearance_mm < 0.0, "{c:?}");
    assert_eq!(c.stratum, Stratum::Infeasible);
    assert_eq!(c.reference_path, ReferencePath::None);
}

#[test]
fn obstacle_only_on_the_straight_path_is_a_detour() {
    let ctx = SimContext::load(None).unwrap();
    let empty = scene(&ctx, vec![]);
    let s = scene(&ctx, vec![sphere(executor_midpoint(&ctx, &empty), 0.02)]);
    let c = ctx.generator.certifier.certify(&s, 1);
    assert!(c.feasible, "{c:?}");
    assert!(!c.straight_path_free, "{c:?}");
    assert_eq!(c.reference_path, ReferencePath::Planned);
    assert!(c.goal_clearance_mm >= 10.0, "{c:?}");
    assert_eq!(c.stratum, Stratum::Detour, "{c:?}");
}

#[test]
fn an_obstacle_appearing_on_the_arm_blocks_the_straight_path() {
    // Appearance is a discontinuity no speed bound covers: it must be checked at its instant.
    let ctx = SimContext::load(None).unwrap();
    let empty = scene(&ctx, vec![]);
    let mid = executor_midpoint(&ctx, &empty);
    let appearing = Obstacle {
        motion: Motion::Appear { at: 0.2 },
        ..sphere(mid, 0.02)
    };
    let s = scene(&ctx, vec![appearing]);
    let c = ctx.generator.certifier.certify(&s, 1);
    assert!(!c.straight_path_free, "{c:?}");
    // The same obstacle appearing after the arm has passed does not.
    let late = Obstacle {
        motion: Motion::Appear { at: 2.5 },
        ..sphere(mid, 0.02)
    };
    let c = ctx.generator.certifier.certify(&scene(&ctx, vec![late]), 1);
    assert!(c.straight_path_free, "{c:?}");
}

#[test]
fn continuous_path_check_agrees_with_dense_sampling() {
    let ctx = SimContext::load(None).unwrap();
    let empty = scene(&ctx, vec![]);
    let mid = executor_midpoint(&ctx, &empty);
    let s = scene(&ctx, vec![sphere(mid + Vector3::new(0.0, 0.0, 0.05), 0.02)]);
    let probe = ClearanceProbe::new(&ctx.chain, &ctx.geometry, &s);
    let c = &ctx.generator.certifier.config;
    let ik = &ctx.generator.certifier.ik;
    let (wps, _) = plan_waypoints_with(ik, &s, c.waypoints);
    let (path, _) = executor_path(
        s.start,
        exact_targets(ik, &s.start, &wps),
        &c.servo,
        c.dt,
        3.0,
    );
    let fast = probe.path_min_clearance(&path, 0.05, f64::NEG_INFINITY);
    let end = path.last().unwrap().0;
    let dense = (0..=20_000)
        .map(|i| {
            let t = end * i as f64 / 20_000.0;
            probe.clearance(&path_at(&path, t), t)
        })
        .fold(f64::INFINITY, f64::min);
    // The advancing check samples at ≤ 1 mm of link motion where clearance is near its minimum.
    assert!(
        fast >= dense - 1e-9,
        "fast {fast} below the dense minimum {dense}"
    );
    assert!(fast - dense < 0.001, "fast {fast} vs dense {dense}");
}

#[test]
fn default_suites_are_feasible_with_consistent_strata_and_reachable_waypoints() {
    let ctx = SimContext::load(None).unwrap();
    for suite in Suite::ALL {
        let mut strata = std::collections::BTreeMap::new();
        let mut unreachable = 0;
        let n = 40;
        for i in 0..n {
            let s = ctx.generator.generate(suite, 3, i).unwrap();
            let c = &s.certificate;
            *strata.entry(c.stratum.as_str()).or_insert(0) += 1;
            unreachable += scene_unreachable_waypoints(&ctx.exact, &s, ctx.config.waypoints);
            // The stratum rule.
            let expected = if !c.feasible {
                Stratum::Infeasible
            } else if c.reference_clearance_mm < 20.0 {
                Stratum::Narrow
            } else if c.straight_path_free {
                Stratum::Straight
            } else {
                Stratum::Detour
            };
            assert_eq!(c.stratum, expected, "{} #{i}: {c:?}", suite.name());
            assert_eq!(
                c.feasible,
                c.goal_clearance_mm >= 10.0 && c.reference_path != ReferencePath::None
            );
            if suite.feasible_only() {
                assert!(c.feasible, "{} #{i}: {c:?}", suite.name());
                assert!(c.reference_clearance_mm >= 5.0);
            } else {
                assert_eq!(c.redraws, 0);
            }
        }
        println!(
            "{}: strata {strata:?}, unreachable waypoints {unreachable}",
            suite.name()
        );
        if suite.feasible_only() {
            assert_eq!(unreachable, 0, "{}", suite.name());
        }
    }
}
