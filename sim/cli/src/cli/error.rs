//! Errors of the command line: each says what went wrong and what to do.

/// A failed `walker` command.
#[derive(Debug, thiserror::Error)]
pub enum CliError {
    /// The model name or path does not name a model file.
    #[error("unknown model `{name}`: known models are {known}; or give a path to a .toml file")]
    UnknownModel {
        /// The name or path given.
        name: String,
        /// The known model names, listed.
        known: String,
    },
    /// A model file failed to load or derive.
    #[error("{0}")]
    Generate(#[from] walker_derive::GenerateError),
    /// A command-line value is malformed or out of range.
    #[error("{0}")]
    Usage(String),
    /// Writing an output failed.
    #[error("{path}: {message}")]
    Io {
        /// The file.
        path: String,
        /// The I/O error's text.
        message: String,
    },
    /// The computation ended without a result (a walker that falls, a solver that does not converge).
    #[error("{0}")]
    NoResult(String),
    /// The command has its output (printed to stdout all the same), but what it reports ended in
    /// a failure of the computation or the model, not of the walker (`walker simulate` whose
    /// integrator failed): exit code 1, so that a script sees it.
    #[error("{reason}")]
    Failed {
        /// What the command prints.
        output: String,
        /// The failure, for stderr.
        reason: String,
    },
}

/// A figure that could not be written, as [`walker_sim::grid::header::GridError`] words it (the
/// file or folder and the reason, once each).
impl From<walker_sim::plot::PlotError> for CliError {
    fn from(e: walker_sim::plot::PlotError) -> Self {
        walker_sim::grid::header::GridError::from(e).into()
    }
}

impl CliError {
    /// 2 for bad input, 1 for a failed computation or I/O.
    pub fn exit_code(&self) -> u8 {
        match self {
            CliError::UnknownModel { .. } | CliError::Usage(_) | CliError::Generate(_) => 2,
            CliError::Io { .. } | CliError::NoResult(_) | CliError::Failed { .. } => 1,
        }
    }
}
