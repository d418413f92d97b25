//! The leaderboard, computed from `scenes.csv` alone. It ranks what users care about: the share
//! of scenes a solver *succeeds* in (`success_5mm`: final error ≤ 5 mm and no contact), with its
//! Wilson 95% CI. Solvers are compared on the same scenes: the exact McNemar test of every pair,
//! Holm-corrected over all pairs (α = 0.05), puts solvers whose difference is not significant into
//! one rank group (walking down the ranking, a solver joins the current group unless it differs
//! significantly from the group's first member). Each row also carries the paired difference in
//! success to the analytic solver with a scene-bootstrap CI, collisions with their CI, final and
//! IK error, clipped clearance, the engine's penetration and force tails, and per-stratum success
//! and collision (`straight` / `detour` / `narrow` scenes of the feasibility certificate).
use crate::bench::report::document::{Block, Table};
use crate::error::Result;
use crate::schema::bench_scenes::{self, BenchSceneRow};
use crate::schema::leaderboard::LeaderboardRow;
use crate::sim::executor::planned::PlanStatus;
use crate::sim::{Executor, Stratum, Suite};
use crate::stats::{self, BootstrapConfig, Discordant};
use serde::Serialize;
use std::collections::HashMap;

/// Columns of the per-architecture table in `leaderboard.md`.
const ARCHITECTURE_COLUMNS: &str =
    "architecture | models | success 5 mm % | collision % | final err mm (median) | local entropy";

/// Family-wise error rate of the rank groups.
pub const RANK_GROUP_ALPHA: f64 = 0.05;
/// The strata of the feasibility certificate reported per solver.
pub const STRATA: [Stratum; 3] = [Stratum::Straight, Stratum::Detour, Stratum::Narrow];
/// The reference every solver is compared with (the sanity rule: the robot's exact solver):
/// `analytic` on the OpenManipulator-X, `reference` on every other arm.
pub const REFERENCE_SOLVERS: [&str; 2] = ["analytic", "reference"];

/// The exact solver's name among `solvers`, if it ran.
pub fn reference_solver<S: AsRef<str>>(solvers: &[S]) -> Option<&str> {
    solvers
        .iter()
        .map(AsRef::as_ref)
        .find(|s| REFERENCE_SOLVERS.contains(s))
}

/// Success and collision of one solver on the scenes of one stratum.
#[derive(Debug, Clone, Copy)]
struct StratumStats {
    scenes: usize,
    success_5mm_pct: f64,
    collision_pct: f64,
}

#[derive(Debug, Clone, Serialize)]
pub struct ArchitectureSummary {
    pub architecture: String,
    pub models: usize,
    pub success_5mm_pct: (f64, f64),
    pub collision_pct: (f64, f64),
    pub final_error_mm_median: (f64, f64),
    pub local_entropy_mean: (f64, f64),
}

fn finite(v: impl Iterator<Item = f64>) -> Vec<f64> {
    v.filter(|x| x.is_finite()).collect()
}

fn q(v: &[f64], p: f64) -> f64 {
    stats::quantile(v, p).unwrap_or(f64::NAN)
}

fn mean(v: &[f64]) -> f64 {
    stats::mean(v).unwrap_or(f64::NAN)
}

fn pct(count: usize, n: usize) -> f64 {
    if n == 0 {
        f64::NAN
    } else {
        100.0 * count as f64 / n as f64
    }
}

/// The scene a row belongs to: rows of different solvers with the same key are paired.
fn scene_key(r: &BenchSceneRow) -> (Suite, u64) {
    (r.scene.suite, r.scene.index)
}

/// success_5mm per scene key of one solver's rows.
fn successes(rows: &[&BenchSceneRow]) -> HashMap<(Suite, u64), bool> {
    rows.iter()
        .map(|r| (scene_key(r), r.scene.success_5mm))
        .collect()
}

