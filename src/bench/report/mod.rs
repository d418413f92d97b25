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
pub mod solver_pages;
use crate::bench::analysis::balance_analysis;
use crate::bench::analysis::leaderboard;
use crate::bench::analysis::pairwise;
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
use std::path::Path;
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
    let comparisons = pairwise::compare_user_models(&table, cfg.seed, cfg.bootstrap_resamples)?;
    let mut headline = headline::blocks(&entries, study.summary.lines().next());
    headline.extend(
        pairwise::sentences(&comparisons)
            .into_iter()
            .map(Block::Paragraph),
    );
    write_figures(out, &table, &entries)?;
    let board = with_figures_after_first_table(leaderboard::blocks(&entries, &archs), out);
    let board_md = document::to_markdown(
        &[
            headline.clone(),
            pairwise::blocks(&comparisons),
            board.clone(),
        ]
        .concat(),
    );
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

    let failures: Vec<crate::schema::failure_attribution::FailureRow> =
        read_required(out, "failure_attribution.csv")?;
    let latency_rows: Vec<crate::schema::accuracy::LatencyRow> =
        read_required(out, "accuracy_latency.csv")?;
    let pages = solver_pages::blocks(&solver_pages::RunFiles {
        table: &table,
        entries: &entries,
        accuracy: &accuracy_rows,
        latency: &latency_rows,
        timings: &timings,
        failures: &failures,
        dir: out,
    });
    write_text(out, "solvers.md", &document::to_markdown(&pages))?;
    let mut balance = study.blocks.clone();
    balance.extend(present_figures(out, &BALANCE_FIGURES));
    let sections = [
        ("Summary", headline),
        ("Your models compared", pairwise::blocks(&comparisons)),
        ("Leaderboard", board),
        ("Balance versus safety", balance),
        ("IK accuracy", accuracy_blocks),
        ("Zoo networks (training)", zoo_blocks),
        ("Paper protocol (paper2d)", paper2d_blocks),
        (
            "Latency and timings (wall clock, machine dependent)",
            latency,
        ),
        ("Per solver", pages),
    ];
    let title = match &cfg.robot {
        Some(robot) => format!("iknet-bench report: {robot}"),
        None => "iknet-bench report".to_string(),
    };
    write_html(out, &title, &sections)?;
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

/// The leaderboard's figures (file, caption), written by [`write_figures`].
const LEADERBOARD_FIGURES: [(&str, &str); 7] = [
    ("success_rate.svg", "Success rate per solver"),
    ("collision_rate.svg", "Collision rate per solver"),
    (
        "accuracy_vs_success.svg",
        "Success vs IK error (Pareto: the solvers no other beats on both)",
    ),
    ("pareto.svg", "Final error vs collision rate (Pareto)"),
    (
        "strata.svg",
        "Success and collisions per stratum of the certificate",
    ),
    (
        "executor_effect.svg",
        "What each executor changes per solver",
    ),
    ("clearance_distribution.svg", "Clearance distributions"),
];

/// The balance study's figures, drawn by the study when it has the data for them.
const BALANCE_FIGURES: [(&str, &str); 3] = [
    (
        "balance_forest.svg",
        "Balance ↔ safety: effects of every design (forest plot)",
    ),
    (
        "balance_vs_clearance.svg",
        "Balance vs clearance (one point per solver)",
    ),
    (
        "failure_profile.svg",
        "Failure attribution: mean profile of failed vs succeeded scenes",
    ),
];

fn write_figures(
    out: &Path,
    table: &[crate::schema::bench_scenes::BenchSceneRow],
    entries: &[crate::schema::leaderboard::LeaderboardRow],
) -> Result<()> {
    write_text(
        out,
        "success_rate.svg",
        &figures::success_bars_svg(entries)?,
    )?;
    write_text(
        out,
        "collision_rate.svg",
        &figures::collision_bars_svg(entries)?,
    )?;
    write_text(
        out,
        "accuracy_vs_success.svg",
        &figures::accuracy_vs_success_svg(entries)?,
    )?;
    write_text(out, "pareto.svg", &figures::pareto_svg(entries)?)?;
    write_text(out, "strata.svg", &figures::strata_svg(entries)?)?;
    write_text(
        out,
        "executor_effect.svg",
        &figures::executor_effect_svg(entries)?,
    )?;
    write_text(
        out,
        "clearance_distribution.svg",
        &figures::clearance_distribution_svg(table, entries)?,
    )
}

