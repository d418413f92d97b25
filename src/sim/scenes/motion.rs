//! Obstacle motion: a pure function of (time, the obstacle's parameters), so a scene replays
//! identically anywhere and at any step size.
use nalgebra::Vector3;
use std::f64::consts::TAU;

/// A glide from the base position to `to` during [start, start + duration], then a hold.
#[derive(Debug, Clone, PartialEq)]
pub struct Glide {
    pub to: Vector3<f64>,
    pub start: f64,
    pub duration: f64,
}

impl Glide {
    fn position(&self, base: &Vector3<f64>, t: f64) -> Vector3<f64> {
        let u = if self.duration > 0.0 {
            (t - self.start) / self.duration
        } else if t >= self.start {
            1.0
        } else {
            0.0
        };
        base.lerp(&self.to, smoothstep(u))
    }

    /// The smoothstep's slope peaks at 1.5.
    fn max_speed(&self, base: &Vector3<f64>) -> f64 {
        if self.duration > 0.0 {
            1.5 * (self.to - base).norm() / self.duration
        } else {
            f64::INFINITY
        }
    }
}

#[derive(Debug, Clone, PartialEq)]
pub enum Motion {
    Static,
    /// (a) One obstacle glides towards the path.
    Approach(Glide),
    /// (b) Gliding obstacles generated in pairs that move towards each other across the path.
    ClosePassage(Glide),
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
            Motion::Approach(g) | Motion::ClosePassage(g) => g.position(base, t),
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

    /// An upper bound on the obstacle's speed (m/s) while present, so clearance checks can skip
    /// ahead in time by (clearance − margin) / speed. The smoothstep's slope peaks at 1.5.
    pub fn max_speed(&self, base: &Vector3<f64>) -> f64 {
        match self {
            Motion::Static | Motion::Appear { .. } => 0.0,
            Motion::Approach(g) | Motion::ClosePassage(g) => g.max_speed(base),
            Motion::Perturb {
                amplitude,
                frequency,
                ..
            } => amplitude * TAU * frequency.iter().map(|f| f * f).sum::<f64>().sqrt(),
            // The triangle wave covers the span twice per period, smoothstepped.
            Motion::LinearPatrol { to, period, .. } => 3.0 * (to - base).norm() / period,
            Motion::CircularPatrol { radius, period, .. } => TAU * radius / period,
        }
    }

    /// When an `Appear` obstacle materialises (its position jumps from absent to present).
    pub fn appears_at(&self) -> Option<f64> {
        match self {
            Motion::Appear { at } => Some(*at),
            _ => None,
        }
    }

    pub fn name(&self) -> &'static str {
        match self {
            Motion::Static => "static",
            Motion::Approach(_) => "approach",
            Motion::ClosePassage(_) => "close_passage",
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
        let m = Motion::Approach(Glide {
            to,
            start: 0.5,
            duration: 1.0,
        });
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

    #[test]
    fn speed_bounds_hold_on_fine_samples() {
        let base = Vector3::new(0.2, 0.0, 0.1);
        let to = Vector3::new(0.1, 0.05, 0.1);
        let motions = [
            Motion::Approach(Glide {
                to,
                start: 0.3,
                duration: 0.7,
            }),
            Motion::Perturb {
                amplitude: 0.01,
                frequency: [0.3, 1.5, 0.9],
                phase: [0.0, 1.0, 2.0],
            },
            Motion::LinearPatrol {
                to,
                period: 1.3,
                phase: 0.2,
            },
            Motion::CircularPatrol {
                radius: 0.05,
                period: 1.5,
                phase: 0.1,
            },
        ];
        let dt = 1e-4;
        for m in motions {
            let bound = m.max_speed(&base);
            let fastest = (0..30_000)
                .map(|i| {
                    let t = i as f64 * dt;
                    let a = m.position(&base, t).unwrap();
                    let b = m.position(&base, t + dt).unwrap();
                    (b - a).norm() / dt
                })
                .fold(0.0, f64::max);
            assert!(
                fastest <= bound * (1.0 + 1e-6),
                "{}: {fastest} > {bound}",
                m.name()
            );
            // The per-axis sinusoids of a perturbation never peak together, so only the glides
            // and patrols are expected to be tight.
            if m.name() != "perturb" {
                assert!(
                    fastest >= 0.9 * bound,
                    "{}: loose bound {bound} ({fastest})",
                    m.name()
                );
            }
        }
    }
}
