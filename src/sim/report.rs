//! The per-scene CSV: one row per scene, in scene order.
use super::runner::SceneResult;
use super::scene::Scene;
use crate::error::{Error, Result};
use crate::util::atomic_file::write_atomically;
use std::path::Path;

pub const COLUMNS: [&str; 32] = [
    "suite",
    "seed",
    "index",
    "solver",
    "status",
    "end_reason",
    "sim_time_s",
    "steps",
    "n_obstacles",
    "ik_failures",
    "final_error_mm",
    "final_orientation_error_deg",
    "time_to_5mm_s",
    "settle_time_s",
    "ee_path_length_m",
    "joint_jerk_rms",
    "joint_limit_hits",
    "contact_onsets",
    "contact_pairs",
    "first_contact_s",
    "contact_time_s",
    "max_penetration_mm",
    "max_contact_force_n",
    "self_contact_onsets",
    "self_contact_time_s",
    "min_clearance_mm",
    "min_clearance_time_s",
    "critical_link",
    "critical_obstacle",
    "dt_s",
    "waypoints",
    "obstacle_motions",
];

/// Fixed formatting so the file is byte-identical across runs and thread counts; empty = none.
fn f(x: f64) -> String {
    if x.is_finite() {
        format!("{x:.6}")
    } else {
        String::new()
    }
}

fn opt(x: Option<f64>) -> String {
    x.map(f).unwrap_or_default()
}

pub fn row(scene: &Scene, solver: &str, r: &SceneResult, dt: f64, waypoints: usize) -> Vec<String> {
    let motions: Vec<&str> = scene.obstacles.iter().map(|o| o.motion.name()).collect();
    vec![
        scene.suite.name().into(),
        scene.seed.to_string(),
        scene.index.to_string(),
        solver.into(),
        if r.diverged { "diverged" } else { "ok" }.into(),
        r.end.as_str().into(),
        f(r.sim_time),
        r.steps.to_string(),
        r.n_obstacles.to_string(),
        r.ik_failures.to_string(),
        f(r.final_error_mm),
        f(r.final_orientation_error_deg),
        opt(r.time_to_5mm),
        opt(r.settle_time),
        f(r.ee_path_length),
        f(r.jerk_rms),
        r.joint_limit_hits.to_string(),
        r.contact_onsets.to_string(),
        r.contact_pairs.to_string(),
        opt(r.first_contact_time),
        f(r.contact_time),
        f(r.max_penetration_mm),
        f(r.max_contact_force),
        r.self_contact_onsets.to_string(),
        f(r.self_contact_time),
        f(r.min_clearance_mm),
        f(r.min_clearance_time),
        r.critical_link.clone(),
        r.critical_obstacle
            .map(|o| o.to_string())
            .unwrap_or_default(),
        f(dt),
        waypoints.to_string(),
        motions.join(";"),
    ]
}

pub fn write_results(
    path: &Path,
    solver: &str,
    scenes: &[Scene],
    results: &[SceneResult],
    dt: f64,
    waypoints: usize,
) -> Result<()> {
    write_atomically(path, |w| {
        let mut csv = csv::Writer::from_writer(w);
        let err = |e: csv::Error| Error::Csv {
            path: path.to_path_buf(),
            message: e.to_string(),
        };
        csv.write_record(COLUMNS).map_err(err)?;
        for (s, r) in scenes.iter().zip(results) {
            csv.write_record(row(s, solver, r, dt, waypoints))
                .map_err(err)?;
        }
        csv.flush().map_err(|e| Error::io(path, e))?;
        Ok(())
    })
}
