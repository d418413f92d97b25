//! The balance ↔ safety study end to end on synthetic scene tables: a planted scene confounder
//! and an accuracy confounder are removed by the within-scene design, a planted within-scene
//! effect is detected, and planted failure attributions are found feature by feature.
use iknet_bench::bench::analysis::balance_study::study;
use iknet_bench::bench::analysis::failure_attribution::failure_attribution;
use iknet_bench::nets::Architecture;
use iknet_bench::schema::bench_scenes::{
    BenchSceneRow, LocalBalanceColumns, SolverIdentity, SolverKind,
};
use iknet_bench::schema::correlation::StudyRow;
use iknet_bench::schema::scenes::SceneRow;
use iknet_bench::sim::{Stratum, Suite};
use iknet_bench::xai::PoseBalance;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

fn normal(rng: &mut ChaCha8Rng) -> f64 {
    let u1: f64 = 1.0 - rng.random::<f64>();
    let u2: f64 = rng.random();
    (-2.0 * u1.ln()).sqrt() * (std::f64::consts::TAU * u2).cos()
}

const NETS: [&str; 6] = [
    "alpha-s1", "alpha-s2", "alpha-s3", "beta-s1", "beta-s2", "beta-s3",
];

/// 300 scenes × 6 networks (+ analytic). The scene's difficulty `a` raises entropy and clearance
/// alike (scene confounder); a model's IK error lowers clearance and, per scene, also moves its
/// entropy (accuracy confounder). `beta` is the planted within-scene effect of entropy on
/// clearance.
fn table(beta: f64, seed: u64) -> Vec<BenchSceneRow> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut rows = Vec::new();
    for index in 0..300u64 {
        let a = normal(&mut rng);
        let stratum = if index % 2 == 0 {
            Stratum::Straight
        } else {
            Stratum::Detour
        };
        for solver in NETS.iter().copied().chain(["analytic"]) {
            let log_ik = (0.5 * normal(&mut rng)).exp().ln_1p();
            let own = normal(&mut rng);
            let entropy = 0.6 + 0.08 * a + 0.03 * log_ik + 0.02 * own;
            let clearance =
                30.0 + 10.0 * a - 8.0 * log_ik + beta * 0.02 * own + 2.0 * normal(&mut rng);
            let collided = clearance < 22.0;
            let target = PoseBalance {
                entropy,
                shares: [1.0 / 7.0; 7],
                ..PoseBalance::NAN
            };
            rows.push(BenchSceneRow {
                scene: SceneRow {
                    suite: Suite::Static,
                    index,
                    solver: solver.into(),
                    ik_error_mm: log_ik.exp_m1(),
                    final_error_mm: log_ik.exp_m1(),
                    collided,
                    success_5mm: !collided,
                    min_clearance_mm: clearance.max(0.0),
                    stratum,
                    ..SceneRow::default()
                },
                local: LocalBalanceColumns::new(&target, (solver != "analytic").then_some(&target)),
                identity: fixture_identity(solver),
            });
        }
    }
    rows
}

fn row<'a>(rows: &'a [StudyRow], design: &str, scope: &str, outcome: &str) -> &'a StudyRow {
    rows.iter()
        .find(|r| r.design.as_str() == design && r.scope == scope && r.outcome.as_str() == outcome)
        .unwrap_or_else(|| panic!("no row {design} {scope} {outcome}"))
}

#[test]
fn confounders_fool_the_marginal_test_but_not_the_within_scene_design() {
    let rows = study(&table(0.0, 1), 300, 199, 0);
    // Marginally, every network's entropy "predicts" clearance (through the scene).
    for net in NETS {
        let m = row(&rows, "marginal", net, "min_clearance_mm");
        assert!(m.inference.ci_lo.unwrap() > 0.3, "{m:?}");
    }
    let w = row(&rows, "within_scene", "networks", "min_clearance_mm");
    assert!(
        w.inference.ci_lo.unwrap() < 0.0 && w.inference.ci_hi.unwrap() > 0.0,
        "{w:?}"
    );
    assert!(w.verdict.starts_with("no evidence"), "{w:?}");
    assert_eq!((w.n, w.n_units), (1800, 300));
    // Baselines are references only: never part of the pooled networks scope.
    assert_eq!(
        row(&rows, "marginal_reference", "analytic", "collided")
            .inference
            .p_bh,
        None
    );
    let across = row(
        &rows,
        "across_architectures",
        "architectures",
        "min_clearance_mm",
    );
    assert_eq!(across.n, 2);
    // Two architectures: no bootstrap CI (it would collapse onto ±1) and no verdict of effect.
    assert!(
        across.inference.ci_lo.is_none() && across.inference.ci_hi.is_none(),
        "{across:?}"
    );
    assert_eq!(across.verdict, "no power (too few units)");
}