/// The paired outcomes of two solvers on the scenes both ran, in the first solver's row order.
fn paired(a: &[&BenchSceneRow], b: &HashMap<(Suite, u64), bool>) -> (Vec<bool>, Vec<bool>) {
    a.iter()
        .filter_map(|r| b.get(&scene_key(r)).map(|&y| (r.scene.success_5mm, y)))
        .unzip()
}

fn stratum_stats(rows: &[&BenchSceneRow], stratum: Stratum) -> StratumStats {
    let of: Vec<&&BenchSceneRow> = rows.iter().filter(|r| r.scene.stratum == stratum).collect();
    StratumStats {
        scenes: of.len(),
        success_5mm_pct: pct(of.iter().filter(|r| r.scene.success_5mm).count(), of.len()),
        collision_pct: pct(of.iter().filter(|r| r.scene.collided).count(), of.len()),
    }
}

fn entry(rows: &[&BenchSceneRow], solver: &str) -> Result<LeaderboardRow> {
    let n = rows.len();
    let col = |f: &dyn Fn(&BenchSceneRow) -> f64| finite(rows.iter().map(|r| f(r)));
    let count = |f: &dyn Fn(&BenchSceneRow) -> bool| rows.iter().filter(|r| f(r)).count();
    let wilson = |k: usize| -> Result<[f64; 2]> {
        let w = stats::wilson_ci(k as u64, n as u64)?;
        Ok([100.0 * w.lower, 100.0 * w.upper])
    };
    let success = count(&|r| r.scene.success_5mm);
    let collided = count(&|r| r.scene.collided);
    let err = col(&|r| r.scene.final_error_mm);
    let [success_5mm_ci_lo, success_5mm_ci_hi] = wilson(success)?;
    let [collision_ci_lo, collision_ci_hi] = wilson(collided)?;
    let [straight, detour, narrow] = STRATA.map(|s| stratum_stats(rows, s));
    let first = rows.first();
    Ok(LeaderboardRow {
        executor: first.map(|r| r.scene.executor).unwrap_or_default(),
        identity: first.map(|r| r.identity.clone()).unwrap_or_default(),
        solver: solver.to_string(),
        scenes: n,
        diverged: count(&|r| r.scene.diverged()),
        success_5mm_pct: pct(success, n),
        success_5mm_ci_lo,
        success_5mm_ci_hi,
        success_10mm_pct: pct(count(&|r| r.scene.success_10mm), n),
        success_20mm_pct: pct(count(&|r| r.scene.success_20mm), n),
        collision_pct: pct(collided, n),
        collision_ci_lo,
        collision_ci_hi,
        final_error_mm_median: q(&err, 0.5),
        final_error_mm_p95: q(&err, 0.95),
        ik_error_mm_median: q(&col(&|r| r.scene.ik_error_mm), 0.5),
        clearance_mm_mean: mean(&col(&|r| r.scene.min_clearance_mm)),
        penetration_mm_p99: q(&col(&|r| r.scene.max_penetration_mm), 0.99),
        contact_force_n_p99: q(&col(&|r| r.scene.max_contact_force_n), 0.99),
        straight_scenes: straight.scenes,
        straight_success_5mm_pct: straight.success_5mm_pct,
        straight_collision_pct: straight.collision_pct,
        detour_scenes: detour.scenes,
        detour_success_5mm_pct: detour.success_5mm_pct,
        detour_collision_pct: detour.collision_pct,
        narrow_scenes: narrow.scenes,
        narrow_success_5mm_pct: narrow.success_5mm_pct,
        narrow_collision_pct: narrow.collision_pct,
        local_entropy_mean: mean(&col(&|r| r.local.local_entropy)),
        goal_in_collision_pct: plan_share(rows, PlanStatus::GoalInCollision, false),
        plan_failed_pct: plan_share(rows, PlanStatus::Failed, false),
        failures_goal_in_collision_pct: plan_share(rows, PlanStatus::GoalInCollision, true),
        failures_plan_failed_pct: plan_share(rows, PlanStatus::Failed, true),
        success_diff_vs_analytic_pp: f64::NAN,
        success_diff_ci_lo: f64::NAN,
        success_diff_ci_hi: f64::NAN,
        p_vs_analytic_holm: f64::NAN,
        ..LeaderboardRow::default()
    })
}

