//! Failure attribution: for each network and input feature, does the feature's share of the
//! local attribution (path mean, `local_share_*`) differ between scenes that failed (collided or
//! missed 5 mm) and scenes that succeeded? Rank-biserial effect (failed vs succeeded) with a
//! bootstrap CI, Mann–Whitney p, BH-adjusted over every (network, feature) row.
use super::scene_rows::{self, is_baseline, BenchSceneRow};
use crate::figures::failure_profile::Profile;
use crate::stats::{self, BootstrapConfig};
use crate::util::csv_rows;
use crate::xai::FEATURE_NAMES;
use serde::{Deserialize, Serialize};

/// One row of `failure_attribution.csv`.
#[derive(Debug, Clone, Default, Serialize, Deserialize)]
pub struct FailureRow {
    pub solver: String,
    pub feature: String,
    pub n_failed: usize,
    pub n_succeeded: usize,
    #[serde(with = "csv_rows::finite5_opt")]
    pub mean_share_failed: Option<f64>,
    #[serde(with = "csv_rows::finite5_opt")]
    pub mean_share_succeeded: Option<f64>,
    #[serde(with = "csv_rows::finite5_opt")]
    pub rank_biserial: Option<f64>,
    #[serde(with = "csv_rows::finite5_opt")]
    pub ci_lo: Option<f64>,
    #[serde(with = "csv_rows::finite5_opt")]
    pub ci_hi: Option<f64>,
    #[serde(with = "csv_rows::finite5_opt")]
    pub p_value: Option<f64>,
    #[serde(with = "csv_rows::finite5_opt")]
    pub p_bh: Option<f64>,
    pub note: String,
}

crate::flat_csv_row!(FailureRow);

/// A scene failed when the arm collided or the end effector missed the target by more than 5 mm.
pub fn failed(r: &BenchSceneRow) -> bool {
    r.scene.collided || !r.scene.success_5mm
}

fn mean(v: &[f64]) -> Option<f64> {
    stats::mean(v).ok()
}

/// The rows (BH adjusted) and, per network with both groups, its mean profile.
pub fn failure_attribution(
    table: &[BenchSceneRow],
    n_boot: usize,
    seed: u64,
) -> (Vec<FailureRow>, Vec<Profile>) {
    let mut rows = Vec::new();
    let mut profiles = Vec::new();
    for solver in scene_rows::solvers(table)
        .iter()
        .filter(|s| !is_baseline(s))
    {
        let own: Vec<&BenchSceneRow> = scene_rows::of_solver(table, solver)
            .into_iter()
            .filter(|r| r.local.shares().iter().all(|v| v.is_finite()))
            .collect();
        let (bad, good): (Vec<&BenchSceneRow>, Vec<&BenchSceneRow>) =
            own.iter().partition(|r| failed(r));
        let mut profile = Profile {
            solver: solver.clone(),
            failed: [f64::NAN; 7],
            succeeded: [f64::NAN; 7],
            n_failed: bad.len(),
            n_succeeded: good.len(),
        };
        for (k, feature) in FEATURE_NAMES.iter().enumerate() {
            let a: Vec<f64> = bad.iter().map(|r| r.local.shares()[k]).collect();
            let b: Vec<f64> = good.iter().map(|r| r.local.shares()[k]).collect();
            profile.failed[k] = mean(&a).unwrap_or(f64::NAN);
            profile.succeeded[k] = mean(&b).unwrap_or(f64::NAN);
            let cfg = BootstrapConfig {
                n_resamples: n_boot,
                level: 0.95,
                seed: seed ^ k as u64,
            };
            let test = stats::rank_biserial_test(&a, &b, &cfg);
            let t = test.as_ref().ok();
            rows.push(FailureRow {
                solver: solver.clone(),
                feature: feature.to_string(),
                n_failed: a.len(),
                n_succeeded: b.len(),
                mean_share_failed: mean(&a),
                mean_share_succeeded: mean(&b),
                rank_biserial: t.map(|t| t.rank_biserial.estimate),
                ci_lo: t.map(|t| t.rank_biserial.lower),
                ci_hi: t.map(|t| t.rank_biserial.upper),
                p_value: t.map(|t| t.p_value),
                p_bh: None,
                note: test.err().map(|e| e.to_string()).unwrap_or_default(),
            });
        }
        if !bad.is_empty() && !good.is_empty() {
            profiles.push(profile);
        }
    }
    let family: Vec<usize> = (0..rows.len())
        .filter(|&i| rows[i].p_value.is_some())
        .collect();
    let p: Vec<f64> = family.iter().filter_map(|&i| rows[i].p_value).collect();
    if let Ok(adj) = stats::bh_adjust(&p) {
        for (&i, a) in family.iter().zip(adj) {
            rows[i].p_bh = Some(a);
        }
    }
    (rows, profiles)
}
