//! The `nullspace` executor on the UR5: the goal becomes the branch of the solver's pose whose
//! approach is clearest. Checked against an independent enumeration of the pose's answers
//! (seeded multi-start Newton with the Jacobian's pseudo-inverse, not the closed form) scored
//! along finer segments.
mod common;
use iknet_bench::kinematics::{ArmChain, Joints};
use iknet_bench::sim::executor::branches::{approach_clearance, Approach};
use iknet_bench::sim::executor::nullspace::{refine, NullspaceConfig};
use iknet_bench::sim::executor::Observation;
use iknet_bench::sim::scenes::motion::Motion;
use iknet_bench::sim::{Obstacle, ObstacleShape, Scene, SimContext};
use nalgebra::{DMatrix, Vector3};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::f64::consts::PI;

const START: [f64; 6] = [0.0, -1.57, 1.57, -1.57, -1.57, 0.0];
const GOAL: [f64; 6] = [0.5, -1.2, 1.5, -1.8, -1.57, 0.3];

/// A sphere 16 cm behind the goal's shoulder (−x of the origin of joint 2), beside which the
/// approach passes; the branches with the shoulder turned the other way keep clear of it.
fn shoulder_scene(ctx: &SimContext, goal: &Joints) -> Scene {
    let shoulder = ctx.chain.frames(goal).0[1].translation.vector;
    common::static_scene(
        &ctx.chain,
        Joints::from_slice(&START),
        *goal,
        vec![Obstacle {
            shape: ObstacleShape::Sphere { radius: 0.05 },
            base: shoulder - Vector3::new(0.16, 0.0, 0.0),
            motion: Motion::Static,
        }],
    )
}

/// The approach from `from` with no span limit.
fn approach(from: Joints) -> Approach {
    Approach {
        from,
        max_span: f64::INFINITY,
    }
}

/// `q` with every angle wrapped into (−π, π] (UR joints span ±2π: one branch, two angles).
fn wrapped(q: &Joints) -> Joints {
    Joints::from_fn(q.len(), |k| {
        let w = q[k].rem_euclid(2.0 * PI);
        if w > PI {
            w - 2.0 * PI
        } else {
            w
        }
    })
}

fn same_branch(a: &Joints, b: &Joints) -> bool {
    let (a, b) = (wrapped(a), wrapped(b));
    (0..a.len()).all(|k| {
        let d = (a[k] - b[k]).abs();
        d.min(2.0 * PI - d) <= 1e-6
    })
}

/// Every answer to FK(`goal`) that 400 seeded random starts converge to, one per branch.
fn answers(chain: &ArmChain, goal: &Joints) -> Vec<Joints> {
    let target = chain.tool_and_jacobian(goal).0;
    let mut rng = ChaCha8Rng::seed_from_u64(7);
    let mut found: Vec<Joints> = vec![];
    for _ in 0..400 {
        let mut q = Joints::from_fn(6, |_| rng.random_range(-PI..PI));
        for _ in 0..100 {
            let (tool, j) = chain.tool_and_jacobian(&q);
            let e = common::pose_twist_error(&target, &tool);
            if e.norm() <= 1e-12 {
                break;
            }
            let j = DMatrix::from_iterator(6, 6, j.iter().copied());
            let Ok(dq) = j.pseudo_inverse(1e-9).map(|p| p * e) else {
                break;
            };
            let scale = (0.5 / dq.amax()).min(1.0);
            for k in 0..6 {
                q[k] += scale * dq[k];
            }
        }
        let tool = chain.tool_and_jacobian(&q).0;
        if common::pose_twist_error(&target, &tool).norm() <= 1e-10
            && !found.iter().any(|f| same_branch(f, &q))
        {
            found.push(wrapped(&q));
        }
    }
    found
}

/// The segment's smallest clearance sampled ten times finer than the executor samples it.
fn fine_approach(ctx: &SimContext, obs: &Observation, from: &Joints, to: &Joints) -> f64 {
    let span = (0..6).fold(0.0f64, |m, k| m.max((to[k] - from[k]).abs()));
    let steps = (span / 0.002).ceil() as usize;
    (0..=steps)
        .map(|i| {
            let q = from.zip_map(to, |a, b| a + (b - a) * i as f64 / steps as f64);
            iknet_bench::sim::executor::filter::clearance(&ctx.chain, &ctx.geometry, obs, &q)
        })
        .fold(f64::INFINITY, f64::min)
}

