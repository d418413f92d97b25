//! Random multi-obstacle scenarios (§3.3.4 and Algorithm 9).

use crate::error::{bail_as, Result};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde::Serialize;

/// A circular obstacle in the plane.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Obstacle {
    pub center: [f64; 2],
    pub radius: f64,
    /// Height in [0.5, 2.0); the paper draws it "for 3D visualization" only,
    /// it plays no part in the planar check. Drawn anyway so the random
    /// stream follows the paper's order (angle, distance, radius, height).
    pub height: f64,
}

/// One evaluation scenario.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Scenario {
    pub seed: u64,
    pub index: u64,
    pub obstacles: Vec<Obstacle>,
    /// Planar target position.
    pub target: [f64; 2],
}

/// Parameters of the generator. [`Default`] is the paper's protocol.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct ScenarioConfig {
    /// Obstacle count is uniform on min..=max ("between 2 and 5").
    pub min_obstacles: usize,
    pub max_obstacles: usize,
    /// Obstacle centre distance from the base, uniform on [min, max).
    /// The paper gives only the minimum, 1.5 ("not too close to the
    /// manipulator base"), measured here to the centre; the maximum 4.0 is
    /// OUR choice (the paper states none): it keeps obstacles between the
    /// base and the far edge of the target annulus (3–5), i.e. in the way.
    pub obstacle_min_dist: f64,
    pub obstacle_max_dist: f64,
    /// Radius uniform on [0.3, 0.8).
    pub radius_min: f64,
    pub radius_max: f64,
    /// Height uniform on [0.5, 2.0) (visual only).
    pub height_min: f64,
    pub height_max: f64,
    /// Target distance from the base uniform on [3.0, 5.0).
    pub target_min_dist: f64,
    pub target_max_dist: f64,
    /// The target is rejected while its distance to some obstacle centre is
    /// < radius + buffer (Algorithm 9 line 12), buffer 0.3.
    pub target_buffer: f64,
    /// Cap on target redraws (the paper's `repeat … until` has none); the
    /// free area is always large, so reaching it means a broken config.
    pub max_target_attempts: usize,
}

impl Default for ScenarioConfig {
    fn default() -> Self {
        Self {
            min_obstacles: 2,
            max_obstacles: 5,
            obstacle_min_dist: 1.5,
            obstacle_max_dist: 4.0,
            radius_min: 0.3,
            radius_max: 0.8,
            height_min: 0.5,
            height_max: 2.0,
            target_min_dist: 3.0,
            target_max_dist: 5.0,
            target_buffer: 0.3,
            max_target_attempts: 10_000,
        }
    }
}

/// RNG seed of scenario `index` under run seed `seed`:
/// `seed ^ index.wrapping_mul(0x9E37_79B9_7F4A_7C15)` (the 64-bit golden
/// ratio, so consecutive indices land far apart; `ChaCha8Rng::seed_from_u64`
/// further expands it with PCG32). Each scenario is thus independent of how
/// many others are generated and in what order.
pub fn scenario_seed(seed: u64, index: u64) -> u64 {
    crate::util::seed::derive(seed, crate::util::seed::Stream::GoldenOffset(index))
}

/// A point at uniform angle in [0, 2π) and uniform distance in [lo, hi) —
/// "a random angle and distance from the origin" (§3.3.4). Note: uniform in
/// distance, not in area, which is what the description literally says.
fn polar(rng: &mut ChaCha8Rng, lo: f64, hi: f64) -> [f64; 2] {
    let angle = rng.random_range(0.0..std::f64::consts::TAU);
    let dist = rng.random_range(lo..hi);
    [dist * angle.cos(), dist * angle.sin()]
}

fn check(cfg: &ScenarioConfig) -> Result<()> {
    let ranges = [
        (cfg.obstacle_min_dist, cfg.obstacle_max_dist),
        (cfg.radius_min, cfg.radius_max),
        (cfg.height_min, cfg.height_max),
        (cfg.target_min_dist, cfg.target_max_dist),
    ];
    if ranges
        .iter()
        .any(|(a, b)| !(a.is_finite() && b.is_finite() && a < b && *a >= 0.0))
    {
        bail_as!(
            Paper2d,
            "scenario config: every range must be finite with 0 <= min < max"
        );
    }
    if cfg.min_obstacles > cfg.max_obstacles
        || cfg.target_buffer.is_nan()
        || cfg.target_buffer < 0.0
    {
        bail_as!(
            Paper2d,
            "scenario config: bad obstacle count range or buffer"
        );
    }
    Ok(())
}

/// Scenario `index` of the run with seed `seed`, a pure function of
/// (seed, index, cfg). Draw order on one `ChaCha8Rng::seed_from_u64(
/// scenario_seed(seed, index))`: obstacle count; per obstacle angle,
/// distance, radius, height; then (angle, distance) target candidates until
/// one clears every obstacle by the buffer.
pub fn generate_scenario(seed: u64, index: u64, cfg: &ScenarioConfig) -> Result<Scenario> {
    check(cfg)?;
    let mut rng = ChaCha8Rng::seed_from_u64(scenario_seed(seed, index));
    let count = rng.random_range(cfg.min_obstacles..=cfg.max_obstacles);
    let obstacles: Vec<Obstacle> = (0..count)
        .map(|_| {
            let center = polar(&mut rng, cfg.obstacle_min_dist, cfg.obstacle_max_dist);
            let radius = rng.random_range(cfg.radius_min..cfg.radius_max);
            let height = rng.random_range(cfg.height_min..cfg.height_max);
            Obstacle {
                center,
                radius,
                height,
            }
        })
        .collect();
    for _ in 0..cfg.max_target_attempts {
        let target = polar(&mut rng, cfg.target_min_dist, cfg.target_max_dist);
        let blocked = obstacles.iter().any(|o| {
            (target[0] - o.center[0]).hypot(target[1] - o.center[1]) < o.radius + cfg.target_buffer
        });
        if !blocked {
            return Ok(Scenario {
                seed,
                index,
                obstacles,
                target,
            });
        }
    }
    bail_as!(
        Paper2d,
        "scenario (seed {seed}, index {index}): no admissible target in {} attempts",
        cfg.max_target_attempts
    )
}

/// Scenarios 0..n of a run (the paper's primary evaluation uses n = 10).
pub fn generate_scenarios(seed: u64, n: u64, cfg: &ScenarioConfig) -> Result<Vec<Scenario>> {
    (0..n).map(|i| generate_scenario(seed, i, cfg)).collect()
}
