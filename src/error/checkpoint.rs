//! Why a checkpoint (`crate::nets::import::checkpoint`) cannot be written or loaded.
use std::path::PathBuf;

#[derive(Debug, thiserror::Error)]
pub enum CheckpointError {
    #[error("{path}: {source}")]
    Io {
        path: PathBuf,
        source: std::io::Error,
    },
    #[error("{path}: invalid metadata JSON: {source}")]
    Json {
        path: PathBuf,
        source: serde_json::Error,
    },
    #[error("{path}: invalid metadata field {field}: {message}")]
    Field {
        path: PathBuf,
        field: String,
        message: String,
    },
    #[error("{path}: cannot read safetensors weights: {message}")]
    Weights { path: PathBuf, message: String },
    #[error("{path}: tensor {tensor} is missing")]
    MissingTensor { path: PathBuf, tensor: String },
    #[error("{path}: tensor {tensor} has shape {found:?}, expected {expected:?}")]
    Shape {
        path: PathBuf,
        tensor: String,
        found: Vec<i64>,
        expected: Vec<i64>,
    },
    #[error("{path}: unexpected tensor {tensor} for architecture {arch}")]
    ExtraTensor {
        path: PathBuf,
        tensor: String,
        arch: String,
    },
    #[error(
        "{path}: sha256 {found} differs from metadata {expected} (file corrupted or replaced)"
    )]
    Hash {
        path: PathBuf,
        found: String,
        expected: String,
    },
    #[error("{path}: {message}")]
    Other { path: PathBuf, message: String },
}
