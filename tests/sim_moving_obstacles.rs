//! Moving obstacles yield to the arm (see `sim/obstacles.rs`): an obstacle driven into the arm
//! stops at its surface instead of crushing it, and one that would appear inside a link waits for
//! its spot to clear — while both still count as contacts.
mod common;

use iknet_bench::sim::measure::{ClearanceMeter, ContactMeter, EventCollector};
use iknet_bench::sim::scenes::motion::{Glide, Motion};
use iknet_bench::sim::scenes::scene::{Obstacle, ObstacleShape};
use iknet_bench::sim::{SimContext, SimWorld};
use nalgebra::Vector3;

/// At q = 0 the forearm runs horizontally at z ≈ 0.2 m (x from ~0.03 to ~0.16 m, y = 0).
fn box_at(base: Vector3<f64>, motion: Motion) -> Obstacle {
    Obstacle {
        shape: ObstacleShape::Box {
            half_extents: [0.02, 0.02, 0.04],
        },
        base,
        motion,
    }
}

struct Run {
    worst_penetration_m: f64,
    onsets: usize,
    max_force_n: f64,
    held_s: f64,
    blocked: usize,
    present: bool,
}

fn run(obstacle: Obstacle, seconds: f64) -> Run {
    let ctx = SimContext::load(None).unwrap();
    let dt = ctx.config.dt;
    let start = [0.0; 4];
    let mut scene = common::obstacle_free_scene(start);
    scene.obstacles.push(obstacle);
    let mut w = SimWorld::build(&ctx.template, &scene, dt).unwrap();
    let ev = EventCollector::default();
    let mut clearance = ClearanceMeter::new(&w);
    let mut contacts = ContactMeter::new(&w);
    let mut worst: f64 = 0.0;
    for i in 1..=(seconds / dt) as usize {
        let t = i as f64 * dt;
        w.command(&start, &[0.0; 4], &ctx.config.servo);
        w.place_obstacles(&scene, t);
        w.step(&ev);
        contacts.after_step(&w, &ev, t, dt);
        if let Some((d, _, _)) = clearance.measure(&w) {
            worst = worst.max(-d);
        }
    }
    Run {
        worst_penetration_m: worst,
        onsets: contacts.onsets,
        max_force_n: contacts.max_force,
        held_s: w.obstacles[0].held,
        blocked: w.blocked_appearances(),
        present: w.obstacles[0].present,
    }
}

#[test]
fn an_obstacle_driven_through_the_forearm_stops_at_its_surface() {
    // The box glides from 60 mm beside the forearm to 60 mm beyond it, straight through the
    // link, in 0.5 s: a kinematic piston would sweep the whole link's width into it.
    let r = run(
        box_at(
            Vector3::new(0.12, 0.08, 0.205),
            Motion::Approach(Glide {
                to: Vector3::new(0.12, -0.08, 0.205),
                start: 0.2,
                duration: 0.5,
            }),
        ),
        1.5,
    );
    println!(
        "penetration {:.3} mm, force {:.1} N, onsets {}, held {:.2} s",
        r.worst_penetration_m * 1e3,
        r.max_force_n,
        r.onsets,
        r.held_s
    );
    assert!(r.onsets >= 1, "the touch must count as a contact");
    assert!(
        r.held_s > 0.5,
        "the obstacle must hold against the arm, held {:.3} s",
        r.held_s
    );
    assert!(
        r.worst_penetration_m <= 0.002,
        "penetration {:.2} mm > 2 mm",
        r.worst_penetration_m * 1e3
    );
    assert!(
        r.max_force_n <= 250.0,
        "force {:.1} N > 250 N",
        r.max_force_n
    );
}

#[test]
fn an_obstacle_that_would_appear_inside_a_link_waits_and_counts_as_a_contact() {
    // Appears at t = 0.2 s centred on the forearm: the spot never clears while the arm holds q = 0.
    let r = run(
        box_at(Vector3::new(0.12, 0.0, 0.205), Motion::Appear { at: 0.2 }),
        0.6,
    );
    assert!(!r.present, "it must not materialise inside the arm");
    assert!(r.blocked > 0);
    assert_eq!(r.onsets, 1, "one blocked appearance is one contact onset");
    assert_eq!(r.worst_penetration_m, 0.0);
}

#[test]
fn an_appearance_clear_of_the_arm_is_on_time_and_not_a_contact() {
    let r = run(
        box_at(Vector3::new(0.12, 0.2, 0.205), Motion::Appear { at: 0.2 }),
        0.6,
    );
    assert!(r.present);
    assert_eq!(r.blocked, 0);
    assert_eq!(r.onsets, 0);
}
