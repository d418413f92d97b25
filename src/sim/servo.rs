//! Servo emulation (Dynamixel XM430-W350: ≤ 4.8 rad/s, ≤ 4.1 N·m) and the waypoint follower that
//! turns an open-loop list of joint targets into rate-limited set-points.
use crate::kinematics::{ArmChain, Joints};

/// Motor torque at which a joint's servo saturates, as a position error (rad): the
/// OpenManipulator-X's XM430 servos were tuned to 2000 N·m/rad at 4.1 N·m, and every arm's joints
/// get the same error-to-saturation, so a joint with more torque gets a stiffer servo.
pub const SATURATION_ERROR: f64 = 4.1 / 2000.0;
/// Derivative gain over proportional gain (s): 10 N·m·s/rad at 2000 N·m/rad.
pub const DAMPING_TIME: f64 = 10.0 / 2000.0;
/// The steady-state error a servo may leave under the largest gravity torque on its joint
/// (rad): a joint whose torque limit saturates too softly for that gets a stiffer servo.
pub const GRAVITY_HOLD_ERROR: f64 = 0.9e-3;
/// Configurations sampled for each joint's largest gravity torque.
const GRAVITY_SAMPLES: u64 = 4096;

/// `GRAVITY_SAMPLES` configurations drawn uniformly within the limits (ChaCha8, seed 0).
fn sampled_configurations(chain: &ArmChain) -> impl Iterator<Item = Joints> + '_ {
    use rand::{Rng, SeedableRng};
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(0);
    (0..GRAVITY_SAMPLES).map(move |_| {
        Joints::from_fn(chain.dof(), |k| {
            rng.random_range(chain.lower[k]..=chain.upper[k])
        })
    })
}

/// Per joint, the largest gravity torque over the [`sampled_configurations`].
pub fn max_gravity_torques(chain: &ArmChain) -> Joints {
    sampled_configurations(chain).fold(chain.zeros(), |worst, q| {
        worst.zip_map(&chain.gravity_torques(&q), |w, t| w.max(t.abs()))
    })
}

/// Share of a joint's spare torque (its effort limit less its largest gravity torque) that a
/// set-point's acceleration may demand: the rest is left for the coupling with the other joints'
/// motion, which the diagonal inertia ignores.
pub const ACCELERATION_SHARE: f64 = 0.5;

/// Per joint, the set-point acceleration its servo can follow (rad/s²): [`ACCELERATION_SHARE`] ×
/// (effort − largest gravity torque, `max_gravity` from [`max_gravity_torques`]) / largest
/// inertia about its axis over the [`sampled_configurations`]. A joint whose gravity torque
/// exceeds its effort somewhere keeps a tenth of its effort for acceleration.
pub fn max_accelerations(chain: &ArmChain, max_gravity: &Joints) -> Joints {
    let inertia = sampled_configurations(chain).fold(chain.zeros(), |worst, q| {
        worst.zip_map(&chain.axis_inertias(&q), f64::max)
    });
    Joints::from_fn(chain.dof(), |k| {
        let spare = (chain.max_effort[k] - max_gravity[k]).max(0.1 * chain.max_effort[k]);
        ACCELERATION_SHARE * spare / inertia[k]
    })
}

