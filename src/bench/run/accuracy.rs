//! Accuracy stage of `bench`: every solver on a seeded synthetic test set and on the real
//! recording (rows within the joint limits and all rows), with the gap to the analytic solver.
//! Every network is evaluated beside its `+mc<N>` (MC-dropout) and `+refine` (DLS polish)
//! variants. Evaluation data only: nothing here is ever trained on. Wall-clock latency is left
//! out so the files are byte-identical for any thread count (it lives in
//! `accuracy_latency.csv`, see [`latency`], and `timings.csv`).
pub mod latency;

use crate::bench::analysis::leaderboard::{reference_solver, REFERENCE_SOLVERS};
use crate::bench::report::document::{self, Block, Table};
use crate::datasets::{generate, ros2, rows_within_limits, DatasetRow};
use crate::error::Result;
use crate::evaluation::{evaluate, EvalReport};
use crate::kinematics::ArmChain;
use crate::schema::accuracy::AccuracyRow;
use crate::solvers::registry::native_dropout;
use crate::solvers::IkSolver;
use crate::util::csv_rows;
use crate::util::messages::note;
use crate::util::seed::derive_seed;
use std::path::Path;

/// Columns of the per-set accuracy table in `accuracy.md`.
const ACCURACY_COLUMNS: &str =
    "solver | pos. median (mm) | mean | p95 | max | orient. median (deg) | limit viol. (%) | failures | gap to analytic (mm)";

/// One evaluation set: a name, and the rows.
pub struct EvalSet {
    pub name: String,
    pub rows: Vec<DatasetRow>,
}

/// Largest timestamp gap when pairing the recording's two files (the `import-ros2` default).
const RECORDING_PAIR_TOLERANCE_NS: i128 = (ros2::DEFAULT_PAIR_TOLERANCE_MS * 1e6) as i128;

/// The synthetic test set (seeded, drawn from a stream no training set uses) and, when its two
/// files are in `recording_dir`, the recording split into rows within the limits and all rows
/// (`None`: a robot without a recording). `recording_required`: the folder was configured
/// explicitly, so its absence is an error rather than a notice.
pub fn eval_sets(
    chain: &ArmChain,
    seed: u64,
    synthetic_rows: usize,
    recording_dir: Option<&Path>,
    recording_required: bool,
) -> Result<Vec<EvalSet>> {
    let mut sets = vec![EvalSet {
        name: "synthetic test".into(),
        rows: generate(chain, synthetic_rows, derive_seed(seed, "accuracy-test", 0)),
    }];
    let Some(recording_dir) = recording_dir else {
        return Ok(sets);
    };
    let (kp, js) = (
        recording_dir.join("kinematics_pose.csv"),
        recording_dir.join("joint_states.csv"),
    );
    if kp.is_file() && js.is_file() {
        let (rows, _) = ros2::import(&kp, &js, &chain.joint_names, RECORDING_PAIR_TOLERANCE_NS)?;
        let inside = rows_within_limits(&rows, chain);
        sets.push(EvalSet {
            name: "recording, within limits".into(),
            rows: inside,
        });
        sets.push(EvalSet {
            name: "recording, all rows".into(),
            rows,
        });
    } else if recording_required {
        return Err(crate::error::Error::Config {
            path: recording_dir.to_path_buf(),
            message: "kinematics_pose.csv and joint_states.csv not found (recording_dir)".into(),
        });
    } else {
        note(&format!(
            "NOTICE: real-robot recording not found in {}; accuracy is reported on the synthetic test set only",
            recording_dir.display()
        ));
    }
    Ok(sets)
}

/// Dropout masks of the accuracy stage's MC-dropout variants.
pub const ACCURACY_MC_MASKS: usize = 10;

/// Whether a spec names a native network (upstream, a model folder, `.safetensors`, `.pth`),
/// the kind that has dropout sites for MC-dropout.
fn is_native_network(spec: &str) -> bool {
    let path = Path::new(spec);
    spec == "upstream"
        || path.is_dir()
        || matches!(
            path.extension().and_then(|e| e.to_str()),
            Some("safetensors") | Some("pth")
        )
}

/// Whether a spec gets an MC-dropout variant: a native network with dropout sites (one that
/// cannot be loaded keeps its variant, so that resolving it names the problem).
fn has_mc_variant(spec: &str) -> bool {
    is_native_network(spec) && native_dropout(spec).is_none_or(|d| d > 0.0)
}

/// The accuracy stage's solver specs: each configured spec, and after every network its
/// `+mc<N>` variant (native networks with dropout) and its `+refine` variant. Classical
/// solvers and specs that already carry a variant suffix are kept as they are.
pub fn specs_with_variants(specs: &[String]) -> Vec<String> {
    let mut out = Vec::new();
    for s in specs {
        out.push(s.clone());
        if REFERENCE_SOLVERS.contains(&s.as_str()) || s == "dls" || s.contains('+') {
            continue;
        }
        if has_mc_variant(s) {
            out.push(format!("{s}+mc{ACCURACY_MC_MASKS}"));
        }
        out.push(format!("{s}+refine"));
    }
    out
}

