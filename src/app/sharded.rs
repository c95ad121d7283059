//! `hpopt study`, `hpopt tolerance` (whole, or one shard) and `hpopt merge`;
//! shard folders and their merge are the library's
//! ([`hpopt::analysis::merge`]).

use super::{paths, sayln, write};
use crate::cli::ToleranceArgs;
use hpopt::analysis::merge::{study_fingerprint, tolerance_inputs, Files};
use hpopt::analysis::shard::ShardPlan;
use hpopt::analysis::{
    self, BoundStudyOptions, BoundStudyOutput, Merged, ToleranceOptions, ToleranceOutput,
    ToleranceResult,
};
use hpopt::config::ToleranceFile;
use hpopt::report::{pages, write_result_dir};
use hpopt::{load, Error};
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use std::io::IsTerminal;
use std::path::{Path, PathBuf};

fn absolute(p: &Path) -> PathBuf {
    std::fs::canonicalize(p).unwrap_or_else(|_| p.to_path_buf())
}

fn shard_plan(shard: Option<&str>) -> Result<Option<ShardPlan>, Error> {
    Ok(shard.map(|s| ShardPlan::parse(s, "--shard")).transpose()?)
}

/// `out`, or `results/<name>` (a shard: `results/<name>_shard_K_of_N`).
fn dir_of(out: Option<&Path>, name: &str, shard: Option<(usize, usize)>) -> PathBuf {
    out.map(Path::to_path_buf).unwrap_or_else(|| match shard {
        None => PathBuf::from("results").join(name),
        Some((k, n)) => PathBuf::from("results").join(format!("{name}_shard_{k}_of_{n}")),
    })
}

/// Writes one shard's folder and says what it holds.
fn write_shard(
    dir: &Path,
    files: &Files,
    command: &str,
    inputs: &[&Path],
    (k, n): (usize, usize),
    held: String,
) -> Result<(), Error> {
    write_result_dir(dir, files, command, inputs, super::force())?;
    sayln!(
        "shard {k}/{n}: {held}; wrote {}/ (merge the shards with: hpopt merge DIR...)",
        dir.display()
    );
    Ok(())
}

fn progress(cases: usize) -> ProgressBar {
    let target = if std::io::stderr().is_terminal() {
        ProgressDrawTarget::stderr()
    } else {
        ProgressDrawTarget::hidden()
    };
    let pb = ProgressBar::with_draw_target(Some(cases as u64), target);
    if let Ok(style) =
        ProgressStyle::with_template("{bar:40} {pos}/{len} cases, {elapsed} elapsed, ~{eta} left")
    {
        pb.set_style(style);
    }
    pb
}

pub fn study(
    file: &Path,
    out: Option<&Path>,
    threads: usize,
    shard: Option<&str>,
) -> Result<u8, Error> {
    let shard = shard_plan(shard)?;
    let bf = load::bound_study(file)?;
    let bs = &bf.bound_study;
    let pb = progress(bs.cases.len());
    let o = BoundStudyOptions {
        threads,
        shard,
        progress: &|| pb.inc(1),
    };
    let output = analysis::bound_study(&bf, &o)?;
    pb.finish_and_clear();
    let mut read = bf.study_inputs.clone();
    read.push(file.to_path_buf());
    let inputs = paths(&read);
    match output {
        BoundStudyOutput::Whole(r) => {
            let mut files = r.data_files()?;
            pages::bound_study_pages(&r, &mut files)?;
            let dir = dir_of(out, &bs.name, None);
            write(&dir, &files, "study", &inputs, &r.answer())?;
            Ok(r.exit_code())
        }
        BoundStudyOutput::Shard(s) => {
            let s = s.of_inputs(absolute(file), study_fingerprint(&bf)?);
            let kn = (s.info.shard, s.info.shards);
            let held = format!("{} of {} cases", s.cases.len(), bs.cases.len());
            let dir = dir_of(out, &bs.name, Some(kn));
            write_shard(&dir, &s.files()?, "study --shard", &inputs, kn, held)?;
            let converged = s.cases.iter().all(|c| c.status == "converged");
            Ok(if converged { 0 } else { 1 })
        }
    }
}

fn write_tolerance(
    tf: &ToleranceFile,
    r: &ToleranceResult,
    out: Option<&Path>,
    inputs: &[&Path],
) -> Result<u8, Error> {
    let mut files = r.data_files()?;
    pages::tolerance_pages(r, &mut files)?;
    let dir = dir_of(out, &tf.name, None);
    write(&dir, &files, "tolerance", inputs, &r.text())?;
    Ok(0)
}

pub fn tolerance(a: &ToleranceArgs) -> Result<u8, Error> {
    let (geometry, tolerances, samples) = (a.geometry.as_path(), a.tolerances.as_path(), a.samples);
    let (threads, out) = (a.threads, a.out.as_deref());
    let shard = shard_plan(a.shard.as_deref())?;
    let (tf, fp, read) = tolerance_inputs(geometry, tolerances, samples)?;
    let output = analysis::tolerance(
        &tf,
        &ToleranceOptions {
            threads,
            shard,
            stop: None,
        },
    )?;
    let inputs = paths(&read);
    match output {
        ToleranceOutput::Whole(r) => write_tolerance(&tf, &r, out, &inputs),
        ToleranceOutput::Shard(mut s) => {
            s.info.geometry = absolute(geometry);
            s.info.tolerances = absolute(tolerances);
            s.info.fingerprint = fp;
            let kn = (s.info.shard, s.info.shards);
            let held = format!("{} of {} samples", s.records.len(), tf.samples);
            let dir = dir_of(out, &tf.name, Some(kn));
            write_shard(&dir, &s.files()?, "tolerance --shard", &inputs, kn, held)?;
            Ok(0)
        }
    }
}

pub fn merge(dirs: &[PathBuf], out: Option<&Path>) -> Result<u8, Error> {
    match analysis::merge(dirs)? {
        Merged::Study { file, result } => {
            let mut files = result.data_files()?;
            pages::bound_study_pages(&result, &mut files)?;
            let dir = dir_of(out, &file.bound_study.name, None);
            let mut read = file.study_inputs.clone();
            read.push(file.path.clone());
            read.extend(dirs.iter().cloned());
            let inputs = paths(&read);
            write(&dir, &files, "merge", &inputs, &result.answer())?;
            Ok(result.exit_code())
        }
        Merged::Tolerance {
            file,
            result,
            inputs,
        } => {
            let mut read = paths(&inputs);
            read.extend(dirs.iter().map(PathBuf::as_path));
            write_tolerance(&file, &result, out, &read)
        }
    }
}
