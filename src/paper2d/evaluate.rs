//! Running a solver through the protocol and aggregating (Algorithms 7 and 11).

use crate::error::{bail_as, Result};
use serde::Serialize;

use super::arm::forward_kinematics;
use super::collision::check_collisions;
use super::scenario::Scenario;

/// A batch IK solver, i.e. `dyn Fn(&[[f64; 7]]) -> crate::Result<Vec<[f64; 4]>>`: network inputs [x, y, z, qx, qy, qz, qw] in, joint
/// angles [θ1, θ2, θ3, θ4] (radians) out, one row per input.
pub type Solver<'a> = dyn Fn(&[[f64; 7]]) -> Result<Vec<[f64; 4]>> + 'a;

/// Evaluation options.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct EvalConfig {
    /// z fed to the network. The paper only says the target pose is given
    /// as "3D position coordinates and a default orientation quaternion
    /// representing no rotation" (§3.3.3); its targets are generated in the
    /// plane and no z is stated, so the default is 0.0.
    pub z_input: f64,
}

impl Default for EvalConfig {
    fn default() -> Self {
        Self { z_input: 0.0 }
    }
}

/// Network input for a planar target: position (x, y, z) followed by the
/// identity quaternion in the paper's (qx, qy, qz, qw) order (§3.1.1), i.e.
/// [x, y, z, 0, 0, 0, 1].
pub fn network_input(target: [f64; 2], z: f64) -> [f64; 7] {
    [target[0], target[1], z, 0.0, 0.0, 0.0, 1.0]
}

/// Per-scenario outcome.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct ScenarioResult {
    pub index: u64,
    pub theta: [f64; 4],
    /// Joint positions p0..p4.
    pub arm: [[f64; 2]; 5],
    pub min_clearance: f64,
    /// 0-based segment (link k+1) and obstacle of the minimum clearance.
    pub critical_segment: Option<usize>,
    pub critical_obstacle: Option<usize>,
    pub collision: bool,
    /// Planar distance |p4 − target|. The paper's 3-D FK only adds a
    /// θ-independent z to the joints, so the planar distance is the
    /// meaningful one; it is also what the 2-D target allows.
    pub target_error: f64,
}

/// Algorithm 11 aggregates over the scenarios, plus the §3.4.2 extras.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Aggregate {
    pub n: usize,
    /// Mean over scenarios of each scenario's minimum clearance
    /// (Algorithm 11 "average clearance").
    pub mean_clearance: f64,
    pub mean_target_error: f64,
    pub collision_count: usize,
    /// collision_count / n (a fraction, not a percentage).
    pub collision_rate: f64,
    /// Smallest clearance over all scenarios (§3.4.2 "Minimum clearance").
    pub worst_clearance: f64,
    /// How often each segment was the critical one (§3.4.2).
    pub critical_segment_counts: [usize; 4],
}

/// Full evaluation output.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Evaluation {
    pub scenarios: Vec<ScenarioResult>,
    pub aggregate: Aggregate,
}

/// Feed every scenario's target to `solver` in one batch (input
/// [`network_input`]`(target, cfg.z_input)`), run planar FK and Algorithm 7
/// on each answer, and aggregate. Errors if there are no scenarios, the
/// solver fails or returns the wrong number of rows, or any angle is
/// non-finite (reported with its scenario index).
pub fn evaluate(
    solver: &Solver<'_>,
    scenarios: &[Scenario],
    cfg: &EvalConfig,
) -> Result<Evaluation> {
    if scenarios.is_empty() {
        bail_as!(Paper2d, "evaluate: no scenarios");
    }
    if !cfg.z_input.is_finite() {
        bail_as!(Paper2d, "evaluate: z_input must be finite");
    }
    let inputs: Vec<[f64; 7]> = scenarios
        .iter()
        .map(|s| network_input(s.target, cfg.z_input))
        .collect();
    let outputs = solver(&inputs)?;
    if outputs.len() != inputs.len() {
        bail_as!(
            Paper2d,
            "evaluate: solver returned {} rows for {} inputs",
            outputs.len(),
            inputs.len()
        );
    }
    let mut results = Vec::with_capacity(scenarios.len());
    for (s, theta) in scenarios.iter().zip(&outputs) {
        if theta.iter().any(|v| !v.is_finite()) {
            bail_as!(
                Paper2d,
                "evaluate: non-finite joint angles {theta:?} for scenario {}",
                s.index
            );
        }
        let arm = forward_kinematics(theta);
        let c = check_collisions(&arm, &s.obstacles);
        let ee = arm[4];
        results.push(ScenarioResult {
            index: s.index,
            theta: *theta,
            arm,
            min_clearance: c.min_clearance,
            critical_segment: c.critical_segment,
            critical_obstacle: c.critical_obstacle,
            collision: c.collision,
            target_error: (ee[0] - s.target[0]).hypot(ee[1] - s.target[1]),
        });
    }
    let aggregate = aggregate(&results);
    Ok(Evaluation {
        scenarios: results,
        aggregate,
    })
}

fn aggregate(r: &[ScenarioResult]) -> Aggregate {
    let n = r.len();
    let nf = n as f64;
    let collision_count = r.iter().filter(|s| s.collision).count();
    let mut counts = [0; 4];
    for s in r {
        if let Some(k) = s.critical_segment {
            counts[k] += 1;
        }
    }
    Aggregate {
        n,
        mean_clearance: r.iter().map(|s| s.min_clearance).sum::<f64>() / nf,
        mean_target_error: r.iter().map(|s| s.target_error).sum::<f64>() / nf,
        collision_count,
        collision_rate: collision_count as f64 / nf,
        worst_clearance: r
            .iter()
            .map(|s| s.min_clearance)
            .fold(f64::INFINITY, f64::min),
        critical_segment_counts: counts,
    }
}
