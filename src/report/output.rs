//! Atomic result folders.
//!
//! Every command writes its own folder whole: the files go into a hidden
//! staging folder beside the target, then one atomic step puts them in
//! place — `rename` when the target does not exist, `renameat2` with
//! `RENAME_EXCHANGE` (through rustix, on Linux) when it does, after which
//! the old result (now at the staging path) is removed. A kill at any
//! moment leaves the old complete result or the new complete one. Where
//! there is no atomic exchange (other platforms, some filesystems) the old
//! folder is renamed aside first: a kill between the two renames leaves
//! the new result complete and the old one at `<staging>.old`. Writers of
//! one folder are serialised by a lock on its parent folder (a lock file
//! beside it where folders cannot be locked); stale staging folders of an
//! earlier killed run are removed under the lock.
//!
//! hpopt replaces only an empty folder or one it wrote (marked by
//! [`MARKER`]); it refuses any other folder, the current folder and its
//! ancestors, and a folder holding the command's own input files.

use std::fs::File;
use std::io::Write;
use std::path::{Path, PathBuf};

/// The marker file in every results folder hpopt writes.
pub const MARKER: &str = ".hpopt-result";

#[derive(Debug, thiserror::Error)]
pub enum OutputError {
    #[error("cannot write results to {}: {source}", path.display())]
    Io {
        path: PathBuf,
        #[source]
        source: std::io::Error,
    },
    #[error("refusing to write results to {}: {why}", path.display())]
    Refused { path: PathBuf, why: String },
}

fn io(path: &Path) -> impl FnOnce(std::io::Error) -> OutputError + '_ {
    move |source| OutputError::Io {
        path: path.to_path_buf(),
        source,
    }
}

fn refused(path: &Path, why: impl Into<String>) -> OutputError {
    OutputError::Refused {
        path: path.to_path_buf(),
        why: why.into(),
    }
}

/// The absolute path the kernel would reach: each existing prefix
/// canonicalised in turn (so `link/..` is the link target's parent, as the
/// kernel resolves it, not the lexical `.`), the missing tail appended.
/// Refused: `..` after a component that does not exist, a component that
/// is a file but has more after it, a dangling symbolic link.
fn absolute(p: &Path) -> std::io::Result<PathBuf> {
    use std::io::{Error, ErrorKind};
    let abs = if p.is_absolute() {
        p.to_path_buf()
    } else {
        std::env::current_dir()?.join(p)
    };
    let mut out = PathBuf::new();
    // The first component of `out` that does not exist, once there is one.
    let mut missing: Option<PathBuf> = None;
    let count = abs.components().count();
    for (i, c) in abs.components().enumerate() {
        match c {
            std::path::Component::CurDir => {}
            std::path::Component::ParentDir => {
                if let Some(m) = &missing {
                    return Err(Error::new(
                        ErrorKind::NotFound,
                        format!("{} does not exist, so `..` after it leads nowhere; write the path without `..`", m.display()),
                    ));
                }
                out.pop();
            }
            other => {
                out.push(other);
                if missing.is_some() {
                    continue;
                }
                match std::fs::symlink_metadata(&out) {
                    Err(_) => missing = Some(out.clone()),
                    Ok(meta) => {
                        if meta.file_type().is_symlink() && !out.exists() {
                            return Err(Error::new(
                                ErrorKind::NotFound,
                                format!("{} is a symbolic link to a missing target; remove the link or point --out elsewhere", out.display()),
                            ));
                        }
                        out = out.canonicalize()?;
                        if i + 1 < count && !out.is_dir() {
                            return Err(Error::new(
                                ErrorKind::NotADirectory,
                                format!("{} is a file, not a folder, so nothing can be written inside it; choose --out in a folder", out.display()),
                            ));
                        }
                    }
                }
            }
        }
    }
    Ok(out)
}

/// Serialises the writers of result folders in `parent`: on Linux an
/// advisory lock on the parent folder itself (nothing is left beside the
/// result); elsewhere a lock file `.NAME.hpopt-lock` beside it.
fn lock_parent(parent: &Path, base: &str) -> std::io::Result<File> {
    #[cfg(target_os = "linux")]
    let lock = {
        let _ = base;
        File::open(parent)?
    };
    #[cfg(not(target_os = "linux"))]
    let lock = File::options()
        .create(true)
        .truncate(false)
        .write(true)
        .open(parent.join(format!(".{base}.hpopt-lock")))?;
    lock.lock()?;
    Ok(lock)
}

