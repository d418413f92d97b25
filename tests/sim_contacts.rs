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

/// Seeds of the configurations `push_into_a_box` tries.
const PUSH_SEEDS: [u64; 4] = [5, 6, 7, 11];

/// The contact check for any shipped arm: its first joint (vertical in all four) pushes the arm
/// at full torque into a box placed beside it, as above. The configuration: among draws (seeded
/// by `seed`) free of self-collision and above the table, the one whose push point (the tool
/// point, or the elbow of an arm with weaker wrist joints) lies farthest from the first joint's
/// axis with a box placement clear of the arm. Returns what failed.
fn push_into_a_box(
    ctx: &iknet_bench::sim::SimContext,
    name: &str,
    seed: u64,
) -> Result<(), String> {
    use iknet_bench::kinematics::Joints;
    use rand::{Rng, SeedableRng};
    {
        let (c, dt) = (&ctx.chain, ctx.config.dt);
        let (frames, _) = c.frames(&c.zeros());
        let axis_point = frames[1].translation.vector;
        let axis = frames[1].rotation * c.joint_origin(0).1.into_inner();
        assert!(axis.z.abs() > 1.0 - 1e-9, "{name}: joint 1 is not vertical");
        // Where the arm meets the box: the tool point, or on an arm whose later joints are
        // weaker than joint 1 (the Panda's wrist: 12 vs 87 N·m), the origin of the last joint as
        // strong as it, so that only joints that can hold joint 1's push carry the contact.
        let weaker = (1..c.dof()).find(|&k| c.max_effort[k] < c.max_effort[0]);
        let push_point = |q: &Joints| match weaker {
            Some(k) => c.frames(q).0[k].translation.vector,
            None => c.fk(q).position,
        };
        let radial = |p: Vector3<f64>| {
            let d = p - axis_point;
            (d - axis * d.dot(&axis)).norm()
        };
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
        let mut starts: Vec<Joints> = (0..400)
            .map(|_| Joints::from_fn(c.dof(), |k| rng.random_range(c.lower[k]..=c.upper[k])))
            .map(|q| Joints::from_fn(c.dof(), |k| if k == 0 { 0.0 } else { q[k] }))
            .filter(|q| {
                let poses = ctx.geometry.shape_poses(c, q);
                let moving =
                    |i: usize| c.links[ctx.geometry.shapes[i].chain_link].attached_after > 0;
                let high = 0.02 * ctx.generator.config.scale;
                (0..poses.len()).all(|i| !moving(i) || poses[i].translation.z > high)
                    && ctx.geometry.self_clearance(&poses) > 0.003
            })
            .collect();
        starts.sort_by(|a, b| radial(push_point(b)).total_cmp(&radial(push_point(a))));
        // The box: beside the push point, turned round joint 1's axis until it clears the arm
        // at the start by 1 cm × scale (from 0.3 rad, before joint 1's target of 1.2 rad).
        let s = ctx.generator.config.scale;
        let box_at = |start: &Joints, angle: f64| {
            let turn =
                nalgebra::Rotation3::from_axis_angle(&nalgebra::Unit::new_normalize(axis), angle);
            let mut scene = common::obstacle_free_scene(*start);
            scene.obstacles.push(Obstacle {
                shape: ObstacleShape::Box {
                    half_extents: [0.02 * s, 0.02 * s, 0.04 * s],
                },
                base: axis_point + turn * (push_point(start) - axis_point),
                motion: Motion::Static,
            });
            scene
        };
        let clear = |scene: &iknet_bench::sim::Scene| {
            iknet_bench::sim::scenes::timed_clearance::ClearanceProbe::new(c, &ctx.geometry, scene)
                .clearance(&scene.start, 0.0)
                > 0.01 * s
        };
        // The start farthest out (by its push point) that has such a placement.
        let scene = starts
            .iter()
            .find_map(|q| {
                (0..12)
                    .map(|i| box_at(q, 0.3 + 0.05 * i as f64))
                    .find(clear)
            })
            .unwrap_or_else(|| {
                panic!(
                    "{name}: no start above the table free of self-collision with a box beside it"
                )
            });
        let start = scene.start;
        let mut w = SimWorld::build(&ctx.template, &scene, dt).unwrap();
        let ev = EventCollector::default();
        let mut clearance = ClearanceMeter::new(&w);
        let mut push = start;
        push[0] = 1.2;
        let still = c.zeros();
        let mut worst_pen: f64 = 0.0;
        for i in 0..(2.0 / dt) as usize {
            w.command(&push, &still, &ctx.config.servo);
            w.place_obstacles(&scene, (i + 1) as f64 * dt);
            w.step(&ev);
            if let Some((d, _, _)) = clearance.measure(&w) {
                worst_pen = worst_pen.max(-d);
            }
        }
        let (q, v) = w.joint_state();
        if !(q[0] > 0.0 && q[0] < 0.3) {
            // How far the held joints gave way (they are commanded to stay at the start).
            let yielded: Vec<String> = (1..c.dof())
                .map(|k| format!("{:.3}", q[k] - start[k]))
                .collect();
            return Err(format!(
                "{name} (seed {seed}): joint 1 did not stop at the box: q1 = {:.3}; held joints 2.. moved by [{}] rad",
                q[0],
                yielded.join(", ")
            ));
        }
        if v[0].abs() >= 0.01 {
            return Err(format!("{name} (seed {seed}): joint 1 still moving: {v:?}"));
        }
        // The moment of the contact forces about joint 1's axis balances its torque limit.
        let box_handle = w.obstacles[0].collider;
        // The moment of the whole contact force (normal and friction) and of its normal part.
        let (mut moment, mut normal_moment) = (0.0, 0.0);
        let mut force = Vector3::zeros();
        let moving = |l: usize| {
            let name = &ctx.template.link_names[l];
            c.links
                .iter()
                .any(|cl| &cl.name == name && cl.attached_after > 0)
        };
        for &(h, owner) in &w.owners {
            // Forces on the base act on the table, not on the arm joint 1 turns.
            if !matches!(owner, Owner::Link(l) if moving(l)) {
                continue;
            }
            let Some(pair) = w.narrow_phase.contact_pair(h, box_handle) else {
                continue;
            };
            let c1 = &w.colliders[pair.collider1];
            // The manifold normal points from collider 1 to 2; the force on the arm opposes it
            // when the arm is collider 1.
            let sign = if pair.collider1 == h { -1.0 } else { 1.0 };
            for m in pair.solver_manifolds() {
                let n = m.data.normal;
                let n = Vector3::new(n.x as f64, n.y as f64, n.z as f64);
                for p in &m.points {
                    let f = (n * p.data.impulse as f64 + friction_impulse(n, &p.data)) * sign / dt;
                    let wp = c1.position() * p.local_p1;
                    let wp = Vector3::new(wp.x as f64, wp.y as f64, wp.z as f64);
                    normal_moment += (wp - axis_point).cross(&(n * sign)).dot(&axis)
                        * (p.data.impulse as f64 / dt);
                    moment += (wp - axis_point).cross(&f).dot(&axis);
                    force += f;
                }
            }
        }
        let tau = c.max_effort[0];
        println!(
            "{name} (seed {seed}): start {start:?}, stopped at q1 = {:.3} rad; |F| = {:.1} N, moment {moment:.2} N·m (normal part {normal_moment:.2}) vs τ1 {tau} N·m; penetration {:.3} mm",
            q[0],
            force.norm(),
            worst_pen * 1e3
        );
        if worst_pen > 0.002 {
            return Err(format!(
                "{name} (seed {seed}): penetration {:.2} mm > 2 mm",
                worst_pen * 1e3
            ));
        }
        if (moment.abs() - tau).abs() > 0.2 * tau {
            return Err(format!(
                "{name} (seed {seed}): contact moment {moment:.2} N·m vs torque limit {tau} N·m (±20 %)"
            ));
        }
        Ok(())
    }
}

