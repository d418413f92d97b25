//! The balance ↔ safety study from `scenes.csv` alone: every design of `balance_designs` over the
//! networks (baselines only as marginal references), one typed row per scope × outcome × design
//! in `correlation.csv`, BH adjustment over the networks' rows, a generated verdict per row and
//! per design (`balance_study.md`) and a forest plot of every effect (`balance_forest.svg`).
use crate::bench::analysis::balance_designs::{self as d, Effect, Obs};
use crate::bench::report::document::{Block, Table};
use crate::schema::bench_scenes::{self, is_baseline, BenchSceneRow};
use crate::schema::correlation::{Design, Outcome, StudyRow};
use crate::schema::estimate_columns::{adjust_bh, EstimateColumns};

/// The study's balance column: the path mean when any network has one, else the target pose.
pub fn balance_column(table: &[BenchSceneRow]) -> (&'static str, fn(&BenchSceneRow) -> f64) {
    let nets = || table.iter().filter(|r| !r.identity.is_baseline());
    if nets().any(|r| r.local.local_path_entropy.is_finite()) {
        ("local_path_entropy", |r| r.local.local_path_entropy)
    } else {
        ("local_entropy", |r| r.local.local_entropy)
    }
}

struct Study<'a> {
    rows: Vec<StudyRow>,
    n_boot: usize,
    n_perm: usize,
    seed: u64,
    balance: &'a str,
}

impl Study<'_> {
    fn push(&mut self, design: Design, scope: &str, outcome: Outcome, e: Effect) {
        let ci = e.ci.unwrap_or([f64::NAN; 2]);
        let slope = e.slope.unwrap_or((f64::NAN, [f64::NAN; 2]));
        let some = |v: f64| v.is_finite().then_some(v);
        self.rows.push(StudyRow {
            scope: scope.into(),
            outcome,
            n: e.n,
            design,
            balance: self.balance.into(),
            n_units: e.n_units,
            effect: e.effect,
            inference: EstimateColumns {
                ci_lo: some(ci[0]),
                ci_hi: some(ci[1]),
                p_value: e.p_value,
                p_bh: None,
            },
            slope: some(slope.0),
            slope_ci_lo: some(slope.1[0]),
            slope_ci_hi: some(slope.1[1]),
            min_detectable_rho: e.min_detectable,
            verdict: String::new(),
            note: e.note,
        });
    }
}

fn scene_key(suites: &[String], r: &BenchSceneRow) -> u64 {
    let s = suites
        .iter()
        .position(|x| x == r.scene.suite.name())
        .unwrap_or(0) as u64;
    (s << 40) | r.scene.index
}

/// The networks of a study and the groups their seeds share.
struct Models<'a> {
    nets: Vec<&'a String>,
    archs: Vec<&'a str>,
    suites: Vec<String>,
    balance: fn(&BenchSceneRow) -> f64,
}

/// Every design's rows (BH-adjusted, with verdicts).
pub fn study(table: &[BenchSceneRow], n_boot: usize, n_perm: usize, seed: u64) -> Vec<StudyRow> {
    let (balance_name, balance) = balance_column(table);
    let solvers = bench_scenes::solvers(table);
    let nets: Vec<&String> = solvers.iter().filter(|s| !is_baseline(table, s)).collect();
    let architecture =
        |s: &str| bench_scenes::identity_of(table, s).map_or("", |i| i.architecture_group());
    let archs: Vec<&str> = nets.iter().fold(Vec::new(), |mut v, s| {
        if !v.contains(&architecture(s)) {
            v.push(architecture(s));
        }
        v
    });
    let models = Models {
        nets,
        archs,
        suites: bench_scenes::first_appearance(table, |r| r.scene.suite.name()),
        balance,
    };
    let mut st = Study {
        rows: Vec::new(),
        n_boot,
        n_perm,
        seed,
        balance: balance_name,
    };
    for name in Outcome::ALL {
        st.marginals(table, &solvers, balance, name);
        let obs = observations(table, &models, name);
        st.network_designs(&obs, &models.nets, name);
    }
    adjust_and_judge(&mut st.rows);
    st.rows
}

/// The networks' rows of `outcome` as observations (rows with a non-finite value left out).
fn observations(table: &[BenchSceneRow], models: &Models, outcome: Outcome) -> Vec<Obs> {
    table
        .iter()
        .filter_map(|r| {
            let model = models.nets.iter().position(|s| **s == r.scene.solver)?;
            let o = Obs {
                model,
                arch: models
                    .archs
                    .iter()
                    .position(|a| *a == r.identity.architecture_group())?,
                scene: scene_key(&models.suites, r),
                stratum: r.scene.stratum.as_str().to_string(),
                balance: (models.balance)(r),
                log_ik_error: r.scene.ik_error_mm.ln_1p(),
                outcome: outcome.of(r),
            };
            (o.balance.is_finite() && o.outcome.is_finite() && o.log_ik_error.is_finite())
                .then_some(o)
        })
        .collect()
}