/// `to` relative to the folder `from` (both absolute): `../configs/x.toml`.
fn relative_to(from: &Path, to: &Path) -> PathBuf {
    let (f, t): (Vec<_>, Vec<_>) = (from.components().collect(), to.components().collect());
    let common = f.iter().zip(&t).take_while(|(a, b)| a == b).count();
    let mut r = PathBuf::new();
    for _ in common..f.len() {
        r.push("..");
    }
    for c in &t[common..] {
        r.push(c);
    }
    r
}

/// The inputs as recorded in the marker of the folder `abs`: relative to
/// it (so a clone elsewhere records the same), sorted.
fn recorded(abs: &Path, inputs: &[&Path]) -> Vec<String> {
    let mut v: Vec<String> = inputs
        .iter()
        .map(|p| {
            let a = absolute(p).unwrap_or_else(|_| p.to_path_buf());
            relative_to(abs, &a).display().to_string()
        })
        .collect();
    v.sort();
    v.dedup();
    v
}

/// Checks that `dir` may be replaced by a result of this command.
fn check_target(
    dir: &Path,
    abs: &Path,
    inputs: &[&Path],
    command: &str,
    force: bool,
) -> Result<(), OutputError> {
    let cwd = std::env::current_dir().map_err(io(dir))?;
    let cwd = cwd.canonicalize().unwrap_or(cwd);
    if cwd.starts_with(abs) {
        return Err(refused(
            dir,
            "it is the current folder or contains it; choose a new folder for --out",
        ));
    }
    for input in inputs {
        if let Ok(i) = absolute(input) {
            if i.starts_with(abs) {
                return Err(refused(dir, format!("it holds this command's input file {}; choose a folder of its own for --out", input.display())));
            }
        }
    }
    if !abs.exists() {
        return Ok(());
    }
    if !abs.is_dir() {
        return Err(refused(dir, "it exists and is not a folder"));
    }
    if let Some(m) = Marker::read(abs) {
        // Another command's result, or one of other inputs, is not
        // replaced by accident (a default folder name shared by two runs).
        if !force && !m.command.is_empty() && m.command != command {
            return Err(refused(dir, format!("it holds the result of `hpopt {}`, not of `hpopt {command}`; choose another folder for --out, or add --force to replace it", m.command)));
        }
        if let Some(theirs) = &m.inputs {
            if !force && *theirs != recorded(abs, inputs) {
                return Err(refused(dir, format!("it holds a result of other input files ({}); choose another folder for --out, or add --force to replace it", theirs.join(", "))));
            }
        }
        // Files a user added to a result folder would go with it.
        if let Some(own) = &m.files {
            let mut extra: Vec<String> = std::fs::read_dir(abs)
                .map_err(io(dir))?
                .flatten()
                .map(|e| e.file_name().to_string_lossy().into_owned())
                .filter(|n| {
                    n != MARKER && !own.iter().any(|f| top(f) == n) && !m.exports.contains(n)
                })
                .collect();
            if !extra.is_empty() {
                extra.sort();
                return Err(refused(dir, format!("it is an hpopt result folder, but it also holds {}, which hpopt did not write there; replacing the folder would delete them: move them out, or choose another folder for --out", extra.join(", "))));
            }
        }
        return Ok(());
    }
    let mut entries = std::fs::read_dir(abs).map_err(io(dir))?;
    if entries.next().is_none() {
        return Ok(());
    }
    Err(refused(dir, format!("it is not empty and was not written by hpopt (no {MARKER} marker), so replacing it could delete your files; choose a new or empty folder for --out")))
}

