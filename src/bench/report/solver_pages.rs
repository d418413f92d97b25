//! A section per solver (`solvers.md`, and folds in `report.html`): how it does under each
//! executor, its accuracy and latency, its worst scenes with their renders, and which inputs its
//! attributions lean on when it fails. Everything is read from the run's result files.
use crate::bench::analysis::worst_scenes;
use crate::bench::report::document::{Block, Table};
use crate::schema::accuracy::{AccuracyRow, LatencyRow};
use crate::schema::bench_scenes::{self, BenchSceneRow};
use crate::schema::failure_attribution::FailureRow;
use crate::schema::leaderboard::LeaderboardRow;
use crate::schema::timings::SolverTiming;
use crate::sim::Executor;
use std::path::Path;

/// Worst scenes listed per solver.
pub const WORST_SCENES: usize = 5;
/// Failure-attribution rows shown per solver (smallest adjusted p first).
const ATTRIBUTION_ROWS: usize = 4;

/// The result files a solver's page is drawn from.
pub struct RunFiles<'a> {
    pub table: &'a [BenchSceneRow],
    pub entries: &'a [LeaderboardRow],
    pub accuracy: &'a [AccuracyRow],
    pub latency: &'a [LatencyRow],
    pub timings: &'a [SolverTiming],
    pub failures: &'a [FailureRow],
    /// The results folder (for the renders and heatmaps that exist).
    pub dir: &'a Path,
}

fn dash(v: f64, decimals: usize) -> String {
    if v.is_finite() {
        format!("{v:.decimals$}")
    } else {
        "–".into()
    }
}

fn opt(v: Option<f64>, decimals: usize) -> String {
    dash(v.unwrap_or(f64::NAN), decimals)
}

/// The base solvers in leaderboard order of their best row.
fn base_solvers(entries: &[LeaderboardRow]) -> Vec<&str> {
    let mut out: Vec<&str> = Vec::new();
    for e in entries {
        if !out.contains(&e.identity.base_solver.as_str()) {
            out.push(&e.identity.base_solver);
        }
    }
    out
}

/// The variants of `base` an accuracy table lists (`improved-s1`, `improved-s1+refine`…).
fn is_variant(name: &str, base: &str) -> bool {
    name == base
        || name
            .strip_prefix(base)
            .is_some_and(|rest| rest.starts_with('+'))
}

fn executor_table(rows: &[&LeaderboardRow]) -> Table {
    Table::with_columns(
        "executor | rank (group) | success 5 mm % [95% CI] | collision % | IK err mm median | final err mm median | goal in collision %",
    )
    .with_rows(rows, |e| {
        vec![
            e.executor.name().to_string(),
            format!("{} ({})", e.rank, e.rank_group),
            format!(
                "{:.1} [{:.1}, {:.1}]",
                e.success_5mm_pct, e.success_5mm_ci_lo, e.success_5mm_ci_hi
            ),
            format!("{:.1}", e.collision_pct),
            dash(e.ik_error_mm_median, 2),
            dash(e.final_error_mm_median, 2),
            dash(e.goal_in_collision_pct, 1),
        ]
    })
}

fn accuracy_table(rows: &[&AccuracyRow]) -> Table {
    Table::with_columns(
        "set | solver | poses | position err mm median / p95 | orientation err deg median / p95 | failures",
    )
    .with_rows(rows, |r| {
        vec![
            r.set.clone(),
            r.solver.clone(),
            r.rows.to_string(),
            format!(
                "{} / {}",
                dash(r.position_error_mm_median, 4),
                dash(r.position_error_mm_p95, 3)
            ),
            format!(
                "{} / {}",
                dash(r.orientation_error_deg_median, 4),
                dash(r.orientation_error_deg_p95, 3)
            ),
            r.failures.to_string(),
        ]
    })
}

fn latency_blocks(base: &str, files: &RunFiles) -> Vec<Block> {
    let batched =
        Table::with_columns("solver | µs/pose batch 1 | µs/pose batch 1024 | inference path")
            .with_rows(
                files.latency.iter().filter(|r| is_variant(&r.solver, base)),
                |r| {
                    vec![
                        r.solver.clone(),
                        dash(r.us_per_pose_batch_1, 3),
                        dash(r.us_per_pose_batch_1024, 3),
                        r.inference_path.clone(),
                    ]
                },
            );
    let bench = Table::with_columns("row | suite | scenes | simulation s | plan ms median")
        .with_rows(
            files.timings.iter().filter(|t| is_variant(&t.solver, base)),
            |t| {
                vec![
                    t.solver.clone(),
                    t.suite.name().to_string(),
                    t.scenes.to_string(),
                    format!("{:.3}", t.sim_seconds),
                    dash(t.plan_ms_median, 3),
                ]
            },
        );
    vec![
        Block::Heading(3, "Latency (wall clock, machine dependent)".into()),
        Block::Table(batched),
        Block::Table(bench),
    ]
}

