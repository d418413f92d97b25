//! The leaderboard, computed from `scenes.csv` alone. Ranking rule: collision rate (ascending),
//! then the 5th-percentile minimum clearance (descending), then the median target error (ascending).
//! A scene "collides" when the simulator recorded at least one arm–obstacle contact onset.
use super::document::{Block, Table};
use super::scene_rows::{self, BenchSceneRow};
use super::zoo::parse_member;
use crate::error::Result;
use crate::stats::{self, BootstrapConfig};
use crate::util::csv_rows::fixed;
use serde::Serialize;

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

pub fn compute(table: &[BenchSceneRow], seed: u64, resamples: usize) -> Result<Vec<Entry>> {
    let mut entries = Vec::new();
    for solver in scene_rows::solvers(table) {
        let rows = scene_rows::of_solver(table, &solver);
        let n = rows.len();
        let col = |f: &dyn Fn(&BenchSceneRow) -> f64| finite(rows.iter().map(|r| f(r)));
        let collided = rows.iter().filter(|r| r.scene.collided()).count();
        let w = stats::wilson_ci(collided as u64, n as u64)?;
        let clearance = col(&|r| r.scene.min_clearance_mm);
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
        let err = col(&|r| r.scene.final_error_mm);
        let t5 = col(&|r| r.scene.time_to_5mm_s.unwrap_or(f64::NAN));
        entries.push(Entry {
            rank: 0,
            solver: solver.clone(),
            scenes: n,
            diverged: rows.iter().filter(|r| r.scene.diverged()).count(),
            collision_rate_pct: 100.0 * w.proportion,
            collision_ci_pct: [100.0 * w.lower, 100.0 * w.upper],
            contact_onsets_mean: mean(&col(&|r| r.scene.contact_onsets as f64)),
            contact_time_s_mean: mean(&col(&|r| r.scene.contact_time_s)),
            clearance_mm_mean: mean(&clearance),
            clearance_mm_ci: ci,
            clearance_mm_p5: q(&clearance, 0.05),
            target_error_mm_median: q(&err, 0.5),
            target_error_mm_p95: q(&err, 0.95),
            reached_5mm_pct: 100.0 * t5.len() as f64 / n.max(1) as f64,
            time_to_5mm_s_median: q(&t5, 0.5),
            jerk_rms_median: q(&col(&|r| r.scene.joint_jerk_rms), 0.5),
            limit_hits_mean: mean(&col(&|r| r.scene.joint_limit_hits as f64)),
            ik_failures_mean: mean(&col(&|r| r.scene.ik_failures as f64)),
            local_entropy_mean: mean(&col(&|r| r.local.local_entropy)),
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

/// The leaderboard and the per-architecture summary as report blocks (`leaderboard.md`).
pub fn blocks(entries: &[Entry], archs: &[ArchitectureSummary]) -> Vec<Block> {
    let mut t = Table::new(&[
        "rank",
        "solver",
        "scenes",
        "collision % [95% CI]",
        "contacts",
        "contact time s",
        "clearance mm mean [CI]",
        "clearance p5 mm",
        "target err mm median / p95",
        "reached 5 mm %",
        "time to 5 mm s",
        "jerk rms",
        "limit hits",
        "local entropy",
    ]);
    for e in entries {
        t.push(vec![
            e.rank.to_string(),
            e.solver.clone(),
            e.scenes.to_string(),
            format!(
                "{:.1} [{:.1}, {:.1}]",
                e.collision_rate_pct, e.collision_ci_pct[0], e.collision_ci_pct[1]
            ),
            format!("{:.2}", e.contact_onsets_mean),
            format!("{:.3}", e.contact_time_s_mean),
            format!(
                "{:.1} [{:.1}, {:.1}]",
                e.clearance_mm_mean, e.clearance_mm_ci[0], e.clearance_mm_ci[1]
            ),
            format!("{:.1}", e.clearance_mm_p5),
            format!(
                "{:.2} / {:.1}",
                e.target_error_mm_median, e.target_error_mm_p95
            ),
            format!("{:.1}", e.reached_5mm_pct),
            format!("{:.3}", e.time_to_5mm_s_median),
            format!("{:.0}", e.jerk_rms_median),
            format!("{:.2}", e.limit_hits_mean),
            format!("{:.3}", e.local_entropy_mean),
        ]);
    }
    let mut blocks = vec![Block::Table(t)];
    if !archs.is_empty() {
        blocks.push(Block::Paragraph(
            "Per architecture (mean ± 95% t half-width across seeds):".into(),
        ));
        let mut t = Table::new(&[
            "architecture",
            "models",
            "collision %",
            "clearance mm",
            "target err mm (median)",
            "local entropy",
        ]);
        let pm = |(m, h): (f64, f64), d: usize| format!("{m:.d$} ± {h:.d$}");
        for a in archs {
            t.push(vec![
                a.architecture.clone(),
                a.models.to_string(),
                pm(a.collision_rate_pct, 1),
                pm(a.clearance_mm_mean, 1),
                pm(a.target_error_mm_median, 2),
                pm(a.local_entropy_mean, 3),
            ]);
        }
        blocks.push(Block::Table(t));
    }
    blocks
}

/// One row of `leaderboard.csv` (columns documented in `results/README.md`).
#[derive(Debug, Clone, Default, Serialize, serde::Deserialize)]
pub struct LeaderboardRow {
    pub rank: usize,
    pub solver: String,
    pub scenes: usize,
    pub diverged: usize,
    #[serde(serialize_with = "fixed::<4, _>")]
    pub collision_rate_pct: f64,
    #[serde(serialize_with = "fixed::<4, _>")]
    pub collision_ci_lo: f64,
    #[serde(serialize_with = "fixed::<4, _>")]
    pub collision_ci_hi: f64,
    #[serde(serialize_with = "fixed::<4, _>")]
    pub contact_onsets_mean: f64,
    #[serde(serialize_with = "fixed::<5, _>")]
    pub contact_time_s_mean: f64,
    #[serde(serialize_with = "fixed::<4, _>")]
    pub clearance_mm_mean: f64,
    #[serde(serialize_with = "fixed::<4, _>")]
    pub clearance_ci_lo: f64,
    #[serde(serialize_with = "fixed::<4, _>")]
    pub clearance_ci_hi: f64,
    #[serde(serialize_with = "fixed::<4, _>")]
    pub clearance_mm_p5: f64,
    #[serde(serialize_with = "fixed::<4, _>")]
    pub target_error_mm_median: f64,
    #[serde(serialize_with = "fixed::<4, _>")]
    pub target_error_mm_p95: f64,
    #[serde(serialize_with = "fixed::<3, _>")]
    pub reached_5mm_pct: f64,
    #[serde(serialize_with = "fixed::<4, _>")]
    pub time_to_5mm_s_median: f64,
    #[serde(serialize_with = "fixed::<4, _>")]
    pub jerk_rms_median: f64,
    #[serde(serialize_with = "fixed::<4, _>")]
    pub limit_hits_mean: f64,
    #[serde(serialize_with = "fixed::<4, _>")]
    pub ik_failures_mean: f64,
    #[serde(serialize_with = "fixed::<5, _>")]
    pub local_entropy_mean: f64,
}

crate::flat_csv_row!(LeaderboardRow);

impl From<&Entry> for LeaderboardRow {
    fn from(e: &Entry) -> Self {
        LeaderboardRow {
            rank: e.rank,
            solver: e.solver.clone(),
            scenes: e.scenes,
            diverged: e.diverged,
            collision_rate_pct: e.collision_rate_pct,
            collision_ci_lo: e.collision_ci_pct[0],
            collision_ci_hi: e.collision_ci_pct[1],
            contact_onsets_mean: e.contact_onsets_mean,
            contact_time_s_mean: e.contact_time_s_mean,
            clearance_mm_mean: e.clearance_mm_mean,
            clearance_ci_lo: e.clearance_mm_ci[0],
            clearance_ci_hi: e.clearance_mm_ci[1],
            clearance_mm_p5: e.clearance_mm_p5,
            target_error_mm_median: e.target_error_mm_median,
            target_error_mm_p95: e.target_error_mm_p95,
            reached_5mm_pct: e.reached_5mm_pct,
            time_to_5mm_s_median: e.time_to_5mm_s_median,
            jerk_rms_median: e.jerk_rms_median,
            limit_hits_mean: e.limit_hits_mean,
            ik_failures_mean: e.ik_failures_mean,
            local_entropy_mean: e.local_entropy_mean,
        }
    }
}

pub fn rows(entries: &[Entry]) -> Vec<LeaderboardRow> {
    entries.iter().map(LeaderboardRow::from).collect()
}