/// Writes `files` (name, contents) as the folder `dir`, atomically.
/// `command` is recorded in the marker; `inputs` are the command's input
/// files (the target may not hold them).
pub fn write_result_dir(
    dir: &Path,
    files: &[(String, Vec<u8>)],
    command: &str,
    inputs: &[&Path],
    force: bool,
) -> Result<(), OutputError> {
    let abs = absolute(dir).map_err(io(dir))?;
    let (parent, base) = match (abs.parent(), abs.file_name()) {
        (Some(p), Some(b)) => (p.to_path_buf(), b.to_string_lossy().into_owned()),
        _ => return Err(refused(dir, "it is a filesystem root")),
    };
    for (name, _) in files {
        let p = Path::new(name);
        if name == MARKER
            || p.is_absolute()
            || p.components()
                .any(|c| !matches!(c, std::path::Component::Normal(_)))
        {
            return Err(refused(
                dir,
                format!("internal error: bad file name {name}"),
            ));
        }
    }
    std::fs::create_dir_all(&parent).map_err(io(dir))?;
    // Serialise writers of this folder.
    let lock = lock_parent(&parent, &base).map_err(io(dir))?;
    check_target(dir, &abs, inputs, command, force)?;
    clean_stale(&parent, &base);
    let stamp = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map(|d| d.as_nanos())
        .unwrap_or(0);
    let staging = parent.join(format!(
        ".{base}.hpopt-staging-{}-{stamp}",
        std::process::id()
    ));
    let result = stage_and_swap(dir, &abs, &staging, files, command, &recorded(&abs, inputs));
    if staging.exists() {
        let _ = std::fs::remove_dir_all(&staging);
    }
    drop(lock);
    result
}

/// Removes staging folders left by killed runs (under the lock no other
/// writer of this folder is running).
fn clean_stale(parent: &Path, base: &str) {
    let prefix = format!(".{base}.hpopt-staging-");
    if let Ok(rd) = std::fs::read_dir(parent) {
        for e in rd.flatten() {
            if e.file_name().to_string_lossy().starts_with(&prefix) {
                let _ = std::fs::remove_dir_all(e.path());
            }
        }
    }
}

fn stage_and_swap(
    dir: &Path,
    abs: &Path,
    staging: &Path,
    files: &[(String, Vec<u8>)],
    command: &str,
    inputs: &[String],
) -> Result<(), OutputError> {
    std::fs::create_dir(staging).map_err(io(dir))?;
    for (name, _) in files {
        if let Some(sub) = staging.join(name).parent() {
            std::fs::create_dir_all(sub).map_err(io(dir))?;
        }
    }
    let mut names: Vec<&str> = files.iter().map(|(n, _)| n.as_str()).collect();
    names.sort_unstable();
    let marker = serde_json::json!({"written_by": "hpopt", "version": env!("CARGO_PKG_VERSION"), "command": command, "inputs": inputs, "files": names});
    let marker = (MARKER.to_string(), marker.to_string().into_bytes());
    let all: Vec<&(String, Vec<u8>)> = files.iter().chain(std::iter::once(&marker)).collect();
    on_threads(&all, |(name, bytes)| {
        let mut f = File::create(staging.join(name))?;
        f.write_all(bytes)?;
        f.sync_all()
    })
    .map_err(io(dir))?;
    // The folder's entries too, before the swap makes them the result.
    if let Ok(d) = File::open(staging) {
        let _ = d.sync_all();
    }
    if !abs.exists() {
        return std::fs::rename(staging, abs).map_err(io(dir));
    }
    match exchange(staging, abs) {
        Ok(()) => {
            // The old result now sits at the staging path.
            remove_folder(staging);
            Ok(())
        }
        Err(Exchange::Unsupported) => {
            // No atomic exchange here: two renames.
            let old = PathBuf::from(format!("{}.old", staging.display()));
            std::fs::rename(abs, &old).map_err(io(dir))?;
            if let Err(e) = std::fs::rename(staging, abs) {
                let _ = std::fs::rename(&old, abs);
                return Err(io(dir)(e));
            }
            remove_folder(&old);
            Ok(())
        }
        Err(Exchange::Failed(e)) => Err(io(dir)(e)),
    }
}

/// `f` for every item, from a few threads at once. Each file is written
/// and flushed to the disk (`sync_all`) before the swap; from several
/// threads the waits for the disk overlap, instead of one after another
/// (on ext4 here, 15 files took 5 ms one by one). The first error wins.
fn on_threads<T: Sync>(
    items: &[T],
    f: impl Fn(&T) -> std::io::Result<()> + Sync,
) -> std::io::Result<()> {
    const THREADS: usize = 4;
    if items.len() <= 1 {
        return items.iter().try_for_each(&f);
    }
    let chunk = items.len().div_ceil(THREADS);
    let f = &f;
    std::thread::scope(|s| {
        let handles: Vec<_> = items
            .chunks(chunk)
            .map(|part| s.spawn(move || part.iter().try_for_each(f)))
            .collect();
        handles.into_iter().try_for_each(|h| {
            h.join()
                .unwrap_or_else(|_| Err(std::io::Error::other("a writer thread panicked")))
        })
    })
}