/// The total friction impulse of a contact point in world space, in the sense of `n` (the
/// manifold normal; the impulses act on collider 1 along −n). rapier keeps the total tangent
/// impulse only in the solver's tangent basis (`tangent_impulse`), which it does not store; the
/// last substep's impulse is kept in that basis and in world space (`warmstart_tangent_*`), which
/// fixes the basis: in the tangent plane, with d = −n and t₂ = d × t₁, the world vector of
/// (A, B) is [(Aa + Bb) w + (Ba − Ab) d × w] / (a² + b²) for the last substep's (a, b) ↦ w.
fn friction_impulse(n: Vector3<f64>, data: &ContactData) -> Vector3<f64> {
    let (a, b) = (
        data.warmstart_tangent_impulse[0] as f64,
        data.warmstart_tangent_impulse[1] as f64,
    );
    let (big_a, big_b) = (
        data.tangent_impulse[0] as f64,
        data.tangent_impulse[1] as f64,
    );
    let w = data.warmstart_tangent_world;
    let w = Vector3::new(w.x as f64, w.y as f64, w.z as f64);
    let norm2 = a * a + b * b;
    if norm2 == 0.0 {
        return Vector3::zeros();
    }
    let d = -n;
    // The world vector acts along d's sense; `n`'s sense is its negative.
    -((big_a * a + big_b * b) * w + (big_b * a - big_a * b) * d.cross(&w)) / norm2
}

fn check_pushes(names: &[&str]) {
    let mut failures = Vec::new();
    for name in names {
        let ctx = common::shipped_context(name);
        failures.extend(
            PUSH_SEEDS
                .iter()
                .filter_map(|&s| push_into_a_box(&ctx, name, s).err()),
        );
    }
    assert!(failures.is_empty(), "{failures:#?}");
}

/// The SO-101 joined when the prediction distance became the fastest point's travel per step
/// (`EngineConfig::fastest_point_speed`): with 10 mm it sank 8.3 mm into the box at impact
/// (seed 7), 0.13 mm now. The Panda joined when the moment counted friction: with normal impulses
/// alone its seed 7 carried 68.9 of 87 N·m; with friction every arm and seed balances its torque
/// limit within 0.2 % (docs/robots.md, "Contacts").
#[test]
fn every_shipped_arm_pushed_into_a_box_penetrates_le_2mm_with_force_torque_over_lever() {
    check_pushes(&["omx", "so101", "ur5", "panda"]);
}