/// Share (%) of the rows — or of the failed rows (`failures_only`: not `success_5mm`) — whose
/// first plan ended with `status`; NaN when no row planned (the executor does not plan) or no row
/// is in the base.
fn plan_share(rows: &[&BenchSceneRow], status: PlanStatus, failures_only: bool) -> f64 {
    if rows
        .iter()
        .all(|r| r.scene.plan_status == PlanStatus::NotPlanned)
    {
        return f64::NAN;
    }
    let base: Vec<&&BenchSceneRow> = rows
        .iter()
        .filter(|r| !failures_only || !r.scene.success_5mm)
        .collect();
    if base.is_empty() {
        return f64::NAN;
    }
    let k = base
        .iter()
        .filter(|r| r.scene.plan_status == status)
        .count();
    pct(k, base.len())
}

/// Every solver's leaderboard row, ranked, with rank groups and the comparison to analytic.
pub fn compute(
    table: &[BenchSceneRow],
    seed: u64,
    resamples: usize,
) -> Result<Vec<LeaderboardRow>> {
    let solvers = bench_scenes::solvers(table);
    let rows: Vec<Vec<&BenchSceneRow>> = solvers
        .iter()
        .map(|s| bench_scenes::of_solver(table, s))
        .collect();
    let mut entries: Vec<LeaderboardRow> = solvers
        .iter()
        .zip(&rows)
        .map(|(s, r)| entry(r, s))
        .collect::<Result<_>>()?;

    // Exact McNemar for every pair of solvers on their common scenes, Holm over all pairs.
    let by_key: Vec<HashMap<(Suite, u64), bool>> = rows.iter().map(|r| successes(r)).collect();
    let mut pairs = Vec::new();
    let mut raw_p = Vec::new();
    for (a, rows_a) in rows.iter().enumerate() {
        for (b, key_b) in by_key.iter().enumerate().skip(a + 1) {
            let (x, y) = paired(rows_a, key_b);
            let d = Discordant::count(&x, &y)?;
            pairs.push((a, b));
            raw_p.push(stats::mcnemar_exact(d));
        }
    }
    let adjusted = stats::holm_adjust(&raw_p)?;
    let p_of = |a: usize, b: usize| -> f64 {
        let key = (a.min(b), a.max(b));
        pairs
            .iter()
            .position(|&p| p == key)
            .map_or(1.0, |i| adjusted[i])
    };

    // Paired difference to the reference, bootstrapped over the common scenes.
    let reference = reference_solver(&solvers).map(str::to_string);
    if let Some(r) = solvers.iter().position(|s| Some(s) == reference.as_ref()) {
        for (i, e) in entries.iter_mut().enumerate() {
            let (x, y) = paired(&rows[i], &by_key[r]);
            let diffs: Vec<f64> = x
                .iter()
                .zip(&y)
                .map(|(&a, &b)| 100.0 * (a as u8 as f64 - b as u8 as f64))
                .collect();
            e.success_diff_vs_analytic_pp = mean(&diffs);
            let cfg = BootstrapConfig {
                n_resamples: resamples,
                level: 0.95,
                seed,
            };
            [e.success_diff_ci_lo, e.success_diff_ci_hi] = stats::bootstrap_ci_mean(&diffs, &cfg)
                .map(|c| [c.lower, c.upper])
                .unwrap_or([f64::NAN; 2]);
            e.p_vs_analytic_holm = if i == r { 1.0 } else { p_of(i, r) };
        }
    }

    // Rank by success, then fewer collisions, then smaller final error; then group.
    let mut order: Vec<usize> = (0..entries.len()).collect();
    order.sort_by(|&a, &b| {
        let (ea, eb) = (&entries[a], &entries[b]);
        eb.success_5mm_pct
            .total_cmp(&ea.success_5mm_pct)
            .then(ea.collision_pct.total_cmp(&eb.collision_pct))
            .then(
                ea.final_error_mm_median
                    .total_cmp(&eb.final_error_mm_median),
            )
            .then(ea.solver.cmp(&eb.solver))
    });
    let mut group = 0;
    let mut leader = None;
    for (rank, &i) in order.iter().enumerate() {
        let same_group = leader.is_some_and(|l| p_of(l, i) >= RANK_GROUP_ALPHA);
        if !same_group {
            group += 1;
            leader = Some(i);
        }
        entries[i].rank = rank + 1;
        entries[i].rank_group = group;
    }
    entries.sort_by_key(|e| e.rank);
    Ok(entries)
}