/// Removes a folder hpopt has just put aside (the old result), its files
/// from a few threads at once (each unlink may wait for the disk).
fn remove_folder(path: &Path) {
    let entries: Vec<PathBuf> = match std::fs::read_dir(path) {
        Ok(rd) => rd.flatten().map(|e| e.path()).collect(),
        Err(_) => return,
    };
    let _ = on_threads(&entries, |p| {
        if p.is_dir() && !p.is_symlink() {
            std::fs::remove_dir_all(p)
        } else {
            std::fs::remove_file(p)
        }
    });
    let _ = std::fs::remove_dir_all(path);
}

/// Why two folders could not be swapped in one step.
enum Exchange {
    /// The platform or filesystem has no atomic exchange.
    Unsupported,
    Failed(std::io::Error),
}

/// Swaps two existing paths atomically: `renameat2(RENAME_EXCHANGE)` on
/// Linux; elsewhere unsupported (the caller falls back to two renames).
#[cfg(target_os = "linux")]
fn exchange(a: &Path, b: &Path) -> Result<(), Exchange> {
    use rustix::fs::{renameat_with, RenameFlags, CWD};
    use rustix::io::Errno;
    match renameat_with(CWD, a, CWD, b, RenameFlags::EXCHANGE) {
        Ok(()) => Ok(()),
        Err(e) if e == Errno::INVAL || e == Errno::NOSYS || e == Errno::NOTSUP => {
            Err(Exchange::Unsupported)
        }
        Err(e) => Err(Exchange::Failed(std::io::Error::from(e))),
    }
}

#[cfg(not(target_os = "linux"))]
fn exchange(_: &Path, _: &Path) -> Result<(), Exchange> {
    Err(Exchange::Unsupported)
}

/// Writes one file atomically (a temporary file beside it, then `rename`).
/// An existing file is replaced only when `replaceable` says so (a file
/// hpopt wrote); the inputs may never be replaced.
pub fn write_file_atomic(
    path: &Path,
    bytes: &[u8],
    inputs: &[&Path],
    replaceable: &dyn Fn(&Path) -> bool,
) -> Result<(), OutputError> {
    let abs = absolute(path).map_err(io(path))?;
    for input in inputs {
        if let Ok(i) = absolute(input) {
            if i == abs {
                return Err(refused(
                    path,
                    "it is this command's input file; give another file for --out",
                ));
            }
        }
    }
    if abs.is_dir() {
        return Err(refused(path, "it is a folder; give a file name for --out"));
    }
    if std::fs::symlink_metadata(path).is_ok_and(|m| m.file_type().is_symlink()) && !abs.exists() {
        return Err(refused(
            path,
            "it is a symbolic link to nothing; give a file name for --out (or remove the link)",
        ));
    }
    // A device or a pipe is neither read (to see who wrote it) nor replaced.
    if let Ok(meta) = std::fs::metadata(&abs) {
        if !meta.is_file() {
            return Err(refused(
                path,
                "it is not a regular file (a device or a pipe); give a file name for --out",
            ));
        }
    }
    if abs.exists() && !replaceable(&abs) {
        return Err(refused(
            path,
            "the file exists and was not written by hpopt, so replacing it could lose your work; give a new file name for --out or move it away",
        ));
    }
    let parent = abs
        .parent()
        .ok_or_else(|| refused(path, "it has no parent folder"))?;
    std::fs::create_dir_all(parent).map_err(io(path))?;
    let name = abs
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    let tmp = parent.join(format!(".{name}.tmp-{}", std::process::id()));
    let write = || -> std::io::Result<()> {
        let mut f = File::create(&tmp)?;
        f.write_all(bytes)?;
        f.sync_all()?;
        std::fs::rename(&tmp, &abs)
    };
    write().map_err(|e| {
        let _ = std::fs::remove_file(&tmp);
        OutputError::Io {
            path: path.to_path_buf(),
            source: e,
        }
    })
}

