//! What the executor adds to a render: the planned joint paths' end-effector curves (dashed) and
//! the executed steps where the safety filter modified the command (markers). Empty for
//! `direct`, so its renders are unchanged.
use super::projection::View;
use crate::kinematics::{ArmChain, Joints};
use crate::sim::runner::Trace;
use nalgebra::Vector3;
use plotters::style::RGBColor;

/// Largest joint step (rad) between FK samples of a planned path: the executor interpolates
/// linearly in joint space, so the end effector's curve between waypoints is not straight.
const DENSIFY_RAD: f64 = 0.02;

pub(super) const PLAN: RGBColor = RGBColor(84, 39, 143);
pub(super) const FILTER: RGBColor = RGBColor(200, 0, 160);

/// The executor's overlays in world coordinates.
#[derive(Default)]
pub(super) struct Overlay {
    /// Per recorded plan: its time and the end-effector curve.
    pub(super) plans: Vec<(f64, Vec<Vector3<f64>>)>,
    /// End-effector positions at the steps where the filter was active.
    pub(super) filter_marks: Vec<Vector3<f64>>,
}

/// The joint path with every segment cut into pieces no joint of which moves more than
/// `max_step` (the first point kept, every later waypoint included exactly).
pub(super) fn densify(path: &[Joints], max_step: f64) -> Vec<Joints> {
    let mut out: Vec<Joints> = path.first().copied().into_iter().collect();
    for w in path.windows(2) {
        let (a, b) = (w[0], w[1]);
        let widest = a.max_change(&b);
        let n = ((widest / max_step).ceil() as usize).max(1);
        for i in 1..=n {
            let u = i as f64 / n as f64;
            out.push(if i == n {
                b
            } else {
                a.zip_map(&b, |a, b| a + (b - a) * u)
            });
        }
    }
    out
}

impl Overlay {
    pub(super) fn new(chain: &ArmChain, trace: &Trace, ee: &[Vector3<f64>]) -> Self {
        let plans = trace
            .plans
            .iter()
            .map(|p| {
                let curve = densify(&p.joints, DENSIFY_RAD)
                    .iter()
                    .map(|q| chain.fk(q).position)
                    .collect();
                (p.time, curve)
            })
            .collect();
        let filter_marks = trace
            .filter_active
            .iter()
            .zip(ee)
            .filter(|(on, _)| **on)
            .map(|(_, p)| *p)
            .collect();
        Overlay {
            plans,
            filter_marks,
        }
    }

    /// Legend entries for what is present (none for `direct`).
    pub(super) fn legend_entries(&self) -> Vec<(RGBColor, String)> {
        let mut entries = Vec::new();
        match self.plans.as_slice() {
            [] => {}
            [_] => entries.push((PLAN, "planned path (dashed)".to_string())),
            [_, (t, _)] => entries.push((
                PLAN,
                format!("planned path (dashed): first; last replan at {t:.2} s thinner"),
            )),
            _ => unreachable!("a trace keeps at most two plans"),
        }
        if !self.filter_marks.is_empty() {
            entries.push((FILTER, "filter active (executed step)".to_string()));
        }
        entries
    }

    /// The projected curves with their stroke widths: the first plan wider than the last one.
    pub(super) fn projected_plans(&self, view: View) -> Vec<(Vec<(f64, f64)>, u32)> {
        self.plans
            .iter()
            .enumerate()
            .map(|(k, (_, c))| (c.iter().map(|v| view.project(v)).collect(), 2 - k as u32))
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn densify_keeps_waypoints_and_bounds_the_step() {
        let path = [[0.0; 4], [0.1, -0.05, 0.0, 0.0], [0.1, -0.05, 0.0, 0.0]].map(Joints::from);
        let d = densify(&path, 0.02);
        // 0.1 rad in steps ≤ 0.02 → 5 pieces; the repeated waypoint adds one point.
        assert_eq!(d.len(), 1 + 5 + 1);
        assert_eq!(d[0], path[0]);
        assert_eq!(d[5], path[1]);
        assert_eq!(d[6], path[2]);
        for w in d.windows(2) {
            assert!(w[0]
                .iter()
                .zip(&w[1])
                .all(|(a, b)| (b - a).abs() <= 0.02 + 1e-12));
        }
        assert!((d[1][1] + 0.01).abs() < 1e-15);
    }
}
