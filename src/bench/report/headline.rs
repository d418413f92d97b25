//! The report's first screen, generated from the leaderboard rows: the best solver under each
//! executor and whether the sanity rule holds (the exact solver in the top rank group of its
//! executor's rows), how far every other solver is from the exact one and why (near misses are
//! accuracy, collisions safety, goals in collision the solver's answer), and the balance study's
//! verdict in one line.
use crate::bench::analysis::leaderboard::reference_solver;
use crate::bench::report::document::{Block, Table};
use crate::schema::bench_scenes::SolverKind;
use crate::schema::leaderboard::LeaderboardRow;
use crate::sim::Executor;

/// The summary blocks; `balance_verdict` is the balance study's primary sentence, if it ran.
pub fn blocks(entries: &[LeaderboardRow], balance_verdict: Option<&str>) -> Vec<Block> {
    let bases: Vec<&str> = entries
        .iter()
        .map(|e| e.identity.base_solver.as_str())
        .collect();
    let Some(exact) = reference_solver(&bases) else {
        return vec![Block::Paragraph(
            "Summary: the exact solver did not run, so nothing is compared with it.".into(),
        )];
    };
    let mut out = vec![
        Block::Paragraph(format!(
            "Success: final error ≤ 5 mm and no contact. Best under each executor, and the exact \
             solver ({exact}) beside it; a rank group holds solvers that do not differ \
             significantly in success on the same scenes."
        )),
        Block::Table(winners(entries, exact)),
        Block::Paragraph(sanity_sentence(entries, exact)),
    ];
    let others = others_table(entries, exact);
    out.push(Block::Paragraph(if others.rows.is_empty() {
        "No other solver ran beside the exact one.".into()
    } else {
        format!(
            "Every other solver against {exact} (direct executor; Δ: paired difference in \
             success, 95% scene-bootstrap CI). Of its failed scenes: near misses end within \
             20 mm of the target without contact (accuracy), collisions touch an obstacle \
             (safety); under planned+filtered, a goal in collision is the solver's answer \
             inside an obstacle."
        )
    }));
    if !others.rows.is_empty() {
        out.push(Block::Table(others));
    }
    if let Some(v) = balance_verdict {
        out.push(Block::Paragraph(format!("Balance study (networks): {v}")));
    }
    out
}

/// The rows of one executor, in leaderboard order.
fn of_executor(entries: &[LeaderboardRow], executor: Executor) -> Vec<&LeaderboardRow> {
    entries.iter().filter(|e| e.executor == executor).collect()
}

/// The exact solver's row among one executor's `rows`.
fn exact_row<'a>(rows: &[&'a LeaderboardRow], exact: &str) -> Option<&'a LeaderboardRow> {
    rows.iter()
        .find(|e| e.identity.base_solver == exact)
        .copied()
}

/// The executors that ran, in `Executor::ALL` order.
fn executors(entries: &[LeaderboardRow]) -> Vec<Executor> {
    Executor::ALL
        .into_iter()
        .filter(|x| entries.iter().any(|e| e.executor == *x))
        .collect()
}

fn winners(entries: &[LeaderboardRow], exact: &str) -> Table {
    let mut t = Table::new(&[
        "executor",
        "best",
        "success 5 mm % [95% CI]",
        "in its rank group",
        "exact solver: success % (rank group)",
    ]);
    for x in executors(entries) {
        let rows = of_executor(entries, x);
        let best = rows[0];
        let tied: Vec<&str> = rows[1..]
            .iter()
            .filter(|e| e.rank_group == best.rank_group)
            .map(|e| e.solver.as_str())
            .collect();
        let exact_cell = exact_row(&rows, exact).map_or("did not run".into(), |e| {
            format!("{:.1} ({})", e.success_5mm_pct, e.rank_group)
        });
        t.push(vec![
            x.name().into(),
            best.solver.clone(),
            format!(
                "{:.1} [{:.1}, {:.1}]",
                best.success_5mm_pct, best.success_5mm_ci_lo, best.success_5mm_ci_hi
            ),
            if tied.is_empty() {
                "alone".into()
            } else {
                tied.join(", ")
            },
            exact_cell,
        ]);
    }
    t
}

/// Whether the exact solver is in the top rank group of every executor's rows, and where not.
fn sanity_sentence(entries: &[LeaderboardRow], exact: &str) -> String {
    let broken: Vec<String> = executors(entries)
        .into_iter()
        .filter_map(|x| {
            let rows = of_executor(entries, x);
            let e = exact_row(&rows, exact)?;
            (e.rank_group != rows[0].rank_group).then(|| {
                format!(
                    "{}: {} leads with {:.1}% (group {}), {exact} {:.1}% (group {})",
                    x.name(),
                    rows[0].solver,
                    rows[0].success_5mm_pct,
                    rows[0].rank_group,
                    e.success_5mm_pct,
                    e.rank_group
                )
            })
        })
        .collect();
    if broken.is_empty() {
        format!(
            "Sanity rule holds: under every executor {exact} is in the top rank group of that \
             executor's rows."
        )
    } else {
        format!(
            "Sanity rule FAILS — suspect the scenes or the metric before the result: {}.",
            broken.join("; ")
        )
    }
}

