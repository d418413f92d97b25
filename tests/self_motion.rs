//! The `nullspace` executor on the 7-joint Panda: the goal moves along its self-motion with the
//! full pose kept. Checked against an independent sweep of the same curve: the null-space
//! direction from an eigen-decomposition of JᵀJ (not the cofactors the family uses), integrated by arc length with
//! minimum-norm pose corrections on all seven joints (not Newton on six with the driver fixed).
mod common;
use iknet_bench::kinematics::{ArmChain, Joints};
use iknet_bench::sim::executor::filter::clearance;
use iknet_bench::sim::executor::nullspace::{refine_goal, NullspaceConfig};
use iknet_bench::sim::executor::self_motion::SelfMotion;
use iknet_bench::sim::{Obstacle, ObstacleShape, Scene, SimContext};
use nalgebra::{DMatrix, DVector, Isometry3};

const START: [f64; 7] = [0.0, -0.3, 0.0, -2.2, 0.0, 1.9, 0.8];
const GOAL: [f64; 7] = [0.3, -0.4, 0.2, -2.0, 0.1, 1.8, 0.6];

/// The unit null vector of the 6×7 Jacobian at `q` (the eigenvector of JᵀJ with the smallest
/// eigenvalue), signed so that its largest component is positive.
fn null_direction(chain: &ArmChain, q: &Joints) -> DVector<f64> {
    let (_, j) = chain.tool_and_jacobian(q);
    let j = DMatrix::from_iterator(6, 7, j.iter().copied());
    let eig = (j.transpose() * &j).symmetric_eigen();
    let k = (0..7)
        .min_by(|&a, &b| eig.eigenvalues[a].total_cmp(&eig.eigenvalues[b]))
        .unwrap();
    let n = eig.eigenvectors.column(k).into_owned();
    let big = n.iamax();
    if n[big] < 0.0 {
        -n
    } else {
        n
    }
}

/// A sphere 14 cm from the goal's elbow (the origin of joint 4) in the direction the
/// self-motion swings it: one way along the family brings the elbow closer, the other clears it.
fn elbow_scene(ctx: &SimContext, goal: &Joints) -> Scene {
    let n = null_direction(&ctx.chain, goal);
    let elbow = |s: f64| {
        let q = Joints::from_fn(7, |k| goal[k] + s * n[k]);
        ctx.chain.frames(&q).0[3].translation.vector
    };
    let swing = (elbow(1e-4) - elbow(-1e-4)).normalize();
    common::static_scene(
        &ctx.chain,
        Joints::from_slice(&START),
        *goal,
        vec![Obstacle {
            shape: ObstacleShape::Sphere { radius: 0.03 },
            base: elbow(0.0) + 0.14 * swing,
            motion: iknet_bench::sim::scenes::motion::Motion::Static,
        }],
    )
}

/// Minimum-norm corrections q += J⁺e on all joints until the pose is held to 1e-11.
fn correct(chain: &ArmChain, q: &mut Joints, target: &Isometry3<f64>) {
    for _ in 0..30 {
        let (tool, j) = chain.tool_and_jacobian(q);
        let e = common::pose_twist_error(target, &tool);
        if e.norm() <= 1e-11 {
            return;
        }
        let j = DMatrix::from_iterator(6, 7, j.iter().copied());
        let dq = j.pseudo_inverse(1e-12).unwrap() * e;
        for k in 0..7 {
            q[k] += dq[k];
        }
    }
}

/// The self-motion swept from `goal` in one direction of joint `driver` by arc-length steps,
/// until the driver has moved `range` or a joint leaves its limits: (driver offset, joints).
fn sweep(
    chain: &ArmChain,
    goal: &Joints,
    driver: usize,
    sign: f64,
    range: f64,
) -> Vec<(f64, Joints)> {
    let target = chain.tool_and_jacobian(goal).0;
    let mut q = *goal;
    let mut out = vec![];
    loop {
        let mut n = null_direction(chain, &q);
        if n[driver] * sign < 0.0 {
            n = -n;
        }
        for i in 0..7 {
            q[i] += 0.002 * n[i];
        }
        correct(chain, &mut q, &target);
        let offset = q[driver] - goal[driver];
        if offset.abs() > range || !chain.within_limits(&q, 0.0) {
            return out;
        }
        out.push((offset, q));
    }
}

