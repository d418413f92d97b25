//! The leaderboard, computed from `scenes.csv` alone. Ranking rule: collision rate (ascending),
//! then the 5th-percentile minimum clearance (descending), then the median target error (ascending).
//! A scene "collides" when the simulator recorded at least one arm–obstacle contact onset.
use super::scene_table::SceneTable;
use super::zoo::parse_member;
use crate::error::{Error, Result};
use crate::stats::{self, BootstrapConfig};
use serde::Serialize;
use std::fmt::Write as _;

#[derive(Debug, Clone, Serialize)]
pub struct Entry {
    pub rank: usize,
    pub solver: String,
    pub scenes: usize,
    pub diverged: usize,
    pub collision_rate_pct: f64,
    pub collision_ci_pct: [f64; 2],
    pub contact_onsets_mean: f64,
    pub contact_time_s_mean: f64,
    pub clearance_mm_mean: f64,
    pub clearance_mm_ci: [f64; 2],
    pub clearance_mm_p5: f64,
    pub target_error_mm_median: f64,
    pub target_error_mm_p95: f64,
    pub reached_5mm_pct: f64,
    pub time_to_5mm_s_median: f64,
    pub jerk_rms_median: f64,
    pub limit_hits_mean: f64,
    pub ik_failures_mean: f64,
    pub local_entropy_mean: f64,
}

#[derive(Debug, Clone, Serialize)]
pub struct ArchitectureSummary {
    pub architecture: String,
    pub models: usize,
    pub collision_rate_pct: (f64, f64),
    pub clearance_mm_mean: (f64, f64),
    pub target_error_mm_median: (f64, f64),
    pub local_entropy_mean: (f64, f64),
}

fn finite(v: impl Iterator<Item = f64>) -> Vec<f64> {
    v.filter(|x| x.is_finite()).collect()
}

fn q(v: &[f64], p: f64) -> f64 {
    stats::quantile(v, p).unwrap_or(f64::NAN)
}

fn mean(v: &[f64]) -> f64 {
    stats::mean(v).unwrap_or(f64::NAN)
}

pub fn compute(table: &SceneTable, seed: u64, resamples: usize) -> Result<Vec<Entry>> {
    let mut entries = Vec::new();
    for solver in table.solvers() {
        let rows: Vec<&Vec<String>> = table
            .rows
            .iter()
            .filter(|r| table.text(r, "solver") == solver)
            .collect();
        let n = rows.len();
        let col = |name: &str| finite(rows.iter().map(|r| table.num(r, name)));
        let collided = rows
            .iter()
            .filter(|r| table.num(r, "contact_onsets") > 0.0)
            .count();
        let w = stats::wilson_ci(collided as u64, n as u64)
            .map_err(|e| Error::Invalid(e.to_string()))?;
        let clearance = col("min_clearance_mm");
        let ci = stats::bootstrap_ci_mean(
            &clearance,
            &BootstrapConfig {
                n_resamples: resamples,
                level: 0.95,
                seed,
            },
        )
        .map(|c| [c.lower, c.upper])
        .unwrap_or([f64::NAN; 2]);
        let err = col("final_error_mm");
        let t5 = col("time_to_5mm_s");
        entries.push(Entry {
            rank: 0,
            solver: solver.clone(),
            scenes: n,
            diverged: rows
                .iter()
                .filter(|r| table.text(r, "status") == "diverged")
                .count(),
            collision_rate_pct: 100.0 * w.proportion,
            collision_ci_pct: [100.0 * w.lower, 100.0 * w.upper],
            contact_onsets_mean: mean(&col("contact_onsets")),
            contact_time_s_mean: mean(&col("contact_time_s")),
            clearance_mm_mean: mean(&clearance),
            clearance_mm_ci: ci,
            clearance_mm_p5: q(&clearance, 0.05),
            target_error_mm_median: q(&err, 0.5),
            target_error_mm_p95: q(&err, 0.95),
            reached_5mm_pct: 100.0 * t5.len() as f64 / n.max(1) as f64,
            time_to_5mm_s_median: q(&t5, 0.5),
            jerk_rms_median: q(&col("joint_jerk_rms"), 0.5),
            limit_hits_mean: mean(&col("joint_limit_hits")),
            ik_failures_mean: mean(&col("ik_failures")),
            local_entropy_mean: mean(&col("local_entropy")),
        });
    }
    entries.sort_by(|a, b| {
        a.collision_rate_pct
            .total_cmp(&b.collision_rate_pct)
            .then(b.clearance_mm_p5.total_cmp(&a.clearance_mm_p5))
            .then(
                a.target_error_mm_median
                    .total_cmp(&b.target_error_mm_median),
            )
            .then(a.solver.cmp(&b.solver))
    });
    for (i, e) in entries.iter_mut().enumerate() {
        e.rank = i + 1;
    }
    Ok(entries)
}

