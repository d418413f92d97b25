//! Balance versus physical safety, from `scenes.csv` alone: the study of `balance_study` (every
//! design, `correlation.csv`, `balance_study.md`, the forest plot), the failure attribution, and
//! the descriptive one-point-per-solver scatter of the paper's headline claim.
use crate::bench::analysis::balance_study;
use crate::bench::analysis::failure_attribution;
use crate::bench::report::document::{self, Block};
use crate::error::{Error, Result};
use crate::figures::failure_profile::failure_profile_svg;
use crate::figures::forest::{forest_svg, ForestRow};
use crate::figures::scatter_fit::{scatter_fit_svg, Band, ScatterFit};
use crate::schema::bench_scenes::{self, BenchSceneRow};
use crate::schema::correlation::ModelPointRow;
use crate::schema::correlation::{Design, Outcome, StudyRow};
use crate::sim::Executor;
use crate::stats;
use crate::util::atomic_file::write_bytes_atomically;
use crate::util::csv_rows;
use std::path::Path;

/// What the study wrote: the printed summary and the report section's blocks.
#[derive(Debug, Clone)]
pub struct StudyOutput {
    pub summary: String,
    pub blocks: Vec<Block>,
}

/// Writes `correlation.csv`, `balance_study.md`, `balance_forest.svg`,
/// `failure_attribution.csv`, `failure_profile.svg`, `correlation_models.csv` and
/// `balance_vs_clearance.svg` into `out`.
pub fn balance_analysis(
    table: &[BenchSceneRow],
    n_boot: usize,
    n_perm: usize,
    seed: u64,
    out: &Path,
) -> Result<StudyOutput> {
    std::fs::create_dir_all(out).map_err(|e| Error::io(out, e))?;
    // The claim is about each network's own answers: executor rows (`solver+planned`, …) reuse
    // their solver's attributions and would count every network again, so the study reads the
    // `direct` rows.
    let direct: Vec<BenchSceneRow> = table
        .iter()
        .filter(|r| r.scene.executor == Executor::Direct)
        .cloned()
        .collect();
    let table = &direct[..];
    let rows = balance_study::study(table, n_boot, n_perm, seed);
    csv_rows::write_rows(&out.join("correlation.csv"), &rows)?;
    let has_networks = table.iter().any(|r| !r.identity.is_baseline());
    let solvers = bench_scenes::first_appearance(table, |r| r.scene.solver.as_str());
    let blocks = if has_networks {
        balance_study::blocks(&rows)
    } else {
        balance_study::no_networks_blocks(&solvers)
    };
    write_bytes_atomically(
        &out.join("balance_study.md"),
        document::to_markdown(&blocks).as_bytes(),
    )?;
    if has_networks {
        write_forest(&rows, out)?;
    } else {
        // Every effect is undefined without networks; a forest from an earlier run must not stay.
        let _ = std::fs::remove_file(out.join("balance_forest.svg"));
    }
    let (failures, profiles) = failure_attribution::failure_attribution(table, n_boot, seed);
    csv_rows::write_rows(&out.join("failure_attribution.csv"), &failures)?;
    if let Ok(svg) = failure_profile_svg(&profiles) {
        write_bytes_atomically(&out.join("failure_profile.svg"), svg.as_bytes())?;
    }
    let points = model_points(table);
    csv_rows::write_rows(&out.join("correlation_models.csv"), &points)?;
    let (x, y): (Vec<f64>, Vec<f64>) = points
        .iter()
        .map(|p| (p.mean_local_entropy, p.mean_min_clearance_mm))
        .unzip();
    let text = if has_networks {
        format!(
            "Within-scene, between-model: {}\nAcross architectures: {}\nall solvers, {}",
            balance_study::design_sentence(&rows, Design::WithinScene, "networks"),
            balance_study::design_sentence(&rows, Design::AcrossArchitectures, "architectures"),
            across_models_sentence(&x, &y, n_boot, n_perm, seed),
        )
    } else {
        balance_study::no_networks_sentence(&solvers)
    };
    write_scatter(&x, &y, out)?;
    Ok(StudyOutput {
        summary: text,
        blocks,
    })
}

/// The forest plot of every networks effect with its CI (`balance_forest.svg`).
fn write_forest(rows: &[StudyRow], out: &Path) -> Result<()> {
    let forest: Vec<ForestRow> = rows
        .iter()
        .filter(|r| !r.design.is_marginal())
        .filter(|r| r.scope.starts_with("networks") || r.scope == "architectures")
        .filter(|r| matches!(r.outcome, Outcome::MinClearanceMm | Outcome::Collided))
        .map(|r| ForestRow {
            label: format!(
                "{} · {} · {}",
                r.design.as_str(),
                r.scope,
                r.outcome.as_str()
            ),
            estimate: r.effect.unwrap_or(f64::NAN),
            lo: r.inference.ci_lo.unwrap_or(f64::NAN),
            hi: r.inference.ci_hi.unwrap_or(f64::NAN),
            highlight: r.verdict == "supported" || r.verdict == "contradicted",
        })
        .collect();
    if let Ok(svg) = forest_svg(
        "Balance ↔ safety: effects with 95% CIs (red: verdict supported/contradicted)",
        "effect (correlation scale)",
        &forest,
    ) {
        write_bytes_atomically(&out.join("balance_forest.svg"), svg.as_bytes())?;
    }
    Ok(())
}

/// Across models: one point per solver (mean local entropy, mean minimum clearance, collision
/// rate), for the solvers with both means.
fn model_points(table: &[BenchSceneRow]) -> Vec<ModelPointRow> {
    let mut points = Vec::new();
    for solver in bench_scenes::solvers(table) {
        let rows = bench_scenes::of_solver(table, &solver);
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
            points.push(ModelPointRow {
                solver,
                mean_local_entropy: me,
                mean_min_clearance_mm: mc,
                collision_rate: col,
            });
        }
    }
    points
}

/// The descriptive across-model Spearman correlation and its reading of the paper's claim.
fn across_models_sentence(x: &[f64], y: &[f64], n_boot: usize, n_perm: usize, seed: u64) -> String {
    match stats::correlation_summary(x, y, n_boot, n_perm, seed) {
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
    }
}

/// The scatter of the model points with a least-squares line and its 95% band
/// (`balance_vs_clearance.svg`).
fn write_scatter(x: &[f64], y: &[f64], out: &Path) -> Result<()> {
    let Ok(f) = stats::fit_line(x, y) else {
        return Ok(());
    };
    let lo = x.iter().cloned().fold(f64::INFINITY, f64::min);
    let hi = x.iter().cloned().fold(f64::NEG_INFINITY, f64::max);
    let grid: Vec<f64> = (0..=20).map(|i| lo + (hi - lo) * i as f64 / 20.0).collect();
    let band = f.band(&grid, 0.95).ok().map(|b| Band {
        x: b.iter().map(|p| p.x).collect(),
        lower: b.iter().map(|p| p.lower).collect(),
        upper: b.iter().map(|p| p.upper).collect(),
    });
    let points: Vec<(f64, f64)> = x.iter().copied().zip(y.iter().copied()).collect();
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
    Ok(())
}
