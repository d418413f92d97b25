//! `zoo.csv`: the run's zoo networks and how they were trained.
use crate::nets::{Architecture, InputEncoding};
use crate::util::csv_rows::{display_opt, none_if_empty};
use serde::{Deserialize, Serialize};

#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct ZooRow {
    /// The solver name of the member (its folder name).
    pub solver: String,
    pub architecture: Architecture,
    pub seed: u64,
    pub input_encoding: InputEncoding,
    /// Generated samples (train + validation + test).
    pub samples: usize,
    pub max_epochs: usize,
    /// The epoch whose weights were kept (lowest validation loss); empty if not recorded.
    #[serde(serialize_with = "display_opt", deserialize_with = "none_if_empty")]
    pub best_epoch: Option<f64>,
    #[serde(serialize_with = "display_opt", deserialize_with = "none_if_empty")]
    pub best_val_loss: Option<f64>,
    /// Wall-clock seconds of the training run where it was trained (machine and load
    /// dependent); empty when it was trained outside `bench`.
    #[serde(serialize_with = "display_opt", deserialize_with = "none_if_empty")]
    pub training_seconds: Option<f64>,
    pub weights_sha256: String,
}

crate::flat_csv_row!(ZooRow);