/// Mean ± 95% t half-width across the seeds of each architecture (zoo members only).
pub fn per_architecture(entries: &[LeaderboardRow]) -> Vec<ArchitectureSummary> {
    let mut out = Vec::new();
    for arch in crate::nets::Architecture::ALL {
        let members: Vec<&LeaderboardRow> = entries
            .iter()
            .filter(|e| e.executor == Executor::Direct && e.identity.architecture == Some(arch))
            .collect();
        if members.is_empty() {
            continue;
        }
        let ci = |f: &dyn Fn(&LeaderboardRow) -> f64| {
            let v: Vec<f64> = members.iter().map(|e| f(e)).collect();
            match stats::mean_ci_t(&v, 0.95) {
                Ok(m) => (m.mean, m.half_width),
                Err(_) => (mean(&v), f64::NAN),
            }
        };
        out.push(ArchitectureSummary {
            architecture: arch.as_str().to_string(),
            models: members.len(),
            success_5mm_pct: ci(&|e| e.success_5mm_pct),
            collision_pct: ci(&|e| e.collision_pct),
            final_error_mm_median: ci(&|e| e.final_error_mm_median),
            local_entropy_mean: ci(&|e| e.local_entropy_mean),
        });
    }
    out
}

/// `v` with `decimals` decimals, or "–" where it is missing (NaN: a solver that was not
/// attributed, or a row that does not plan).
fn value_or_dash(v: f64, decimals: usize) -> String {
    if v.is_finite() {
        format!("{v:.decimals$}")
    } else {
        "–".into()
    }
}

fn ci_cell(v: f64, lo: f64, hi: f64) -> String {
    format!("{v:.1} [{lo:.1}, {hi:.1}]")
}

