//! Errors of building report files.

#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ReportError {
    #[error(transparent)]
    NonFinite(#[from] super::format::NonFinite),
    #[cfg(feature = "plots")]
    #[error(transparent)]
    Plot(#[from] super::plots::PlotError),
    #[error("cannot write {file} as TOML: {message}")]
    Toml { file: String, message: String },
    #[error("cannot write {file} as JSON: {message}")]
    Json { file: String, message: String },
}

/// Pretty JSON of a serialisable value.
pub fn json<T: serde::Serialize>(file: &str, v: &T) -> Result<Vec<u8>, ReportError> {
    serde_json::to_string_pretty(v)
        .map(|s| (s + "\n").into_bytes())
        .map_err(|e| ReportError::Json {
            file: file.to_string(),
            message: e.to_string(),
        })
}
