//! The attribution run (`explain`, and the bench's global attribution stage): global attributions
//! of one solver (paper §3.2) — exact Shapley, KernelSHAP, permutation importance, partial
//! dependence, interactions, integrated gradients — as typed CSVs and SVG figures in one folder,
//! plus the attribution-balance summary. One function per method.
use crate::datasets::{generate, read_pose_rows};
use crate::error::{Error, Result};
use crate::figures::attribution::{self as figures, FigureLabels};
use crate::kinematics::ArmChain;
use crate::schema::attribution::{
    BalanceRow, IgRow, InteractionRow, KernelPointRow, PdpRow, PermutationRow, ShapImportanceRow,
    ShapPointRow,
};
use crate::solvers::IkSolver;
use crate::util::atomic_file::write_bytes_atomically;
use crate::util::csv_rows::{debug, write_rows, CsvRow};
use crate::xai;
use crate::xai::shapley_exact::ShapleyExplanation;
use crate::xai::{solver_model::SolverModel, ImportanceMatrix};
use serde::Serialize;
use std::path::{Path, PathBuf};
use std::time::Instant;

pub use crate::xai::FEATURE_NAMES as FEATURES;
pub const ALL_METHODS: [&str; 6] = ["exact", "kernel", "permutation", "pdp", "interaction", "ig"];

#[derive(Debug, Clone)]
pub struct ExplainConfig {
    pub methods: Vec<String>,
    pub background: usize,
    pub test: usize,
    pub seed: u64,
    /// Poses to explain from a dataset CSV (every row; `test` is then ignored).
    pub data: Option<PathBuf>,
    /// Background poses from a dataset CSV (every row; `background` is then ignored).
    pub background_data: Option<PathBuf>,
}

impl ExplainConfig {
    /// `all` or a comma-separated list of methods.
    pub fn parse_methods(text: &str) -> Vec<String> {
        if text == "all" {
            ALL_METHODS.iter().map(|s| s.to_string()).collect()
        } else {
            text.split(',').map(|s| s.trim().to_string()).collect()
        }
    }

    fn validate(&self) -> Result<()> {
        if let Some(m) = self
            .methods
            .iter()
            .find(|m| !ALL_METHODS.contains(&m.as_str()))
        {
            return Err(Error::unknown_name(
                "attribution method",
                m.as_str(),
                format!("one of {ALL_METHODS:?} or all"),
            ));
        }
        if self.background == 0 || self.test == 0 {
            return Err(Error::Invalid(
                "--background and --test must be at least 1".into(),
            ));
        }
        Ok(())
    }

    fn wants(&self, method: &str) -> bool {
        self.methods.iter().any(|x| x == method)
    }
}

#[derive(Debug, Clone, Serialize)]
pub struct ExplainSummary {
    pub solver: String,
    /// Joints × features mean |SHAP| (exact), row-major.
    pub shap_importance: Option<Vec<f64>>,
    pub balance: Option<xai::Balance>,
    pub kernel_max_abs_diff_vs_exact: Option<f64>,
    pub permutation_importance: Option<Vec<f64>>,
    /// Top feature name per joint by mean |SHAP| and by permutation importance.
    pub top_shap_features: Option<Vec<String>>,
    pub top_permutation_features: Option<Vec<String>>,
    pub seconds: std::collections::BTreeMap<String, f64>,
    /// Methods that do not apply to this solver, and why.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub notes: Vec<String>,
}

fn xerr(e: Error) -> Error {
    Error::Attribution {
        source: Box::new(e),
    }
}

/// Everything one method needs: the model, the points, the output folder, the summary to fill.
struct Run<'a> {
    solver: &'a dyn IkSolver,
    model: SolverModel<'a>,
    background: Vec<f64>,
    test: Vec<f64>,
    seed: u64,
    out: &'a Path,
    /// The chain's joint names: the output labels of every file and figure.
    joints: Vec<String>,
    labels: FigureLabels,
    summary: ExplainSummary,
}

impl Run<'_> {
    fn timed(&mut self, name: &str, started: Instant) {
        self.summary
            .seconds
            .insert(name.to_string(), started.elapsed().as_secs_f64());
    }

    fn csv<T: CsvRow>(&self, name: &str, rows: &[T]) -> Result<()> {
        write_rows(&self.out.join(name), rows)
    }

    /// Writes the figure `name`, drawn with the run's labels under the title "solver: `what`".
    fn figure(
        &self,
        name: &str,
        what: &str,
        draw: impl FnOnce(&FigureLabels, &str) -> crate::Result<String>,
    ) -> Result<()> {
        let svg = draw(&self.labels, &format!("{}: {what}", self.solver.name())).map_err(xerr)?;
        write_bytes_atomically(&self.out.join(name), svg.as_bytes())
    }
}