#[derive(Debug, Clone)]
pub struct ServoConfig {
    /// PD gains of each joint's force-based motor (N·m/rad, N·m·s/rad).
    pub stiffness: Joints,
    pub damping: Joints,
    /// Motor torque limit per joint (N·m), from the URDF effort limits.
    pub max_torque: Joints,
    /// Set-point rate limit (rad/s), the slowest joint's URDF velocity limit, so a path timed
    /// by it is followed by every joint.
    pub max_velocity: f64,
    /// Per joint, the set-point acceleration limit (rad/s², [`max_accelerations`]), or `None`:
    /// the set-point's speed then jumps, which a light arm follows (the OpenManipulator-X, whose
    /// reference runs were made so) and a heavy one does not (the UR5 left its planned path by up
    /// to 0.6 rad, docs/physics.md).
    pub max_acceleration: Option<Joints>,
    /// Advance to the next waypoint once every joint is this close to the current one (rad)…
    pub waypoint_tolerance: f64,
    /// …or after this long on it (s).
    pub waypoint_budget: f64,
    /// Settled: every joint within this of the last target (rad)…
    pub settle_tolerance: f64,
    /// …moving slower than this (rad/s)…
    pub settle_velocity: f64,
    /// …for this long (s).
    pub settle_hold: f64,
    /// The set-point holds while any joint lags it by more than this (rad): a blocked arm is not
    /// wound up into the obstacle, and resumes from where it is once free.
    pub hold_error: f64,
    /// Share of the episode timeout by which the schedule has reached the last waypoint, so even a
    /// slowed or blocked arm is always commanded the target with time left to get there.
    pub schedule_share: f64,
}

impl ServoConfig {
    /// Per joint, the URDF's effort limit, saturating at [`SATURATION_ERROR`] — or stiffer, so
    /// that the joint's largest gravity torque leaves at most [`GRAVITY_HOLD_ERROR`] — with
    /// derivative time [`DAMPING_TIME`] (`tests/sim_servo.rs` checks every shipped arm holds
    /// within 1 mrad; the OpenManipulator-X's gains are the saturation rule's); the set-point
    /// rate is the slowest joint's velocity limit.
    pub fn for_chain(chain: &ArmChain) -> Self {
        Self::for_gravity(chain, &max_gravity_torques(chain))
    }

    /// [`ServoConfig::for_chain`] given the chain's [`max_gravity_torques`].
    fn for_gravity(chain: &ArmChain, gravity: &Joints) -> Self {
        let stiffness = chain.max_effort.zip_map(gravity, |e, g| {
            (e / SATURATION_ERROR).max(g / GRAVITY_HOLD_ERROR)
        });
        let slowest = chain
            .max_velocity
            .iter()
            .copied()
            .fold(f64::INFINITY, f64::min);
        Self::with_gains_and_limits(
            stiffness,
            stiffness.map(|k| k * DAMPING_TIME),
            chain.max_effort,
            slowest,
        )
    }

    /// [`ServoConfig::for_chain`] with the set-point acceleration limited per joint
    /// ([`max_accelerations`]) on every arm but the OpenManipulator-X, whose committed runs
    /// predate the limit (`exact`: the arm's exact solver, which tells it apart).
    pub fn for_arm(chain: &ArmChain, exact: &crate::solvers::ExactIk) -> Self {
        let gravity = max_gravity_torques(chain);
        let mut servo = Self::for_gravity(chain, &gravity);
        if !exact.is_paper_arm() {
            servo.max_acceleration = Some(max_accelerations(chain, &gravity));
        }
        servo
    }

    /// The given PD gains and motor limits with the tuned follower and settling thresholds.
    pub fn with_gains_and_limits(
        stiffness: Joints,
        damping: Joints,
        max_torque: Joints,
        max_velocity: f64,
    ) -> Self {
        ServoConfig {
            stiffness,
            damping,
            max_torque,
            max_velocity,
            max_acceleration: None,
            waypoint_tolerance: 0.02,
            waypoint_budget: 0.25,
            settle_tolerance: 0.002,
            settle_velocity: 0.02,
            settle_hold: 0.05,
            hold_error: 0.1,
            schedule_share: 0.5,
        }
    }
}

/// Feeds waypoints to the servos in order, moving the set-point at ≤ `max_velocity`.
#[derive(Debug, Clone)]
pub struct WaypointFollower {
    waypoints: Vec<Joints>,
    current: usize,
    setpoint: Joints,
    /// The set-point's velocity (rad/s): kept between steps when its acceleration is limited.
    velocity: Joints,
    /// Per joint, the range of the start and the waypoints: an accelerated set-point that
    /// overshoots a waypoint stays in it, so never beyond a joint limit it could not reach.
    lowest: Joints,
    highest: Joints,
    time_on_current: f64,
    elapsed: f64,
    /// Longest stay on one waypoint (s): the configured budget, shortened so that all of them fit
    /// before `deadline`.
    budget: f64,
    /// From this time on (s) the last waypoint is commanded, whatever the progress.
    deadline: f64,
}

