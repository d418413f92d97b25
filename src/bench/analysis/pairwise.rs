//! The user's models compared pairwise, computed from `scenes.csv` alone. Under each executor,
//! every model the user brought (`SolverIdentity::is_users_model`) is compared with the exact
//! solver, every zoo member, the user's other models (each pair once) and the remaining solvers
//! (DLS, the upstream IKNet) on the scenes both ran — rows of one (suite, index) are one scene.
//! Each comparison carries the paired difference in success and in collisions with a
//! scene-bootstrap 95% CI, the discordant counts and the exact McNemar p on success,
//! Holm-corrected over every comparison returned.
use crate::bench::analysis::leaderboard::reference_solver;
use crate::bench::report::document::{Block, Table};
use crate::error::Result;
use crate::schema::bench_scenes::{BenchSceneRow, SolverIdentity};
use crate::sim::{Executor, Suite};
use crate::stats::{self, BootstrapConfig, Discordant};
use serde::Serialize;
use std::collections::HashMap;

/// A difference is called significant when its Holm-corrected p is below this.
pub const SIGNIFICANCE_ALPHA: f64 = 0.05;

/// Columns of the per-executor table.
const COLUMNS: &str = "your model | compared with | role | scenes | success % (yours / theirs) | \
                       Δ success pp [95% CI] | Δ collision pp [95% CI] | \
                       discordant (yours only / theirs only) | p (Holm) | verdict";

/// What the solver a user model is compared with is.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum ComparatorRole {
    /// The arm's exact solver (`analytic` or `reference`).
    Exact,
    /// A member of the model zoo (it has an architecture).
    ZooMember,
    /// Another model the user brought.
    UserModel,
    /// Anything else: DLS, the upstream IKNet.
    Other,
}

impl ComparatorRole {
    /// The role as the report's `role` column shows it.
    pub fn as_str(self) -> &'static str {
        match self {
            ComparatorRole::Exact => "exact solver",
            ComparatorRole::ZooMember => "zoo member",
            ComparatorRole::UserModel => "your model",
            ComparatorRole::Other => "other",
        }
    }

    /// The role of a solver with `identity`; `exact` is the exact solver's registry name under
    /// the same executor, if it ran.
    fn of(identity: &SolverIdentity, exact: Option<&str>) -> ComparatorRole {
        if identity.is_users_model() {
            ComparatorRole::UserModel
        } else if identity.architecture.is_some() {
            ComparatorRole::ZooMember
        } else if exact == Some(identity.base_solver.as_str()) {
            ComparatorRole::Exact
        } else {
            ComparatorRole::Other
        }
    }

    /// Position of the role in a model's list of comparators.
    fn order(self) -> u8 {
        match self {
            ComparatorRole::Exact => 0,
            ComparatorRole::ZooMember => 1,
            ComparatorRole::UserModel => 2,
            ComparatorRole::Other => 3,
        }
    }
}

/// The outcome of one comparison at [`SIGNIFICANCE_ALPHA`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Verdict {
    /// The user's model succeeds significantly more often.
    Better,
    /// The user's model succeeds significantly less often.
    Worse,
    NoSignificantDifference,
}

impl Verdict {
    pub fn as_str(self) -> &'static str {
        match self {
            Verdict::Better => "better",
            Verdict::Worse => "worse",
            Verdict::NoSignificantDifference => "no significant difference",
        }
    }
}

/// One user model compared with one other solver under one executor, on the scenes both ran.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PairedComparison {
    pub executor: Executor,
    /// The user model's row label (`scene.solver`).
    pub model: String,
    /// The comparator's row label.
    pub other: String,
    pub other_role: ComparatorRole,
    /// Scenes both ran.
    pub scenes: usize,
    /// Success (`success_5mm`) on the common scenes, %.
    pub model_success_pct: f64,
    pub other_success_pct: f64,
    /// Mean over the common scenes of 100 · (model − other) success.
    pub success_diff_pp: f64,
    /// Scene-bootstrap 95% CI of that mean; NaN when fewer than 2 scenes are common or the
    /// bootstrap fails.
    pub success_diff_ci: [f64; 2],
    /// The same for `collided`.
    pub collision_diff_pp: f64,
    pub collision_diff_ci: [f64; 2],
    /// Scenes only the model succeeded in.
    pub model_only_successes: u64,
    /// Scenes only the comparator succeeded in.
    pub other_only_successes: u64,
    /// Exact McNemar p on success, Holm-adjusted over every comparison returned together.
    pub p_holm: f64,
}

