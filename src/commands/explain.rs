//! `explain`: global attributions of one solver (paper §3.2) — exact Shapley, KernelSHAP,
//! permutation importance, partial dependence, interactions, integrated gradients — as CSVs and
//! SVG figures in one folder, plus the attribution-balance summary.
use crate::datasets::generate;
use crate::error::{Error, Result};
use crate::kinematics::ArmChain;
use crate::solvers::IkSolver;
use crate::util::atomic_file::write_bytes_atomically;
use crate::xai::figures::{self, FigureLabels};
use crate::xai::{self, solver_model::SolverModel, ImportanceMatrix};
use serde::Serialize;
use std::fmt::Write as _;
use std::path::Path;

pub use crate::kinematics::{JOINT_FIELDS as JOINTS, POSE_FIELDS as FEATURES};
pub const ALL_METHODS: [&str; 6] = ["exact", "kernel", "permutation", "pdp", "interaction", "ig"];

#[derive(Debug, Clone)]
pub struct ExplainConfig {
    pub methods: Vec<String>,
    pub background: usize,
    pub test: usize,
    pub seed: u64,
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
}

fn xerr(e: anyhow::Error) -> Error {
    Error::Invalid(format!("attribution failed: {e:#}"))
}

fn write(dir: &Path, name: &str, text: &str) -> Result<()> {
    write_bytes_atomically(&dir.join(name), text.as_bytes())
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

pub fn explain(
    solver: &dyn IkSolver,
    chain: &ArmChain,
    cfg: &ExplainConfig,
    out: &Path,
) -> Result<ExplainSummary> {
    for m in &cfg.methods {
        if !ALL_METHODS.contains(&m.as_str()) {
            return Err(Error::Invalid(format!(
                "unknown attribution method `{m}` (expected one of {ALL_METHODS:?} or all)"
            )));
        }
    }
    if cfg.background == 0 || cfg.test == 0 {
        return Err(Error::Invalid(
            "--background and --test must be at least 1".into(),
        ));
    }
    std::fs::create_dir_all(out).map_err(|e| Error::io(out, e))?;
    let wants = |m: &str| cfg.methods.iter().any(|x| x == m);
    let model = SolverModel { solver };
    let labels = FigureLabels::default();
    let (bg, test) = explain_points(chain, cfg.background, cfg.test, cfg.seed);
    let mut summary = ExplainSummary {
        solver: solver.name(),
        shap_importance: None,
        balance: None,
        kernel_max_abs_diff_vs_exact: None,
        permutation_importance: None,
        top_shap_features: None,
        top_permutation_features: None,
        seconds: Default::default(),
    };
    let timed = |summary: &mut ExplainSummary, name: &str, t: std::time::Instant| {
        summary
            .seconds
            .insert(name.to_string(), t.elapsed().as_secs_f64());
    };
    let title = solver.name();

    let mut exact = None;
    let mut importance: Option<ImportanceMatrix> = None;
    if wants("exact") || wants("kernel") || wants("interaction") {
        let t = std::time::Instant::now();
        let ex = xai::exact_shapley_many(&model, &test, &bg).map_err(xerr)?;
        timed(&mut summary, "exact", t);
        let imp = xai::mean_abs_shap(&ex).map_err(xerr)?;
        let mut csv = String::from("point,joint,feature,phi,base_value,fx\n");
        for (p, e) in ex.iter().enumerate() {
            for j in 0..4 {
                for i in 0..7 {
                    let _ = writeln!(
                        csv,
                        "{p},{},{},{:?},{:?},{:?}",
                        JOINTS[j],
                        FEATURES[i],
                        e.phi(i, j),
                        e.base_value[j],
                        e.fx[j]
                    );
                }
            }
        }
        write(out, "shap_exact_points.csv", &csv)?;
        let norm = xai::normalise_importance(&imp, xai::Normalisation::ModelMax).map_err(xerr)?;
        let mut csv = String::from("joint,feature,mean_abs_shap,normalised\n");
        for j in 0..4 {
            for i in 0..7 {
                let _ = writeln!(
                    csv,
                    "{},{},{:?},{:?}",
                    JOINTS[j],
                    FEATURES[i],
                    imp.get(j, i),
                    norm.get(j, i)
                );
            }
        }
        write(out, "shap_importance.csv", &csv)?;
        write(
            out,
            "shap_bars.svg",
            &figures::shap_bar_svg(&imp, &labels, &format!("{title}: mean |SHAP| (exact)"))
                .map_err(xerr)?,
        )?;
        write(
            out,
            "importance_heatmap.svg",
            &figures::importance_heatmap_svg(
                &norm,
                &labels,
                &format!("{title}: normalised importance (eq. 13)"),
            )
            .map_err(xerr)?,
        )?;
        let bal = xai::balance_matrix(&imp).map_err(xerr)?;
        let mut csv =
            String::from("scope,entropy,gini,max_share,position_share,orientation_share\n");
        for (name, b) in JOINTS
            .iter()
            .zip(&bal.per_row)
            .map(|(n, b)| (n.to_string(), b))
            .chain([("overall".to_string(), &bal.overall)])
        {
            let _ = writeln!(
                csv,
                "{name},{:?},{:?},{:?},{:?},{:?}",
                b.entropy, b.gini, b.max_share, b.position_share, b.orientation_share
            );
        }
        write(out, "balance.csv", &csv)?;
        summary.balance = Some(bal.overall);
        summary.shap_importance = Some(imp.values.clone());
        summary.top_shap_features = Some(top_per_joint(&imp));
        importance = Some(imp);
        exact = Some(ex);
    }
    if wants("kernel") {
        let t = std::time::Instant::now();
        let cfgk = xai::KernelShapConfig::auto(7, cfg.seed);
        let ks = xai::kernel_shap_many(&model, &test, &bg, &cfgk).map_err(xerr)?;
        timed(&mut summary, "kernel", t);
        let ex = exact.as_ref().expect("exact computed above");
        let mut diff: f64 = 0.0;
        let mut csv = String::from("point,joint,feature,phi_kernel,phi_exact\n");
        for (p, (k, e)) in ks.iter().zip(ex).enumerate() {
            for j in 0..4 {
                for i in 0..7 {
                    diff = diff.max((k.explanation.phi(i, j) - e.phi(i, j)).abs());
                    let _ = writeln!(
                        csv,
                        "{p},{},{},{:?},{:?}",
                        JOINTS[j],
                        FEATURES[i],
                        k.explanation.phi(i, j),
                        e.phi(i, j)
                    );
                }
            }
        }
        write(out, "shap_kernel_points.csv", &csv)?;
        summary.kernel_max_abs_diff_vs_exact = Some(diff);
    }
    if wants("permutation") {
        let t = std::time::Instant::now();
        let mut all = bg.clone();
        all.extend_from_slice(&test);
        let pi = xai::permutation_importance(
            &model,
            &all,
            &xai::PermutationConfig {
                n_repeats: 5,
                seed: cfg.seed,
            },
        )
        .map_err(xerr)?;
        timed(&mut summary, "permutation", t);
        let mut csv = String::from("joint,feature,mean,std\n");
        for j in 0..4 {
            for i in 0..7 {
                let _ = writeln!(
                    csv,
                    "{},{},{:?},{:?}",
                    JOINTS[j],
                    FEATURES[i],
                    pi.mean(i, j),
                    pi.std(i, j)
                );
            }
        }
        write(out, "permutation_importance.csv", &csv)?;
        write(
            out,
            "permutation.svg",
            &figures::permutation_bars_svg(
                &pi,
                &labels,
                &format!("{title}: permutation importance"),
            )
            .map_err(xerr)?,
        )?;
        let m = ImportanceMatrix::new(
            4,
            7,
            (0..4)
                .flat_map(|j| (0..7).map(move |i| (i, j)))
                .map(|(i, j)| pi.mean(i, j))
                .collect(),
        )
        .map_err(xerr)?;
        summary.top_permutation_features = Some(top_per_joint(&m));
        summary.permutation_importance = Some(m.values);
    }
    if wants("pdp") {
        let t = std::time::Instant::now();
        let pd = xai::partial_dependence(&model, &bg, 20).map_err(xerr)?;
        timed(&mut summary, "pdp", t);
        let mut csv = String::from("feature,value,joint,pd\n");
        for i in 0..7 {
            let g = pd.grid_of(i);
            for (k, v) in g.iter().enumerate() {
                for j in 0..4 {
                    let _ = writeln!(
                        csv,
                        "{},{v:?},{},{:?}",
                        FEATURES[i],
                        JOINTS[j],
                        pd.curve(i, j)[k]
                    );
                }
            }
        }
        write(out, "pdp.csv", &csv)?;
        write(
            out,
            "pdp.svg",
            &figures::pdp_lines_svg(&pd, &labels, &format!("{title}: partial dependence"))
                .map_err(xerr)?,
        )?;
    }
    if wants("interaction") {
        let t = std::time::Instant::now();
        let imp = importance.as_ref().expect("exact computed above");
        let ia = xai::interaction_analysis(&model, &bg, imp, &xai::InteractionConfig::default())
            .map_err(xerr)?;
        timed(&mut summary, "interaction", t);
        let mut csv = String::from("joint,feature_i,feature_j,strength_eq9,h_squared\n");
        for (j, pairs) in ia.pairs.iter().enumerate() {
            for p in pairs {
                let _ = writeln!(
                    csv,
                    "{},{},{},{:?},{:?}",
                    JOINTS[j],
                    FEATURES[p.feature_i],
                    FEATURES[p.feature_j],
                    p.strength,
                    p.h_squared
                );
            }
            if let Some(strongest) = pairs
                .iter()
                .max_by(|a, b| a.strength.total_cmp(&b.strength))
            {
                let name = format!(
                    "interaction_{}_{}_{}.svg",
                    JOINTS[j], FEATURES[strongest.feature_i], FEATURES[strongest.feature_j]
                );
                write(
                    out,
                    &name,
                    &figures::interaction_heatmap_svg(
                        strongest,
                        &labels,
                        &format!("{title}: {}", JOINTS[j]),
                    )
                    .map_err(xerr)?,
                )?;
            }
        }
        write(out, "interaction.csv", &csv)?;
    }
    if wants("ig") {
        let grad = |rows: &[f64]| -> anyhow::Result<Vec<f64>> {
            let poses: Vec<[f64; 7]> = rows
                .chunks_exact(7)
                .map(|c| c.try_into().unwrap())
                .collect();
            match solver.jacobian(&poses) {
                Some(r) => Ok(r?),
                None => anyhow::bail!("{} is not differentiable", solver.name()),
            }
        };
        if solver
            .jacobian(&[[0.2, 0.0, 0.1, 0.0, 0.0, 0.0, 1.0]])
            .is_some()
        {
            let t = std::time::Instant::now();
            let n_bg = bg.len() / 7;
            let baseline: Vec<f64> = (0..7)
                .map(|i| (0..n_bg).map(|r| bg[r * 7 + i]).sum::<f64>() / n_bg as f64)
                .collect();
            let mut csv = String::from("point,joint,feature,ig\n");
            for (p, x) in test.chunks_exact(7).enumerate() {
                let a = xai::integrated_gradients(grad, x, &baseline, 32, 4).map_err(xerr)?;
                for j in 0..4 {
                    for i in 0..7 {
                        let _ =
                            writeln!(csv, "{p},{},{},{:?}", JOINTS[j], FEATURES[i], a[i * 4 + j]);
                    }
                }
            }
            timed(&mut summary, "ig", t);
            write(out, "integrated_gradients.csv", &csv)?;
        } else {
            write(
                out,
                "integrated_gradients.csv",
                &format!(
                    "# {} is not differentiable: no integrated gradients\n",
                    solver.name()
                ),
            )?;
        }
    }
    let json = serde_json::to_string_pretty(&summary).map_err(|e| Error::Invalid(e.to_string()))?;
    write(out, "summary.json", &json)?;
    Ok(summary)
}
