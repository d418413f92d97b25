//! A training run's settings (shared by the loop and its optimiser step).
use crate::nets::training::loss::LossConfig;
use serde::{Deserialize, Serialize};
use std::path::PathBuf;

/// What the optimiser minimises; both are reported every epoch either way.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Objective {
    /// Paper eq. 5 through differentiable FK.
    Pose,
    /// Plain joint-space MSE against the dataset joints.
    JointMse,
}

#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct TrainConfig {
    pub lr: f64,
    pub weight_decay: f64,
    pub batch_size: usize,
    pub max_epochs: usize,
    pub early_stop_patience: usize,
    pub plateau_patience: usize,
    pub plateau_factor: f64,
    pub seed: u64,
    pub objective: Objective,
    pub loss: LossConfig,
    /// Standardise inputs/outputs with training statistics (see `normalization`).
    pub normalize: bool,
    /// Per-epoch CSV: epoch, train_loss, val_loss, val_joint_mse, lr.
    pub curve_csv: Option<PathBuf>,
    pub show_progress: bool,
}

impl Default for TrainConfig {
    fn default() -> Self {
        Self {
            lr: 1e-3,
            weight_decay: 1e-5,
            batch_size: 128,
            max_epochs: 200,
            early_stop_patience: 10,
            plateau_patience: 5,
            plateau_factor: 0.5,
            seed: 0,
            objective: Objective::Pose,
            loss: LossConfig::default(),
            normalize: true,
            curve_csv: None,
            show_progress: true,
        }
    }
}