impl PairedComparison {
    /// Better / worse when `p_holm` < [`SIGNIFICANCE_ALPHA`], by the sign of the difference.
    pub fn verdict(&self) -> Verdict {
        if self.p_holm < SIGNIFICANCE_ALPHA && self.success_diff_pp > 0.0 {
            Verdict::Better
        } else if self.p_holm < SIGNIFICANCE_ALPHA && self.success_diff_pp < 0.0 {
            Verdict::Worse
        } else {
            Verdict::NoSignificantDifference
        }
    }
}

type SceneKey = (Suite, u64);

/// The scene a row belongs to: rows of different solvers with the same key are paired.
fn scene_key(r: &BenchSceneRow) -> SceneKey {
    (r.scene.suite, r.scene.index)
}

/// The rows of one row label under one executor.
struct Solver<'a> {
    label: &'a str,
    role: ComparatorRole,
    /// In file order, each scene once (its first row).
    rows: Vec<&'a BenchSceneRow>,
    by_scene: HashMap<SceneKey, &'a BenchSceneRow>,
}

/// The solvers of `executor`'s rows in order of first appearance.
fn solvers_of(table: &[BenchSceneRow], executor: Executor) -> Vec<Solver<'_>> {
    let mut labels: Vec<&str> = Vec::new();
    let mut identities: Vec<&SolverIdentity> = Vec::new();
    let mut rows: Vec<Vec<&BenchSceneRow>> = Vec::new();
    let mut by_scene: Vec<HashMap<SceneKey, &BenchSceneRow>> = Vec::new();
    for r in table.iter().filter(|r| r.scene.executor == executor) {
        let i = match labels.iter().position(|&l| l == r.scene.solver) {
            Some(i) => i,
            None => {
                labels.push(&r.scene.solver);
                identities.push(&r.identity);
                rows.push(Vec::new());
                by_scene.push(HashMap::new());
                labels.len() - 1
            }
        };
        if let std::collections::hash_map::Entry::Vacant(e) = by_scene[i].entry(scene_key(r)) {
            e.insert(r);
            rows[i].push(r);
        }
    }
    let bases: Vec<&str> = identities
        .iter()
        .map(|id| id.base_solver.as_str())
        .collect();
    let exact = reference_solver(&bases);
    labels
        .into_iter()
        .zip(identities)
        .zip(rows.into_iter().zip(by_scene))
        .map(|((label, identity), (rows, by_scene))| Solver {
            label,
            role: ComparatorRole::of(identity, exact),
            rows,
            by_scene,
        })
        .collect()
}

/// The rows of `a` and `b` on the scenes both ran, in `a`'s row order.
fn paired<'a>(a: &Solver<'a>, b: &Solver<'a>) -> Vec<(&'a BenchSceneRow, &'a BenchSceneRow)> {
    a.rows
        .iter()
        .filter_map(|&r| b.by_scene.get(&scene_key(r)).map(|&o| (r, o)))
        .collect()
}

fn mean(v: &[f64]) -> f64 {
    stats::mean(v).unwrap_or(f64::NAN)
}

/// Mean of `diffs` and its percentile bootstrap CI ([NaN, NaN] below 2 values or on failure).
fn mean_with_ci(diffs: &[f64], cfg: &BootstrapConfig) -> (f64, [f64; 2]) {
    let ci = if diffs.len() < 2 {
        [f64::NAN; 2]
    } else {
        stats::bootstrap_ci_mean(diffs, cfg)
            .map(|c| [c.lower, c.upper])
            .unwrap_or([f64::NAN; 2])
    };
    (mean(diffs), ci)
}

/// 100 · (a − b) per pair.
fn diffs_pp(a: &[bool], b: &[bool]) -> Vec<f64> {
    a.iter()
        .zip(b)
        .map(|(&x, &y)| 100.0 * (f64::from(u8::from(x)) - f64::from(u8::from(y))))
        .collect()
}

fn pct(v: &[bool]) -> f64 {
    if v.is_empty() {
        f64::NAN
    } else {
        100.0 * v.iter().filter(|&&x| x).count() as f64 / v.len() as f64
    }
}