/// Mean ± 95% t half-width across the seeds of each architecture (zoo members only).
pub fn per_architecture(entries: &[Entry]) -> Vec<ArchitectureSummary> {
    let mut out = Vec::new();
    for arch in super::zoo::ARCHITECTURES {
        let members: Vec<&Entry> = entries
            .iter()
            .filter(|e| parse_member(&e.solver).is_some_and(|(a, _)| a == arch))
            .collect();
        if members.is_empty() {
            continue;
        }
        let ci = |f: &dyn Fn(&Entry) -> f64| {
            let v: Vec<f64> = members.iter().map(|e| f(e)).collect();
            match stats::mean_ci_t(&v, 0.95) {
                Ok(m) => (m.mean, m.half_width),
                Err(_) => (mean(&v), f64::NAN),
            }
        };
        out.push(ArchitectureSummary {
            architecture: arch.to_string(),
            models: members.len(),
            collision_rate_pct: ci(&|e| e.collision_rate_pct),
            clearance_mm_mean: ci(&|e| e.clearance_mm_mean),
            target_error_mm_median: ci(&|e| e.target_error_mm_median),
            local_entropy_mean: ci(&|e| e.local_entropy_mean),
        });
    }
    out
}

pub fn to_markdown(entries: &[Entry], archs: &[ArchitectureSummary]) -> String {
    let mut s = String::new();
    let _ = writeln!(s, "| rank | solver | scenes | collision % [95% CI] | contacts | contact time s | clearance mm mean [CI] | clearance p5 mm | target err mm median / p95 | reached 5 mm % | time to 5 mm s | jerk rms | limit hits | local entropy |");
    let _ = writeln!(
        s,
        "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"
    );
    for e in entries {
        let _ = writeln!(
            s,
            "| {} | {} | {} | {:.1} [{:.1}, {:.1}] | {:.2} | {:.3} | {:.1} [{:.1}, {:.1}] | {:.1} | {:.2} / {:.1} | {:.1} | {:.3} | {:.0} | {:.2} | {:.3} |",
            e.rank, e.solver, e.scenes, e.collision_rate_pct, e.collision_ci_pct[0], e.collision_ci_pct[1], e.contact_onsets_mean,
            e.contact_time_s_mean, e.clearance_mm_mean, e.clearance_mm_ci[0], e.clearance_mm_ci[1], e.clearance_mm_p5,
            e.target_error_mm_median, e.target_error_mm_p95, e.reached_5mm_pct, e.time_to_5mm_s_median, e.jerk_rms_median,
            e.limit_hits_mean, e.local_entropy_mean
        );
    }
    if !archs.is_empty() {
        let _ = writeln!(
            s,
            "\nPer architecture (mean ± 95% t half-width across seeds):\n"
        );
        let _ = writeln!(s, "| architecture | models | collision % | clearance mm | target err mm (median) | local entropy |");
        let _ = writeln!(s, "|---|---|---|---|---|---|");
        for a in archs {
            let _ = writeln!(
                s,
                "| {} | {} | {:.1} ± {:.1} | {:.1} ± {:.1} | {:.2} ± {:.2} | {:.3} ± {:.3} |",
                a.architecture,
                a.models,
                a.collision_rate_pct.0,
                a.collision_rate_pct.1,
                a.clearance_mm_mean.0,
                a.clearance_mm_mean.1,
                a.target_error_mm_median.0,
                a.target_error_mm_median.1,
                a.local_entropy_mean.0,
                a.local_entropy_mean.1
            );
        }
    }
    s
}

pub fn to_csv(entries: &[Entry]) -> String {
    let mut s = String::from("rank,solver,scenes,diverged,collision_rate_pct,collision_ci_lo,collision_ci_hi,contact_onsets_mean,contact_time_s_mean,clearance_mm_mean,clearance_ci_lo,clearance_ci_hi,clearance_mm_p5,target_error_mm_median,target_error_mm_p95,reached_5mm_pct,time_to_5mm_s_median,jerk_rms_median,limit_hits_mean,ik_failures_mean,local_entropy_mean\n");
    for e in entries {
        let _ = writeln!(
            s,
            "{},{},{},{},{:.4},{:.4},{:.4},{:.4},{:.5},{:.4},{:.4},{:.4},{:.4},{:.4},{:.4},{:.3},{:.4},{:.4},{:.4},{:.4},{:.5}",
            e.rank, e.solver, e.scenes, e.diverged, e.collision_rate_pct, e.collision_ci_pct[0], e.collision_ci_pct[1], e.contact_onsets_mean,
            e.contact_time_s_mean, e.clearance_mm_mean, e.clearance_mm_ci[0], e.clearance_mm_ci[1], e.clearance_mm_p5, e.target_error_mm_median,
            e.target_error_mm_p95, e.reached_5mm_pct, e.time_to_5mm_s_median, e.jerk_rms_median, e.limit_hits_mean, e.ik_failures_mean,
            e.local_entropy_mean
        );
    }
    s
}