fn top_per_joint(m: &ImportanceMatrix) -> Vec<String> {
    (0..m.n_outputs)
        .map(|j| {
            let row = m.row(j);
            let i = (0..row.len())
                .max_by(|&a, &b| row[a].total_cmp(&row[b]))
                .unwrap_or(0);
            FEATURES[i].to_string()
        })
        .collect()
}

/// Every (joint, feature) pair of `joints` joints in the files' order: joint-major.
fn joint_feature_pairs(joints: usize) -> impl Iterator<Item = (usize, usize)> {
    (0..joints).flat_map(|j| (0..FEATURES.len()).map(move |i| (j, i)))
}

/// Background and test poses: disjoint seeded samples of the synthetic (uniform-joint) distribution.
pub fn explain_points(
    chain: &ArmChain,
    background: usize,
    test: usize,
    seed: u64,
) -> (Vec<f64>, Vec<f64>) {
    let rows = generate(chain, background + test, seed);
    let flat =
        |r: &[crate::datasets::DatasetRow]| r.iter().flat_map(|r| r.pose).collect::<Vec<f64>>();
    (flat(&rows[..background]), flat(&rows[background..]))
}

/// One pose of `points.csv` / `background.csv`: the exact (canonicalised) poses an attribution
/// used, in the dataset CSV's pose columns, so another toolkit can reproduce it.
#[derive(Debug, Clone, Default, Serialize, serde::Deserialize)]
pub struct PointRow {
    pub point: usize,
    #[serde(serialize_with = "debug")]
    pub x: f64,
    #[serde(serialize_with = "debug")]
    pub y: f64,
    #[serde(serialize_with = "debug")]
    pub z: f64,
    #[serde(serialize_with = "debug")]
    pub qx: f64,
    #[serde(serialize_with = "debug")]
    pub qy: f64,
    #[serde(serialize_with = "debug")]
    pub qz: f64,
    #[serde(serialize_with = "debug")]
    pub qw: f64,
}

crate::flat_csv_row!(PointRow);

fn write_points(path: &Path, flat: &[f64]) -> Result<()> {
    let rows: Vec<PointRow> = flat
        .chunks_exact(7)
        .enumerate()
        .map(|(point, p)| PointRow {
            point,
            x: p[0],
            y: p[1],
            z: p[2],
            qx: p[3],
            qy: p[4],
            qz: p[5],
            qw: p[6],
        })
        .collect();
    write_rows(path, &rows)
}

/// Every pose of a dataset CSV (pose columns; canonicalised as the harness reads them).
fn read_poses(path: &Path) -> Result<Vec<f64>> {
    let rows = read_pose_rows(path)?;
    if rows.poses.is_empty() {
        return Err(Error::Csv {
            path: path.to_path_buf(),
            message: "no pose rows to explain".into(),
        });
    }
    Ok(rows.poses.iter().flat_map(|p| p.to_array()).collect())
}

/// The background and test poses of a run: the files when given, else seeded generated poses.
pub fn points_used(chain: &ArmChain, cfg: &ExplainConfig) -> Result<(Vec<f64>, Vec<f64>)> {
    let (generated_bg, generated_test) = explain_points(chain, cfg.background, cfg.test, cfg.seed);
    let background = match &cfg.background_data {
        Some(p) => read_poses(p)?,
        None => generated_bg,
    };
    let test = match &cfg.data {
        Some(p) => read_poses(p)?,
        None => generated_test,
    };
    Ok((background, test))
}

pub fn explain(
    solver: &dyn IkSolver,
    chain: &ArmChain,
    cfg: &ExplainConfig,
    out: &Path,
) -> Result<ExplainSummary> {
    cfg.validate()?;
    std::fs::create_dir_all(out).map_err(|e| Error::io(out, e))?;
    let (background, test) = points_used(chain, cfg)?;
    write_points(&out.join("points.csv"), &test)?;
    write_points(&out.join("background.csv"), &background)?;
    let mut run = Run {
        solver,
        model: SolverModel {
            solver,
            joints: chain.dof(),
        },
        background,
        test,
        seed: cfg.seed,
        out,
        joints: chain.joint_names.clone(),
        labels: FigureLabels::for_joints(&chain.joint_names),
        summary: ExplainSummary {
            solver: solver.name(),
            shap_importance: None,
            balance: None,
            kernel_max_abs_diff_vs_exact: None,
            permutation_importance: None,
            top_shap_features: None,
            top_permutation_features: None,
            seconds: Default::default(),
            notes: Vec::new(),
        },
    };
    let exact = if cfg.wants("exact") || cfg.wants("kernel") || cfg.wants("interaction") {
        Some(exact_shapley(&mut run)?)
    } else {
        None
    };
    if let (true, Some((ex, _))) = (cfg.wants("kernel"), &exact) {
        kernel_shap(&mut run, ex)?;
    }
    if cfg.wants("permutation") {
        permutation(&mut run)?;
    }
    if cfg.wants("pdp") {
        partial_dependence(&mut run)?;
    }
    if let (true, Some((_, importance))) = (cfg.wants("interaction"), &exact) {
        interactions(&mut run, importance)?;
    }
    if cfg.wants("ig") {
        integrated_gradients(&mut run)?;
    }
    let json = serde_json::to_string_pretty(&run.summary)?;
    write_bytes_atomically(&out.join("summary.json"), json.as_bytes())?;
    Ok(run.summary)
}

