//! The report stage: a function of the result files in one folder alone (`scenes.csv`,
//! `accuracy.csv`, `paper2d.csv`, `timings.csv`, `xai/`, `renders/`). It writes the leaderboard,
//! the correlations, the Markdown views, the figures, `summary.json` and `report.html`; Markdown
//! and HTML are both rendered from the same blocks. A missing input is an error naming the file.
pub mod document;
pub mod headline;
pub mod leaderboard_figures;
pub mod merge;
pub mod paper2d_table;
pub mod robots;
use crate::bench::analysis::balance_analysis;
use crate::bench::analysis::leaderboard;
use crate::bench::report::document::{Block, Table};
use crate::bench::run::accuracy;
use crate::bench::run::Shard;
use crate::bench::BenchConfig;
use crate::schema::timings::SolverTiming;

use crate::bench::report::leaderboard_figures as figures;
use crate::bench::zoo::table;
use crate::error::{Error, Result};
use crate::schema::accuracy::AccuracyRow;
use crate::schema::bench_scenes;
use crate::schema::paper2d::Paper2dRow;
use crate::schema::zoo::ZooRow;
use crate::util::atomic_file::write_bytes_atomically;
use crate::util::csv_rows::{self, CsvRow};
use serde::Serialize;
use std::path::{Path, PathBuf};
use std::time::Instant;

/// Columns of the latency table (from `timings.csv`).
const LATENCY_COLUMNS: &str =
    "solver | suite | scenes | IK µs/pose (batched) | simulation s | local attribution s | inference path";

pub const RESULTS_README: &str = include_str!("../../../results/README.md");

/// Wall-clock seconds per stage of one run (for `summary.json`).
#[derive(Debug, Clone, Default, Serialize)]
pub struct StageTimes {
    pub setup_and_zoo: f64,
    pub simulation_and_local_attribution: f64,
    pub global_attribution: f64,
    pub paper2d: f64,
    pub accuracy: f64,
    pub renders: f64,
}

impl StageTimes {
    pub fn to_json(&self) -> serde_json::Value {
        serde_json::to_value(self).unwrap_or_default()
    }
}

fn read_required<T: CsvRow>(out: &Path, name: &str) -> Result<Vec<T>> {
    let path = out.join(name);
    if !path.is_file() {
        return Err(Error::Invalid(format!(
            "{}: missing (the report needs every result file of the run)",
            path.display()
        )));
    }
    csv_rows::read_rows(&path)
}

fn write_text(out: &Path, name: &str, text: &str) -> Result<()> {
    write_bytes_atomically(&out.join(name), text.as_bytes())
}

/// The latency table from `timings.csv` (wall clock, machine dependent).
fn latency_blocks(timings: &[SolverTiming]) -> Vec<Block> {
    let t = Table::with_columns(LATENCY_COLUMNS).with_rows(timings, |r| {
        vec![
            r.solver.clone(),
            r.suite.name().to_string(),
            r.scenes.to_string(),
            format!("{:.4}", r.ik_us_per_pose),
            format!("{:.3}", r.sim_seconds),
            format!("{:.3}", r.attribution_seconds),
            r.inference_path.clone(),
        ]
    });
    vec![Block::Table(t)]
}

