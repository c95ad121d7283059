//! Errors of reading foreign hard-point files and writing them back. Every
//! message names the file, the line (where the format has lines) and what
//! was expected.

use crate::config::ConfigError;
use std::path::PathBuf;

#[derive(Debug, thiserror::Error)]
pub enum ImportError {
    #[error("{}: cannot read the file: {source}", path.display())]
    Read {
        path: PathBuf,
        #[source]
        source: std::io::Error,
    },
    #[error("{}: line {line}: {message}", path.display())]
    Line {
        path: PathBuf,
        line: usize,
        message: String,
    },
    #[error("{}: {message}", path.display())]
    File { path: PathBuf, message: String },
    #[error("{}: the mapping has no source point for `{role}` ({family}); looked for {looked_for}; give it in --map (`{role} = \"source name\"` under [points])", path.display())]
    MissingRole {
        path: PathBuf,
        family: &'static str,
        role: String,
        looked_for: String,
    },
    #[error("{option}: {message}")]
    Option { option: String, message: String },
    /// The source holds no wheel radius and none was given. How to give
    /// one depends on where the file was named (`--radius` of `hpopt
    /// import`, `radius` of a study's `[import]`): the loader rewords it.
    #[error("--radius: {} holds no wheel radius; give the loaded radius in mm with --radius MM", path.display())]
    NoRadius { path: PathBuf },
    #[error("{}: the geometry imported from it is not valid: {source}", path.display())]
    Geometry {
        /// The source file.
        path: PathBuf,
        #[source]
        source: Box<ConfigError>,
    },
    #[error(transparent)]
    Config(#[from] Box<ConfigError>),
    #[error("{}: {message}", path.display())]
    Write { path: PathBuf, message: String },
}

impl From<ConfigError> for ImportError {
    fn from(e: ConfigError) -> ImportError {
        ImportError::Config(Box::new(e))
    }
}

impl ImportError {
    pub(crate) fn line(path: &std::path::Path, line: usize, message: impl Into<String>) -> Self {
        ImportError::Line {
            path: path.to_path_buf(),
            line,
            message: message.into(),
        }
    }
    pub(crate) fn file(path: &std::path::Path, message: impl Into<String>) -> Self {
        ImportError::File {
            path: path.to_path_buf(),
            message: message.into(),
        }
    }
}