/// One comparison with its raw (unadjusted) McNemar p in `p_holm`.
fn compare(
    executor: Executor,
    model: &Solver<'_>,
    other: &Solver<'_>,
    cfg: &BootstrapConfig,
) -> Result<Option<PairedComparison>> {
    let pairs = paired(model, other);
    if pairs.is_empty() {
        return Ok(None);
    }
    let (ms, os): (Vec<bool>, Vec<bool>) = pairs
        .iter()
        .map(|(m, o)| (m.scene.success_5mm, o.scene.success_5mm))
        .unzip();
    let (mc, oc): (Vec<bool>, Vec<bool>) = pairs
        .iter()
        .map(|(m, o)| (m.scene.collided, o.scene.collided))
        .unzip();
    let d = Discordant::count(&ms, &os)?;
    let (success_diff_pp, success_diff_ci) = mean_with_ci(&diffs_pp(&ms, &os), cfg);
    let (collision_diff_pp, collision_diff_ci) = mean_with_ci(&diffs_pp(&mc, &oc), cfg);
    Ok(Some(PairedComparison {
        executor,
        model: model.label.to_string(),
        other: other.label.to_string(),
        other_role: other.role,
        scenes: pairs.len(),
        model_success_pct: pct(&ms),
        other_success_pct: pct(&os),
        success_diff_pp,
        success_diff_ci,
        collision_diff_pp,
        collision_diff_ci,
        model_only_successes: d.only_a,
        other_only_successes: d.only_b,
        p_holm: stats::mcnemar_exact(d),
    }))
}

/// Every user model compared with the other solvers of its executor (see the module doc).
/// Executors in declaration order (`Executor::ALL`), models in order of first appearance, each
/// model's comparators: the exact solver, the zoo members, the user's later models, the others
/// (each group in order of first appearance). Comparisons without a common scene are left out;
/// empty when no user model ran.
pub fn compare_user_models(
    table: &[BenchSceneRow],
    seed: u64,
    resamples: usize,
) -> Result<Vec<PairedComparison>> {
    let cfg = BootstrapConfig {
        n_resamples: resamples,
        level: 0.95,
        seed,
    };
    let mut out = Vec::new();
    for executor in Executor::ALL {
        let solvers = solvers_of(table, executor);
        let models: Vec<usize> = (0..solvers.len())
            .filter(|&i| solvers[i].role == ComparatorRole::UserModel)
            .collect();
        for (k, &m) in models.iter().enumerate() {
            let mut others: Vec<usize> = (0..solvers.len())
                .filter(|&i| i != m)
                .filter(|&i| {
                    solvers[i].role != ComparatorRole::UserModel || models[k + 1..].contains(&i)
                })
                .collect();
            // Stable: first appearance within a role.
            others.sort_by_key(|&i| solvers[i].role.order());
            for o in others {
                out.extend(compare(executor, &solvers[m], &solvers[o], &cfg)?);
            }
        }
    }
    let raw: Vec<f64> = out.iter().map(|c| c.p_holm).collect();
    for (c, p) in out.iter_mut().zip(stats::holm_adjust(&raw)?) {
        c.p_holm = p;
    }
    Ok(out)
}

/// `v` with one decimal and its sign (a typographic minus), "0.0" for zero.
fn signed(v: f64) -> String {
    if !v.is_finite() {
        return "–".into();
    }
    let s = format!("{:.1}", v.abs());
    if s == "0.0" {
        s
    } else if v < 0.0 {
        format!("−{s}")
    } else {
        format!("+{s}")
    }
}

/// "[lo, hi]", or "[–]" when the CI is missing.
fn ci_bracket(ci: [f64; 2]) -> String {
    if ci.iter().all(|v| v.is_finite()) {
        format!("[{}, {}]", signed(ci[0]), signed(ci[1]))
    } else {
        "[–]".into()
    }
}

fn p_cell(p: f64) -> String {
    if p < 0.001 {
        "<0.001".into()
    } else {
        format!("{p:.3}")
    }
}

