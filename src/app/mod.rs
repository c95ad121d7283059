//! The commands behind the CLI: load, compute, write, summarise.

mod error;
mod interop;
mod relocate;
mod roll;
mod run;
mod sensitivity;
mod study;
mod sweep;
mod tolerance;

pub use error::Error;

use crate::cli::{Cli, Command};
use std::path::{Path, PathBuf};

/// Runs one command; `Ok` carries the exit code (0, or 1 for an optimisation
/// that did not converge).
pub fn run(cli: Cli) -> Result<u8, Error> {
    match cli.command {
        Command::Sweep {
            config,
            out,
            compare,
        } => sweep::run(&config, out.as_deref(), compare),
        Command::Sensitivity {
            config,
            out,
            metric,
            coordinates,
            top,
            validate_mm,
        } => sensitivity::run(&sensitivity::Options {
            config: &config,
            out: out.as_deref(),
            metric: metric.as_deref(),
            coordinates: &coordinates,
            top,
            validate_mm,
        }),
        Command::Roll { config, out } => roll::run(&config, out.as_deref()),
        Command::Import {
            file,
            out,
            format,
            family,
            map,
            side,
            radius,
            units,
            camber,
            toe,
        } => {
            let opts = interop::options(interop::RawOptions {
                format,
                family,
                map,
                side,
                radius,
                units,
                camber,
                toe,
            })?;
            interop::import(&file, &out, &opts)
        }
        Command::Export {
            result,
            like,
            out,
            map,
            format,
            units,
        } => {
            let opts = interop::options(interop::RawOptions {
                format,
                map,
                units,
                ..Default::default()
            })?;
            interop::export(&result, &like, out.as_deref(), &opts)
        }
        Command::Run {
            study,
            out,
            dump_qp,
        } => run::run(&study, out.as_deref(), dump_qp.as_deref()),
        Command::Relocate { config, moves, out } => relocate::run(&config, &moves, out.as_deref()),
        Command::Study {
            file,
            out,
            threads,
            shard,
        } => study::run(&file, out.as_deref(), threads, shard.as_deref()),
        Command::Tolerance {
            geometry,
            tolerances,
            samples,
            threads,
            shard,
            out,
        } => tolerance::run(
            &geometry,
            &tolerances,
            samples,
            threads,
            shard.as_deref(),
            out.as_deref(),
        ),
        Command::Merge { shards, out } => {
            if study::is_study_shard(&shards) {
                study::merge(&shards, out.as_deref())
            } else {
                tolerance::merge(&shards, out.as_deref())
            }
        }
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

/// The context of an error: the file it came from.
pub(crate) fn ctx(p: &Path) -> String {
    p.display().to_string()
}
