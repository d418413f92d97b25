//! Training one model into a folder (the `train` subcommand and the zoo): the paper's training procedure (§3.1.4) on a seeded synthetic dataset, saved as a
//! model folder: `model.safetensors` + `model.json` (metadata) + `training_curve.csv`.
use crate::datasets::generate;
use crate::error::{Context, Error, Result};
use crate::evaluation::{evaluate, EvalReport};
use crate::kinematics::ArmChain;
use crate::nets::import::checkpoint::{save_checkpoint, Provenance, Training, TrainingRecipe};
use crate::nets::training::config::{Objective, TrainConfig};
use crate::nets::training::train::{train, Dataset};
use crate::nets::Architecture;
use crate::nets::{ArchSpec, InputEncoding};
use crate::solvers::neural::{torch_fk, NetRef, NeuralSolver};
use crate::solvers::registry::MODEL_FILE;
use crate::util::seed::derive_seed;
use std::path::Path;

/// One training run's settings (the `train` subcommand's flags, and the zoo's members).
#[derive(Debug, Clone)]
pub struct TrainSettings {
    /// original | improved | focused | mlp
    pub arch: String,
    /// Names the dataset, the initial weights, the shuffling and the dropout masks.
    pub seed: u64,
    /// Generated samples (80% training, 10% validation, 10% test).
    pub samples: usize,
    /// Largest number of epochs (early stopping usually ends sooner).
    pub max_epochs: usize,
    /// fk (eq. 5 through differentiable FK) | joint (joint-space MSE); None = the
    /// architecture's [`default_objective`]
    pub loss: Option<String>,
    /// quaternion | rot6d (see `nets::architectures::input_encoding`).
    pub input_encoding: String,
    /// Show the per-epoch progress bar (the training curve CSV is written either way).
    pub show_progress: bool,
}

const TRAIN_INTRA_OP_THREADS: usize = 1;

fn recipe(samples: usize, cfg: &TrainConfig) -> TrainingRecipe {
    TrainingRecipe {
        samples,
        max_epochs: cfg.max_epochs,
        batch_size: cfg.batch_size,
        lr: cfg.lr,
        weight_decay: cfg.weight_decay,
        early_stop_patience: cfg.early_stop_patience,
        plateau_patience: cfg.plateau_patience,
        plateau_factor: cfg.plateau_factor,
        intra_op_threads: TRAIN_INTRA_OP_THREADS,
    }
}

/// The recipe `train_model` records for `samples` and `epochs` (for checking existing models).
pub fn expected_recipe(samples: usize, epochs: usize) -> TrainingRecipe {
    recipe(
        samples,
        &TrainConfig {
            max_epochs: epochs,
            ..TrainConfig::default()
        },
    )
}

/// Restores libtorch's intra-op thread count when training ends (also on error), so library
/// callers that train in-process keep their own setting.
struct IntraOpThreadsGuard(i32);

impl Drop for IntraOpThreadsGuard {
    fn drop(&mut self) {
        let _ = crate::nets::set_intra_op_threads(self.0.max(1) as usize);
    }
}

/// The paper's layer widths of the architecture named `name`.
pub fn arch_spec(name: &str) -> Result<ArchSpec> {
    Ok(ArchSpec::of(Architecture::parse(name)?))
}

/// What an architecture trains on unless told otherwise (and always in the zoo): the paper's
/// pose loss (eq. 5) for its three, the plain joint-space MSE for the MLP baseline.
pub fn default_objective(arch: Architecture) -> Objective {
    match arch {
        Architecture::Mlp => Objective::JointMse,
        Architecture::Original | Architecture::Improved | Architecture::Focused => Objective::Pose,
    }
}

/// Trains one model and writes its folder. Split: 80% train, 10% validation, 10% test, from one
/// dataset whose seed is derived from the training seed (so a seed names the whole run).
pub fn train_model(chain: &ArmChain, args: &TrainSettings, out: &Path) -> Result<EvalReport> {
    let spec = arch_spec(&args.arch)?.with_input(InputEncoding::parse(&args.input_encoding)?);
    let objective = match args.loss.as_deref() {
        None => default_objective(spec.architecture),
        Some("fk") => Objective::Pose,
        Some("joint") => Objective::JointMse,
        Some(other) => return Err(Error::unknown_name("loss", other, "fk or joint")),
    };
    if args.samples < 100 {
        return Err(Error::Invalid("--samples must be at least 100".into()));
    }
    // One intra-op thread: libtorch's reductions then run in one fixed order, so a seed gives
    // the same weights on any core count (with 2 threads they differ in the last bits, and
    // training amplifies that). It also keeps the zoo trainer from oversubscribing the cores.
    let _restore = IntraOpThreadsGuard(tch::get_num_threads());
    crate::nets::set_intra_op_threads(TRAIN_INTRA_OP_THREADS).context("libtorch threads")?;
    std::fs::create_dir_all(out).map_err(|e| Error::io(out, e))?;
    let rows = generate(
        chain,
        args.samples,
        derive_seed(args.seed, "train-dataset", 0),
    );
    let n_train = args.samples * 8 / 10;
    let n_val = args.samples / 10;
    let poses: Vec<[f64; 7]> = rows.iter().map(|r| r.pose).collect();
    let joints: Vec<crate::kinematics::Joints> = rows.iter().map(|r| r.joints).collect();
    let train_set = Dataset {
        poses: &poses[..n_train],
        joints: &joints[..n_train],
    };
    let val_set = Dataset {
        poses: &poses[n_train..n_train + n_val],
        joints: &joints[n_train..n_train + n_val],
    };
    let cfg = TrainConfig {
        max_epochs: args.max_epochs,
        seed: args.seed,
        objective,
        curve_csv: Some(out.join("training_curve.csv")),
        show_progress: args.show_progress,
        ..TrainConfig::default()
    };
    let fk = torch_fk(chain)?;
    let outcome = train(&spec, &fk, train_set, val_set, &cfg).context("training failed")?;
    let test_rows = &rows[n_train + n_val..];
    let report = {
        let solver = NeuralSolver::new(NetRef(&outcome.net), args.arch.as_str());
        evaluate(&solver, chain, test_rows)?
    };
    let mut metrics = std::collections::BTreeMap::new();
    metrics.insert("best_epoch".into(), outcome.best_epoch as f64);
    metrics.insert("best_val_loss".into(), outcome.best_val_loss);
    metrics.insert(
        "test_position_error_mm_median".into(),
        report.position_error_mm.median,
    );
    metrics.insert(
        "test_position_error_mm_mean".into(),
        report.position_error_mm.mean,
    );
    metrics.insert(
        "test_orientation_error_deg_median".into(),
        report.orientation_error_deg.median,
    );
    let prov = Provenance {
        crate_version: env!("CARGO_PKG_VERSION").to_string(),
        training: Training {
            seed: Some(args.seed),
            dataset_sha256: Some(outcome.dataset_sha256.clone()),
            objective: Some(objective),
            loss: Some(cfg.loss.clone()),
            metrics,
            recipe: Some(recipe(args.samples, &cfg)),
        },
    };
    let mut net = outcome.net;
    // The OpenManipulator-X's joints go unrecorded, so its checkpoints keep their bytes.
    if chain.joint_names[..] != crate::kinematics::JOINT_FIELDS[..] {
        net.set_joint_names(Some(chain.joint_names.clone()));
    }
    save_checkpoint(&net, &prov, &out.join(MODEL_FILE))?;
    Ok(report)
}