/// Percent of the failed scenes (100 − success) that `pct` (a percent of all scenes) makes up.
fn of_failures(pct: f64, success: f64) -> String {
    let failed = 100.0 - success;
    if failed <= 0.0 {
        "–".into()
    } else {
        format!("{:.0}", 100.0 * pct / failed)
    }
}

fn others_table(entries: &[LeaderboardRow], exact: &str) -> Table {
    let mut t = Table::new(&[
        "solver",
        "kind",
        "success 5 mm %",
        "Δ vs exact pp [CI]",
        "IK err mm median",
        "failures: near miss / collision %",
        "planned+filtered success % (goal in collision %)",
    ]);
    let combined = of_executor(entries, Executor::PlannedFiltered);
    for e in of_executor(entries, Executor::Direct)
        .into_iter()
        .filter(|e| e.identity.base_solver != exact)
    {
        let near_miss = e.success_20mm_pct - e.success_5mm_pct;
        let planned = combined
            .iter()
            .find(|c| c.identity.base_solver == e.identity.base_solver)
            .map_or("–".into(), |c| {
                format!("{:.1} ({:.1})", c.success_5mm_pct, c.goal_in_collision_pct)
            });
        t.push(vec![
            e.solver.clone(),
            match e.identity.is_users_model() {
                true => "your model".into(),
                false => kind_name(e.identity.solver_kind).into(),
            },
            format!("{:.1}", e.success_5mm_pct),
            format!(
                "{:.1} [{:.1}, {:.1}]",
                e.success_diff_vs_analytic_pp, e.success_diff_ci_lo, e.success_diff_ci_hi
            ),
            format!("{:.2}", e.ik_error_mm_median),
            format!(
                "{} / {}",
                of_failures(near_miss, e.success_5mm_pct),
                of_failures(e.collision_pct, e.success_5mm_pct)
            ),
            planned,
        ]);
    }
    t
}

fn kind_name(kind: SolverKind) -> &'static str {
    match kind {
        SolverKind::Analytic | SolverKind::Reference => "exact",
        SolverKind::Numerical => "numerical",
        SolverKind::Network => "network",
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::bench::report::document::to_markdown;
    use crate::schema::bench_scenes::SolverIdentity;

    fn row(solver: &str, executor: Executor, group: usize, success: f64) -> LeaderboardRow {
        let base = solver.split('+').next().unwrap();
        LeaderboardRow {
            rank_group: group,
            solver: solver.into(),
            success_5mm_pct: success,
            success_20mm_pct: success,
            executor,
            identity: SolverIdentity::new(base, None),
            ..LeaderboardRow::default()
        }
    }

    #[test]
    fn the_sanity_rule_is_judged_per_executor() {
        // Direct: analytic shares the top group; planned: dls+planned alone in a better group.
        let entries = vec![
            row("dls+planned", Executor::Planned, 1, 90.0),
            row("analytic+planned", Executor::Planned, 2, 80.0),
            row("dls", Executor::Direct, 3, 71.0),
            row("analytic", Executor::Direct, 3, 70.0),
        ];
        let text = to_markdown(&blocks(&entries, None));
        assert!(text.contains("| direct | dls | "), "{text}");
        assert!(text.contains("| analytic | 70.0 (3) |"), "{text}");
        assert!(
            text.contains("Sanity rule FAILS")
                && text.contains(
                    "planned: dls+planned leads with 90.0% (group 1), analytic 80.0% (group 2)"
                )
                && !text.contains("direct: dls leads"),
            "{text}"
        );
        let held = to_markdown(&blocks(&entries[2..], Some("no evidence")));
        assert!(held.contains("Sanity rule holds"), "{held}");
        assert!(
            held.contains("Balance study (networks): no evidence"),
            "{held}"
        );
    }

    /// 60% success, 40% failed: 10 points of near misses and 20 of collisions are 25% and 50%
    /// of the failures; the planned+filtered row's success and goals in collision beside it.
    #[test]
    fn failures_are_split_into_near_misses_and_collisions() {
        let mut net = row("net", Executor::Direct, 2, 60.0);
        net.success_20mm_pct = 70.0;
        net.collision_pct = 20.0;
        net.ik_error_mm_median = 4.5;
        net.success_diff_vs_analytic_pp = -30.0;
        let mut planned = row("net+planned+filtered", Executor::PlannedFiltered, 1, 85.0);
        planned.goal_in_collision_pct = 3.0;
        let entries = vec![planned, row("analytic", Executor::Direct, 1, 90.0), net];
        let text = to_markdown(&blocks(&entries, None));
        assert!(
            text.contains(
                "| net | network | 60.0 | -30.0 [0.0, 0.0] | 4.50 | 25 / 50 | 85.0 (3.0) |"
            ),
            "{text}"
        );
        let alone = to_markdown(&blocks(&entries[1..2], None));
        assert!(alone.contains("No other solver ran"), "{alone}");
    }
}
