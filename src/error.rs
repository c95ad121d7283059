//! The crate's error type: one variant per layer, composed with `#[from]`.
//! Every error is bad input or an unusable environment: exit code 2.

use crate::config::ConfigError;
use crate::kinematics::SolveError;
use crate::report::OutputError;

#[derive(Debug, thiserror::Error)]
pub enum Error {
    #[error(transparent)]
    Config(#[from] ConfigError),
    #[error("{context}: {source}")]
    Solve {
        context: String,
        #[source]
        source: SolveError,
    },
    #[error(transparent)]
    Output(#[from] OutputError),
    #[error("{context}: {source}")]
    VelocityMethod {
        context: String,
        #[source]
        source: crate::kinematics::velocity_method::SingularSystem,
    },
    #[error("{context}: {source}")]
    Validation {
        context: String,
        #[source]
        source: crate::sensitivity::validation::ValidationError,
    },
    #[error("{context}: the baseline geometry cannot be evaluated: {source}")]
    Baseline {
        context: String,
        #[source]
        source: crate::optimise::evaluator::Rejection,
    },
    #[error("{context}: the optimiser failed: {message}")]
    Optimiser { context: String, message: String },
    #[error("cannot draw the report: {0}")]
    Report(String),
    #[error("{0}")]
    Usage(String),
}

impl Error {
    /// The process exit code for this error.
    pub fn exit_code(&self) -> u8 {
        2
    }
}