fn worst_table(rows: &[&BenchSceneRow]) -> Table {
    Table::with_columns(
        "suite | scene | stratum | outcome | final err mm | IK err mm | max penetration mm | min clearance mm | critical link",
    )
    .with_rows(rows, |r| {
        let s = &r.scene;
        let outcome = if s.diverged() {
            "diverged"
        } else if s.collided {
            "collision"
        } else {
            "miss"
        };
        vec![
            s.suite.name().to_string(),
            s.index.to_string(),
            s.stratum.as_str().to_string(),
            outcome.to_string(),
            dash(s.final_error_mm, 2),
            dash(s.ik_error_mm, 2),
            dash(s.max_penetration_mm, 2),
            dash(s.min_clearance_mm, 1),
            s.critical_link.clone(),
        ]
    })
}

fn attribution_blocks(base: &str, failures: &[FailureRow]) -> Vec<Block> {
    let mut rows: Vec<&FailureRow> = failures
        .iter()
        .filter(|r| r.solver == base && r.inference.p_bh.is_some())
        .collect();
    let mut blocks = vec![Block::Heading(3, "Failure attribution".into())];
    if rows.is_empty() {
        blocks.push(Block::Paragraph(
            "No failure attribution: the solver has no local attributions (the exact and \
             numerical solvers are not attributed), or too few failed scenes to compare."
                .into(),
        ));
        return blocks;
    }
    rows.sort_by(|a, b| {
        let p = |r: &FailureRow| r.inference.p_bh.unwrap_or(f64::INFINITY);
        p(a).total_cmp(&p(b))
            .then(a.contrast.as_str().cmp(b.contrast.as_str()))
            .then(a.feature.cmp(&b.feature))
    });
    rows.truncate(ATTRIBUTION_ROWS);
    blocks.push(Block::Paragraph(format!(
        "The {ATTRIBUTION_ROWS} input features whose attribution share differs most clearly \
         between the solver's bad scenes (collided, or failed) and the rest: rank-biserial \
         effect (> 0: a larger share in bad scenes) with its 95% bootstrap CI, \
         Benjamini–Hochberg-adjusted p (see balance_study.md)."
    )));
    blocks.push(Block::Table(
        Table::with_columns(
            "contrast | feature | bad / other scenes | mean share bad / other | rank-biserial [95% CI] | p (BH)",
        )
        .with_rows(rows, |r| {
            vec![
                r.contrast.as_str().to_string(),
                r.feature.clone(),
                format!("{} / {}", r.n_failed, r.n_succeeded),
                format!(
                    "{} / {}",
                    opt(r.mean_share_failed, 3),
                    opt(r.mean_share_succeeded, 3)
                ),
                format!(
                    "{} [{}, {}]",
                    opt(r.rank_biserial, 3),
                    opt(r.inference.ci_lo, 3),
                    opt(r.inference.ci_hi, 3)
                ),
                opt(r.inference.p_bh, 4),
            ]
        }),
    ));
    blocks
}

/// The renders of `base`'s rows in `renders/` (named `<suite>-<index>-<row label>.svg`), with
/// the scene each shows, and its importance heatmap when it was attributed.
fn figures(base: &str, dir: &Path) -> Vec<Block> {
    let files: Vec<String> = std::fs::read_dir(dir.join("renders"))
        .map(|d| {
            d.filter_map(|e| e.ok())
                .filter_map(|e| e.file_name().into_string().ok())
                .collect()
        })
        .unwrap_or_default();
    let mut renders: Vec<(String, String)> = files
        .into_iter()
        .filter_map(|file| {
            let stem = file.strip_suffix(".svg")?;
            let mut parts = stem.splitn(3, '-');
            let (suite, index, label) = (parts.next()?, parts.next()?, parts.next()?);
            // Suite names have dashes too (`static-unfiltered`): the index is the first number.
            let (suite, index, label): (String, u64, String) = match index.parse::<u64>() {
                Ok(i) => (suite.to_string(), i, label.to_string()),
                Err(_) => {
                    let (i, label) = label.split_once('-')?;
                    (
                        format!("{suite}-{index}"),
                        i.parse().ok()?,
                        label.to_string(),
                    )
                }
            };
            is_variant(&label, base).then(|| {
                (
                    format!("renders/{file}"),
                    format!("{label} on {suite} scene {index}"),
                )
            })
        })
        .collect();
    renders.sort();
    let mut blocks: Vec<Block> = renders
        .into_iter()
        .map(|(file, caption)| Block::figure(caption, file))
        .collect();
    let heatmap = format!("xai/{base}/importance_heatmap.svg");
    if dir.join(&heatmap).is_file() {
        blocks.push(Block::figure(
            format!("{base}: normalised SHAP importance"),
            heatmap,
        ));
    }
    blocks
}

