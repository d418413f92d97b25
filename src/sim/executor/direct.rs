//! `direct`: the solver's per-waypoint answers fed to the waypoint follower, unchanged (the
//! paper's executor and the default).
use crate::kinematics::Joints;
use crate::sim::servo::{ServoConfig, WaypointFollower};

pub struct DirectSource {
    follower: WaypointFollower,
}

impl DirectSource {
    pub fn new(start: Joints, targets: Vec<Joints>, timeout: f64, servo: &ServoConfig) -> Self {
        DirectSource {
            follower: WaypointFollower::new(start, targets, timeout, servo),
        }
    }

    pub fn update(&mut self, q: &Joints, dt: f64, servo: &ServoConfig) -> (Joints, Joints) {
        self.follower.update(q, dt, servo)
    }

    /// The last waypoint is commanded and the set-point sits on it.
    pub fn finished(&self) -> bool {
        self.follower.on_last() && self.follower.setpoint_reached()
    }
}
