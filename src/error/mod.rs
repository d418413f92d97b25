//! The project's one error type: every failure names the input (file, line, field) it came from.
//!
//! Design: a flat enum whose cases say *what kind* of thing failed. Three families that have
//! many precise, self-describing cases of their own (statistics, attribution-input checks,
//! checkpoint validation) keep their own enum and are reached through one transparent
//! `#[from]` variant each ([`Error::Stats`], [`Error::Xai`], [`Error::Checkpoint`]): their
//! messages stay exactly as they are and a caller can still match on the precise cause.
//! Foreign errors convert through `#[from]` variants; context that used to be attached with
//! `anyhow::Context` is kept by [`Error::Context`] (see the [`Context`] trait).
use std::path::PathBuf;

mod checkpoint;
mod stats;
mod xai;

pub use checkpoint::CheckpointError;
pub use stats::StatsError;
pub use xai::XaiError;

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
    /// A configuration file (or a file of settings such as a shard's summary) is malformed.
    #[error("{path}: {message}")]
    Config { path: PathBuf, message: String },
    /// A name given by the user (solver, architecture, method, loss, …) is not one we know.
    #[error("unknown {what} `{name}` (expected {expected})")]
    UnknownName {
        what: &'static str,
        name: String,
        expected: String,
    },
    /// A file or folder given as a solver cannot be used (missing, wrong kind).
    #[error("{path}: {message}")]
    ModelFile { path: PathBuf, message: String },
    /// Shard folders that cannot be merged into one run.
    #[error("merge: {0}")]
    Merge(String),
    #[error("invalid pose: {0}")]
    Pose(String),
    #[error("{0}")]
    Kinematics(String),
    /// A network's architecture, weights, normalisation or inputs do not fit together.
    #[error("{0}")]
    Model(String),
    /// A foreign model file (PyTorch pickle, TorchScript, upstream weights) cannot be read.
    #[error("{0}")]
    Import(String),
    /// A thread count or pool (libtorch's or rayon's) cannot be set up.
    #[error("{0}")]
    Threads(String),
    /// Training could not run or produced an unusable network.
    #[error("{0}")]
    Training(String),
    /// The paper's 2-D evaluation could not run.
    #[error("{0}")]
    Paper2d(String),
    /// An attribution (explanation) of a solver failed; `source` is the cause.
    #[error("attribution failed: {source}")]
    Attribution {
        #[source]
        source: Box<Error>,
    },
    /// A solver (network, TorchScript module, …) failed on its inputs.
    #[error("{solver}: {source}")]
    Solver {
        solver: String,
        #[source]
        source: Box<Error>,
    },
    /// Drawing an SVG figure failed.
    #[error("{0}")]
    Figure(String),
    #[error(transparent)]
    Stats(#[from] StatsError),
    #[error(transparent)]
    Xai(#[from] XaiError),
    #[error(transparent)]
    Checkpoint(#[from] CheckpointError),
    #[error("{0}")]
    Torch(#[from] tch::TchError),
    #[error("{0}")]
    Json(#[from] serde_json::Error),
    #[error("{0}")]
    Zip(#[from] zip::result::ZipError),
    #[error("{0}")]
    CsvFormat(#[from] csv::Error),
    /// An I/O error whose file is named by an enclosing [`Error::Context`] (or not known).
    #[error("{0}")]
    UnnamedIo(#[from] std::io::Error),
    /// What was being done when `source` happened (a file, a row, a stage).
    #[error("{context}: {source}")]
    Context {
        context: String,
        #[source]
        source: Box<Error>,
    },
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

    /// Wrap this error in what was being done when it happened.
    pub fn context(self, context: impl Into<String>) -> Self {
        Error::Context {
            context: context.into(),
            source: Box::new(self),
        }
    }

    pub fn unknown_name(
        what: &'static str,
        name: impl Into<String>,
        expected: impl Into<String>,
    ) -> Self {
        Error::UnknownName {
            what,
            name: name.into(),
            expected: expected.into(),
        }
    }

    /// The innermost cause (through `Context`, `Attribution` and `Solver` wrappers).
    pub fn root(&self) -> &Error {
        match self {
            Error::Context { source, .. }
            | Error::Attribution { source }
            | Error::Solver { source, .. } => source.root(),
            e => e,
        }
    }
}

/// `anyhow::Context` for the crate's error: attach what was being done to any error that
/// converts into [`Error`].
pub trait Context<T> {
    fn context(self, context: impl Into<String>) -> Result<T>;
    fn with_context<C: Into<String>>(self, f: impl FnOnce() -> C) -> Result<T>;
}

impl<T, E: Into<Error>> Context<T> for std::result::Result<T, E> {
    fn context(self, context: impl Into<String>) -> Result<T> {
        self.map_err(|e| e.into().context(context))
    }
    fn with_context<C: Into<String>>(self, f: impl FnOnce() -> C) -> Result<T> {
        self.map_err(|e| e.into().context(f()))
    }
}

/// `return Err(Error::<Variant>(format!(…)))` for the crate's string-carrying variants.
macro_rules! bail_as {
    ($variant:ident, $($arg:tt)+) => {
        return Err($crate::error::Error::$variant(format!($($arg)+)))
    };
}
/// `Error::<Variant>(format!(…))`.
macro_rules! err_as {
    ($variant:ident, $($arg:tt)+) => {
        $crate::error::Error::$variant(format!($($arg)+))
    };
}
pub(crate) use {bail_as, err_as};