/// The section "Your models compared": one table per executor; empty without comparisons.
pub fn blocks(comparisons: &[PairedComparison]) -> Vec<Block> {
    if comparisons.is_empty() {
        return Vec::new();
    }
    let mut blocks = vec![
        Block::Heading(1, "Your models compared".into()),
        Block::Paragraph(format!(
            "Each of your models against the exact solver, every zoo member, your other models \
             and the remaining solvers under the same executor, paired on the scenes both ran. \
             Δ = your model minus the other, in percentage points, with its 95% scene-bootstrap \
             CI (– with fewer than two common scenes). p: exact McNemar test on success, \
             Holm-corrected over every comparison in these tables; a difference is called \
             significant when p < {SIGNIFICANCE_ALPHA}."
        )),
    ];
    for executor in Executor::ALL {
        let of: Vec<&PairedComparison> = comparisons
            .iter()
            .filter(|c| c.executor == executor)
            .collect();
        if of.is_empty() {
            continue;
        }
        blocks.push(Block::Heading(2, format!("under {}", executor.name())));
        let t = Table::with_columns(COLUMNS).with_rows(of, |c| {
            vec![
                c.model.clone(),
                c.other.clone(),
                c.other_role.as_str().to_string(),
                c.scenes.to_string(),
                format!("{:.1} / {:.1}", c.model_success_pct, c.other_success_pct),
                format!(
                    "{} {}",
                    signed(c.success_diff_pp),
                    ci_bracket(c.success_diff_ci)
                ),
                format!(
                    "{} {}",
                    signed(c.collision_diff_pp),
                    ci_bracket(c.collision_diff_ci)
                ),
                format!("{} / {}", c.model_only_successes, c.other_only_successes),
                p_cell(c.p_holm),
                c.verdict().as_str().to_string(),
            ]
        });
        blocks.push(Block::Table(t));
    }
    blocks
}

