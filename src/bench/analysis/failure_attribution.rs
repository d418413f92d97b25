//! Failure attribution: for each network and input feature, does the feature's share of the
//! local attribution (path mean, `local_share_*`) differ between scenes that went wrong and
//! scenes that did not? Two contrasts, because a weak network may succeed (≤ 5 mm, no contact)
//! in almost no scene, which leaves the success group empty:
//! - `collision`: collided vs collision-free scenes;
//! - `failure`: failed (collided or missed 5 mm) vs succeeded scenes.
//!
//! Rank-biserial effect (bad vs good group) with a bootstrap CI, Mann–Whitney p, BH-adjusted
//! over every (network, contrast, feature) row.
use crate::figures::failure_profile::Profile;
use crate::schema::bench_scenes::{self, is_baseline, BenchSceneRow};
use crate::schema::estimate_columns::{adjust_bh, EstimateColumns};
use crate::schema::failure_attribution::{Contrast, FailureRow};
use crate::stats::{self, BootstrapConfig};
use crate::xai::FEATURE_NAMES;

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
    for solver in bench_scenes::solvers(table)
        .iter()
        .filter(|s| !is_baseline(table, s))
    {
        let own: Vec<&BenchSceneRow> = bench_scenes::of_solver(table, solver)
            .into_iter()
            .filter(|r| r.local.shares().iter().all(|v| v.is_finite()))
            .collect();
        for contrast in Contrast::ALL {
            let (bad, good): (Vec<&BenchSceneRow>, Vec<&BenchSceneRow>) =
                own.iter().partition(|r| contrast.is_bad(r));
            let mut profile = Profile {
                solver: solver.clone(),
                contrast: contrast.as_str().to_string(),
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
                    contrast,
                    feature: feature.to_string(),
                    n_failed: a.len(),
                    n_succeeded: b.len(),
                    mean_share_failed: mean(&a),
                    mean_share_succeeded: mean(&b),
                    rank_biserial: t.map(|t| t.rank_biserial.estimate),
                    inference: EstimateColumns {
                        ci_lo: t.map(|t| t.rank_biserial.lower),
                        ci_hi: t.map(|t| t.rank_biserial.upper),
                        p_value: t.map(|t| t.p_value),
                        p_bh: None,
                    },
                    note: test.err().map(|e| e.to_string()).unwrap_or_default(),
                });
            }
            if !bad.is_empty() && !good.is_empty() {
                profiles.push(profile);
            }
        }
    }
    adjust_bh(rows.iter_mut().map(|r| &mut r.inference));
    (rows, profiles)
}