/// Writes the file `target` of `hpopt export`, atomically. Inside a result
/// folder it is never one of the result's own files (the marker lists
/// them); an earlier export's file there may be replaced, and the export
/// is recorded in the marker. Elsewhere an existing file is refused.
pub fn write_export(target: &Path, bytes: &[u8], inputs: &[&Path]) -> Result<(), OutputError> {
    let folder = absolute(target)
        .ok()
        .and_then(|t| t.parent().map(Path::to_path_buf));
    let marker = folder.as_deref().and_then(Marker::read);
    let name = target
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    if let (Some(m), Some(f)) = (&marker, &folder) {
        if m.owns(&name) && !m.exports.contains(&name) {
            return Err(refused(
                target,
                format!(
                    "it is part of the result in {} (written by `hpopt {}`); give --out a new file name",
                    f.display(),
                    m.command
                ),
            ));
        }
    }
    let replaceable = |_: &Path| marker.as_ref().is_some_and(|m| m.exports.contains(&name));
    write_file_atomic(target, bytes, inputs, &replaceable)?;
    match (&marker, &folder) {
        (Some(_), Some(f)) => Marker::add_export(f, &name),
        _ => Ok(()),
    }
}

/// Refuses two output folders of one command (`a_flag` and `b_flag`) that
/// are one folder or nest: the second write would replace the first.
pub fn check_apart(a: &Path, a_flag: &str, b: &Path, b_flag: &str) -> Result<(), OutputError> {
    let (x, y) = (absolute(a).map_err(io(a))?, absolute(b).map_err(io(b))?);
    if x.starts_with(&y) || y.starts_with(&x) {
        return Err(refused(
            a,
            format!("{a_flag} and {b_flag} {} are the same folder or one holds the other, so the second would replace the first; give {a_flag} a folder of its own", b.display()),
        ));
    }
    Ok(())
}

/// Whether `dir` is a folder hpopt wrote (holds the marker).
pub fn is_result_dir(dir: &Path) -> bool {
    dir.join(MARKER).is_file()
}

/// The first component of a file name of a result (`qp_0001/x` → `qp_0001`).
fn top(name: &str) -> &str {
    name.split('/').next().unwrap_or(name)
}

/// A result folder's marker: the command that wrote it, the files it
/// wrote (absent in folders of older versions) and the files `hpopt
/// export` added to it since.
#[derive(Debug, Clone, Default)]
pub struct Marker {
    pub command: String,
    /// The absolute paths of the files the command read (absent in older folders).
    pub inputs: Option<Vec<String>>,
    pub files: Option<Vec<String>>,
    pub exports: Vec<String>,
}

impl Marker {
    /// The marker of `dir`, if it is a result folder.
    pub fn read(dir: &Path) -> Option<Marker> {
        let text = std::fs::read_to_string(dir.join(MARKER)).ok()?;
        let v: serde_json::Value = serde_json::from_str(&text).unwrap_or_default();
        let strings = |k: &str| {
            v[k].as_array().map(|a| {
                a.iter()
                    .filter_map(|s| s.as_str().map(str::to_string))
                    .collect::<Vec<_>>()
            })
        };
        Some(Marker {
            command: v["command"].as_str().unwrap_or("").to_string(),
            inputs: strings("inputs"),
            files: strings("files"),
            exports: strings("exports").unwrap_or_default(),
        })
    }

    /// Whether the result wrote `name` itself (or, for an older folder
    /// that lists nothing, may have).
    pub fn owns(&self, name: &str) -> bool {
        self.files
            .as_ref()
            .is_none_or(|f| f.iter().any(|n| n == name || top(n) == name))
    }

    /// Records `name` as written by `hpopt export` into the result `dir`.
    pub fn add_export(dir: &Path, name: &str) -> Result<(), OutputError> {
        let path = dir.join(MARKER);
        let text = std::fs::read_to_string(&path).map_err(io(&path))?;
        let mut v: serde_json::Value =
            serde_json::from_str(&text).unwrap_or_else(|_| serde_json::json!({}));
        let list = v
            .as_object_mut()
            .map(|o| o.entry("exports").or_insert_with(|| serde_json::json!([])));
        if let Some(serde_json::Value::Array(a)) = list {
            if !a.iter().any(|s| s == name) {
                a.push(serde_json::json!(name));
            }
        }
        let tmp = dir.join(format!(".{MARKER}.tmp-{}", std::process::id()));
        std::fs::write(&tmp, v.to_string())
            .and_then(|()| std::fs::rename(&tmp, &path))
            .map_err(|e| {
                let _ = std::fs::remove_file(&tmp);
                io(&path)(e)
            })
    }
}
