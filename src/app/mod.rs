//! The commands behind the CLI: parse what was typed, load the inputs
//! ([`hpopt::load`]), call one analysis ([`hpopt::analysis`]), render its
//! files ([`hpopt::report`]) and write them as one result folder.

mod analyses;
mod interop;
mod sharded;

use crate::cli::{Cli, Command};
use hpopt::Error;
use std::path::{Path, PathBuf};

/// Runs one command; `Ok` carries the exit code (0, or 1 for an optimisation
/// that did not converge).
pub fn run(cli: Cli) -> Result<u8, Error> {
    FORCE.store(cli.force, std::sync::atomic::Ordering::Relaxed);
    match cli.command {
        Command::Sweep {
            config,
            out,
            compare,
        } => analyses::sweep(&config, out.as_deref(), compare),
        Command::Sensitivity(a) => analyses::sensitivity(&a),
        Command::Roll { config, out } => analyses::roll(&config, out.as_deref()),
        Command::Kc { config, out } => analyses::kc(&config, out.as_deref()),
        Command::Import { file, out, flags } => {
            interop::import(&file, &out, &interop::options(flags.text())?)
        }
        Command::Export(a) => interop::export(&a),
        Command::Run {
            study,
            out,
            dump_qp,
        } => analyses::run(&study, out.as_deref(), dump_qp.as_deref()),
        Command::Relocate {
            config,
            moves,
            adjust,
            shim,
            out,
        } => analyses::relocate(&config, &moves, &adjust, &shim, out.as_deref()),
        Command::Study {
            file,
            out,
            threads,
            shard,
        } => sharded::study(&file, out.as_deref(), threads, shard.as_deref()),
        Command::Tolerance(a) => sharded::tolerance(&a),
        Command::Merge { shards, out } => sharded::merge(&shards, out.as_deref()),
        Command::Serve(a) => analyses::serve(&a),
    }
}

/// Writes a line to stdout, ignoring a closed pipe (`hpopt … | head` must
/// not panic).
macro_rules! sayln {
    ($($arg:tt)*) => {{
        use std::io::Write as _;
        let _ = writeln!(std::io::stdout().lock(), $($arg)*);
    }};
}
/// Writes to stdout, ignoring a closed pipe.
macro_rules! say {
    ($($arg:tt)*) => {{
        use std::io::Write as _;
        let _ = write!(std::io::stdout().lock(), $($arg)*);
    }};
}
pub(crate) use {say, sayln};

/// The files a command read, as the writer takes them.
pub(crate) fn paths(read: &[PathBuf]) -> Vec<&Path> {
    read.iter().map(PathBuf::as_path).collect()
}

/// `results/<stem of path><suffix>/` unless `out` is given.
pub(crate) fn output_dir(path: &Path, out: Option<&Path>, suffix: &str) -> PathBuf {
    match out {
        Some(o) => o.to_path_buf(),
        None => {
            let stem = path
                .file_stem()
                .map(|s| s.to_string_lossy().into_owned())
                .unwrap_or_else(|| "hpopt".into());
            PathBuf::from("results").join(format!("{stem}{suffix}"))
        }
    }
}

/// Writes a result folder and says so, after the command's text.
/// `--force`: replace a result another command or other inputs made.
static FORCE: std::sync::atomic::AtomicBool = std::sync::atomic::AtomicBool::new(false);

pub(crate) fn force() -> bool {
    FORCE.load(std::sync::atomic::Ordering::Relaxed)
}

pub(crate) fn write(
    dir: &Path,
    files: &[(String, Vec<u8>)],
    command: &str,
    inputs: &[&Path],
    text: &str,
) -> Result<(), Error> {
    hpopt::report::write_result_dir(dir, files, command, inputs, force())?;
    say!("{text}");
    sayln!("wrote {}/ ({} files)", dir.display(), files.len());
    Ok(())
}
