//! Why an analysis could not run: bad input (with the file or option that
//! holds it) or a mechanism that cannot reach what was asked. Every
//! message names the file, key or option and the value.

use crate::config::ConfigError;
use crate::import::ImportError;
use crate::kinematics::velocity_method::VelocityError;
use crate::kinematics::SolveError;
use crate::load::LoadError;
use crate::metrics::roll::RollError;
use crate::optimise::OptimiseError;
use crate::sensitivity::validation::ValidationError;
use crate::study::tolerance::ToleranceError;
use crate::study::RunError;

#[derive(Debug, thiserror::Error)]
pub enum AnalysisError {
    #[error(transparent)]
    Load(#[from] LoadError),
    #[error("{context}: {source}")]
    Solve {
        context: String,
        #[source]
        source: Box<SolveError>,
    },
    #[error("{context}: {source}")]
    Roll {
        context: String,
        #[source]
        source: Box<RollError>,
    },
    #[error("{context}: {source}")]
    VelocityMethod {
        context: String,
        #[source]
        source: Box<VelocityError>,
    },
    #[error("{context}: {source}")]
    Validation {
        context: String,
        #[source]
        source: Box<ValidationError>,
    },
    #[error("{context}: {source}")]
    Optimise {
        context: String,
        #[source]
        source: Box<OptimiseError>,
    },
    #[error("{context}: {source}")]
    Tolerance {
        context: String,
        #[source]
        source: Box<ToleranceError>,
    },
    #[error("{context}: {source}")]
    Compliance {
        context: String,
        #[source]
        source: Box<crate::compliance::ComplianceError>,
    },
    #[error(transparent)]
    Cases(#[from] RunError),
    /// An option or a value given in code (the message names it).
    #[error("{0}")]
    Input(String),
    /// The caller asked the run to stop (a Python caller's Ctrl-C).
    #[error("interrupted")]
    Interrupted,
}

impl From<ConfigError> for AnalysisError {
    fn from(e: ConfigError) -> AnalysisError {
        AnalysisError::Load(LoadError::from(e))
    }
}

impl From<ImportError> for AnalysisError {
    fn from(e: ImportError) -> AnalysisError {
        AnalysisError::Load(LoadError::from(e))
    }
}

/// The context of an error: the file it came from.
pub(crate) fn ctx(p: &std::path::Path) -> String {
    p.display().to_string()
}

/// A solve error of the file at `path`.
pub(crate) fn solve(path: &std::path::Path) -> impl Fn(SolveError) -> AnalysisError + '_ {
    move |source| AnalysisError::Solve {
        context: ctx(path),
        source: Box::new(source),
    }
}

/// An optimisation error of the file at `path`.
pub(crate) fn optimise(path: &std::path::Path) -> impl Fn(OptimiseError) -> AnalysisError + '_ {
    move |source| AnalysisError::Optimise {
        context: ctx(path),
        source: Box::new(source),
    }
}
