//! `hpopt study`, `hpopt tolerance` (whole, or one shard) and `hpopt merge`.
//!
//! A bound-study shard folder holds `cases.json` (every case's outcome,
//! full precision, null for a number that is not finite) and `shard.json`;
//! a tolerance shard folder `samples.csv` (every record, full precision)
//! and `shard.json`. `merge` reads them and the library puts them together
//! ([`hpopt::analysis::shard`]).

use super::{sayln, write};
use hpopt::analysis::shard::{
    fingerprint, merge_study, merge_tolerance, parse_samples, samples_csv, ShardPlan, StudyShard,
    StudyShardCase, StudyShardInfo, ToleranceShard, ToleranceShardInfo,
};
use hpopt::analysis::tolerance::tolerance_result;
use hpopt::analysis::{
    self, BoundStudyOptions, BoundStudyOutput, ToleranceOptions, ToleranceOutput,
};
use hpopt::config::{read_text, BoundStudyFile, ToleranceFile};
use hpopt::load;
use hpopt::report::pages;
use hpopt::study::tolerance::MAX_SAMPLES;
use hpopt::Error;
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use std::io::IsTerminal;
use std::path::{Path, PathBuf};

fn absolute(p: &Path) -> PathBuf {
    std::fs::canonicalize(p).unwrap_or_else(|_| p.to_path_buf())
}

fn json<T: serde::Serialize>(v: &T) -> Result<Vec<u8>, Error> {
    serde_json::to_vec_pretty(v).map_err(|e| Error::Usage(e.to_string()))
}

fn study_fingerprint(bf: &BoundStudyFile) -> Result<String, Error> {
    Ok(fingerprint(&[
        &read_text(&bf.path)?,
        &read_text(&bf.study_file.path)?,
        &read_text(&bf.study_file.geometry_file.path)?,
    ]))
}

fn shard_plan(shard: Option<&str>) -> Result<Option<ShardPlan>, Error> {
    Ok(shard.map(|s| ShardPlan::parse(s, "--shard")).transpose()?)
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
    let pb = ProgressBar::with_draw_target(
        Some(bs.cases.len() as u64),
        if std::io::stderr().is_terminal() {
            ProgressDrawTarget::stderr()
        } else {
            ProgressDrawTarget::hidden()
        },
    );
    if let Ok(style) =
        ProgressStyle::with_template("{bar:40} {pos}/{len} cases, {elapsed} elapsed, ~{eta} left")
    {
        pb.set_style(style);
    }
    let o = BoundStudyOptions {
        threads,
        shard,
        progress: &|| pb.inc(1),
    };
    let output = analysis::bound_study(&bf, &o)?;
    pb.finish_and_clear();
    let inputs = [
        file,
        bf.study_file.path.as_path(),
        bf.study_file.geometry_file.path.as_path(),
    ];
    match output {
        BoundStudyOutput::Whole(r) => {
            let mut files = r.data_files()?;
            pages::bound_study_pages(&r, &mut files)?;
            let dir = out
                .map(Path::to_path_buf)
                .unwrap_or_else(|| PathBuf::from("results").join(&bs.name));
            write(&dir, &files, "study", &inputs, &r.answer())?;
            Ok(r.exit_code())
        }
        BoundStudyOutput::Shard(s) => {
            let s = s.of_inputs(absolute(file), study_fingerprint(&bf)?);
            let (k, n) = (s.info.shard, s.info.shards);
            let files = vec![
                ("cases.json".to_string(), json(&s.cases)?),
                ("shard.json".to_string(), json(&s.info)?),
            ];
            let dir = out.map(Path::to_path_buf).unwrap_or_else(|| {
                PathBuf::from("results").join(format!("{}_shard_{k}_of_{n}", bs.name))
            });
            hpopt::report::write_result_dir(&dir, &files, "study --shard", &inputs)?;
            sayln!(
                "shard {k}/{n}: {} of {} cases; wrote {}/ (merge the shards with: hpopt merge DIR...)",
                s.cases.len(),
                bs.cases.len(),
                dir.display()
            );
            let converged = s.cases.iter().all(|c| c.status == "converged");
            Ok(if converged { 0 } else { 1 })
        }
    }
}

/// The tolerance file of a geometry, with `--samples`, and its inputs' fingerprint.
fn tolerance_inputs(
    geometry: &Path,
    tolerances: &Path,
    samples: Option<usize>,
) -> Result<(ToleranceFile, String), Error> {
    let gfile = load::geometry(geometry)?;
    let mut tf = load::tolerances(tolerances, &gfile)?;
    if let Some(n) = samples {
        if !(2..=MAX_SAMPLES).contains(&n) {
            return Err(Error::Usage(format!(
                "--samples {n}: expected 2 to {MAX_SAMPLES}"
            )));
        }
        tf.samples = n;
    }
    let fp = fingerprint(&[
        &read_text(geometry)?,
        &read_text(tolerances)?,
        &tf.samples.to_string(),
    ]);
    Ok((tf, fp))
}

