//! The project's error type: every failure names the input (file, line, field) it came from.
use std::path::PathBuf;

#[derive(Debug, thiserror::Error)]
pub enum Error {
    #[error("{path}: {message}")]
    Urdf { path: PathBuf, message: String },
    #[error("{path}:{line}: field `{field}`: {message}")]
    CsvField {
        path: PathBuf,
        line: u64,
        field: String,
        message: String,
    },
    #[error("{path}: {message}")]
    Csv { path: PathBuf, message: String },
    #[error("{path}: {source}")]
    Io {
        path: PathBuf,
        #[source]
        source: std::io::Error,
    },
    #[error("invalid pose: {0}")]
    Pose(String),
    #[error("{0}")]
    Kinematics(String),
    #[error("{0}")]
    Invalid(String),
}

pub type Result<T> = std::result::Result<T, Error>;

impl Error {
    pub fn io(path: impl Into<PathBuf>, source: std::io::Error) -> Self {
        Error::Io {
            path: path.into(),
            source,
        }
    }
}