impl WaypointFollower {
    pub fn new(start: Joints, waypoints: Vec<Joints>, timeout: f64, cfg: &ServoConfig) -> Self {
        let deadline = cfg.schedule_share * timeout;
        let budget = cfg
            .waypoint_budget
            .min(deadline / waypoints.len().max(1) as f64);
        let (lowest, highest) = waypoints.iter().fold((start, start), |(lo, hi), w| {
            (lo.zip_map(w, f64::min), hi.zip_map(w, f64::max))
        });
        WaypointFollower {
            waypoints,
            current: 0,
            setpoint: start,
            velocity: Joints::zeros(start.len()),
            lowest,
            highest,
            time_on_current: 0.0,
            elapsed: 0.0,
            budget,
            deadline,
        }
    }

    pub fn current(&self) -> usize {
        self.current
    }

    pub fn on_last(&self) -> bool {
        self.current + 1 >= self.waypoints.len()
    }

    pub fn last(&self) -> Option<&Joints> {
        self.waypoints.last()
    }

    pub fn setpoint_reached(&self) -> bool {
        self.waypoints
            .get(self.current)
            .is_none_or(|w| *w == self.setpoint)
    }

    /// Advances by `dt` given the measured joints; returns the set-point and its velocity.
    pub fn update(&mut self, q: &Joints, dt: f64, cfg: &ServoConfig) -> (Joints, Joints) {
        let Some(&wp) = self.waypoints.get(self.current) else {
            return (self.setpoint, Joints::zeros(q.len()));
        };
        self.time_on_current += dt;
        self.elapsed += dt;
        let close = (0..q.len()).all(|k| (q[k] - wp[k]).abs() <= cfg.waypoint_tolerance);
        // An accelerated set-point passes through a waypoint rather than landing on it, without
        // waiting for the arm (which would make it stop at every waypoint): the hold below
        // still stops it when the arm lags.
        let passed = match cfg.max_acceleration {
            None => self.setpoint_reached() && close,
            Some(_) => {
                (0..q.len()).all(|k| (self.setpoint[k] - wp[k]).abs() <= cfg.waypoint_tolerance)
            }
        };
        if !self.on_last() && (passed || self.time_on_current >= self.budget) {
            self.current += 1;
            self.time_on_current = 0.0;
        }
        if self.elapsed >= self.deadline {
            self.current = self.waypoints.len() - 1;
        }
        let lagging = (0..q.len()).any(|k| (q[k] - self.setpoint[k]).abs() > cfg.hold_error);
        if lagging {
            self.velocity = Joints::zeros(q.len());
            return (self.setpoint, self.velocity);
        }
        let wp = self.waypoints[self.current];
        match &cfg.max_acceleration {
            None => self.step_at_speed(&wp, dt, cfg.max_velocity),
            Some(acc) => self.step_accelerated(&wp, dt, cfg.max_velocity, acc),
        }
        (self.setpoint, self.velocity)
    }

    /// Every joint at the speed limit towards `wp`, landing exactly on it.
    fn step_at_speed(&mut self, wp: &Joints, dt: f64, max_velocity: f64) {
        let step = max_velocity * dt;
        for k in 0..wp.len() {
            let d = (wp[k] - self.setpoint[k]).clamp(-step, step);
            // Land exactly on the waypoint so "reached" is an equality, not a tolerance.
            self.setpoint[k] = if (wp[k] - self.setpoint[k]).abs() <= step {
                wp[k]
            } else {
                self.setpoint[k] + d
            };
            self.velocity[k] = d / dt;
        }
    }

