//! Reading and parsing configuration text: bounded reads, TOML parsing with
//! the line of the error, and the shared value checks.

use super::ConfigError;
use nalgebra::Vector3;
use std::io::Read;
use std::path::Path;

/// Largest configuration file read, bytes (16 MiB: far beyond any geometry).
pub const MAX_FILE_BYTES: u64 = 16 << 20;

/// Reads a text file of at most `MAX_FILE_BYTES` (16 MiB).
pub fn read_text(path: &Path) -> Result<String, ConfigError> {
    let io = |source| ConfigError::Read {
        path: path.to_path_buf(),
        source,
    };
    let file = std::fs::File::open(path).map_err(io)?;
    if !file.metadata().map_err(io)?.is_file() {
        return Err(ConfigError::Parse {
            path: path.to_path_buf(),
            message: "not a regular file (a device, a pipe or a folder); give a configuration file"
                .into(),
        });
    }
    let mut buf = Vec::new();
    file.take(MAX_FILE_BYTES + 1)
        .read_to_end(&mut buf)
        .map_err(io)?;
    if buf.len() as u64 > MAX_FILE_BYTES {
        return Err(ConfigError::TooLarge {
            path: path.to_path_buf(),
            size: buf.len() as u64,
            max: MAX_FILE_BYTES,
        });
    }
    if buf.starts_with(&[0xFF, 0xFE]) || buf.starts_with(&[0xFE, 0xFF]) {
        return Err(ConfigError::Parse {
            path: path.to_path_buf(),
            message: "UTF-16 text is not supported: save the file as UTF-8".into(),
        });
    }
    if buf.starts_with(&[0xEF, 0xBB, 0xBF]) {
        buf.drain(..3);
    }
    String::from_utf8(buf).map_err(|e| ConfigError::Parse {
        path: path.to_path_buf(),
        message: format!(
            "the file is not UTF-8 text (invalid byte at offset {})",
            e.utf8_error().valid_up_to()
        ),
    })
}

/// Parses TOML text into a raw table; the error shows the line.
pub(crate) fn parse_toml<T: serde::de::DeserializeOwned>(
    text: &str,
    path: &Path,
) -> Result<T, ConfigError> {
    toml::from_str(text).map_err(|e| {
        let mut message = e.to_string().trim_end().to_string();
        if message.len() > 2000 {
            message = crate::conventions::clip(&message);
        }
        ConfigError::Parse {
            path: path.to_path_buf(),
            message,
        }
    })
}

/// A results-folder name: letters, digits, '_', '-', '.', not hidden.
pub(crate) fn check_name(path: &Path, name: &str) -> Result<(), ConfigError> {
    let ok = !name.is_empty()
        && name.len() <= 128
        && !name.starts_with('.')
        && name
            .chars()
            .all(|c| c.is_ascii_alphanumeric() || c == '_' || c == '-' || c == '.');
    if ok {
        Ok(())
    } else {
        Err(ConfigError::invalid(path, "name", name, "expected a folder name of at most 128 letters, digits, '_', '-' or '.', not starting with '.' (results go to results/<name>/)"))
    }
}

/// A coordinate triple `[x, y, z]` in mm, finite and within range.
pub(crate) fn vec3(path: &Path, key: &str, v: &[f64]) -> Result<Vector3<f64>, ConfigError> {
    if v.len() != 3 {
        return Err(ConfigError::invalid(
            path,
            key,
            v,
            format!("expected 3 coordinates [x, y, z] in mm, got {}", v.len()),
        ));
    }
    let max = crate::geometry::MAX_COORDINATE_MM;
    if let Some(bad) = v.iter().find(|x| !(x.is_finite() && x.abs() <= max)) {
        return Err(ConfigError::invalid(
            path,
            key,
            v,
            format!("every coordinate must be a finite number within ±{max:e} mm; {bad:?} is not"),
        ));
    }
    Ok(Vector3::new(v[0], v[1], v[2]))
}

/// A number from a TOML value (integer or float).
pub(crate) fn number(v: &toml::Value) -> Option<f64> {
    match v {
        toml::Value::Float(f) => Some(*f),
        toml::Value::Integer(i) => Some(*i as f64),
        _ => None,
    }
}

/// `[x, y, z]` from a TOML value.
pub(crate) fn vec3_value(
    path: &Path,
    key: &str,
    v: &toml::Value,
) -> Result<Vector3<f64>, ConfigError> {
    match v {
        toml::Value::Array(a) => {
            let nums: Option<Vec<f64>> = a.iter().map(number).collect();
            match nums {
                Some(n) => vec3(path, key, &n),
                None => Err(ConfigError::invalid(
                    path,
                    key,
                    Raw(v),
                    "expected [x, y, z], three numbers in mm",
                )),
            }
        }
        _ => Err(ConfigError::invalid(
            path,
            key,
            Raw(v),
            "expected [x, y, z], three numbers in mm",
        )),
    }
}

/// A TOML value shown as written.
pub(crate) struct Raw<'a>(pub &'a toml::Value);

impl std::fmt::Debug for Raw<'_> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}", self.0)
    }
}