fn solver_page(base: &str, files: &RunFiles) -> Block {
    let rows: Vec<&LeaderboardRow> = files
        .entries
        .iter()
        .filter(|e| e.identity.base_solver == base)
        .collect();
    let direct = rows.iter().find(|e| e.executor == Executor::Direct);
    let summary = match direct {
        Some(d) => format!(
            "{base}: {:.1}% success, {:.1}% collisions under direct (rank {}); {} executor rows",
            d.success_5mm_pct,
            d.collision_pct,
            d.rank,
            rows.len()
        ),
        None => format!("{base}: {} executor rows", rows.len()),
    };
    let accuracy: Vec<&AccuracyRow> = files
        .accuracy
        .iter()
        .filter(|r| is_variant(&r.solver, base))
        .collect();
    let scene_rows: Vec<&BenchSceneRow> = bench_scenes::of_solver(files.table, base);
    let worst = worst_scenes::worst(&scene_rows, WORST_SCENES);
    let mut blocks = vec![
        Block::Table(executor_table(&rows)),
        Block::Heading(3, "IK accuracy".into()),
        Block::Table(accuracy_table(&accuracy)),
    ];
    blocks.extend(latency_blocks(base, files));
    blocks.push(Block::Heading(3, "Worst scenes (direct)".into()));
    blocks.push(match worst.is_empty() {
        true => Block::Paragraph("No failed scene.".into()),
        false => Block::Table(worst_table(&worst)),
    });
    blocks.extend(attribution_blocks(base, files.failures));
    blocks.extend(figures(base, files.dir));
    Block::Fold(summary, blocks)
}

/// The per-solver section: one fold per solver, in leaderboard order.
pub fn blocks(files: &RunFiles) -> Vec<Block> {
    let mut blocks = vec![
        Block::Heading(1, "Per solver".into()),
        Block::Paragraph(
            "One entry per solver (open it): its rows under each executor, its accuracy and \
             latency, its worst scenes under direct execution (diverged, then collisions by \
             penetration, then misses by final error) with renders of the scenes drawn, and \
             what its attributions show about its failures."
                .into(),
        ),
    ];
    blocks.extend(
        base_solvers(files.entries)
            .into_iter()
            .map(|base| solver_page(base, files)),
    );
    blocks
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn variants_match_their_base_only() {
        assert!(is_variant("improved-s1", "improved-s1"));
        assert!(is_variant("improved-s1+refine", "improved-s1"));
        assert!(!is_variant("improved-s10", "improved-s1"));
        assert!(!is_variant("dls", "analytic"));
    }

    #[test]
    fn renders_are_found_by_row_label_and_scene() {
        let dir = std::env::temp_dir().join(format!("iknet-pages-{}", std::process::id()));
        std::fs::create_dir_all(dir.join("renders")).unwrap();
        for f in [
            "static-0-analytic.svg",
            "dynamic-12-analytic+planned+filtered.svg",
            "static-unfiltered-3-analytic.svg",
            "static-0-dls.svg",
        ] {
            std::fs::write(dir.join("renders").join(f), "<svg/>").unwrap();
        }
        let captions: Vec<String> = figures("analytic", &dir)
            .into_iter()
            .map(|b| match b {
                Block::Figure(f) => f.caption,
                other => panic!("{other:?}"),
            })
            .collect();
        assert_eq!(
            captions,
            [
                "analytic+planned+filtered on dynamic scene 12",
                "analytic on static scene 0",
                "analytic on static-unfiltered scene 3",
            ]
        );
        let _ = std::fs::remove_dir_all(&dir);
    }
}