#[test]
fn a_planted_within_scene_effect_is_supported() {
    let rows = study(&table(200.0, 2), 300, 199, 0);
    let w = row(&rows, "within_scene", "networks", "min_clearance_mm");
    assert!(
        w.inference.ci_lo.unwrap() > 0.2 && w.inference.p_bh.unwrap() < 0.05,
        "{w:?}"
    );
    assert_eq!(w.verdict, "supported");
    let s = row(
        &rows,
        "within_scene",
        "networks/straight",
        "min_clearance_mm",
    );
    assert_eq!((s.n_units, s.verdict.as_str()), (150, "supported"));
    // The slope is in outcome units per unit of entropy: 200 · 0.02 / 0.02 = 200 per unit.
    assert!((s.slope.unwrap() - 200.0).abs() < 40.0, "{s:?}");
}

#[test]
fn failure_attribution_finds_the_planted_feature() {
    let mut t = table(0.0, 3);
    for r in t.iter_mut() {
        // Failed scenes lean on x; successful ones spread evenly.
        let x = if r.scene.collided { 0.4 } else { 0.1 } + 0.05 * (r.scene.index % 5) as f64 / 5.0;
        let rest = (1.0 - x) / 6.0;
        let mut shares = [rest; 7];
        shares[0] = x;
        let p = PoseBalance {
            shares,
            ..PoseBalance::NAN
        };
        let keep = r.local.local_entropy;
        r.local = LocalBalanceColumns::new(&PoseBalance { entropy: keep, ..p }, Some(&p));
    }
    // Here a scene fails exactly when it collides, so both contrasts see the same groups.
    let (rows, profiles) = failure_attribution(&t, 200, 0);
    for contrast in ["collision", "failure"] {
        let x = rows
            .iter()
            .find(|r| r.solver == "alpha-s1" && r.contrast.as_str() == contrast && r.feature == "x")
            .unwrap();
        assert!(
            x.rank_biserial.unwrap() > 0.9 && x.inference.p_bh.unwrap() < 1e-3,
            "{x:?}"
        );
        assert!(x.n_failed > 0 && x.n_succeeded > 0);
    }
    assert_eq!(
        profiles.len(),
        2 * NETS.len(),
        "one profile per network and contrast; analytic is a baseline, not profiled"
    );
    assert!(rows.iter().all(|r| r.solver != "analytic"));

    // A weak network that never reaches 5 mm: the failure contrast has no success group (its
    // rows say so and it gets no profile), the collision contrast still finds the feature.
    for r in t.iter_mut() {
        r.scene.success_5mm = false;
    }
    let (rows, profiles) = failure_attribution(&t, 200, 0);
    let find = |contrast: &str| {
        rows.iter()
            .find(|r| r.solver == "alpha-s1" && r.contrast.as_str() == contrast && r.feature == "x")
            .unwrap()
    };
    let (collision, failure) = (find("collision"), find("failure"));
    assert!(collision.rank_biserial.unwrap() > 0.9, "{collision:?}");
    assert_eq!(failure.n_succeeded, 0);
    assert!(
        failure.rank_biserial.is_none() && !failure.note.is_empty(),
        "{failure:?}"
    );
    assert!(profiles.iter().all(|p| p.contrast == "collision"));
    assert_eq!(profiles.len(), NETS.len());
}

/// The fixture's networks are zoo-like members `<family>-s<seed>`: `alpha` seeds share one
/// architecture, `beta` seeds another.
fn fixture_identity(solver: &str) -> SolverIdentity {
    let member = solver.rsplit_once("-s").map(|(family, seed)| {
        let arch = match family {
            "alpha" => Architecture::Original,
            _ => Architecture::Improved,
        };
        (arch, seed.parse().unwrap())
    });
    SolverIdentity::new(solver, member)
}

