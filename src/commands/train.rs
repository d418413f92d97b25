//! `train`: one IKNet trained into a model folder.
use crate::commands::robot::Robot;
use crate::error::Result;
use crate::train::{train_model, TrainSettings};
use std::path::Path;

/// The `train` subcommand's flags.
#[derive(Debug, Clone, clap::Args)]
pub struct TrainArgs {
    /// original | improved | focused (the paper's) | mlp (a plain ReLU MLP baseline)
    #[arg(long)]
    pub arch: String,
    /// Training seed: names the dataset, the initial weights, the shuffling and the dropout masks
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
    /// Generated samples (80% training, 10% validation, 10% test)
    #[arg(long, default_value_t = 50_000)]
    pub samples: usize,
    /// Largest number of epochs (early stopping usually ends sooner)
    #[arg(long, default_value_t = 200)]
    pub epochs: usize,
    /// fk (eq. 5 through differentiable FK) | joint (joint-space MSE); default fk for the
    /// paper's architectures, joint for mlp
    #[arg(long)]
    pub loss: Option<String>,
    /// How the first layer sees the orientation: quaternion (the paper's) | rot6d (the
    /// rotation matrix's first two columns, continuous in the rotation; `nets::input_encoding`)
    #[arg(long, default_value = "quaternion")]
    pub input_encoding: String,
    /// Hide the per-epoch progress bar (the training curve CSV is written either way)
    #[arg(long = "no-progress", action = clap::ArgAction::SetFalse)]
    pub show_progress: bool,
}

impl From<&TrainArgs> for TrainSettings {
    fn from(a: &TrainArgs) -> Self {
        TrainSettings {
            arch: a.arch.clone(),
            seed: a.seed,
            samples: a.samples,
            max_epochs: a.epochs,
            loss: a.loss.clone(),
            input_encoding: a.input_encoding.clone(),
            show_progress: a.show_progress,
        }
    }
}

/// Trains on `robot`'s chain (its tool frame, its joint limits).
pub fn train(robot: &Robot, args: &TrainArgs, out: &Path) -> Result<String> {
    let chain = robot.arm_chain()?;
    let report = train_model(&chain, &TrainSettings::from(args), out)?;
    Ok(format!(
        "model written to {}\n{}",
        out.display(),
        report.to_text("synthetic test split")
    ))
}
