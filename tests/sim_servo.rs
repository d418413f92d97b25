//! Servo tracking under gravity: an unobstructed arm commanded to hold a configuration settles
//! within 1 mrad on every joint (the configurations put the largest gravity loads on joints 2–4).
mod common;

use iknet_bench::sim::{measure::EventCollector, SimContext, SimWorld};

#[test]
fn servo_holds_targets_under_gravity_within_1_mrad() {
    let ctx = SimContext::load(None).unwrap();
    let dt = ctx.config.dt;
    let mut worst: f64 = 0.0;
    for q in [
        [0.0, 1.2, -0.6, -0.4],
        [0.7, -1.0, 0.3, 1.2],
        [-1.5, 0.5, 0.5, 0.5],
        [0.0, 0.0, 0.0, 0.0],
    ] {
        let scene = common::obstacle_free_scene(q);
        let mut w = SimWorld::build(&ctx.template, &scene, dt).unwrap();
        let ev = EventCollector::default();
        for _ in 0..(1.5 / dt) as usize {
            w.command(&q, &[0.0; 4], &ctx.config.servo);
            w.step(&ev);
        }
        let (qs, v) = w.joint_state();
        let err = (0..4).map(|k| (qs[k] - q[k]).abs()).fold(0.0, f64::max);
        println!(
            "q = {q:?}: steady-state error {:.4} mrad, |v| max {:.2e}",
            err * 1e3,
            v.iter().map(|x| x.abs()).fold(0.0, f64::max)
        );
        worst = worst.max(err);
    }
    println!(
        "servo gains K = {:?} N·m/rad, D = {:?} N·m·s/rad; worst error {:.4} mrad",
        ctx.config.servo.stiffness,
        ctx.config.servo.damping,
        worst * 1e3
    );
    assert!(worst <= 1e-3, "steady-state error {worst} rad > 1 mrad");
}