/// (set name, per-solver reports in solver order).
pub type AccuracyTable = Vec<(String, Vec<EvalReport>)>;

pub fn evaluate_all(
    solvers: &[Box<dyn IkSolver>],
    chain: &ArmChain,
    sets: &[EvalSet],
) -> Result<AccuracyTable> {
    let mut out = Vec::new();
    for set in sets.iter().filter(|s| !s.rows.is_empty()) {
        let reports = solvers
            .iter()
            .map(|s| evaluate(s.as_ref(), chain, &set.rows))
            .collect::<Result<Vec<_>>>()?;
        out.push((set.name.clone(), reports));
    }
    Ok(out)
}

/// Median position error of the robot's exact solver (analytic or reference) in this set, if
/// it was evaluated.
fn exact_median(reports: &[EvalReport]) -> Option<f64> {
    let names: Vec<&str> = reports.iter().map(|r| r.solver.as_str()).collect();
    let exact = reference_solver(&names)?;
    reports
        .iter()
        .find(|r| r.solver == exact)
        .map(|r| r.position_error_mm.median)
}

pub fn rows(table: &AccuracyTable) -> Vec<AccuracyRow> {
    let mut out = Vec::new();
    for (set, reports) in table {
        let base = exact_median(reports);
        for r in reports {
            let (p, o) = (&r.position_error_mm, &r.orientation_error_deg);
            // Per-joint columns for 4-joint arms only: on a 5–7-joint arm the dataset's joints
            // are one of several exact branches, so a joint error measures which branch a
            // solver picked, not how accurate it is (the pose errors are the measure there).
            let mae4 = match r.joint_mae_rad.len() {
                4 => r.joint_mae_rad.as4(),
                _ => [f64::NAN; 4],
            };
            out.push(AccuracyRow {
                set: set.clone(),
                solver: r.solver.clone(),
                rows: r.rows,
                joint_mae_rad_1: mae4[0],
                joint_mae_rad_2: mae4[1],
                joint_mae_rad_3: mae4[2],
                joint_mae_rad_4: mae4[3],
                position_error_mm_mean: p.mean,
                position_error_mm_median: p.median,
                position_error_mm_p95: p.p95,
                position_error_mm_max: p.max,
                orientation_error_deg_mean: o.mean,
                orientation_error_deg_median: o.median,
                orientation_error_deg_p95: o.p95,
                orientation_error_deg_max: o.max,
                limit_violation_pct: r.limit_violation_pct,
                failures: r.failures,
                median_gap_to_analytic_mm: base.map(|b| p.median - b),
            });
        }
    }
    out
}

pub fn to_csv(table: &AccuracyTable) -> Result<String> {
    csv_rows::to_csv_string(&rows(table))
}

/// `accuracy.md` as report blocks, from the rows of `accuracy.csv` alone.
pub fn blocks(rows: &[AccuracyRow]) -> Vec<Block> {
    let names: Vec<&str> = rows.iter().map(|r| r.solver.as_str()).collect();
    let exact = reference_solver(&names).unwrap_or("analytic");
    let mut blocks = vec![
        Block::Heading(1, "IK accuracy".into()),
        Block::Paragraph(
            "End-effector error through FK of each solver's joints. The recording is the \
real-robot evaluation data (never trained on); \"within limits\" keeps the rows whose recorded \
joints are inside the URDF limits. Gap = median position error minus the analytic solver's."
                .replace("analytic", exact),
        ),
    ];
    let mut sets: Vec<&str> = Vec::new();
    for r in rows {
        if !sets.contains(&r.set.as_str()) {
            sets.push(&r.set);
        }
    }
    for set in sets {
        let of_set: Vec<&AccuracyRow> = rows.iter().filter(|r| r.set == set).collect();
        let n = of_set.first().map_or(0, |r| r.rows);
        blocks.push(Block::Heading(2, format!("{set} ({n} rows)")));
        let columns = ACCURACY_COLUMNS.replace("gap to analytic", &format!("gap to {exact}"));
        let t = Table::with_columns(&columns).with_rows(of_set, |r| {
            vec![
                r.solver.clone(),
                format!("{:.2}", r.position_error_mm_median),
                format!("{:.2}", r.position_error_mm_mean),
                format!("{:.2}", r.position_error_mm_p95),
                format!("{:.2}", r.position_error_mm_max),
                format!("{:.2}", r.orientation_error_deg_median),
                format!("{:.2}", r.limit_violation_pct),
                r.failures.to_string(),
                r.median_gap_to_analytic_mm
                    .map_or("–".to_string(), |g| format!("{g:.2}")),
            ]
        });
        blocks.push(Block::Table(t));
    }
    blocks
}

