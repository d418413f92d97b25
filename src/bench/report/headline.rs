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
    if let Some(why) = networks_sentence(entries, exact) {
        out.push(Block::Paragraph(why));
    }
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

/// The networks against the exact solver under `direct`, in two sentences: the best network
/// and who shares the exact solver's rank group; for the others, whether most of each one's
/// gap is misses without contact (accuracy) or extra collisions (safety).
fn networks_sentence(entries: &[LeaderboardRow], exact: &str) -> Option<String> {
    let direct = of_executor(entries, Executor::Direct);
    let reference = exact_row(&direct, exact)?;
    let nets: Vec<&LeaderboardRow> = direct
        .iter()
        .copied()
        .filter(|e| e.identity.solver_kind == SolverKind::Network)
        .collect();
    let best = nets.first()?;
    let mut s = format!(
        "Networks under direct: the best, {} (median IK error {:.2} mm), succeeds in {:.1}%, \
         {:+.1} pp [{:.1}, {:.1}] against {exact}",
        best.solver,
        best.ik_error_mm_median,
        best.success_5mm_pct,
        best.success_diff_vs_analytic_pp,
        best.success_diff_ci_lo,
        best.success_diff_ci_hi
    );
    let (tied, behind): (Vec<&LeaderboardRow>, Vec<&LeaderboardRow>) = nets
        .iter()
        .partition(|e| e.rank_group == reference.rank_group);
    s += &match tied.len() {
        0 => format!("; no network is in {exact}'s rank group."),
        n => format!(
            "; {n} of {} networks share {exact}'s rank group ({}).",
            nets.len(),
            names(&tied)
        ),
    };
    if behind.is_empty() {
        return Some(s);
    }
    // The gap to the exact solver, split into extra collisions and the rest (misses).
    let extra_collisions = |e: &LeaderboardRow| e.collision_pct - reference.collision_pct;
    let gap = |e: &LeaderboardRow| reference.success_5mm_pct - e.success_5mm_pct;
    let (accuracy, safety): (Vec<&LeaderboardRow>, Vec<&LeaderboardRow>) = behind
        .iter()
        .partition(|e| gap(e) - extra_collisions(e) >= extra_collisions(e));
    let (lo, hi) = behind
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), e| {
            (lo.min(gap(e)), hi.max(gap(e)))
        });
    let group = |rows: &[&LeaderboardRow], what: &str| match rows.len() {
        0 => None,
        n => Some(format!("{what} for {n} ({})", names(rows))),
    };
    let causes: Vec<String> = [
        group(&accuracy, "misses without contact (accuracy)"),
        group(&safety, "extra collisions (safety)"),
    ]
    .into_iter()
    .flatten()
    .collect();
    let trail = match behind.len() {
        1 => format!("The other one trails it by {hi:.1} pp"),
        n => format!("The other {n} trail it by {lo:.1}–{hi:.1} pp"),
    };
    s += &format!(" {trail}; most of the gap is {}.", causes.join(", and "));
    Some(s)
}

/// Solver names, comma-separated.
fn names(rows: &[&LeaderboardRow]) -> String {
    rows.iter()
        .map(|e| e.solver.as_str())
        .collect::<Vec<_>>()
        .join(", ")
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

    /// Exact solver 70% success with 25% collisions; `close` ties with it; `blurry` loses 30 pp
    /// with 1 pp more collisions (accuracy); `reckless` loses 12 pp with 10 more (safety).
    #[test]
    fn the_networks_gap_is_split_into_accuracy_and_safety() {
        let mut exact = row("analytic", Executor::Direct, 1, 70.0);
        exact.collision_pct = 25.0;
        let net = |name: &str, group, success, collisions, diff| {
            let mut e = row(name, Executor::Direct, group, success);
            e.identity.solver_kind = SolverKind::Network;
            e.collision_pct = collisions;
            e.success_diff_vs_analytic_pp = diff;
            e.ik_error_mm_median = 1.5;
            e
        };
        let entries = vec![
            net("close", 1, 71.0, 25.0, 1.0),
            exact,
            row("dls", Executor::Direct, 1, 69.0),
            net("reckless", 2, 58.0, 35.0, -12.0),
            net("blurry", 3, 40.0, 26.0, -30.0),
        ];
        let text = to_markdown(&blocks(&entries, None));
        assert!(
            text.contains(
                "Networks under direct: the best, close (median IK error 1.50 mm), succeeds in \
                 71.0%, +1.0 pp [0.0, 0.0] against analytic; 1 of 3 networks share analytic's \
                 rank group (close). The other 2 trail it by 12.0–30.0 pp; most of the gap is \
                 misses without contact (accuracy) for 1 (blurry), and extra collisions \
                 (safety) for 1 (reckless)."
            ),
            "{text}"
        );
        // Without networks there is nothing to say about them.
        let classical = to_markdown(&blocks(&entries[1..3], None));
        assert!(!classical.contains("Networks under direct"), "{classical}");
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
                "| net | your model | 60.0 | -30.0 [0.0, 0.0] | 4.50 | 25 / 50 | 85.0 (3.0) |"
            ),
            "{text}"
        );
        // One network behind the exact solver, mostly by its collisions (20 of the 30 pp).
        assert!(
            text.contains(
                "The other one trails it by 30.0 pp; most of the gap is extra collisions \
                 (safety) for 1 (net)."
            ),
            "{text}"
        );
        let alone = to_markdown(&blocks(&entries[1..2], None));
        assert!(!alone.contains("Networks under direct"), "{alone}");
        assert!(alone.contains("No other solver ran"), "{alone}");
    }
}