/// The leaderboard and the per-architecture summary as report blocks (`leaderboard.md`).
pub fn blocks(entries: &[LeaderboardRow], archs: &[ArchitectureSummary]) -> Vec<Block> {
    let names: Vec<&str> = entries.iter().map(|e| e.solver.as_str()).collect();
    let reference = reference_solver(&names).unwrap_or(REFERENCE_SOLVERS[0]);
    let delta_header = format!("Δ success vs {reference} pp [CI]");
    let mut header = vec![
        "rank (group)",
        "solver",
        "scenes",
        "success 5 mm % [95% CI]",
        "10 mm %",
        "20 mm %",
        delta_header.as_str(),
        "collision % [CI]",
        "final err mm median / p95",
        "IK err mm median",
        "clearance mm mean",
        "penetration p99 mm",
    ];
    let stratum_headers: Vec<String> = STRATA
        .iter()
        .map(|s| format!("{}: success / collision %", s.as_str()))
        .collect();
    header.extend(stratum_headers.iter().map(String::as_str));
    header.push("local entropy");
    let mut t = Table::new(&header);
    for e in entries {
        let mut row = vec![
            format!("{} ({})", e.rank, e.rank_group),
            match e.identity.is_users_model() {
                true => format!("{} (yours)", e.solver),
                false => e.solver.clone(),
            },
            e.scenes.to_string(),
            ci_cell(e.success_5mm_pct, e.success_5mm_ci_lo, e.success_5mm_ci_hi),
            format!("{:.1}", e.success_10mm_pct),
            format!("{:.1}", e.success_20mm_pct),
            ci_cell(
                e.success_diff_vs_analytic_pp,
                e.success_diff_ci_lo,
                e.success_diff_ci_hi,
            ),
            ci_cell(e.collision_pct, e.collision_ci_lo, e.collision_ci_hi),
            format!(
                "{:.2} / {:.1}",
                e.final_error_mm_median, e.final_error_mm_p95
            ),
            format!("{:.2}", e.ik_error_mm_median),
            format!("{:.1}", e.clearance_mm_mean),
            format!("{:.2}", e.penetration_mm_p99),
        ];
        let strata = [
            (
                e.straight_scenes,
                e.straight_success_5mm_pct,
                e.straight_collision_pct,
            ),
            (
                e.detour_scenes,
                e.detour_success_5mm_pct,
                e.detour_collision_pct,
            ),
            (
                e.narrow_scenes,
                e.narrow_success_5mm_pct,
                e.narrow_collision_pct,
            ),
        ];
        row.extend(strata.map(|(scenes, success, collision)| {
            if scenes == 0 {
                "–".to_string()
            } else {
                format!("{success:.1} / {collision:.1} (n={scenes})")
            }
        }));
        row.push(value_or_dash(e.local_entropy_mean, 3));
        t.push(row);
    }
    let mut intro = format!(
        "Ranked by success (final error ≤ 5 mm and no contact). Solvers in one rank group do \
         not differ significantly in success on the same scenes (exact McNemar, Holm-corrected \
         over all pairs, α = {RANK_GROUP_ALPHA}). Δ vs {reference}: paired difference in success, \
         95% scene-bootstrap CI."
    );
    if entries.iter().any(|e| e.local_entropy_mean.is_nan()) {
        intro.push_str(
            " Local entropy –: no scene of the solver was attributed (on arms other than the \
             OpenManipulator-X the exact solver, a reference of the balance study, is not \
             explained).",
        );
    }
    let mut blocks = vec![Block::Paragraph(intro), Block::Table(t)];
    blocks.extend(planning_blocks(entries));
    if !archs.is_empty() {
        blocks.push(Block::Paragraph(
            "Per architecture (mean ± 95% t half-width across seeds):".into(),
        ));
        let pm = |(m, h): (f64, f64), d: usize| format!("{m:.d$} ± {h:.d$}");
        let t = Table::with_columns(ARCHITECTURE_COLUMNS).with_rows(archs, |a| {
            vec![
                a.architecture.clone(),
                a.models.to_string(),
                pm(a.success_5mm_pct, 1),
                pm(a.collision_pct, 1),
                pm(a.final_error_mm_median, 2),
                pm(a.local_entropy_mean, 3),
            ]
        });
        blocks.push(Block::Table(t));
    }
    blocks
}