fn write_tolerance(
    tf: &ToleranceFile,
    r: &hpopt::analysis::ToleranceResult,
    out: Option<&Path>,
    inputs: &[&Path],
) -> Result<u8, Error> {
    let mut files = r.data_files()?;
    pages::tolerance_pages(r, &mut files)?;
    let dir = out
        .map(Path::to_path_buf)
        .unwrap_or_else(|| PathBuf::from("results").join(&tf.name));
    write(&dir, &files, "tolerance", inputs, &r.text())?;
    Ok(0)
}

pub fn tolerance(
    geometry: &Path,
    tolerances: &Path,
    samples: Option<usize>,
    threads: usize,
    shard: Option<&str>,
    out: Option<&Path>,
) -> Result<u8, Error> {
    let shard = shard_plan(shard)?;
    let (tf, fp) = tolerance_inputs(geometry, tolerances, samples)?;
    let output = analysis::tolerance(&tf, &ToleranceOptions { threads, shard })?;
    let inputs = [geometry, tolerances];
    match output {
        ToleranceOutput::Whole(r) => write_tolerance(&tf, &r, out, &inputs),
        ToleranceOutput::Shard(mut s) => {
            s.info.geometry = absolute(geometry);
            s.info.tolerances = absolute(tolerances);
            s.info.fingerprint = fp;
            let (k, n) = (s.info.shard, s.info.shards);
            let files = vec![
                ("samples.csv".to_string(), samples_csv(&s.records)),
                ("shard.json".to_string(), json(&s.info)?),
            ];
            let dir = out.map(Path::to_path_buf).unwrap_or_else(|| {
                PathBuf::from("results").join(format!("{}_shard_{k}_of_{n}", tf.name))
            });
            hpopt::report::write_result_dir(&dir, &files, "tolerance --shard", &inputs)?;
            sayln!(
                "shard {k}/{n}: {} of {} samples; wrote {}/ (merge the shards with: hpopt merge DIR...)",
                s.records.len(),
                tf.samples,
                dir.display()
            );
            Ok(0)
        }
    }
}

/// A shard folder's file, read.
fn shard_file(dir: &Path, name: &str) -> Result<String, Error> {
    let p = dir.join(name);
    if !p.is_file() {
        return Err(Error::Usage(format!(
            "{}: not a shard folder (no {name}); give the --out folders of `hpopt tolerance --shard K/N` or `hpopt study --shard K/N`",
            dir.display()
        )));
    }
    Ok(read_text(&p)?)
}

fn parse<T: serde::de::DeserializeOwned>(dir: &Path, name: &str, what: &str) -> Result<T, Error> {
    serde_json::from_str(&shard_file(dir, name)?).map_err(|e| {
        Error::Usage(format!(
            "{}: not a shard description of {what}: {e}",
            dir.join(name).display()
        ))
    })
}

pub fn merge(dirs: &[PathBuf], out: Option<&Path>) -> Result<u8, Error> {
    let first = dirs
        .first()
        .ok_or_else(|| Error::Usage("merge: give the shard folders to merge".into()))?;
    let kind: serde_json::Value = parse(first, "shard.json", "hpopt")?;
    let labels: Vec<String> = dirs.iter().map(|d| d.display().to_string()).collect();
    if kind["kind"] == "study" {
        let mut shards = Vec::new();
        for d in dirs {
            let info: StudyShardInfo = parse(d, "shard.json", "hpopt study --shard")?;
            let cases: Vec<StudyShardCase> = parse(d, "cases.json", "hpopt study --shard")?;
            shards.push(StudyShard { info, cases });
        }
        let bf = load::bound_study(&shards[0].info.file)?;
        let r = merge_study(&bf.bound_study, &study_fingerprint(&bf)?, &labels, &shards)?;
        let mut files = r.data_files()?;
        pages::bound_study_pages(&r, &mut files)?;
        let dir = out
            .map(Path::to_path_buf)
            .unwrap_or_else(|| PathBuf::from("results").join(&bf.bound_study.name));
        write(&dir, &files, "merge", &[&bf.path], &r.answer())?;
        return Ok(r.exit_code());
    }
    let mut shards = Vec::new();
    for d in dirs {
        let info: ToleranceShardInfo = parse(d, "shard.json", "hpopt tolerance --shard")?;
        let text = shard_file(d, "samples.csv")?;
        let records = parse_samples(&text, info.record_len)
            .map_err(|e| Error::Usage(format!("{}: {e}", d.join("samples.csv").display())))?;
        shards.push(ToleranceShard { info, records });
    }
    let i0 = shards[0].info.clone();
    let (tf, fp) = tolerance_inputs(&i0.geometry, &i0.tolerances, Some(i0.samples))?;
    let expected = ToleranceShardInfo {
        fingerprint: fp,
        seed: tf.analysis.seed,
        record_len: tf.analysis.record_len(),
        samples: tf.samples,
        ..i0.clone()
    };
    let records = merge_tolerance(&expected, &labels, &shards)?;
    let r = tolerance_result(&tf, &records)?;
    write_tolerance(&tf, &r, out, &[&i0.geometry, &i0.tolerances])
}
