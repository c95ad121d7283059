//! Errors of reading and validating configuration files.

use crate::geometry::GeometryError;
use std::path::PathBuf;

#[derive(Debug, thiserror::Error)]
pub enum ConfigError {
    #[error("{}: cannot read the file: {source}", path.display())]
    Read {
        path: PathBuf,
        #[source]
        source: std::io::Error,
    },
    #[error("{}: {message}", path.display())]
    Parse { path: PathBuf, message: String },
    #[error("{}: `{key}` = {value}: {expected}", path.display())]
    Invalid {
        path: PathBuf,
        key: String,
        value: String,
        expected: String,
    },
    #[error("{}: {source}", path.display())]
    Geometry {
        path: PathBuf,
        #[source]
        source: GeometryError,
    },
}

impl ConfigError {
    pub(crate) fn invalid(
        path: &std::path::Path,
        key: impl Into<String>,
        value: impl std::fmt::Debug,
        expected: impl Into<String>,
    ) -> ConfigError {
        ConfigError::Invalid {
            path: path.to_path_buf(),
            key: key.into(),
            value: format!("{value:?}"),
            expected: expected.into(),
        }
    }
}