/// Exact interventional Shapley values, their mean |SHAP| importance, its figures and balance.
fn exact_shapley(run: &mut Run) -> Result<(Vec<ShapleyExplanation>, ImportanceMatrix)> {
    let t = Instant::now();
    let ex = xai::exact_shapley_many(&run.model, &run.test, &run.background).map_err(xerr)?;
    run.timed("exact", t);
    let imp = xai::mean_abs_shap(&ex).map_err(xerr)?;
    let joints = &run.joints;
    let points: Vec<ShapPointRow> = ex
        .iter()
        .enumerate()
        .flat_map(|(p, e)| {
            joint_feature_pairs(joints.len()).map(move |(j, i)| ShapPointRow {
                point: p,
                joint: joints[j].clone(),
                feature: FEATURES[i].into(),
                phi: e.phi(i, j),
                base_value: e.base_value[j],
                fx: e.fx[j],
            })
        })
        .collect();
    run.csv("shap_exact_points.csv", &points)?;
    let norm = xai::normalise_importance(&imp, xai::Normalisation::ModelMax).map_err(xerr)?;
    let importance: Vec<ShapImportanceRow> = joint_feature_pairs(run.joints.len())
        .map(|(j, i)| ShapImportanceRow {
            joint: run.joints[j].clone(),
            feature: FEATURES[i].into(),
            mean_abs_shap: imp.get(j, i),
            normalised: norm.get(j, i),
        })
        .collect();
    run.csv("shap_importance.csv", &importance)?;
    run.figure("shap_bars.svg", "mean |SHAP| (exact)", |l, t| {
        figures::shap_bar_svg(&imp, l, t)
    })?;
    run.figure(
        "importance_heatmap.svg",
        "normalised importance (eq. 13)",
        |l, t| figures::importance_heatmap_svg(&norm, l, t),
    )?;
    let bal = xai::balance_matrix(&imp).map_err(xerr)?;
    let balance: Vec<BalanceRow> = run
        .joints
        .iter()
        .cloned()
        .zip(&bal.per_row)
        .chain([("overall".to_string(), &bal.overall)])
        .map(|(scope, b)| BalanceRow {
            scope,
            entropy: b.entropy,
            gini: b.gini,
            max_share: b.max_share,
            position_share: b.position_share,
            orientation_share: b.orientation_share,
        })
        .collect();
    run.csv("balance.csv", &balance)?;
    run.summary.balance = Some(bal.overall);
    run.summary.shap_importance = Some(imp.values.clone());
    run.summary.top_shap_features = Some(top_per_joint(&imp));
    Ok((ex, imp))
}

/// KernelSHAP on the same points, against the exact values.
fn kernel_shap(run: &mut Run, exact: &[ShapleyExplanation]) -> Result<()> {
    let t = Instant::now();
    let cfg = xai::KernelShapConfig::auto(7, run.seed);
    let ks = xai::kernel_shap_many(&run.model, &run.test, &run.background, &cfg).map_err(xerr)?;
    run.timed("kernel", t);
    let joints = &run.joints;
    let rows: Vec<KernelPointRow> = ks
        .iter()
        .zip(exact)
        .enumerate()
        .flat_map(|(p, (k, e))| {
            joint_feature_pairs(joints.len()).map(move |(j, i)| KernelPointRow {
                point: p,
                joint: joints[j].clone(),
                feature: FEATURES[i].into(),
                phi_kernel: k.explanation.phi(i, j),
                phi_exact: e.phi(i, j),
            })
        })
        .collect();
    let diff = rows
        .iter()
        .map(|r| (r.phi_kernel - r.phi_exact).abs())
        .fold(0.0, f64::max);
    run.csv("shap_kernel_points.csv", &rows)?;
    run.summary.kernel_max_abs_diff_vs_exact = Some(diff);
    Ok(())
}