    /// Every joint towards `wp` along the joint-space line (the farthest joint at the speed
    /// limit), each joint's velocity changing by at most its acceleration limit per step:
    /// through intermediate waypoints at speed, braking onto the last one and landing exactly
    /// on it.
    fn step_accelerated(&mut self, wp: &Joints, dt: f64, max_velocity: f64, acc: &Joints) {
        let last = self.on_last();
        let longest = (0..wp.len())
            .map(|k| (wp[k] - self.setpoint[k]).abs())
            .fold(0.0, f64::max);
        let duration = (longest / max_velocity).max(dt);
        for k in 0..wp.len() {
            let d = wp[k] - self.setpoint[k];
            let a = acc[k];
            let mut wanted = d / duration;
            if last {
                // The fastest speed from which steps that each lose a·dt still stop within d
                // (the continuous √(2ad) overshoots by about half a step's travel).
                let braking = a * dt * ((0.25 + 2.0 * d.abs() / (a * dt * dt)).sqrt() - 0.5);
                wanted = wanted.clamp(-braking, braking);
            }
            let v = self.velocity[k] + (wanted - self.velocity[k]).clamp(-a * dt, a * dt);
            let next = self.setpoint[k] + v * dt;
            if last && d.abs() <= a * dt * dt && v.abs() <= a * dt {
                self.setpoint[k] = wp[k];
                self.velocity[k] = 0.0;
            } else if !(self.lowest[k]..=self.highest[k]).contains(&next) {
                self.setpoint[k] = next.clamp(self.lowest[k], self.highest[k]);
                self.velocity[k] = 0.0;
            } else {
                self.setpoint[k] = next;
                self.velocity[k] = v;
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn j(a: [f64; 4]) -> Joints {
        Joints::from(a)
    }

    fn test_config() -> ServoConfig {
        let one = Joints::from([1.0; 4]);
        ServoConfig::with_gains_and_limits(one, one, one, 4.8)
    }

    #[test]
    fn setpoint_holds_while_the_arm_lags() {
        let cfg = test_config();
        let dt = 1.0 / 240.0;
        let mut f = WaypointFollower::new(j([0.0; 4]), vec![j([1.0, 0.0, 0.0, 0.0])], 3.0, &cfg);
        // The arm stays blocked at 0: the set-point advances only until it leads by hold_error.
        let mut sp = j([0.0; 4]);
        for _ in 0..240 {
            sp = f.update(&j([0.0; 4]), dt, &cfg).0;
        }
        assert!(sp[0] > cfg.hold_error && sp[0] <= cfg.hold_error + 4.8 * dt + 1e-12);
    }

    #[test]
    fn schedule_reaches_the_last_waypoint_by_the_deadline() {
        let cfg = test_config();
        let dt = 1.0 / 240.0;
        // 40 waypoints × 0.25 s budget would take 10 s; the arm never moves (fully blocked).
        let wps: Vec<Joints> = (1..=40)
            .map(|i| j([i as f64 * 0.05, 0.0, 0.0, 0.0]))
            .collect();
        let mut f = WaypointFollower::new(j([0.0; 4]), wps, 3.0, &cfg);
        let mut on_last_at = None;
        for step in 1..=720 {
            f.update(&j([0.0; 4]), dt, &cfg);
            if f.on_last() && on_last_at.is_none() {
                on_last_at = Some(step as f64 * dt);
            }
        }
        let t = on_last_at.expect("the last waypoint is never commanded");
        assert!(t <= 0.5 * 3.0 + dt, "last waypoint commanded at {t} s");
    }

    #[test]
    fn setpoint_rate_is_limited() {
        let cfg = test_config();
        let dt = 1.0 / 240.0;
        let mut f = WaypointFollower::new(j([0.0; 4]), vec![j([1.0, -1.0, 0.0, 0.5])], 3.0, &cfg);
        let mut prev = j([0.0; 4]);
        for _ in 0..100 {
            let (sp, v) = f.update(&prev, dt, &cfg);
            for k in 0..4 {
                assert!((sp[k] - prev[k]).abs() <= 4.8 * dt + 1e-12);
                assert!(v[k].abs() <= 4.8 + 1e-9);
            }
            prev = sp;
        }
        assert_eq!(prev, [1.0, -1.0, 0.0, 0.5]);
    }

    fn accelerated_config() -> ServoConfig {
        let mut cfg = test_config();
        cfg.max_acceleration = Some(j([20.0, 5.0, 40.0, 10.0]));
        cfg
    }

    /// An accelerated set-point, followed exactly (as the certificate assumes): every joint's
    /// velocity changes by at most its limit per step (finite differences of the set-points),
    /// the speed stays within the limit, the set-point never leaves the waypoints' range, and it
    /// lands exactly on the last waypoint at rest.
    #[test]
    fn accelerated_setpoint_keeps_its_limits_and_lands_on_the_last_waypoint() {
        let cfg = accelerated_config();
        let acc = cfg.max_acceleration.unwrap();
        let dt = 1.0 / 240.0;
        let wps: Vec<Joints> = (1..=10)
            .map(|i| {
                let u = i as f64 / 10.0;
                j([u, -0.5 * u, (3.0 * u).sin() * 0.4, 1.0 - u])
            })
            .collect();
        let start = j([0.0, 0.0, 0.0, 1.0]);
        let mut f = WaypointFollower::new(start, wps.clone(), 3.0, &cfg);
        let (mut prev, mut prev_v) = (start, Joints::zeros(4));
        let mut landed_at = None;
        for step in 0..720 {
            let (sp, v) = f.update(&prev, dt, &cfg);
            for k in 0..4 {
                let fd = (sp[k] - prev[k]) / dt;
                assert!(v[k].abs() <= 4.8 + 1e-9, "joint {k} at {} rad/s", v[k]);
                let landing = f.on_last() && sp[k] == wps.last().unwrap()[k] && v[k] == 0.0;
                let on_bound = sp[k] == f.lowest[k] || sp[k] == f.highest[k];
                if !landing && !on_bound {
                    assert!(
                        (fd - v[k]).abs() < 1e-9,
                        "joint {k}, step {step}: {fd} vs {}",
                        v[k]
                    );
                    assert!(
                        (v[k] - prev_v[k]).abs() <= acc[k] * dt + 1e-9,
                        "joint {k}, step {step}"
                    );
                }
                assert!((f.lowest[k]..=f.highest[k]).contains(&sp[k]));
            }
            if f.on_last() && f.setpoint_reached() && landed_at.is_none() {
                landed_at = Some(step);
            }
            (prev, prev_v) = (sp, v);
        }
        assert!(landed_at.is_some(), "never landed on the last waypoint");
        assert_eq!(prev, *wps.last().unwrap());
        assert_eq!(prev_v, Joints::zeros(4));
    }

    /// The same moves without the limit jump to full speed in one step (what a heavy arm cannot
    /// follow): the accelerated follower is slower to arrive, but by no more than its ramps.
    #[test]
    fn accelerated_setpoint_arrives_later_by_its_ramps() {
        let dt = 1.0 / 240.0;
        let arrival = |cfg: &ServoConfig| {
            let mut f = WaypointFollower::new(j([0.0; 4]), vec![j([1.2, 0.0, 0.0, 0.0])], 3.0, cfg);
            let mut q = j([0.0; 4]);
            (1..=720)
                .find(|_| {
                    q = f.update(&q, dt, cfg).0;
                    f.setpoint_reached()
                })
                .unwrap() as f64
                * dt
        };
        let (plain, accelerated) = (arrival(&test_config()), arrival(&accelerated_config()));
        // Rest to rest at 20 rad/s²: 1.2 / 4.8 + 4.8 / 20 s.
        let ideal = 1.2 / 4.8 + 4.8 / 20.0;
        assert!((plain - 1.2 / 4.8).abs() <= 2.0 * dt, "{plain}");
        assert!(
            accelerated >= ideal - 2.0 * dt && accelerated <= ideal + 0.05,
            "{accelerated} vs {ideal}"
        );
    }
}
