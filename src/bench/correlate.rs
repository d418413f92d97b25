//! Balance versus physical safety, from `scenes.csv` alone: per solver and pooled, the local
//! attribution entropy against minimum clearance, collision occurrence, contact time and target
//! error (Spearman ρ and Pearson r with bootstrap CIs and permutation p-values; point-biserial and
//! a logistic fit for collisions), and across models (one point per solver) the paper's headline
//! claim: more balanced attributions ↔ larger clearance.
use super::scene_table::SceneTable;
use crate::error::{Error, Result};
use crate::figures::scatter_fit::{scatter_fit_svg, Band, ScatterFit};
use crate::stats;
use crate::util::atomic_file::write_bytes_atomically;
use std::fmt::Write as _;
use std::path::Path;

pub const OUTCOMES: [&str; 4] = [
    "min_clearance_mm",
    "collided",
    "contact_time_s",
    "final_error_mm",
];

fn outcome(table: &SceneTable, row: &[String], name: &str) -> f64 {
    if name == "collided" {
        (table.num(row, "contact_onsets") > 0.0) as u8 as f64
    } else {
        table.num(row, name)
    }
}

fn opt(x: Option<f64>) -> String {
    x.filter(|v| v.is_finite())
        .map(|v| format!("{v:.5}"))
        .unwrap_or_default()
}

/// Writes `correlation.csv`, `correlation_models.csv` and `balance_vs_clearance.svg` into `out`;
/// returns a short text summary of the across-model test.
pub fn correlate(
    table: &SceneTable,
    n_boot: usize,
    n_perm: usize,
    seed: u64,
    out: &Path,
) -> Result<String> {
    std::fs::create_dir_all(out).map_err(|e| Error::io(out, e))?;
    let mut csv = String::from("scope,outcome,n,spearman_rho,spearman_ci_lo,spearman_ci_hi,p_perm_spearman,pearson_r,pearson_ci_lo,pearson_ci_hi,p_perm_pearson,point_biserial,logit_slope,logit_ci_lo,logit_ci_hi,note\n");
    let mut scopes: Vec<(String, Vec<&Vec<String>>)> = table
        .solvers()
        .into_iter()
        .map(|s| {
            (
                s.clone(),
                table
                    .rows
                    .iter()
                    .filter(|r| table.text(r, "solver") == s)
                    .collect(),
            )
        })
        .collect();
    scopes.push(("pooled".into(), table.rows.iter().collect()));
    for (scope, rows) in &scopes {
        for name in OUTCOMES {
            let pairs: Vec<(f64, f64)> = rows
                .iter()
                .map(|r| (table.num(r, "local_entropy"), outcome(table, r, name)))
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
            let _ = writeln!(
                csv,
                "{scope},{name},{},{},{},{},{},{},{},{},{},{},{},{},{},\"{}\"",
                x.len(),
                opt(s.map(|s| s.spearman_rho)),
                opt(s.map(|s| s.spearman_ci[0])),
                opt(s.map(|s| s.spearman_ci[1])),
                opt(s.map(|s| s.p_perm_spearman)),
                opt(s.map(|s| s.pearson_r)),
                opt(s.map(|s| s.pearson_ci[0])),
                opt(s.map(|s| s.pearson_ci[1])),
                opt(s.map(|s| s.p_perm_pearson)),
                opt(pb),
                opt(logit.map(|l| l.0)),
                opt(logit.map(|l| l.1)),
                opt(logit.map(|l| l.2)),
                note.replace('"', "'")
            );
        }
    }
    write_bytes_atomically(&out.join("correlation.csv"), csv.as_bytes())?;

    // Across models: one point per solver (mean local entropy, mean minimum clearance).
    let mut points = Vec::new();
    let mut mcsv = String::from("solver,mean_local_entropy,mean_min_clearance_mm,collision_rate\n");
    for (scope, rows) in scopes.iter().filter(|(s, _)| s != "pooled") {
        let e: Vec<f64> = rows
            .iter()
            .map(|r| table.num(r, "local_entropy"))
            .filter(|v| v.is_finite())
            .collect();
        let c: Vec<f64> = rows
            .iter()
            .map(|r| table.num(r, "min_clearance_mm"))
            .filter(|v| v.is_finite())
            .collect();
        let col = rows
            .iter()
            .filter(|r| table.num(r, "contact_onsets") > 0.0)
            .count() as f64
            / rows.len().max(1) as f64;
        if let (Ok(me), Ok(mc)) = (stats::mean(&e), stats::mean(&c)) {
            points.push((me, mc));
            let _ = writeln!(mcsv, "{scope},{me:.6},{mc:.4},{col:.5}");
        }
    }
    write_bytes_atomically(&out.join("correlation_models.csv"), mcsv.as_bytes())?;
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