/// Permutation importance over background and test points together.
fn permutation(run: &mut Run) -> Result<()> {
    let t = Instant::now();
    let mut all = run.background.clone();
    all.extend_from_slice(&run.test);
    let pi = xai::permutation_importance(
        &run.model,
        &all,
        &xai::PermutationConfig {
            n_repeats: 5,
            seed: run.seed,
        },
    )
    .map_err(xerr)?;
    run.timed("permutation", t);
    let rows: Vec<PermutationRow> = joint_feature_pairs(run.joints.len())
        .map(|(j, i)| PermutationRow {
            joint: run.joints[j].clone(),
            feature: FEATURES[i].into(),
            mean: pi.mean(i, j),
            std: pi.std(i, j),
        })
        .collect();
    run.csv("permutation_importance.csv", &rows)?;
    run.figure("permutation.svg", "permutation importance", |l, t| {
        figures::permutation_bars_svg(&pi, l, t)
    })?;
    run.summary.top_permutation_features = Some(top_per_joint(&pi.mean));
    run.summary.permutation_importance = Some(pi.mean.values);
    Ok(())
}

/// Partial dependence of every joint on every feature over a 20-point grid.
fn partial_dependence(run: &mut Run) -> Result<()> {
    let t = Instant::now();
    let pd = xai::partial_dependence(&run.model, &run.background, 20).map_err(xerr)?;
    run.timed("pdp", t);
    let mut rows = Vec::new();
    for (i, feature) in FEATURES.iter().enumerate() {
        for (k, v) in pd.grid_of(i).iter().enumerate() {
            for (j, joint) in run.joints.iter().enumerate() {
                rows.push(PdpRow {
                    feature: feature.to_string(),
                    value: *v,
                    joint: joint.to_string(),
                    pd: pd.curve(i, j)[k],
                });
            }
        }
    }
    run.csv("pdp.csv", &rows)?;
    run.figure("pdp.svg", "partial dependence", |l, t| {
        figures::pdp_lines_svg(&pd, l, t)
    })
}

/// Pairwise interactions per joint, with a heatmap of each joint's strongest pair.
fn interactions(run: &mut Run, importance: &ImportanceMatrix) -> Result<()> {
    let t = Instant::now();
    let ia = xai::interaction_analysis(
        &run.model,
        &run.background,
        importance,
        &xai::InteractionConfig::default(),
    )
    .map_err(xerr)?;
    run.timed("interaction", t);
    let mut rows = Vec::new();
    for (j, pairs) in ia.pairs.iter().enumerate() {
        rows.extend(pairs.iter().map(|p| InteractionRow {
            joint: run.joints[j].clone(),
            feature_i: FEATURES[p.feature_i].into(),
            feature_j: FEATURES[p.feature_j].into(),
            strength_eq9: p.strength,
            h_squared: p.h_squared,
        }));
        if let Some(strongest) = pairs
            .iter()
            .max_by(|a, b| a.strength.total_cmp(&b.strength))
        {
            let name = format!(
                "interaction_{}_{}_{}.svg",
                run.joints[j], FEATURES[strongest.feature_i], FEATURES[strongest.feature_j]
            );
            run.figure(&name, &run.joints[j], |l, t| {
                figures::interaction_heatmap_svg(strongest, l, t)
            })?;
        }
    }
    run.csv("interaction.csv", &rows)
}

/// Integrated gradients from the background mean, for solvers with a Jacobian.
fn integrated_gradients(run: &mut Run) -> Result<()> {
    let solver = run.solver;
    if solver
        .jacobian(&[[0.2, 0.0, 0.1, 0.0, 0.0, 0.0, 1.0]])
        .is_none()
    {
        run.summary.notes.push(format!(
            "ig: {} is not differentiable, so integrated_gradients.csv has no rows",
            solver.name()
        ));
        return run.csv::<IgRow>("integrated_gradients.csv", &[]);
    }
    let grad = |rows: &[f64]| -> crate::Result<Vec<f64>> {
        let poses: Vec<[f64; 7]> = rows
            .chunks_exact(7)
            .map(|c| c.try_into().expect("chunks of 7"))
            .collect();
        match solver.jacobian(&poses) {
            Some(r) => Ok(r?),
            None => Err(Error::Invalid(format!(
                "{} is not differentiable",
                solver.name()
            ))),
        }
    };
    let t = Instant::now();
    let bg = &run.background;
    let n_bg = bg.len() / 7;
    let baseline: Vec<f64> = (0..7)
        .map(|i| (0..n_bg).map(|r| bg[r * 7 + i]).sum::<f64>() / n_bg as f64)
        .collect();
    let mut rows = Vec::new();
    let n_joints = run.joints.len();
    for (p, x) in run.test.chunks_exact(7).enumerate() {
        let a = xai::integrated_gradients(grad, x, &baseline, 32, n_joints).map_err(xerr)?;
        rows.extend(joint_feature_pairs(run.joints.len()).map(|(j, i)| IgRow {
            point: p,
            joint: run.joints[j].clone(),
            feature: FEATURES[i].into(),
            ig: a[i * n_joints + j],
        }));
    }
    run.timed("ig", t);
    run.csv("integrated_gradients.csv", &rows)
}
