//! Contacts a physicist would accept: the arm driven at full servo torque into a static box stops
//! at its surface (penetration ≤ 2 mm, from parry's exact query and from rapier's manifold) and
//! the box pushes back with the force the servo can produce: torque limit / lever arm, ±20 %.
//!
//! joint1 (base yaw, vertical axis) does the pushing: gravity has no moment about its axis and the
//! other joints' servos only hold the arm's shape, so at rest the contact's moment about the axis
//! equals joint1's torque limit exactly. The lever arm is the moment arm of the contact normal about
//! the axis, taken at the impulse-weighted contact point that rapier reports.
mod common;

use iknet_bench::sim::arm::Owner;
use iknet_bench::sim::measure::{ClearanceMeter, EventCollector};
use iknet_bench::sim::scenes::motion::Motion;
use iknet_bench::sim::scenes::scene::{Obstacle, ObstacleShape};
use iknet_bench::sim::{SimContext, SimWorld};
use nalgebra::Vector3;
use rapier3d::prelude::*;

/// Pushes joint1 towards +1 rad (the box is in the way at ≈ +0.2 rad) and measures the contact
/// once the arm has come to rest against the box.
#[test]
fn full_torque_into_a_static_box_penetrates_le_2mm_with_force_torque_over_lever() {
    let ctx = SimContext::load(None).unwrap();
    let dt = ctx.config.dt;
    // The servo limit as the URDF states it (effort of joint1), not a copy of the number.
    let tau = ctx.chain.max_effort[0];
    assert!(
        (tau - 4.1).abs() < 1e-9,
        "URDF effort limit of joint1: {tau}"
    );
    let start = [0.0, 0.0, 0.0, 0.0];
    let mut scene = common::obstacle_free_scene(start);
    // At q = 0 the forearm runs horizontally at z ≈ 0.2 m; the box's −y face is 45 mm beside it.
    scene.obstacles.push(Obstacle {
        shape: ObstacleShape::Box {
            half_extents: [0.02, 0.02, 0.04],
        },
        base: Vector3::new(0.13, 0.065, 0.205),
        motion: Motion::Static,
    });
    let mut w = SimWorld::build(&ctx.template, &scene, dt).unwrap();
    let ev = EventCollector::default();
    let mut clearance = ClearanceMeter::new(&w);
    let push = [1.0, 0.0, 0.0, 0.0];
    let mut worst_pen: f64 = 0.0;
    let steps = (1.5 / dt) as usize;
    for i in 0..steps {
        w.command(&push, &[0.0; 4], &ctx.config.servo);
        w.place_obstacles(&scene, (i + 1) as f64 * dt);
        w.step(&ev);
        if let Some((d, _, _)) = clearance.measure(&w) {
            worst_pen = worst_pen.max(-d);
        }
    }
    let (q, v) = w.joint_state();
    println!("at rest: q = {q:?}, v = {v:?}");
    assert!(
        q[0] > 0.05 && q[0] < 0.5,
        "joint1 did not stop at the box: {q:?}"
    );
    assert!(v[0].abs() < 0.01, "joint1 still moving: {v:?}");

    // Normal impulses, their world points and the moment about joint1's axis (the world z axis
    // through the base: the base link sits at the origin).
    let box_handle = w.obstacles[0].collider;
    let mut force = Vector3::zeros();
    let mut weighted_point = Vector3::zeros();
    let mut total = 0.0;
    let mut deepest: f64 = 0.0;
    for &(h, owner) in &w.owners {
        if !matches!(owner, Owner::Link(_)) {
            continue;
        }
        let Some(pair) = w.narrow_phase.contact_pair(h, box_handle) else {
            continue;
        };
        let c1 = &w.colliders[pair.collider1];
        for m in pair.solver_manifolds() {
            let n = m.data.normal;
            let n = Vector3::new(n.x as f64, n.y as f64, n.z as f64);
            for p in &m.points {
                let imp = p.data.impulse as f64;
                let wp = c1.position() * p.local_p1;
                let wp = Vector3::new(wp.x as f64, wp.y as f64, wp.z as f64);
                force += n * imp / dt;
                weighted_point += wp * imp;
                total += imp;
            }
        }
        if let Some((_, c)) = pair.find_deepest_contact() {
            deepest = deepest.max(-(c.dist as f64));
        }
    }
    assert!(
        total > 0.0,
        "no contact impulse between the arm and the box"
    );
    let p = weighted_point / total;
    let f = force.norm();
    let dir = force / f;
    // Moment arm of the force's line of action about the z axis: |(p × dir)·z|.
    let lever = (p.x * dir.y - p.y * dir.x).abs();
    let expected = tau / lever;
    println!(
        "contact at {p:?}, normal {dir:?}: |F| = {f:.2} N, lever {:.1} mm, τ/lever = {expected:.2} N; \
         penetration: parry max {:.3} mm, manifold at rest {:.3} mm",
        lever * 1e3,
        worst_pen * 1e3,
        deepest * 1e3
    );
    assert!(
        worst_pen <= 0.002,
        "penetration {:.2} mm > 2 mm",
        worst_pen * 1e3
    );
    assert!(
        deepest <= 0.002,
        "manifold depth {:.2} mm > 2 mm",
        deepest * 1e3
    );
    assert!(
        (f - expected).abs() <= 0.2 * expected,
        "contact force {f:.2} N vs τ/lever {expected:.2} N (±20 %)"
    );
}