impl Study<'_> {
    /// Marginal Spearman per solver: the references (baselines use the target-pose entropy, the
    /// only one they have).
    fn marginals(
        &mut self,
        table: &[BenchSceneRow],
        solvers: &[String],
        balance: fn(&BenchSceneRow) -> f64,
        name: Outcome,
    ) {
        for s in solvers {
            let f: fn(&BenchSceneRow) -> f64 = if is_baseline(table, s) {
                |r| r.local.local_entropy
            } else {
                balance
            };
            let (x, y): (Vec<f64>, Vec<f64>) = bench_scenes::of_solver(table, s)
                .iter()
                .map(|r| (f(r), name.of(r)))
                .filter(|(a, b)| a.is_finite() && b.is_finite())
                .unzip();
            let e = d::marginal(&x, &y, self.n_boot, self.n_perm, self.seed);
            let design = if is_baseline(table, s) {
                Design::MarginalReference
            } else {
                Design::Marginal
            };
            self.push(design, s, name, e);
        }
    }

    /// The networks' designs: partial per network and per stratum scope, within-scene per
    /// scope, and the model-level designs over the networks' means.
    fn network_designs(&mut self, obs: &[Obs], nets: &[&String], name: Outcome) {
        let (n_boot, n_perm, seed) = (self.n_boot, self.n_perm, self.seed);
        for (m, s) in nets.iter().enumerate() {
            let own: Vec<Obs> = obs.iter().filter(|o| o.model == m).cloned().collect();
            self.push(
                Design::Partial,
                s,
                name,
                d::partial(&own, n_boot, n_perm, seed),
            );
        }
        let strata: [(&str, Option<&str>); 4] = [
            ("networks", None),
            ("networks/straight", Some("straight")),
            ("networks/detour", Some("detour")),
            ("networks/narrow", Some("narrow")),
        ];
        for (scope, stratum) in strata {
            let keep: Vec<Obs> = obs
                .iter()
                .filter(|o| stratum.is_none_or(|s| o.stratum == s))
                .cloned()
                .collect();
            if keep.is_empty() {
                continue;
            }
            self.push(
                Design::Partial,
                scope,
                name,
                d::partial(&keep, n_boot, n_perm, seed),
            );
            let e = d::within_scene(&keep, n_boot, n_perm, seed);
            self.push(Design::WithinScene, scope, name, e);
        }
        let points = d::model_means(obs, nets.len());
        self.push(Design::AcrossModels, "networks", name, {
            let (x, y): (Vec<f64>, Vec<f64>) = points.iter().map(|p| (p.1, p.2)).unzip();
            let mut e = d::marginal(&x, &y, n_boot, n_perm, seed);
            e.note = "one point per network (mean over its scenes)".into();
            e
        });
        let e = d::between_seeds(&points, n_boot, n_perm, seed);
        self.push(Design::BetweenSeeds, "architectures", name, e);
        let e = d::across_architectures(&points, n_boot, n_perm, seed);
        self.push(Design::AcrossArchitectures, "architectures", name, e);
    }
}

/// BH over every networks row with a p-value (the baselines' reference rows are not part of the
/// family), then the verdict of each row.
fn adjust_and_judge(rows: &mut [StudyRow]) {
    adjust_bh(
        rows.iter_mut()
            .filter(|r| r.design != Design::MarginalReference)
            .map(|r| &mut r.inference),
    );
    for r in rows.iter_mut() {
        r.verdict = verdict(r);
    }
}

/// supported / contradicted (CI excludes 0 in the predicted / opposite direction and the BH
/// p-value, where there is one, is below 0.05) or no evidence at this power.
pub fn verdict(r: &StudyRow) -> String {
    let sign = r.outcome.claimed_sign();
    let (Some(lo), Some(hi)) = (r.inference.ci_lo, r.inference.ci_hi) else {
        return if r.n_units < crate::bench::analysis::balance_designs::MIN_UNITS_FOR_CI {
            "no power (too few units)"
        } else {
            "undefined"
        }
        .into();
    };
    let significant = r
        .inference
        .p_bh
        .or(r.inference.p_value)
        .is_none_or(|p| p < 0.05);
    if significant && lo * hi > 0.0 {
        return if lo * sign > 0.0 {
            "supported"
        } else {
            "contradicted"
        }
        .into();
    }
    match r.min_detectable_rho {
        Some(m) => format!("no evidence (detectable |ρ| ≥ {m:.2} at 80% power)"),
        None => "no evidence at this power".into(),
    }
}