pub fn to_markdown(table: &AccuracyTable) -> String {
    document::to_markdown(&blocks(&rows(table)))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::robot::default_robot;
    use crate::solvers::registry::resolve;

    fn chain() -> ArmChain {
        ArmChain::from_model(&default_robot().unwrap(), 0.0).unwrap()
    }

    #[test]
    fn every_network_gets_its_variants_beside_it() {
        let specs: Vec<String> = ["analytic", "dls", "upstream", "m.onnx", "x.pth", "y+refine"]
            .map(String::from)
            .to_vec();
        assert_eq!(
            specs_with_variants(&specs),
            [
                "analytic",
                "dls",
                "upstream",
                "upstream+mc10",
                "upstream+refine",
                "m.onnx",
                "m.onnx+refine",
                "x.pth",
                "x.pth+mc10",
                "x.pth+refine",
                "y+refine"
            ]
        );
    }

    #[test]
    fn a_network_without_dropout_gets_no_mc_variant() {
        use crate::nets::import::checkpoint::{save_checkpoint, Provenance};
        use crate::nets::{ArchSpec, IkNet, Normalization};
        let dir = tempfile::tempdir().unwrap();
        let mut specs = Vec::new();
        for (name, arch) in [("mlp", ArchSpec::mlp()), ("improved", ArchSpec::improved())] {
            let mut net = IkNet::new(&arch, Normalization::identity(4), name).unwrap();
            net.finalize().unwrap();
            let path = dir.path().join(format!("{name}.safetensors"));
            save_checkpoint(&net, &Provenance::default(), &path).unwrap();
            specs.push(path.display().to_string());
        }
        let (mlp, improved) = (&specs[0], &specs[1]);
        assert_eq!(
            specs_with_variants(&specs),
            [
                mlp.clone(),
                format!("{mlp}+refine"),
                improved.clone(),
                format!("{improved}+mc10"),
                format!("{improved}+refine"),
            ]
        );
    }

    #[test]
    fn analytic_is_exact_and_its_gap_is_zero_on_the_synthetic_set() {
        let chain = chain();
        let missing = tempfile::tempdir().unwrap();
        let sets = eval_sets(&chain, 7, 300, Some(missing.path()), false).unwrap();
        assert_eq!(sets.len(), 1, "no recording in an empty folder");
        let solvers = vec![
            resolve("analytic", &chain).unwrap(),
            resolve("dls", &chain).unwrap(),
        ];
        let table = evaluate_all(&solvers, &chain, &sets).unwrap();
        let reports = &table[0].1;
        assert_eq!(reports[0].rows, 300);
        assert!(reports[0].position_error_mm.max < 1e-6, "{:?}", reports[0]);
        let csv = to_csv(&table).unwrap();
        let lines: Vec<&str> = csv.lines().collect();
        assert_eq!(lines.len(), 3, "{csv}");
        assert!(lines[1].starts_with("synthetic test,analytic,300,"));
        let gap: f64 = lines[1].rsplit(',').next().unwrap().parse().unwrap();
        assert_eq!(gap, 0.0);
        let dls_gap: f64 = lines[2].rsplit(',').next().unwrap().parse().unwrap();
        assert!(dls_gap >= 0.0 && dls_gap.is_finite());
        // Same seed, same rows; another seed, other rows.
        let again = eval_sets(&chain, 7, 300, Some(missing.path()), false).unwrap();
        assert_eq!(again[0].rows[5].joints, sets[0].rows[5].joints);
        let other = eval_sets(&chain, 8, 300, Some(missing.path()), false).unwrap();
        assert_ne!(other[0].rows[5].joints, sets[0].rows[5].joints);
        assert!(to_markdown(&table).contains("## synthetic test (300 rows)"));
        let e = eval_sets(&chain, 7, 10, Some(missing.path()), true)
            .err()
            .expect("an explicit recording_dir must exist")
            .to_string();
        assert!(e.contains("recording_dir"), "{e}");
    }

    #[test]
    fn recording_sets_split_rows_by_the_limits() {
        let Some(dir) = crate::util::reference::upstream_for_test(
            "recording_sets_split_rows_by_the_limits",
            "kinematics_pose.csv",
        ) else {
            return;
        };
        let chain = chain();
        let sets = eval_sets(&chain, 0, 10, Some(&dir), true).unwrap();
        assert_eq!(sets.len(), 3);
        let (within, all) = (&sets[1].rows, &sets[2].rows);
        // 8,758 recorded rows, 7,843 of them inside the URDF limits.
        assert_eq!((within.len(), all.len()), (7843, 8758));
        let solvers = vec![resolve("analytic", &chain).unwrap()];
        let table = evaluate_all(&solvers, &chain, &sets[1..]).unwrap();
        // The recorded joints reproduce the recorded poses through FK, so exact IK is exact here.
        assert!(table[0].1[0].position_error_mm.median < 1e-6);
        // Set names contain commas: every CSV row must still have the header's field count.
        let csv = to_csv(&table).unwrap();
        let mut rdr = csv::Reader::from_reader(csv.as_bytes());
        let width = rdr.headers().unwrap().len();
        let rows: Vec<csv::StringRecord> = rdr.records().map(|r| r.unwrap()).collect();
        assert_eq!(rows.len(), 2);
        assert!(rows.iter().all(|r| r.len() == width));
        assert_eq!(&rows[0][0], "recording, within limits");
    }
}