/// Writes every report file of `out` from its result files; returns the printed summary.
pub fn report(
    cfg: &BenchConfig,
    out: &Path,
    specs: &[String],
    shard: Shard,
    stages: &serde_json::Value,
    started: Instant,
) -> Result<String> {
    let table = bench_scenes::read(&out.join("scenes.csv"))?;
    let accuracy_rows: Vec<AccuracyRow> = read_required(out, "accuracy.csv")?;
    let paper2d_rows: Vec<Paper2dRow> = read_required(out, "paper2d.csv")?;
    let timings: Vec<SolverTiming> = read_required(out, "timings.csv")?;
    let zoo_rows: Vec<ZooRow> = read_required(out, "zoo.csv")?;

    let entries = leaderboard::compute(&table, cfg.seed, cfg.bootstrap_resamples)?;
    let archs = leaderboard::per_architecture(&entries);
    let study = balance_analysis::balance_analysis(
        &table,
        cfg.bootstrap_resamples,
        cfg.permutations,
        cfg.seed,
        out,
    )?;
    let headline = headline::blocks(&entries, study.summary.lines().next());
    let board = leaderboard::blocks(&entries, &archs);
    let board_md = document::to_markdown(&[headline.clone(), board.clone()].concat());
    write_text(out, "leaderboard.md", &board_md)?;
    csv_rows::write_rows(&out.join("leaderboard.csv"), &entries)?;
    let accuracy_blocks = accuracy::blocks(&accuracy_rows);
    let accuracy_md = document::to_markdown(&accuracy_blocks);
    write_text(out, "accuracy.md", &accuracy_md)?;
    let zoo_blocks = table::blocks(&zoo_rows);
    write_text(out, "zoo.md", &document::to_markdown(&zoo_blocks))?;
    let paper2d_blocks = paper2d_table::blocks(&paper2d_rows);
    write_text(out, "paper2d.md", &document::to_markdown(&paper2d_blocks))?;
    let mut latency = latency_blocks(&timings);
    latency.extend(accuracy::latency::blocks(&read_required::<
        crate::schema::accuracy::LatencyRow,
    >(
        out, "accuracy_latency.csv"
    )?));
    let latency_md = document::to_markdown(&latency);

    write_text(
        out,
        "success_rate.svg",
        &figures::success_bars_svg(&entries)?,
    )?;
    write_text(
        out,
        "collision_rate.svg",
        &figures::collision_bars_svg(&entries)?,
    )?;
    write_text(out, "pareto.svg", &figures::pareto_svg(&entries)?)?;
    write_text(
        out,
        "clearance_distribution.svg",
        &figures::clearance_distribution_svg(&table, &entries)?,
    )?;
    let sections = [
        ("Summary", headline),
        ("Leaderboard", board),
        ("Balance versus safety", study.blocks.clone()),
        ("IK accuracy", accuracy_blocks),
        ("Zoo networks (training)", zoo_blocks),
        ("Paper protocol (paper2d)", paper2d_blocks),
        (
            "Latency and timings (wall clock, machine dependent)",
            latency,
        ),
    ];
    let title = match &cfg.robot {
        Some(robot) => format!("iknet-bench report: {robot}"),
        None => "iknet-bench report".to_string(),
    };
    write_html(out, &title, &sections, &report_figures(out, &entries))?;
    let summary = serde_json::json!({
        "crate_version": env!("CARGO_PKG_VERSION"),
        "git_commit": env!("IKNET_BENCH_BUILD_COMMIT"),
        "config": cfg,
        "config_hash": cfg.hash(),
        "shard": shard,
        "solvers": specs,
        "inference_paths": timings
            .iter()
            .map(|t| (t.solver.clone(), serde_json::Value::from(t.inference_path.clone())))
            .collect::<serde_json::Map<_, _>>(),
        "timings_s": stages,
        "total_s": started.elapsed().as_secs_f64(),
        "balance_vs_clearance": study.summary,
    });
    write_text(
        out,
        "summary.json",
        &serde_json::to_string_pretty(&summary).unwrap_or_default(),
    )?;
    write_text(out, "README.md", RESULTS_README)?;
    Ok(format!(
        "{board_md}\n{accuracy_md}\n{}\n\n{latency_md}\nresults written to {} in {:.1} s",
        study.summary,
        out.display(),
        started.elapsed().as_secs_f64()
    ))
}