/// Figure blocks for the files of `list` that exist in `out`.
fn present_figures(out: &Path, list: &[(&str, &str)]) -> Vec<Block> {
    list.iter()
        .filter(|(file, _)| out.join(file).is_file())
        .map(|(file, caption)| Block::figure(*caption, *file))
        .collect()
}

/// The leaderboard's blocks with its figures right below its main table.
fn with_figures_after_first_table(mut board: Vec<Block>, out: &Path) -> Vec<Block> {
    let at = board
        .iter()
        .position(|b| matches!(b, Block::Table(_)))
        .map_or(board.len(), |i| i + 1);
    let figures = present_figures(out, &LEADERBOARD_FIGURES);
    board.splice(at..at, figures);
    board
}

/// Sorts a table by the clicked column (numbers by value, then text; a second click reverses).
const SORT_SCRIPT: &str = "<script>document.querySelectorAll('table.sortable').forEach(function(t){\
var hs=t.tHead.rows[0].cells;Array.prototype.forEach.call(hs,function(th,i){th.title='click to sort';\
th.addEventListener('click',function(){var b=t.tBodies[0],rows=Array.prototype.slice.call(b.rows),\
dir=th.getAttribute('data-sort')==='asc'?-1:1;Array.prototype.forEach.call(hs,function(h){h.removeAttribute('data-sort')});\
th.setAttribute('data-sort',dir>0?'asc':'desc');function key(r){var s=r.cells[i]?r.cells[i].textContent.trim():'';\
var m=s.match(/^[-+]?[0-9]+(\\.[0-9]+)?(e[-+]?[0-9]+)?/i);return m?parseFloat(m[0]):s}\
rows.sort(function(p,q){var x=key(p),y=key(q),xn=typeof x==='number',yn=typeof y==='number';\
if(xn&&yn)return dir*(x-y);if(xn!==yn)return xn?-1:1;return dir*x.localeCompare(y)});\
rows.forEach(function(r){b.appendChild(r)})})})});</script>";

const STYLE: &str = "body{font-family:sans-serif;margin:2em auto;max-width:1240px;padding:0 1em}\
h2{border-bottom:1px solid #ccc;padding-bottom:.2em;margin-top:2em}\
.table{overflow-x:auto}table{border-collapse:collapse;font-size:12px}\
th,td{border:1px solid #ccc;padding:2px 6px;text-align:left}th{background:#eee;cursor:pointer}\
th[data-sort=asc]::after{content:' ▲'}th[data-sort=desc]::after{content:' ▼'}\
details.fold{margin:.6em 0}details.fold>summary{cursor:pointer;font-weight:bold;color:#235}\
.figures{display:grid;grid-template-columns:repeat(auto-fit,minmax(540px,1fr));gap:1em;align-items:start}\
figure{margin:0}.figures figure.wide{grid-column:1/-1}figure svg{max-width:100%;height:auto}\
figcaption{font-size:13px;color:#444}";

/// A self-contained `report.html`: the sections with their figures inlined and the sorting
/// script (no external files or scripts: it works offline from `file://`).
fn write_html(out: &Path, title: &str, sections: &[(&str, Vec<Block>)]) -> Result<()> {
    let title = document::escape_html(title);
    let mut html = format!(
        "<!DOCTYPE html><html><head><meta charset=\"utf-8\"><meta name=\"viewport\" content=\"width=device-width\"><title>{title}</title><style>{STYLE}</style></head><body><h1>{title}</h1>\n"
    );
    // A section without blocks (no model of the user's ran) is left out.
    for (title, blocks) in sections.iter().filter(|(_, b)| !b.is_empty()) {
        html.push_str(&document::section_html(title, blocks, out)?);
    }
    html.push_str(SORT_SCRIPT);
    html.push_str("</body></html>\n");
    write_text(out, "report.html", &html)
}
