use super::close;
use crate::paper2d::{
    check_collisions, closest_point_on_segment, segment_circle_clearance, Obstacle,
};

const A: [f64; 2] = [0.0, 0.0];
const B: [f64; 2] = [4.0, 0.0];

#[test]
fn closest_point_interior() {
    // Centre (2,3) projects to t = 0.5 → (2,0); clearance 3 - 1 = 2.
    assert_eq!(closest_point_on_segment(A, B, [2.0, 3.0]), [2.0, 0.0]);
    close(segment_circle_clearance(A, B, [2.0, 3.0], 1.0), 2.0, 1e-15);
}

#[test]
fn closest_point_at_endpoint() {
    // Centre (6,3): t = 1.5 clamps to 1 → (4,0); distance √(4+9) = √13.
    assert_eq!(closest_point_on_segment(A, B, [6.0, 3.0]), B);
    close(
        segment_circle_clearance(A, B, [6.0, 3.0], 1.0),
        13f64.sqrt() - 1.0,
        1e-15,
    );
    // Behind the start: t < 0 clamps to 0 → (0,0); distance 5 (3-4-5).
    close(
        segment_circle_clearance(A, B, [-3.0, -4.0], 0.5),
        4.5,
        1e-15,
    );
}

#[test]
fn intersecting_and_degenerate() {
    // Centre 0.5 above the segment, radius 1: clearance -0.5.
    close(segment_circle_clearance(A, B, [2.0, 0.5], 1.0), -0.5, 1e-15);
    // Zero-length segment: distance to the point.
    close(segment_circle_clearance(A, A, [3.0, 4.0], 1.0), 4.0, 1e-15);
}

#[test]
fn collision_report_picks_critical_pair() {
    let arm = [[0.0, 0.0], [2.0, 0.0], [2.0, 2.0]];
    let obs = [
        // 1.0 from segment 0 → clearance 0.5.
        Obstacle {
            center: [1.0, -1.0],
            radius: 0.5,
            height: 1.0,
        },
        // 0.5 from segment 1 (x = 2.5 vs x = 2) → clearance 0.2.
        Obstacle {
            center: [2.5, 1.0],
            radius: 0.3,
            height: 1.0,
        },
    ];
    let r = check_collisions(&arm, &obs);
    close(r.min_clearance, 0.2, 1e-15);
    assert_eq!(r.critical_segment, Some(1));
    assert_eq!(r.critical_obstacle, Some(1));
    assert!(!r.collision);
    // Touching (distance == radius) is a collision (Algorithm 7: distance <= radius).
    let touch = [Obstacle {
        center: [1.0, 1.0],
        radius: 1.0,
        height: 1.0,
    }];
    let r = check_collisions(&arm, &touch);
    assert_eq!(r.min_clearance, 0.0);
    assert!(r.collision);
    // No obstacles: +∞ and no critical pair.
    let r = check_collisions(&arm, &[]);
    assert_eq!(r.min_clearance, f64::INFINITY);
    assert_eq!(r.critical_segment, None);
}
