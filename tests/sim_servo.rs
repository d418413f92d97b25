//! Servo tracking under gravity, for every shipped arm: an unobstructed arm commanded to hold a
//! configuration settles within 1 mrad on every joint. The configurations: the zero
//! configuration (clamped into the limits; the OpenManipulator-X's and UR5's stretch the arm
//! horizontally, the largest gravity load), the middle of the ranges, and seeded draws free of
//! self-collision.
mod common;

use iknet_bench::kinematics::Joints;
use iknet_bench::sim::{measure::EventCollector, SimContext, SimWorld};
use rand::{Rng, SeedableRng};

fn configurations(ctx: &SimContext) -> Vec<Joints> {
    let c = &ctx.chain;
    let mut out = vec![
        c.clamp(&c.zeros()),
        c.lower.zip_map(&c.upper, |l, u| 0.5 * (l + u)),
    ];
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(3);
    while out.len() < 5 {
        let q = Joints::from_fn(c.dof(), |k| rng.random_range(c.lower[k]..=c.upper[k]));
        let poses = ctx.geometry.shape_poses(c, &q);
        let above_table = poses.iter().all(|p| p.translation.z > 0.0);
        if above_table && ctx.geometry.self_clearance(&poses) > 0.005 {
            out.push(q);
        }
    }
    out
}

/// The worst steady-state error (rad) over the configurations, after 1.5 s of holding each.
fn worst_hold_error(ctx: &SimContext) -> f64 {
    let dt = ctx.config.dt;
    let mut worst: f64 = 0.0;
    for q in configurations(ctx) {
        let scene = common::obstacle_free_scene(q);
        let mut w = SimWorld::build(&ctx.template, &scene, dt).unwrap();
        let ev = EventCollector::default();
        let still = ctx.chain.zeros();
        for _ in 0..(1.5 / dt) as usize {
            w.command(&q, &still, &ctx.config.servo);
            w.step(&ev);
        }
        let (qs, v) = w.joint_state();
        let err = (0..q.len())
            .map(|k| (qs[k] - q[k]).abs())
            .fold(0.0, f64::max);
        println!(
            "  q = {q:?}: steady-state error {:.4} mrad, |v| max {:.2e}",
            err * 1e3,
            v.iter().map(|x| x.abs()).fold(0.0, f64::max)
        );
        worst = worst.max(err);
    }
    worst
}

#[test]
fn every_arm_holds_its_targets_under_gravity_within_1_mrad() {
    for name in ["omx", "so101", "ur5", "panda"] {
        let ctx = common::shipped_context(name);
        println!(
            "{name}: K = {:?} N·m/rad, D = {:?} N·m·s/rad",
            ctx.config.servo.stiffness, ctx.config.servo.damping
        );
        let worst = worst_hold_error(&ctx);
        println!("{name}: worst error {:.4} mrad", worst * 1e3);
        assert!(
            worst <= 1e-3,
            "{name}: steady-state error {worst} rad > 1 mrad"
        );
    }
}