#[test]
fn the_refined_goal_keeps_the_pose_and_is_the_clearest_of_an_independent_sweep() {
    let ctx = common::shipped_context("panda");
    let goal = Joints::from_slice(&GOAL);
    let scene = elbow_scene(&ctx, &goal);
    let obs = common::observe(&scene);
    let cfg = NullspaceConfig::default();
    let family = SelfMotion::through(&ctx.chain, &goal).expect("a regular goal");
    let d = family.driver();
    let mut swept: Vec<(f64, Joints)> = sweep(&ctx.chain, &goal, d, -1.0, cfg.self_motion_range);
    swept.extend(sweep(&ctx.chain, &goal, d, 1.0, cfg.self_motion_range));
    assert!(
        swept.len() > 100,
        "the sweep covers the range ({} points)",
        swept.len()
    );
    // The same curve: the family's member at each swept offset is the swept configuration.
    for (offset, q) in swept.iter().step_by(20) {
        let member = family
            .at(*offset)
            .expect("within the limits where the sweep is");
        let gap = (0..7).fold(0.0f64, |m, k| m.max((member[k] - q[k]).abs()));
        assert!(
            gap <= 1e-7,
            "offset {offset}: the family is {gap} rad off the sweep"
        );
    }
    let c0 = clearance(&ctx.chain, &ctx.geometry, &obs, &goal);
    let best = swept
        .iter()
        .map(|(o, q)| (clearance(&ctx.chain, &ctx.geometry, &obs, q), *o))
        .fold((c0, 0.0), |b, x| if x.0 > b.0 { x } else { b });
    assert!(
        c0 > 0.0 && best.0 > c0 + 0.005,
        "the scene has a clearer member: {best:?} vs {c0}"
    );
    let refined = refine_goal(&ctx.chain, &ctx.geometry, &obs, &goal, &cfg);
    let c = clearance(&ctx.chain, &ctx.geometry, &obs, &refined.joints);
    assert!(
        c >= best.0 - 2e-4,
        "refined clearance {c}, swept best {best:?}"
    );
    assert!((refined.clearance_gain - (c - c0)).abs() < 1e-12);
    assert!((refined.family_change - (refined.joints[d] - goal[d])).abs() < 1e-15);
    let (want, got) = (ctx.chain.fk(&goal), ctx.chain.fk(&refined.joints));
    assert!((want.position - got.position).norm() <= 1e-9);
    assert!(want.orientation.angle_to(&got.orientation) <= 1e-8);
    println!(
        "panda self-motion: clearance {:.1} → {:.1} mm (sweep best {:.1} mm), driver joint {} moved {:.1}°",
        c0 * 1e3,
        c * 1e3,
        best.0 * 1e3,
        d + 1,
        refined.family_change.to_degrees()
    );
}

#[test]
fn without_a_range_or_an_obstacle_the_goal_is_left_as_given() {
    let ctx = common::shipped_context("panda");
    let goal = Joints::from_slice(&GOAL);
    let scene = elbow_scene(&ctx, &goal);
    let off = NullspaceConfig {
        self_motion_range: 0.0,
        ..NullspaceConfig::default()
    };
    let r = refine_goal(
        &ctx.chain,
        &ctx.geometry,
        &common::observe(&scene),
        &goal,
        &off,
    );
    assert_eq!((r.joints, r.family_change), (goal, 0.0));
    let empty = common::static_scene(&ctx.chain, Joints::from_slice(&START), goal, vec![]);
    let r = refine_goal(
        &ctx.chain,
        &ctx.geometry,
        &common::observe(&empty),
        &goal,
        &NullspaceConfig::default(),
    );
    assert_eq!((r.joints, r.family_change), (goal, 0.0));
}