/// The figures of `report.html`, in order: bench charts, scene renders, per-solver heatmaps.
fn report_figures(
    out: &Path,
    entries: &[crate::schema::leaderboard::LeaderboardRow],
) -> Vec<(String, PathBuf)> {
    let mut figures: Vec<(String, PathBuf)> = vec![
        ("Success rate".into(), out.join("success_rate.svg")),
        (
            "Final error vs collision rate (Pareto)".into(),
            out.join("pareto.svg"),
        ),
        ("Collision rate".into(), out.join("collision_rate.svg")),
        (
            "Clearance distributions".into(),
            out.join("clearance_distribution.svg"),
        ),
    ];
    for (caption, file) in [
        (
            "Balance ↔ safety: effects of every design (forest plot)",
            "balance_forest.svg",
        ),
        (
            "Failure attribution: mean profile of failed vs succeeded scenes",
            "failure_profile.svg",
        ),
    ] {
        if out.join(file).is_file() {
            figures.push((caption.into(), out.join(file)));
        }
    }
    let balance = out.join("balance_vs_clearance.svg");
    if balance.is_file() {
        // Absent when fewer than two solvers give a line fit.
        figures.push((
            "Balance vs clearance (one point per solver)".into(),
            balance,
        ));
    }
    // Step-by-step renders of a few scenes (paper Figs. 10–15), when `bench` produced them.
    if let Ok(dir) = std::fs::read_dir(out.join("renders")) {
        let mut renders: Vec<PathBuf> = dir
            .filter_map(|e| e.ok())
            .map(|e| e.path())
            .filter(|p| p.extension().is_some_and(|x| x == "svg"))
            .collect();
        renders.sort();
        for r in renders {
            let name = r
                .file_stem()
                .and_then(|s| s.to_str())
                .unwrap_or("")
                .to_string();
            figures.push((format!("Scene render: {name}"), r));
        }
    }
    for e in entries {
        // Executor rows (`solver+executor`) share their solver's attributions: no folder.
        let heatmap = out
            .join("xai")
            .join(&e.solver)
            .join("importance_heatmap.svg");
        if heatmap.is_file() {
            figures.push((format!("{}: normalised SHAP importance", e.solver), heatmap));
        }
    }
    figures
}

const STYLE: &str = "body{font-family:sans-serif;margin:2em auto;max-width:1240px;padding:0 1em}\
h2{border-bottom:1px solid #ccc;padding-bottom:.2em;margin-top:2em}\
.table{overflow-x:auto}table{border-collapse:collapse;font-size:12px}\
th,td{border:1px solid #ccc;padding:2px 6px;text-align:left}th{background:#eee}\
figure{margin:1em 0}figure svg{max-width:100%;height:auto}\
figcaption{font-size:13px;color:#444}";

/// A self-contained `report.html`: the sections, then the SVG figures inlined (no external
/// files or scripts). Every figure scales to the page width.
fn write_html(
    out: &Path,
    title: &str,
    sections: &[(&str, Vec<Block>)],
    figures: &[(String, PathBuf)],
) -> Result<()> {
    let title = document::escape_html(title);
    let mut html = format!(
        "<!DOCTYPE html><html><head><meta charset=\"utf-8\"><meta name=\"viewport\" content=\"width=device-width\"><title>{title}</title><style>{STYLE}</style></head><body><h1>{title}</h1>\n"
    );
    for (title, blocks) in sections {
        html.push_str(&document::section_html(title, blocks));
    }
    html.push_str("<h2>Figures</h2>\n");
    for (caption, path) in figures {
        let svg = std::fs::read_to_string(path).map_err(|e| Error::io(path, e))?;
        let body = svg.find("<svg").map(|i| &svg[i..]).unwrap_or(&svg);
        html.push_str(&format!(
            "<figure>{}<figcaption>{}</figcaption></figure>\n",
            responsive_svg(body),
            document::escape_html(caption)
        ));
    }
    html.push_str("</body></html>\n");
    write_text(out, "report.html", &html)
}

/// Gives an inline SVG a viewBox from its width/height, so CSS can scale it to the page.
fn responsive_svg(svg: &str) -> String {
    let Some(end) = svg.find('>') else {
        return svg.to_string();
    };
    let open = &svg[..end];
    if open.contains("viewBox") {
        return svg.to_string();
    }
    let attr = |name: &str| -> Option<f64> {
        let key = format!(" {name}=\"");
        let start = open.find(&key)? + key.len();
        let len = open[start..].find('"')?;
        open[start..start + len].trim_end_matches("px").parse().ok()
    };
    match (attr("width"), attr("height")) {
        (Some(w), Some(h)) => format!("{open} viewBox=\"0 0 {w} {h}\"{}", &svg[end..]),
        _ => svg.to_string(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn svgs_get_a_view_box_so_they_scale() {
        let s = responsive_svg("<svg width=\"1600\" height=\"400\" xmlns=\"x\"><g/></svg>");
        assert!(
            s.starts_with(
                "<svg width=\"1600\" height=\"400\" xmlns=\"x\" viewBox=\"0 0 1600 400\">"
            ),
            "{s}"
        );
        let kept = "<svg viewBox=\"0 0 1 1\"></svg>";
        assert_eq!(responsive_svg(kept), kept);
    }
}