/// One sentence per user model under the direct executor: its success against the exact
/// solver's and how many zoo members it beats, loses to or ties with.
pub fn sentences(comparisons: &[PairedComparison]) -> Vec<String> {
    let direct: Vec<&PairedComparison> = comparisons
        .iter()
        .filter(|c| c.executor == Executor::Direct)
        .collect();
    let mut models: Vec<&str> = Vec::new();
    for c in &direct {
        if !models.contains(&c.model.as_str()) {
            models.push(&c.model);
        }
    }
    let mut out = Vec::new();
    for model in models {
        let of: Vec<&&PairedComparison> = direct.iter().filter(|c| c.model == model).collect();
        let mut s = format!("{model} (yours, direct): ");
        match of.iter().find(|c| c.other_role == ComparatorRole::Exact) {
            Some(e) => s.push_str(&format!(
                "{:.1}% success vs {:.1}% for the exact solver {} (Δ {} pp {})",
                e.model_success_pct,
                e.other_success_pct,
                e.other,
                signed(e.success_diff_pp),
                ci_bracket(e.success_diff_ci)
            )),
            None => s.push_str("no exact solver ran on the same scenes"),
        }
        let zoo: Vec<Verdict> = of
            .iter()
            .filter(|c| c.other_role == ComparatorRole::ZooMember)
            .map(|c| c.verdict())
            .collect();
        if !zoo.is_empty() {
            let count = |v: Verdict| zoo.iter().filter(|&&z| z == v).count();
            s.push_str(&format!(
                "; significantly better than {} of {} zoo member{}, worse than {}, no \
                 significant difference to {}",
                count(Verdict::Better),
                zoo.len(),
                if zoo.len() == 1 { "" } else { "s" },
                count(Verdict::Worse),
                count(Verdict::NoSignificantDifference)
            ));
        }
        s.push('.');
        out.push(s);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::bench::report::document::to_markdown;
    use crate::schema::bench_scenes::LocalBalanceColumns;
    use crate::schema::scenes::SceneRow;

    /// Which kind of solver a test row belongs to.
    #[derive(Clone, Copy)]
    enum Kind {
        /// The registry's solver of that name (analytic, reference, dls, upstream, a user file).
        Named,
        /// A zoo member (architecture set).
        Zoo,
    }

    /// A row of `label` (base solver `base`) under `executor` on (suite, index).
    #[allow(clippy::too_many_arguments)]
    fn row_full(
        base: &str,
        kind: Kind,
        executor: Executor,
        suite: Suite,
        index: u64,
        success: bool,
        collided: bool,
    ) -> BenchSceneRow {
        let label = match executor {
            Executor::Direct => base.to_string(),
            e => format!("{base}+{}", e.name()),
        };
        let mut identity = SolverIdentity::new(base, None);
        if let Kind::Zoo = kind {
            identity.architecture = Some(Default::default());
            identity.training_seed = Some(1);
        }
        BenchSceneRow {
            scene: SceneRow {
                suite,
                index,
                solver: label,
                executor,
                success_5mm: success,
                collided,
                ..SceneRow::default()
            },
            local: LocalBalanceColumns::default(),
            identity,
        }
    }

    /// A direct, static-suite row.
    fn row(base: &str, kind: Kind, index: u64, success: bool, collided: bool) -> BenchSceneRow {
        row_full(
            base,
            kind,
            Executor::Direct,
            Suite::Static,
            index,
            success,
            collided,
        )
    }

    /// C(n, k) as f64, by the product formula.
    fn choose(n: u64, k: u64) -> f64 {
        (0..k).fold(1.0, |acc, i| acc * (n - i) as f64 / (i + 1) as f64)
    }

    /// Two-sided exact binomial (McNemar) p by hand.
    fn mcnemar_by_hand(b: u64, c: u64) -> f64 {
        let n = b + c;
        let tail: f64 = (0..=b.min(c)).map(|k| choose(n, k)).sum::<f64>() / 2f64.powi(n as i32);
        (2.0 * tail).min(1.0)
    }

    /// The 10-scene table of the first test: analytic succeeds on every scene but 9; the user's
    /// model on 0, 1 and 9 (and collides on 3 and 4); a zoo member on 0, 1, 2 and 9.
    fn ten_scenes() -> Vec<BenchSceneRow> {
        let mut t = Vec::new();
        for i in 0..10 {
            t.push(row("analytic", Kind::Named, i, i != 9, false));
            t.push(row(
                "my_ik.onnx",
                Kind::Named,
                i,
                [0, 1, 9].contains(&i),
                i == 3 || i == 4,
            ));
            t.push(row(
                "improved-s1",
                Kind::Zoo,
                i,
                [0, 1, 2, 9].contains(&i),
                false,
            ));
        }
        t
    }

    #[test]
    fn differences_discordant_counts_and_holm_p_match_hand_computation() {
        let c = compare_user_models(&ten_scenes(), 7, 500).unwrap();
        assert_eq!(c.len(), 2, "{c:#?}");
        let exact = &c[0];
        assert_eq!(
            (exact.model.as_str(), exact.other.as_str(), exact.other_role),
            ("my_ik.onnx", "analytic", ComparatorRole::Exact)
        );
        assert_eq!(exact.scenes, 10);
        assert_eq!(exact.model_success_pct, 30.0);
        assert_eq!(exact.other_success_pct, 90.0);
        // Per-scene differences: +100 on scene 9, −100 on scenes 2..=8, 0 on 0 and 1.
        let by_hand = (100.0 - 7.0 * 100.0) / 10.0;
        assert!((exact.success_diff_pp - by_hand).abs() < 1e-12);
        assert!((exact.collision_diff_pp - 20.0).abs() < 1e-12);
        assert_eq!(
            (exact.model_only_successes, exact.other_only_successes),
            (1, 7)
        );
        // Raw p: 2·(C(8,0) + C(8,1))/2^8 = 18/256; the zoo member's: b = 0, c = 1 → 1. Holm
        // multiplies the smallest of the two by 2; the other stays max(2·p₁, 1·p₂) = 1.
        let p_exact = mcnemar_by_hand(1, 7);
        assert!((p_exact - 18.0 / 256.0).abs() < 1e-15);
        assert!(
            (exact.p_holm - 2.0 * p_exact).abs() < 1e-12,
            "{}",
            exact.p_holm
        );
        let zoo = &c[1];
        assert_eq!(
            (zoo.other.as_str(), zoo.other_role),
            ("improved-s1", ComparatorRole::ZooMember)
        );
        assert_eq!((zoo.model_only_successes, zoo.other_only_successes), (0, 1));
        assert!((zoo.success_diff_pp + 10.0).abs() < 1e-12);
        assert_eq!(zoo.p_holm, 1.0);
        assert_eq!(exact.verdict(), Verdict::NoSignificantDifference);
    }

    #[test]
    fn the_ci_contains_the_estimate_and_collapses_for_equal_differences() {
        let c = compare_user_models(&ten_scenes(), 3, 1000).unwrap();
        for cmp in &c {
            let [lo, hi] = cmp.success_diff_ci;
            assert!(
                lo <= cmp.success_diff_pp && cmp.success_diff_pp <= hi,
                "{cmp:#?}"
            );
            let [lo, hi] = cmp.collision_diff_ci;
            assert!(
                lo <= cmp.collision_diff_pp && cmp.collision_diff_pp <= hi,
                "{cmp:#?}"
            );
        }
        // The model fails every scene the exact solver succeeds in; neither collides.
        let mut t = Vec::new();
        for i in 0..12 {
            t.push(row("reference", Kind::Named, i, true, false));
            t.push(row("mine", Kind::Named, i, false, false));
        }
        let c = compare_user_models(&t, 3, 200).unwrap();
        assert_eq!(c.len(), 1);
        assert_eq!(c[0].other_role, ComparatorRole::Exact);
        assert_eq!(c[0].success_diff_pp, -100.0);
        assert_eq!(c[0].success_diff_ci, [-100.0, -100.0]);
        assert_eq!(c[0].collision_diff_ci, [0.0, 0.0]);
        assert_eq!(c[0].verdict(), Verdict::Worse);
        // The same seed gives the same intervals.
        let again = compare_user_models(&ten_scenes(), 3, 1000).unwrap();
        assert_eq!(again, compare_user_models(&ten_scenes(), 3, 1000).unwrap());
    }

    #[test]
    fn no_user_model_means_no_comparison() {
        let t: Vec<BenchSceneRow> = ten_scenes()
            .into_iter()
            .filter(|r| r.scene.solver != "my_ik.onnx")
            .collect();
        assert!(compare_user_models(&t, 1, 100).unwrap().is_empty());
        assert!(compare_user_models(&[], 1, 100).unwrap().is_empty());
    }

    #[test]
    fn models_are_compared_under_their_own_executor_only() {
        let mut t = Vec::new();
        for i in 0..6 {
            for e in [Executor::Planned, Executor::Direct] {
                t.push(row_full(
                    "mine",
                    Kind::Named,
                    e,
                    Suite::Static,
                    i,
                    i < 3,
                    false,
                ));
                t.push(row_full(
                    "analytic",
                    Kind::Named,
                    e,
                    Suite::Static,
                    i,
                    true,
                    false,
                ));
            }
        }
        // A solver that ran under `filtered` only: never a comparator of the direct model.
        for i in 0..6 {
            t.push(row_full(
                "dls",
                Kind::Named,
                Executor::Filtered,
                Suite::Static,
                i,
                true,
                false,
            ));
        }
        let c = compare_user_models(&t, 1, 100).unwrap();
        let got: Vec<(Executor, &str, &str)> = c
            .iter()
            .map(|c| (c.executor, c.model.as_str(), c.other.as_str()))
            .collect();
        // Executors in declaration order, not in order of appearance.
        assert_eq!(
            got,
            [
                (Executor::Direct, "mine", "analytic"),
                (Executor::Planned, "mine+planned", "analytic+planned"),
            ]
        );
        assert!(c.iter().all(|c| c.other_role == ComparatorRole::Exact));
    }

    #[test]
    fn comparators_are_ordered_by_role_and_user_models_paired_once() {
        let labels = [
            ("dls", Kind::Named),
            ("mine", Kind::Named),
            ("improved-s2", Kind::Zoo),
            ("upstream", Kind::Named),
            ("analytic", Kind::Named),
            ("theirs.onnx", Kind::Named),
            ("improved-s1", Kind::Zoo),
        ];
        let mut t = Vec::new();
        for i in 0..4 {
            for (name, kind) in labels {
                t.push(row(name, kind, i, i % 2 == 0, false));
            }
        }
        let c = compare_user_models(&t, 1, 100).unwrap();
        let got: Vec<(&str, &str, ComparatorRole)> = c
            .iter()
            .map(|c| (c.model.as_str(), c.other.as_str(), c.other_role))
            .collect();
        use ComparatorRole::*;
        assert_eq!(
            got,
            [
                ("mine", "analytic", Exact),
                ("mine", "improved-s2", ZooMember),
                ("mine", "improved-s1", ZooMember),
                ("mine", "theirs.onnx", UserModel),
                ("mine", "dls", Other),
                ("mine", "upstream", Other),
                ("theirs.onnx", "analytic", Exact),
                ("theirs.onnx", "improved-s2", ZooMember),
                ("theirs.onnx", "improved-s1", ZooMember),
                ("theirs.onnx", "dls", Other),
                ("theirs.onnx", "upstream", Other),
            ]
        );
        // Identical outcomes: nothing discordant, p = 1 after Holm.
        assert!(c
            .iter()
            .all(|c| c.p_holm == 1.0 && c.success_diff_pp == 0.0));
    }

    #[test]
    fn scenes_are_paired_by_suite_and_index_not_by_row_order() {
        // The model succeeds on the static scenes, the exact solver on the dynamic ones with
        // the same indices; the exact solver's rows come in reverse order. Paired by row order
        // every pair would agree; paired by index alone the suites would collide.
        let mut model = Vec::new();
        let mut exact = Vec::new();
        for suite in [Suite::Static, Suite::Dynamic] {
            for i in 0..5 {
                let static_ = suite == Suite::Static;
                model.push(row_full(
                    "mine",
                    Kind::Named,
                    Executor::Direct,
                    suite,
                    i,
                    static_,
                    false,
                ));
                exact.push(row_full(
                    "analytic",
                    Kind::Named,
                    Executor::Direct,
                    suite,
                    i,
                    !static_,
                    !static_ && i == 0,
                ));
            }
        }
        // A scene only the model ran is not paired.
        model.push(row_full(
            "mine",
            Kind::Named,
            Executor::Direct,
            Suite::Static,
            99,
            true,
            true,
        ));
        exact.reverse();
        let t: Vec<BenchSceneRow> = model.into_iter().chain(exact).collect();
        let c = compare_user_models(&t, 1, 100).unwrap();
        assert_eq!(c.len(), 1);
        assert_eq!(c[0].scenes, 10);
        assert_eq!(
            (c[0].model_only_successes, c[0].other_only_successes),
            (5, 5)
        );
        assert_eq!(c[0].success_diff_pp, 0.0);
        assert_eq!(
            (c[0].model_success_pct, c[0].other_success_pct),
            (50.0, 50.0)
        );
        // The exact solver collides on (dynamic, 0) only: −100 / 10 scenes.
        assert!((c[0].collision_diff_pp + 10.0).abs() < 1e-12);
        assert!((c[0].p_holm - mcnemar_by_hand(5, 5)).abs() < 1e-12);
    }

    #[test]
    fn a_single_common_scene_has_no_ci_and_shows_a_dash() {
        let t = vec![
            row("analytic", Kind::Named, 0, true, false),
            row("analytic", Kind::Named, 1, true, false),
            row("mine", Kind::Named, 1, false, false),
        ];
        let c = compare_user_models(&t, 1, 100).unwrap();
        assert_eq!(c.len(), 1);
        assert_eq!(c[0].scenes, 1);
        assert_eq!(c[0].success_diff_pp, -100.0);
        assert!(c[0].success_diff_ci.iter().all(|v| v.is_nan()));
        let text = to_markdown(&blocks(&c));
        assert!(
            text.contains("| mine | analytic | exact solver | 1 | 0.0 / 100.0 | −100.0 [–] | 0.0 [–] | 0 / 1 | 1.000 | no significant difference |"),
            "{text}"
        );
        assert!(!text.contains("NaN"), "{text}");
    }

    /// A hand-made comparison of `model` with `other`.
    fn comparison(
        executor: Executor,
        model: &str,
        other: &str,
        role: ComparatorRole,
        diff: f64,
        p: f64,
    ) -> PairedComparison {
        PairedComparison {
            executor,
            model: model.into(),
            other: other.into(),
            other_role: role,
            scenes: 60,
            model_success_pct: 60.0,
            other_success_pct: 60.0 - diff,
            success_diff_pp: diff,
            success_diff_ci: [diff - 2.0, diff + 2.0],
            collision_diff_pp: 0.0,
            collision_diff_ci: [-1.0, 1.0],
            model_only_successes: 4,
            other_only_successes: 2,
            p_holm: p,
        }
    }

    #[test]
    fn blocks_show_one_table_per_executor_with_verdicts() {
        use ComparatorRole::*;
        assert!(blocks(&[]).is_empty());
        assert!(sentences(&[]).is_empty());
        let c = vec![
            comparison(
                Executor::Planned,
                "mine+planned",
                "analytic+planned",
                Exact,
                5.0,
                0.2,
            ),
            comparison(Executor::Direct, "mine", "analytic", Exact, 12.5, 0.012),
            comparison(
                Executor::Direct,
                "mine",
                "original-s1",
                ZooMember,
                -20.0,
                0.0004,
            ),
            comparison(Executor::Direct, "mine", "dls", Other, 0.0, 1.0),
        ];
        let b = blocks(&c);
        assert_eq!(b[0], Block::Heading(1, "Your models compared".into()));
        assert!(
            matches!(&b[1], Block::Paragraph(p) if p.contains("Holm") && p.contains("McNemar"))
        );
        let headings: Vec<&str> = b
            .iter()
            .filter_map(|b| match b {
                Block::Heading(2, t) => Some(t.as_str()),
                _ => None,
            })
            .collect();
        assert_eq!(headings, ["under direct", "under planned"]);
        let tables: Vec<&Table> = b
            .iter()
            .filter_map(|b| match b {
                Block::Table(t) => Some(t),
                _ => None,
            })
            .collect();
        assert_eq!(tables.len(), 2);
        assert_eq!(tables[0].header.len(), 10);
        assert_eq!(tables[0].header[9], "verdict");
        let verdicts: Vec<&str> = tables[0].rows.iter().map(|r| r[9].as_str()).collect();
        assert_eq!(verdicts, ["better", "worse", "no significant difference"]);
        assert_eq!(
            tables[0].rows[0],
            [
                "mine",
                "analytic",
                "exact solver",
                "60",
                "60.0 / 47.5",
                "+12.5 [+10.5, +14.5]",
                "0.0 [−1.0, +1.0]",
                "4 / 2",
                "0.012",
                "better"
            ]
        );
        assert_eq!(tables[0].rows[1][8], "<0.001");
        assert_eq!(tables[0].rows[1][2], "zoo member");
        assert_eq!(tables[1].rows.len(), 1);
        assert_eq!(tables[1].rows[0][9], "no significant difference");
    }

    #[test]
    fn sentences_summarise_the_direct_comparisons_per_model() {
        use ComparatorRole::*;
        let mut c = vec![PairedComparison {
            model_success_pct: 60.0,
            other_success_pct: 68.3,
            success_diff_pp: -8.3,
            success_diff_ci: [-11.0, -5.6],
            ..comparison(
                Executor::Direct,
                "my_ik.onnx",
                "analytic",
                Exact,
                -8.3,
                0.001,
            )
        }];
        let zoo = [(1.0, 0.01); 3]
            .into_iter()
            .chain([(-1.0, 0.02); 2])
            .chain([(3.0, 0.5), (-3.0, 0.06), (0.0, 1.0), (1.0, 0.05)]);
        for (i, (diff, p)) in zoo.enumerate() {
            c.push(comparison(
                Executor::Direct,
                "my_ik.onnx",
                &format!("improved-s{i}"),
                ZooMember,
                diff,
                p,
            ));
        }
        c.push(comparison(
            Executor::Direct,
            "my_ik.onnx",
            "dls",
            Other,
            -30.0,
            0.0,
        ));
        c.push(comparison(
            Executor::Planned,
            "my_ik.onnx+planned",
            "analytic+planned",
            Exact,
            1.0,
            0.5,
        ));
        c.push(comparison(
            Executor::Direct,
            "other.pt",
            "improved-s0",
            ZooMember,
            5.0,
            0.01,
        ));
        assert_eq!(
            sentences(&c),
            [
                "my_ik.onnx (yours, direct): 60.0% success vs 68.3% for the exact solver analytic \
                 (Δ −8.3 pp [−11.0, −5.6]); significantly better than 3 of 9 zoo members, worse \
                 than 2, no significant difference to 4.",
                "other.pt (yours, direct): no exact solver ran on the same scenes; significantly \
                 better than 1 of 1 zoo member, worse than 0, no significant difference to 0.",
            ]
        );
    }

    #[test]
    fn sentences_come_from_computed_comparisons() {
        let c = compare_user_models(&ten_scenes(), 7, 200).unwrap();
        let s = sentences(&c);
        assert_eq!(s.len(), 1);
        assert!(
            s[0].starts_with(
                "my_ik.onnx (yours, direct): 30.0% success vs 90.0% for the exact solver \
                 analytic (Δ −60.0 pp ["
            ),
            "{s:?}"
        );
        assert!(
            s[0].ends_with(
                "significantly better than 0 of 1 zoo member, worse than 0, no significant \
                 difference to 1."
            ),
            "{s:?}"
        );
    }
}
