//! Balance versus physical safety, from `scenes.csv` alone: per solver and pooled, the local
//! attribution entropy against minimum clearance, collision occurrence, contact time and target
//! error (Spearman ρ and Pearson r with bootstrap CIs and permutation p-values; point-biserial and
//! a logistic fit for collisions), and across models (one point per solver) the paper's headline
//! claim: more balanced attributions ↔ larger clearance.
use super::scene_rows::{self, BenchSceneRow};
use crate::error::{Error, Result};
use crate::figures::scatter_fit::{scatter_fit_svg, Band, ScatterFit};
use crate::stats;
use crate::util::atomic_file::write_bytes_atomically;
use crate::util::csv_rows::{self, finite_opt, fixed};
use serde::{Deserialize, Serialize};
use std::path::Path;

pub const OUTCOMES: [&str; 4] = [
    "min_clearance_mm",
    "collided",
    "contact_time_s",
    "final_error_mm",
];

fn outcome(row: &BenchSceneRow, name: &str) -> f64 {
    match name {
        "collided" => row.scene.collided as u8 as f64,
        "min_clearance_mm" => row.scene.min_clearance_mm,
        "contact_time_s" => row.scene.contact_time_s,
        "final_error_mm" => row.scene.final_error_mm,
        _ => f64::NAN,
    }
}

/// One row of `correlation.csv`: local entropy against one outcome within one scope (a solver or
/// all scenes pooled). Empty cells: undefined (see `note`).
#[derive(Debug, Clone, Default, Serialize, Deserialize)]
pub struct CorrelationRow {
    pub scope: String,
    pub outcome: String,
    pub n: usize,
    #[serde(serialize_with = "finite_opt::<5, _>")]
    pub spearman_rho: Option<f64>,
    #[serde(serialize_with = "finite_opt::<5, _>")]
    pub spearman_ci_lo: Option<f64>,
    #[serde(serialize_with = "finite_opt::<5, _>")]
    pub spearman_ci_hi: Option<f64>,
    #[serde(serialize_with = "finite_opt::<5, _>")]
    pub p_perm_spearman: Option<f64>,
    #[serde(serialize_with = "finite_opt::<5, _>")]
    pub pearson_r: Option<f64>,
    #[serde(serialize_with = "finite_opt::<5, _>")]
    pub pearson_ci_lo: Option<f64>,
    #[serde(serialize_with = "finite_opt::<5, _>")]
    pub pearson_ci_hi: Option<f64>,
    #[serde(serialize_with = "finite_opt::<5, _>")]
    pub p_perm_pearson: Option<f64>,
    #[serde(serialize_with = "finite_opt::<5, _>")]
    pub point_biserial: Option<f64>,
    #[serde(serialize_with = "finite_opt::<5, _>")]
    pub logit_slope: Option<f64>,
    #[serde(serialize_with = "finite_opt::<5, _>")]
    pub logit_ci_lo: Option<f64>,
    #[serde(serialize_with = "finite_opt::<5, _>")]
    pub logit_ci_hi: Option<f64>,
    pub note: String,
}

/// One row of `correlation_models.csv`: one point per solver of the across-model test.
#[derive(Debug, Clone, Default, Serialize, Deserialize)]
pub struct ModelPointRow {
    pub solver: String,
    #[serde(serialize_with = "fixed::<6, _>")]
    pub mean_local_entropy: f64,
    #[serde(serialize_with = "fixed::<4, _>")]
    pub mean_min_clearance_mm: f64,
    #[serde(serialize_with = "fixed::<5, _>")]
    pub collision_rate: f64,
}

crate::flat_csv_row!(CorrelationRow, ModelPointRow);