#[test]
fn the_chosen_branch_has_the_clearest_approach_of_an_independent_enumeration() {
    let ctx = common::shipped_context("ur5");
    let goal = Joints::from_slice(&GOAL);
    let start = Joints::from_slice(&START);
    let scene = shoulder_scene(&ctx, &goal);
    let obs = common::observe(&scene);
    let all = answers(&ctx.chain, &goal);
    assert_eq!(all.len(), 8, "a regular UR5 pose has eight branches");
    let cfg = NullspaceConfig::default();
    let r = refine(
        &ctx.chain,
        &ctx.geometry,
        &obs,
        &ctx.exact,
        &approach(start),
        &goal,
        &cfg,
    );
    // Branches a joint-space turn moves outside the limits are not candidates; the UR5's ±2π
    // keeps every branch in reach, each in one or two representatives.
    let own = fine_approach(&ctx, &obs, &start, &goal);
    let scores: Vec<f64> = all
        .iter()
        .map(|q| {
            let q = ctx.chain.clamp(q);
            let self_ok = approach_clearance(&ctx.chain, &ctx.geometry, &obs, &start, &q);
            if self_ok == f64::NEG_INFINITY {
                f64::NEG_INFINITY
            } else {
                fine_approach(&ctx, &obs, &start, &q)
            }
        })
        .collect();
    let best = scores.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    assert!(
        own > 0.0 && best > own + cfg.branch_margin + 0.005,
        "the scene has a clearer branch: own {own}, best {best}"
    );
    assert!(
        all.iter().any(|q| same_branch(q, &r.joints)),
        "the goal became one of the pose's answers"
    );
    let chosen = fine_approach(&ctx, &obs, &start, &r.joints);
    // The executor samples every 0.02 rad: its minimum can miss the true one by a little.
    assert!(
        chosen >= best - 1e-3,
        "chosen approach {chosen}, independent best {best}"
    );
    let (want, got) = (ctx.chain.fk(&goal), ctx.chain.fk(&r.joints));
    assert!((want.position - got.position).norm() <= 1e-9);
    assert!(want.orientation.angle_to(&got.orientation) <= 1e-9);
    println!(
        "ur5 branch choice: approach clearance {:.1} → {:.1} mm (independent best {:.1} mm over {} branches), largest joint change {:.0}°",
        own * 1e3,
        chosen * 1e3,
        best * 1e3,
        all.len(),
        r.family_change.to_degrees()
    );
}

#[test]
fn without_an_obstacle_with_branch_choice_off_or_out_of_reach_the_goal_stays() {
    let ctx = common::shipped_context("ur5");
    let goal = Joints::from_slice(&GOAL);
    let start = Joints::from_slice(&START);
    let empty = common::static_scene(&ctx.chain, start, goal, vec![]);
    let cfg = NullspaceConfig::default();
    let r = refine(
        &ctx.chain,
        &ctx.geometry,
        &common::observe(&empty),
        &ctx.exact,
        &approach(start),
        &goal,
        &cfg,
    );
    assert_eq!((r.joints, r.family_change), (goal, 0.0));
    let off = NullspaceConfig {
        branch_margin: -1.0,
        ..cfg
    };
    let scene = shoulder_scene(&ctx, &goal);
    let r = refine(
        &ctx.chain,
        &ctx.geometry,
        &common::observe(&scene),
        &ctx.exact,
        &approach(start),
        &goal,
        &off,
    );
    assert_eq!((r.joints, r.family_change), (goal, 0.0));
    // A span that admits only the goal's own branch (the clearer ones turn the shoulder by half
    // a turn) leaves it too.
    let own_span = (0..6).fold(0.0f64, |m, k| m.max((goal[k] - start[k]).abs()));
    let short = Approach {
        from: start,
        max_span: own_span + 0.1,
    };
    let r = refine(
        &ctx.chain,
        &ctx.geometry,
        &common::observe(&scene),
        &ctx.exact,
        &short,
        &goal,
        &cfg,
    );
    assert_eq!((r.joints, r.family_change), (goal, 0.0));
}