const DESIGNS: [(Design, &str, &str); 5] = [
    (
        Design::WithinScene,
        "networks",
        "Within-scene, between-model (scene fixed effects, controlling ln(1 + IK error))",
    ),
    (
        Design::Partial,
        "networks",
        "Partial association given IK error (pooled networks)",
    ),
    (
        Design::WithinScene,
        "networks/straight",
        "Per stratum: straight scenes (within-scene)",
    ),
    (
        Design::WithinScene,
        "networks/detour",
        "Per stratum: detour scenes (within-scene)",
    ),
    (
        Design::AcrossArchitectures,
        "architectures",
        "Across architectures (architecture means of seeds)",
    ),
];

fn fmt(v: Option<f64>, p: usize) -> String {
    v.map_or("–".into(), |v| format!("{v:.p$}"))
}

/// The verdict sentence of one design on the primary outcome (minimum clearance) and collisions
/// (plain text: the same blocks render as Markdown and HTML, so no inline markup).
pub fn design_sentence(rows: &[StudyRow], design: Design, scope: &str) -> String {
    let pick = |o: Outcome| {
        rows.iter()
            .find(|r| r.design == design && r.scope == scope && r.outcome == o)
    };
    let part = |o: Outcome| match pick(o) {
        Some(r) => format!(
            "{}: effect {} [95% CI {}, {}], BH p = {}, n = {} ({} units) — {}",
            o.as_str(),
            fmt(r.effect, 3),
            fmt(r.inference.ci_lo, 3),
            fmt(r.inference.ci_hi, 3),
            fmt(r.inference.p_bh.or(r.inference.p_value), 3),
            r.n,
            r.n_units,
            r.verdict
        ),
        None => format!("{}: not computed", o.as_str()),
    };
    format!(
        "{}; {}.",
        part(Outcome::MinClearanceMm),
        part(Outcome::Collided)
    )
}

/// The one line a bench without networks gets instead of the study: it has no learned
/// attributions to compare (`solvers` are the ones it ran).
pub fn no_networks_sentence(solvers: &[String]) -> String {
    format!(
        "No networks in this bench (solvers: {}): the study compares networks' attributions, and the exact solver and DLS have none to compare. Add a model to --solvers (a zoo member, ONNX, TorchScript, .safetensors or .pth) to run it.",
        solvers.join(", ")
    )
}

/// `balance_study.md` for a bench without networks: the title and [`no_networks_sentence`].
pub fn no_networks_blocks(solvers: &[String]) -> Vec<Block> {
    vec![
        Block::Heading(1, "Balance ↔ safety study".into()),
        Block::Paragraph(no_networks_sentence(solvers)),
    ]
}

/// `balance_study.md` blocks: the verdict per design, the method, and the full table.
pub fn blocks(rows: &[StudyRow]) -> Vec<Block> {
    let balance = rows.first().map_or("local_entropy", |r| r.balance.as_str());
    let mut b = vec![
        Block::Heading(1, "Balance ↔ safety study".into()),
        Block::Paragraph(format!(
            "Claim tested: networks whose attributions are more balanced (higher {balance}) keep larger clearances and collide less. Networks only; analytic and DLS appear as marginal references. Effects are on a correlation scale (Spearman ρ, partial Spearman, or within-cluster partial r); CIs are 95% percentile bootstraps resampling scenes (or models/architectures); p-values are permutation p-values (within scene for the fixed-effects design); multiple comparisons: Benjamini–Hochberg over all networks rows (every design, scope and outcome). Verdict: supported / contradicted when the CI excludes 0 in the predicted / opposite direction with BH p < 0.05, else no evidence, with the smallest |ρ| the design detects at 80% power."
        )),
    ];
    for (design, scope, title) in DESIGNS {
        b.push(Block::Heading(2, title.to_string()));
        b.push(Block::Paragraph(design_sentence(rows, design, scope)));
    }
    // Pooled and architecture-level designs; the per-solver rows stay in correlation.csv.
    let pooled = |r: &&StudyRow| r.scope.starts_with("networks") || r.scope == "architectures";
    let columns = "design | scope | outcome | n | units | effect | 95% CI | BH p | min detectable |ρ| | verdict";
    let t = Table::with_columns(columns).with_rows(rows.iter().filter(pooled), |r| {
        vec![
            r.design.as_str().to_string(),
            r.scope.clone(),
            r.outcome.as_str().to_string(),
            r.n.to_string(),
            r.n_units.to_string(),
            fmt(r.effect, 3),
            format!(
                "[{}, {}]",
                fmt(r.inference.ci_lo, 3),
                fmt(r.inference.ci_hi, 3)
            ),
            fmt(r.inference.p_bh, 3),
            fmt(r.min_detectable_rho, 3),
            r.verdict.clone(),
        ]
    });
    b.push(Block::Table(t));
    b
}
