//! [`Error`]: every layer's error composed, for a caller of the library as
//! a whole (the command line, a Python module, a server). Every variant is
//! bad input or an unusable environment, and its message names the file,
//! key or option, the value and what would be valid.

use crate::analysis::AnalysisError;
use crate::config::ConfigError;
use crate::import::ImportError;
use crate::load::LoadError;
use crate::report::ReportError;

#[derive(Debug, thiserror::Error)]
pub enum Error {
    #[error(transparent)]
    Analysis(#[from] Box<AnalysisError>),
    #[error(transparent)]
    Report(#[from] Box<ReportError>),
    #[cfg(feature = "fs")]
    #[error(transparent)]
    Output(#[from] Box<crate::report::OutputError>),
    /// A command-line option or a request (the message names it).
    #[error("{0}")]
    Usage(String),
}

impl Error {
    /// The process exit code for this error: 2 (bad input).
    pub fn exit_code(&self) -> u8 {
        2
    }
}

impl From<AnalysisError> for Error {
    fn from(e: AnalysisError) -> Error {
        Error::Analysis(Box::new(e))
    }
}

impl From<LoadError> for Error {
    fn from(e: LoadError) -> Error {
        AnalysisError::Load(e).into()
    }
}

impl From<ConfigError> for Error {
    fn from(e: ConfigError) -> Error {
        AnalysisError::from(e).into()
    }
}

impl From<ImportError> for Error {
    fn from(e: ImportError) -> Error {
        AnalysisError::from(e).into()
    }
}

impl From<ReportError> for Error {
    fn from(e: ReportError) -> Error {
        Error::Report(Box::new(e))
    }
}

#[cfg(feature = "fs")]
impl From<crate::report::OutputError> for Error {
    fn from(e: crate::report::OutputError) -> Error {
        Error::Output(Box::new(e))
    }
}
