//! Atomic output: every file of a result is written into a staging folder
//! beside the target, then moved into place by `rename`, so a reader never
//! sees a half-written result and a failed run leaves the old one intact.

use std::path::{Path, PathBuf};

/// How an existing output directory is treated.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Replace {
    /// Replace the named files only (the folder may hold other things).
    Files,
    /// Replace the whole folder: it belongs to hpopt.
    Directory,
}

#[derive(Debug, thiserror::Error)]
#[error("cannot write results to {}: {source}", path.display())]
pub struct OutputError {
    pub path: PathBuf,
    #[source]
    pub source: std::io::Error,
}

fn io_err(path: &Path) -> impl FnOnce(std::io::Error) -> OutputError + '_ {
    move |source| OutputError {
        path: path.to_path_buf(),
        source,
    }
}

/// Writes `files` (name, contents) into `dir` atomically.
pub fn write_atomically(
    dir: &Path,
    files: &[(String, Vec<u8>)],
    replace: Replace,
) -> Result<(), OutputError> {
    let parent = match dir.parent() {
        Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
        _ => PathBuf::from("."),
    };
    std::fs::create_dir_all(&parent).map_err(io_err(dir))?;
    let base = dir
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_else(|| "out".into());
    let stamp = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map(|d| d.as_nanos())
        .unwrap_or(0);
    let staging = parent.join(format!(".{base}.tmp-{}-{stamp}", std::process::id()));
    let result = stage_and_move(dir, &staging, files, replace);
    if staging.exists() {
        let _ = std::fs::remove_dir_all(&staging);
    }
    result
}

fn stage_and_move(
    dir: &Path,
    staging: &Path,
    files: &[(String, Vec<u8>)],
    replace: Replace,
) -> Result<(), OutputError> {
    std::fs::create_dir(staging).map_err(io_err(dir))?;
    for (name, bytes) in files {
        let p = staging.join(name);
        if let Some(sub) = p.parent() {
            std::fs::create_dir_all(sub).map_err(io_err(dir))?;
        }
        std::fs::write(&p, bytes).map_err(io_err(dir))?;
    }
    if dir.exists() && !dir.is_dir() {
        return Err(OutputError {
            path: dir.to_path_buf(),
            source: std::io::Error::new(
                std::io::ErrorKind::AlreadyExists,
                "it exists and is not a directory",
            ),
        });
    }
    if !dir.exists() {
        return std::fs::rename(staging, dir).map_err(io_err(dir));
    }
    match replace {
        Replace::Files => {
            for (name, _) in files {
                let target = dir.join(name);
                if let Some(sub) = target.parent() {
                    std::fs::create_dir_all(sub).map_err(io_err(dir))?;
                }
                std::fs::rename(staging.join(name), &target).map_err(io_err(dir))?;
            }
            Ok(())
        }
        Replace::Directory => {
            let old = PathBuf::from(format!("{}.old", staging.display()));
            std::fs::rename(dir, &old).map_err(io_err(dir))?;
            if let Err(e) = std::fs::rename(staging, dir) {
                let _ = std::fs::rename(&old, dir);
                return Err(io_err(dir)(e));
            }
            let _ = std::fs::remove_dir_all(&old);
            Ok(())
        }
    }
}
