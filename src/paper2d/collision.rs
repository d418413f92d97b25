//! Arm–obstacle collision check (Algorithm 7).

use serde::Serialize;

use super::geometry::closest_point_on_segment;
use super::scenario::Obstacle;

/// Output of Algorithm 7 for one arm configuration.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct CollisionReport {
    /// Minimum over obstacles and segments of (distance − radius);
    /// +∞ if there are no obstacles.
    pub min_clearance: f64,
    /// 0-based index of the segment achieving it (segment k joins p_k and
    /// p_{k+1}, i.e. it is link k+1); `None` if there are no obstacles.
    pub critical_segment: Option<usize>,
    /// 0-based index of the obstacle achieving it.
    pub critical_obstacle: Option<usize>,
    /// True if some segment reaches into some disc: distance <= radius
    /// (Algorithm 7 line 17; §3.3.2 says "clearance ≤ 0"), so touching counts.
    pub collision: bool,
}

/// Algorithm 7, literally: obstacles in the outer loop, segments in the
/// inner loop, a strict `<` update — so ties go to the first
/// (obstacle, segment) pair in that order — and zero-length segments
/// skipped (`if line_len > 0`).
pub fn check_collisions(arm: &[[f64; 2]], obstacles: &[Obstacle]) -> CollisionReport {
    let mut report = CollisionReport {
        min_clearance: f64::INFINITY,
        critical_segment: None,
        critical_obstacle: None,
        collision: false,
    };
    for (oi, obs) in obstacles.iter().enumerate() {
        for si in 0..arm.len().saturating_sub(1) {
            let (a, b) = (arm[si], arm[si + 1]);
            if (b[0] - a[0]).hypot(b[1] - a[1]) <= 0.0 {
                continue;
            }
            let p = closest_point_on_segment(a, b, obs.center);
            let distance = (p[0] - obs.center[0]).hypot(p[1] - obs.center[1]);
            let clearance = distance - obs.radius;
            if clearance < report.min_clearance {
                report.min_clearance = clearance;
                report.critical_segment = Some(si);
                report.critical_obstacle = Some(oi);
            }
            if distance <= obs.radius {
                report.collision = true;
            }
        }
    }
    report
}