/// The study groups seeds by the identity columns, not by names: a user's model whose name
/// looks like a zoo member's is its own group, and a zoo member's group is its architecture.
#[test]
fn architecture_groups_come_from_the_identity_columns() {
    let member = SolverIdentity::new("improved-s12", Some((Architecture::Improved, 12)));
    assert_eq!(member.architecture_group(), "improved");
    assert_eq!(member.solver_kind, SolverKind::Network);
    let user = SolverIdentity::new("my-sweep-s3", None);
    assert_eq!(user.architecture_group(), "my-sweep-s3");
    assert!(!user.is_baseline());
    assert!(SolverIdentity::new("analytic", None).is_baseline());
    assert_eq!(
        SolverIdentity::new("dls", None).solver_kind,
        SolverKind::Numerical
    );
}

/// `explain --data F --background-data G`: the file's poses are the ones explained, and
/// points.csv / background.csv record exactly the poses used; a bad file is a clear error.
#[test]
fn explain_uses_and_exports_the_users_points() {
    use iknet_bench::datasets::HEADER;
    use iknet_bench::explain::{explain, ExplainConfig};
    use iknet_bench::kinematics::ArmChain;
    use iknet_bench::robot::default_robot;
    use iknet_bench::solvers::AnalyticIk;
    let dir = tempfile::tempdir().unwrap();
    let write = |name: &str, poses: &[[f64; 7]]| {
        let mut text = HEADER.join(",") + "\n";
        for p in poses {
            let cells: Vec<String> = p
                .iter()
                .map(|v| format!("{v:?}"))
                .chain(std::iter::repeat_n("0.0".to_string(), 4))
                .collect();
            text += &(cells.join(",") + "\n");
        }
        let path = dir.path().join(name);
        std::fs::write(&path, text).unwrap();
        path
    };
    let data = write(
        "data.csv",
        &[
            [0.2, 0.0, 0.1, 0.0, 0.0, 0.0, 1.0],
            [0.15, 0.05, 0.12, 0.0, 0.0, 0.0, 1.0],
        ],
    );
    let bg = write(
        "bg.csv",
        &[
            [0.18, -0.02, 0.1, 0.0, 0.0, 0.0, 1.0],
            [0.22, 0.03, 0.08, 0.0, 0.0, 0.0, 1.0],
            [0.2, 0.01, 0.15, 0.0, 0.0, 0.0, 1.0],
        ],
    );
    let chain = ArmChain::from_model(&default_robot().unwrap(), 0.0).unwrap();
    let solver = AnalyticIk::new(chain.clone()).unwrap();
    let cfg = ExplainConfig {
        methods: vec!["exact".into()],
        background: 50,
        test: 20,
        seed: 0,
        data: Some(data.clone()),
        background_data: Some(bg),
    };
    let out = dir.path().join("out");
    explain(&solver, &chain, &cfg, &out).unwrap();
    let rows = |f: &str| -> Vec<Vec<String>> {
        let mut r = csv::Reader::from_path(out.join(f)).unwrap();
        r.records()
            .map(|r| r.unwrap().iter().map(String::from).collect())
            .collect()
    };
    let points = rows("points.csv");
    assert_eq!(points.len(), 2, "every row of --data, not --test 20");
    assert_eq!(&points[1][1..4], ["0.15", "0.05", "0.12"]);
    assert_eq!(
        rows("background.csv").len(),
        3,
        "every row of --background-data"
    );
    // One Shapley row per (point, joint, feature) for the two given points.
    assert_eq!(rows("shap_exact_points.csv").len(), 2 * 4 * 7);
    let bad = dir.path().join("bad.csv");
    std::fs::write(&bad, "x,y\n1,2\n").unwrap();
    let e = explain(
        &solver,
        &chain,
        &ExplainConfig {
            data: Some(bad),
            ..cfg
        },
        &out,
    )
    .unwrap_err();
    assert!(e.to_string().contains("bad.csv"), "{e}");
}