/// Writes `correlation.csv`, `correlation_models.csv` and `balance_vs_clearance.svg` into `out`;
/// returns a short text summary of the across-model test.
pub fn correlate(
    table: &[BenchSceneRow],
    n_boot: usize,
    n_perm: usize,
    seed: u64,
    out: &Path,
) -> Result<String> {
    std::fs::create_dir_all(out).map_err(|e| Error::io(out, e))?;
    let mut csv: Vec<CorrelationRow> = Vec::new();
    let mut scopes: Vec<(String, Vec<&BenchSceneRow>)> = scene_rows::solvers(table)
        .into_iter()
        .map(|s| (s.clone(), scene_rows::of_solver(table, &s)))
        .collect();
    scopes.push(("pooled".into(), table.iter().collect()));
    for (scope, rows) in &scopes {
        for name in OUTCOMES {
            let pairs: Vec<(f64, f64)> = rows
                .iter()
                .map(|r| (r.local.local_entropy, outcome(r, name)))
                .filter(|(a, b)| a.is_finite() && b.is_finite())
                .collect();
            let (x, y): (Vec<f64>, Vec<f64>) = pairs.iter().copied().unzip();
            let summary = stats::correlate(&x, &y, n_boot, n_perm, seed);
            let (pb, logit, note) = if name == "collided" {
                let yb: Vec<bool> = y.iter().map(|v| *v > 0.5).collect();
                let pb = stats::point_biserial(&yb, &x).ok();
                match stats::logistic_regression(&[&x], &yb, &stats::LogisticConfig::default()) {
                    Ok(f) => (
                        pb,
                        Some((f.coefficients[1], f.ci_lower[1], f.ci_upper[1])),
                        String::new(),
                    ),
                    Err(e) => (pb, None, format!("logistic: {e}")),
                }
            } else {
                (None, None, String::new())
            };
            let note = match &summary {
                Err(e) => format!("{note} correlation undefined: {e}")
                    .trim()
                    .to_string(),
                Ok(_) => note,
            };
            let s = summary.as_ref().ok();
            csv.push(CorrelationRow {
                scope: scope.clone(),
                outcome: name.to_string(),
                n: x.len(),
                spearman_rho: s.map(|s| s.spearman_rho),
                spearman_ci_lo: s.map(|s| s.spearman_ci[0]),
                spearman_ci_hi: s.map(|s| s.spearman_ci[1]),
                p_perm_spearman: s.map(|s| s.p_perm_spearman),
                pearson_r: s.map(|s| s.pearson_r),
                pearson_ci_lo: s.map(|s| s.pearson_ci[0]),
                pearson_ci_hi: s.map(|s| s.pearson_ci[1]),
                p_perm_pearson: s.map(|s| s.p_perm_pearson),
                point_biserial: pb,
                logit_slope: logit.map(|l| l.0),
                logit_ci_lo: logit.map(|l| l.1),
                logit_ci_hi: logit.map(|l| l.2),
                note,
            });
        }
    }
    csv_rows::write_rows(&out.join("correlation.csv"), &csv)?;

    // Across models: one point per solver (mean local entropy, mean minimum clearance).
    let mut points = Vec::new();
    let mut mcsv: Vec<ModelPointRow> = Vec::new();
    for (scope, rows) in scopes.iter().filter(|(s, _)| s != "pooled") {
        let e: Vec<f64> = rows
            .iter()
            .map(|r| r.local.local_entropy)
            .filter(|v| v.is_finite())
            .collect();
        let c: Vec<f64> = rows
            .iter()
            .map(|r| r.scene.min_clearance_mm)
            .filter(|v| v.is_finite())
            .collect();
        let col =
            rows.iter().filter(|r| r.scene.collided).count() as f64 / rows.len().max(1) as f64;
        if let (Ok(me), Ok(mc)) = (stats::mean(&e), stats::mean(&c)) {
            points.push((me, mc));
            mcsv.push(ModelPointRow {
                solver: scope.clone(),
                mean_local_entropy: me,
                mean_min_clearance_mm: mc,
                collision_rate: col,
            });
        }
    }
    csv_rows::write_rows(&out.join("correlation_models.csv"), &mcsv)?;
    let (x, y): (Vec<f64>, Vec<f64>) = points.iter().copied().unzip();
    let text = match stats::correlate(&x, &y, n_boot, n_perm, seed) {
        Ok(s) => {
            let verdict = if s.spearman_ci[0] > 0.0 {
                "supports"
            } else if s.spearman_ci[1] < 0.0 {
                "contradicts"
            } else {
                "neither supports nor contradicts"
            };
            format!(
                "across {} models: Spearman ρ(mean local entropy, mean min clearance) = {:.3} [95% CI {:.3}, {:.3}], permutation p = {:.3} — the data {verdict} the paper's claim that more balanced attributions go with larger clearance",
                s.n, s.spearman_rho, s.spearman_ci[0], s.spearman_ci[1], s.p_perm_spearman
            )
        }
        Err(e) => format!("across-model correlation undefined: {e}"),
    };
    if let Ok(f) = stats::fit_line(&x, &y) {
        let lo = x.iter().cloned().fold(f64::INFINITY, f64::min);
        let hi = x.iter().cloned().fold(f64::NEG_INFINITY, f64::max);
        let grid: Vec<f64> = (0..=20).map(|i| lo + (hi - lo) * i as f64 / 20.0).collect();
        let band = f.band(&grid, 0.95).ok().map(|b| Band {
            x: b.iter().map(|p| p.x).collect(),
            lower: b.iter().map(|p| p.lower).collect(),
            upper: b.iter().map(|p| p.upper).collect(),
        });
        let svg = scatter_fit_svg(&ScatterFit {
            points: &points,
            intercept: f.intercept,
            slope: f.slope,
            band: band.as_ref(),
            title: "Attribution balance vs clearance (one point per solver)",
            x_label: "mean local attribution entropy",
            y_label: "mean minimum clearance (mm)",
        });
        if let Ok(svg) = svg {
            write_bytes_atomically(&out.join("balance_vs_clearance.svg"), svg.as_bytes())?;
        }
    }
    Ok(text)
}
