//! Obstacle motion: a pure function of (time, the obstacle's parameters), so a scene replays
//! identically anywhere and at any step size.
use nalgebra::Vector3;
use std::f64::consts::TAU;

#[derive(Debug, Clone, PartialEq)]
pub enum Motion {
    Static,
    /// (a) Glides from the base position to `to` during [start, start + duration], then holds.
    Approach {
        to: Vector3<f64>,
        start: f64,
        duration: f64,
    },
    /// (b) Like `Approach`; generated in pairs that move towards each other across the path.
    ClosePassage {
        to: Vector3<f64>,
        start: f64,
        duration: f64,
    },
    /// (c) Absent (no body in the world's reach, no collisions) before `at`, then static.
    Appear {
        at: f64,
    },
    /// (d) Small smooth random displacement: a sinusoid per axis.
    Perturb {
        amplitude: f64,
        frequency: [f64; 3],
        phase: [f64; 3],
    },
    /// (e) Back and forth between the base position and `to`, one round trip per `period`.
    LinearPatrol {
        to: Vector3<f64>,
        period: f64,
        phase: f64,
    },
    /// (e) A horizontal circle of `radius` about the base position, one lap per `period`.
    CircularPatrol {
        radius: f64,
        period: f64,
        phase: f64,
    },
}

/// C¹ ramp 0 → 1 on [0, 1], so gliding obstacles start and stop without velocity jumps.
fn smoothstep(u: f64) -> f64 {
    let u = u.clamp(0.0, 1.0);
    u * u * (3.0 - 2.0 * u)
}

impl Motion {
    pub fn position(&self, base: &Vector3<f64>, t: f64) -> Option<Vector3<f64>> {
        Some(match self {
            Motion::Static => *base,
            Motion::Approach {
                to,
                start,
                duration,
            }
            | Motion::ClosePassage {
                to,
                start,
                duration,
            } => {
                let u = if *duration > 0.0 {
                    (t - start) / duration
                } else if t >= *start {
                    1.0
                } else {
                    0.0
                };
                base.lerp(to, smoothstep(u))
            }
            Motion::Appear { at } => {
                if t < *at {
                    return None;
                }
                *base
            }
            Motion::Perturb {
                amplitude,
                frequency,
                phase,
            } => {
                base + Vector3::from_fn(|i, _| {
                    amplitude * (TAU * frequency[i] * t + phase[i]).sin()
                })
            }
            Motion::LinearPatrol { to, period, phase } => {
                // Triangle wave 0 → 1 → 0 per period, smoothed at the turning points.
                let u = (t / period + phase).rem_euclid(1.0);
                let tri = 1.0 - (2.0 * u - 1.0).abs();
                base.lerp(to, smoothstep(tri))
            }
            Motion::CircularPatrol {
                radius,
                period,
                phase,
            } => {
                let a = TAU * (t / period + phase);
                base + Vector3::new(radius * a.cos(), radius * a.sin(), 0.0)
            }
        })
    }

    pub fn name(&self) -> &'static str {
        match self {
            Motion::Static => "static",
            Motion::Approach { .. } => "approach",
            Motion::ClosePassage { .. } => "close_passage",
            Motion::Appear { .. } => "appear",
            Motion::Perturb { .. } => "perturb",
            Motion::LinearPatrol { .. } => "linear_patrol",
            Motion::CircularPatrol { .. } => "circular_patrol",
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn motions_are_pure_and_continuous() {
        let base = Vector3::new(0.2, 0.0, 0.1);
        let to = Vector3::new(0.1, 0.0, 0.1);
        let m = Motion::Approach {
            to,
            start: 0.5,
            duration: 1.0,
        };
        assert_eq!(m.position(&base, 0.0), Some(base));
        assert_eq!(m.position(&base, 2.0), Some(to));
        assert_eq!(m.position(&base, 1.0), m.position(&base, 1.0));
        let a = Motion::Appear { at: 1.0 };
        assert_eq!(a.position(&base, 0.99), None);
        assert_eq!(a.position(&base, 1.0), Some(base));
        let c = Motion::CircularPatrol {
            radius: 0.05,
            period: 2.0,
            phase: 0.0,
        };
        let p = c.position(&base, 0.5).unwrap();
        assert!(((p - base).norm() - 0.05).abs() < 1e-12);
        let l = Motion::LinearPatrol {
            to,
            period: 2.0,
            phase: 0.0,
        };
        assert!((l.position(&base, 1.0).unwrap() - to).norm() < 1e-12);
    }
}
