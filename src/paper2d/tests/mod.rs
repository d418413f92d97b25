//! Unit tests; all expected values computed by hand (shown inline).

mod evaluate;
mod geometry;
mod kinematics;
mod scenario;

#[track_caller]
pub(crate) fn close(a: f64, b: f64, tol: f64) {
    assert!((a - b).abs() <= tol, "{a} vs {b} (diff {})", (a - b).abs());
}
