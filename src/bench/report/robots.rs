//! The cross-robot table of `bench --robots …`, from each robot's bench folder alone
//! (`scenes.csv`, `leaderboard.csv`): the strata, the exact solver's and DLS's success and
//! collisions, the sanity rule and what the planning executors add.
use crate::bench::analysis::leaderboard::reference_solver;
use crate::bench::report::document::{self, Block, Table};
use crate::error::{Error, Result};
use crate::schema::bench_scenes;
use crate::schema::leaderboard::LeaderboardRow;
use crate::schema::robots::RobotRow;
use crate::sim::Stratum;
use crate::util::atomic_file::write_bytes_atomically;
use crate::util::csv_rows;
use std::path::Path;

/// The sanity rule: the exact solver succeeds on ≥ this share of `straight` scenes (%)…
pub const SANITY_SUCCESS_PCT: f64 = 95.0;
/// …and collides on ≤ this share of them (%).
pub const SANITY_COLLISION_PCT: f64 = 1.0;

const COLUMNS: &str = "robot | DoF | exact solver | scenes | straight / detour / narrow % | \
redraws per scene | exact success % | exact collision % | straight: exact success / collision % | \
sanity rule | DLS success % | DLS collision % | exact planned+filtered success / collision % | \
planned+filtered gain pp";

/// `robot`'s row from its bench folder `dir`; `dof`: its chain's joints.
pub fn row(robot: &str, dof: usize, dir: &Path) -> Result<RobotRow> {
    let board: Vec<LeaderboardRow> = csv_rows::read_rows(&dir.join("leaderboard.csv"))?;
    let names: Vec<&str> = board.iter().map(|r| r.solver.as_str()).collect();
    let missing = |what: &str| {
        Error::Invalid(format!(
            "{}: no {what} row (the cross-robot table needs the exact solver and dls)",
            dir.join("leaderboard.csv").display()
        ))
    };
    let exact = reference_solver(&names)
        .ok_or_else(|| missing("exact-solver"))?
        .to_string();
    let entry = |label: &str| board.iter().find(|r| r.solver == label);
    let direct = entry(&exact).ok_or_else(|| missing(&exact))?;
    let dls = entry("dls").ok_or_else(|| missing("dls"))?;
    let guarded = entry(&format!("{exact}+planned+filtered"));
    let scenes = bench_scenes::read(&dir.join("scenes.csv"))?;
    let exact_rows = bench_scenes::of_solver(&scenes, &exact);
    let n = exact_rows.len().max(1) as f64;
    let share =
        |s: Stratum| 100.0 * exact_rows.iter().filter(|r| r.scene.stratum == s).count() as f64 / n;
    let redraws = exact_rows
        .iter()
        .map(|r| r.scene.redraws as f64)
        .sum::<f64>()
        / n;
    let pf = |f: fn(&LeaderboardRow) -> f64| guarded.map_or(f64::NAN, f);
    Ok(RobotRow {
        robot: robot.to_string(),
        dof,
        exact_solver: exact.clone(),
        scenes: exact_rows.len(),
        straight_pct: share(Stratum::Straight),
        detour_pct: share(Stratum::Detour),
        narrow_pct: share(Stratum::Narrow),
        redraws_per_scene: redraws,
        exact_success_pct: direct.success_5mm_pct,
        exact_collision_pct: direct.collision_pct,
        exact_straight_success_pct: direct.straight_success_5mm_pct,
        exact_straight_collision_pct: direct.straight_collision_pct,
        sanity_rule_holds: direct.straight_success_5mm_pct >= SANITY_SUCCESS_PCT
            && direct.straight_collision_pct <= SANITY_COLLISION_PCT,
        dls_success_pct: dls.success_5mm_pct,
        dls_collision_pct: dls.collision_pct,
        exact_planned_filtered_success_pct: pf(|r| r.success_5mm_pct),
        exact_planned_filtered_collision_pct: pf(|r| r.collision_pct),
        planned_filtered_gain_pp: pf(|r| r.success_5mm_pct) - direct.success_5mm_pct,
    })
}

/// `robots.md` as report blocks.
pub fn blocks(rows: &[RobotRow]) -> Vec<Block> {
    let pct = |x: f64| format!("{x:.1}");
    let t = Table::with_columns(COLUMNS).with_rows(rows, |r| {
        vec![
            r.robot.clone(),
            r.dof.to_string(),
            r.exact_solver.clone(),
            r.scenes.to_string(),
            format!(
                "{:.0} / {:.0} / {:.0}",
                r.straight_pct, r.detour_pct, r.narrow_pct
            ),
            format!("{:.2}", r.redraws_per_scene),
            pct(r.exact_success_pct),
            pct(r.exact_collision_pct),
            format!(
                "{:.1} / {:.1}",
                r.exact_straight_success_pct, r.exact_straight_collision_pct
            ),
            if r.sanity_rule_holds {
                "holds"
            } else {
                "fails"
            }
            .to_string(),
            pct(r.dls_success_pct),
            pct(r.dls_collision_pct),
            format!(
                "{:.1} / {:.1}",
                r.exact_planned_filtered_success_pct, r.exact_planned_filtered_collision_pct
            ),
            format!("{:+.1}", r.planned_filtered_gain_pp),
        ]
    });
    vec![
        Block::Heading(1, "Every arm".into()),
        Block::Paragraph(format!(
            "One row per robot, from its own bench folder (same seed and suites). Exact = the \
             robot's exact solver, executed direct unless named. The sanity rule holds when the \
             exact solver succeeds on ≥ {SANITY_SUCCESS_PCT}% of the straight-stratum scenes with \
             ≤ {SANITY_COLLISION_PCT}% collisions. Gain = success under planned+filtered minus \
             under direct."
        )),
        Block::Table(t),
    ]
}

/// Writes `robots.csv` and `robots.md` into `out`; returns the Markdown.
pub fn write(out: &Path, rows: &[RobotRow]) -> Result<String> {
    csv_rows::write_rows(&out.join("robots.csv"), rows)?;
    let md = document::to_markdown(&blocks(rows));
    write_bytes_atomically(&out.join("robots.md"), md.as_bytes())?;
    Ok(md)
}
