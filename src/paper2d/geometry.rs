//! Point–segment geometry (eq. 12).

/// Closest point on segment [a, b] to `o`, by eq. 12: t = (o - a)·v / |v|²
/// with v = b - a, clamped to [0, 1], point a + t'v. A zero-length segment
/// returns `a` (eq. 12 would divide by zero there).
pub fn closest_point_on_segment(a: [f64; 2], b: [f64; 2], o: [f64; 2]) -> [f64; 2] {
    let v = [b[0] - a[0], b[1] - a[1]];
    let len2 = v[0] * v[0] + v[1] * v[1];
    if len2 == 0.0 {
        return a;
    }
    let t = ((o[0] - a[0]) * v[0] + (o[1] - a[1]) * v[1]) / len2;
    let t = t.clamp(0.0, 1.0);
    [a[0] + t * v[0], a[1] + t * v[1]]
}

/// Clearance between segment [a, b] and the circle (centre, radius):
/// distance from the centre to the closest point of the segment minus the
/// radius (Algorithm 7 lines 9–11). Negative when the segment enters the disc.
pub fn segment_circle_clearance(a: [f64; 2], b: [f64; 2], centre: [f64; 2], radius: f64) -> f64 {
    let p = closest_point_on_segment(a, b, centre);
    (p[0] - centre[0]).hypot(p[1] - centre[1]) - radius
}