/// Where the planning executors' failures come from: the solver (its goal is in an obstacle) or
/// the planner (no path found), per row that plans.
fn planning_blocks(entries: &[LeaderboardRow]) -> Vec<Block> {
    let planned: Vec<&LeaderboardRow> = entries
        .iter()
        .filter(|e| e.goal_in_collision_pct.is_finite())
        .collect();
    if planned.is_empty() {
        return Vec::new();
    }
    let cell = |v: f64| value_or_dash(v, 1);
    let t = Table::new(&[
        "solver",
        "scenes",
        "success 5 mm %",
        "collision %",
        "goal in collision %",
        "plan failed %",
        "of failures: goal in collision % / plan failed %",
    ])
    .with_rows(planned, |e| {
        vec![
            e.solver.clone(),
            e.scenes.to_string(),
            format!("{:.1}", e.success_5mm_pct),
            format!("{:.1}", e.collision_pct),
            cell(e.goal_in_collision_pct),
            cell(e.plan_failed_pct),
            format!(
                "{} / {}",
                cell(e.failures_goal_in_collision_pct),
                cell(e.failures_plan_failed_pct)
            ),
        ]
    });
    vec![
        Block::Paragraph(
            "Planning executors: a goal in collision is the solver's failure (its answer puts the \
             arm into an obstacle), a failed plan the planner's; both episodes then run direct. \
             The last column splits the scenes that did not succeed."
                .into(),
        ),
        Block::Table(t),
    ]
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::schema::bench_scenes::{LocalBalanceColumns, SolverIdentity};
    use crate::schema::scenes::SceneRow;

    /// A scene row of `solver` on scene `index`: final error, collided, stratum.
    fn row(
        solver: &str,
        index: u64,
        error_mm: f64,
        collided: bool,
        stratum: Stratum,
    ) -> BenchSceneRow {
        BenchSceneRow {
            scene: SceneRow {
                suite: Suite::Static,
                index,
                solver: solver.into(),
                final_error_mm: error_mm,
                ik_error_mm: error_mm,
                collided,
                contact_onsets: collided as usize,
                success_5mm: error_mm <= 5.0 && !collided,
                success_10mm: error_mm <= 10.0 && !collided,
                success_20mm: error_mm <= 20.0 && !collided,
                min_clearance_mm: if collided { 0.0 } else { 30.0 + error_mm },
                stratum,
                ..SceneRow::default()
            },
            local: LocalBalanceColumns::default(),
            identity: SolverIdentity::new(solver, None),
        }
    }

    /// The sanity rule: on feasible scenes the exact solver succeeds; a solver that stops short
    /// of the target (and so touches nothing) must not rank above it. The old clearance-first
    /// ranking put it first.
    #[test]
    fn a_solver_that_misses_the_target_never_outranks_the_exact_one() {
        let mut table = Vec::new();
        for i in 0..40 {
            // analytic: exact, touches an obstacle on 2 detour scenes.
            let detour = i % 10 == 0;
            let stratum = if detour {
                Stratum::Detour
            } else {
                Stratum::Straight
            };
            table.push(row("analytic", i, 0.0, detour && i < 20, stratum));
            // short: 60 mm short of every target, never in contact, larger clearance.
            table.push(row("short", i, 60.0, false, stratum));
            // close: 3 mm off, collides on 3 straight scenes — statistically tied with analytic.
            table.push(row("close", i, 3.0, i % 10 == 7 && i < 30, stratum));
        }
        let e = compute(&table, 1, 200).unwrap();
        let names: Vec<&str> = e.iter().map(|e| e.solver.as_str()).collect();
        assert_eq!(names, ["analytic", "close", "short"], "{e:#?}");
        assert_eq!(e[0].success_5mm_pct, 95.0);
        assert_eq!(e[2].success_5mm_pct, 0.0);
        // analytic (38/40) and close (37/40) share a group; short is significantly worse.
        assert_eq!(
            (e[0].rank_group, e[1].rank_group, e[2].rank_group),
            (1, 1, 2)
        );
        assert!(e[2].p_vs_analytic_holm < 0.05);
        assert!(e[1].p_vs_analytic_holm >= 0.05);
        assert_eq!(e[2].success_diff_vs_analytic_pp, -95.0);
        assert!(e[2].success_diff_ci_hi < 0.0);
        assert_eq!(e[0].success_diff_vs_analytic_pp, 0.0);
        // Per stratum: analytic collides on 2 of its 4 detour scenes, on no straight one.
        assert_eq!(e[0].straight_scenes, 36);
        assert_eq!(e[0].straight_collision_pct, 0.0);
        assert_eq!(e[0].detour_scenes, 4);
        assert_eq!(e[0].detour_collision_pct, 50.0);
        assert_eq!(e[0].narrow_scenes, 0);
        // The clearance of the solver that stops short is larger: ranking by it would be wrong.
        assert!(e[2].clearance_mm_mean > e[0].clearance_mm_mean);
    }

    /// The planning split on hand-made rows: 10 planned episodes, 2 goals in collision and 1
    /// failed plan (none of them succeeds), 7 planned of which 5 succeed.
    #[test]
    fn planning_failures_are_split_into_goal_in_collision_and_planner() {
        let mut table = Vec::new();
        for i in 0..10 {
            let status = match i {
                0 | 1 => PlanStatus::GoalInCollision,
                2 => PlanStatus::Failed,
                _ => PlanStatus::Planned,
            };
            let error = if i < 5 { 50.0 } else { 1.0 };
            let mut r = row("net+planned", i, error, false, Stratum::Straight);
            r.scene.plan_status = status;
            table.push(r);
            let mut d = row("net", i, error, false, Stratum::Straight);
            d.scene.plan_status = PlanStatus::NotPlanned;
            table.push(d);
        }
        let e = compute(&table, 1, 100).unwrap();
        let planned = e.iter().find(|e| e.solver == "net+planned").unwrap();
        assert_eq!(planned.goal_in_collision_pct, 20.0);
        assert_eq!(planned.plan_failed_pct, 10.0);
        // 5 scenes failed: 2 of them had the goal in collision, 1 a failed plan.
        assert_eq!(planned.failures_goal_in_collision_pct, 40.0);
        assert_eq!(planned.failures_plan_failed_pct, 20.0);
        let direct = e.iter().find(|e| e.solver == "net").unwrap();
        assert!(direct.goal_in_collision_pct.is_nan() && direct.plan_failed_pct.is_nan());
        let text = crate::bench::report::document::to_markdown(&blocks(&e, &[]));
        assert!(
            text.contains("| net+planned | 10 | 50.0 | 0.0 | 20.0 | 10.0 | 40.0 / 20.0 |"),
            "{text}"
        );
    }

    /// A solver with no attributed scene shows "–" and the reason, not "NaN"; a table where
    /// every solver was attributed does not carry the sentence.
    #[test]
    fn an_unattributed_solver_shows_a_dash_for_local_entropy() {
        let mut table = Vec::new();
        for i in 0..6 {
            let mut exact = row("reference", i, 0.0, false, Stratum::Straight);
            exact.local.local_entropy = f64::NAN;
            let mut net = row("net", i, 1.0, false, Stratum::Straight);
            net.local.local_entropy = 0.5;
            table.extend([exact, net]);
        }
        let e = compute(&table, 1, 100).unwrap();
        let text = crate::bench::report::document::to_markdown(&blocks(&e, &[]));
        let line = |name: &str| {
            text.lines()
                .find(|l| l.contains(&format!("| {name} |")))
                .unwrap_or_else(|| panic!("no row of {name}: {text}"))
                .to_string()
        };
        assert!(line("reference").ends_with("| – |"), "{text}");
        assert!(line("net (yours)").ends_with("| 0.500 |"), "{text}");
        assert!(!text.contains("NaN") && text.contains("no scene of the solver was attributed"));
        let attributed: Vec<BenchSceneRow> = table
            .into_iter()
            .filter(|r| r.scene.solver == "net")
            .collect();
        let text = crate::bench::report::document::to_markdown(&blocks(
            &compute(&attributed, 1, 100).unwrap(),
            &[],
        ));
        assert!(!text.contains("attributed"), "{text}");
    }

    #[test]
    fn unpaired_scenes_are_left_out_of_the_paired_tests() {
        let table = vec![
            row("analytic", 0, 0.0, false, Stratum::Straight),
            row("analytic", 1, 0.0, false, Stratum::Straight),
            row("other", 1, 50.0, false, Stratum::Straight),
        ];
        let e = compute(&table, 1, 100).unwrap();
        let other = e.iter().find(|e| e.solver == "other").unwrap();
        assert_eq!(other.scenes, 1);
        assert_eq!(other.success_diff_vs_analytic_pp, -100.0);
    }
}
