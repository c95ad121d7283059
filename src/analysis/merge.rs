//! Shard folders in and out, and `hpopt merge` as one call.
//!
//! A bound-study shard folder holds `cases.json` (every case's outcome,
//! full precision, null for a number that is not finite) and `shard.json`;
//! a tolerance shard folder holds `samples.csv` (every record, full
//! precision) and `shard.json`. [`merge`] reads the folders, checks them
//! against the inputs as they are now and returns the whole run's result.

use super::bound_study::merge_study;
use super::error::AnalysisError;
use super::shard::{
    fingerprint, merge_tolerance, parse_samples, samples_csv, StudyShard, StudyShardCase,
    StudyShardInfo, ToleranceShard, ToleranceShardInfo,
};
use super::tolerance::tolerance_result;
use super::{BoundStudyResult, ToleranceResult};
use crate::config::{read_text, BoundStudyFile, ToleranceFile};
use crate::load;
use crate::study::tolerance::MAX_SAMPLES;
use std::path::{Path, PathBuf};

/// A result folder's files: name and contents.
pub type Files = Vec<(String, Vec<u8>)>;

fn json<T: serde::Serialize>(v: &T) -> Result<Vec<u8>, AnalysisError> {
    serde_json::to_vec_pretty(v).map_err(|e| AnalysisError::Input(e.to_string()))
}

/// The fingerprint of a bound study's inputs: the text of the bound-study
/// file and of every file its study reads (geometry, an axle's other
/// corner, a K&C file and its bushings' data) as they are now.
pub fn study_fingerprint(bf: &BoundStudyFile) -> Result<String, AnalysisError> {
    let mut texts = vec![read_text(&bf.path)?];
    for p in &bf.study_inputs {
        texts.push(read_text(p)?);
    }
    let parts: Vec<&str> = texts.iter().map(String::as_str).collect();
    Ok(fingerprint(&parts))
}

/// A tolerance analysis's inputs: the tolerance file of `geometry` (any
/// kind [`load::geometry`] takes), its sample count replaced by `samples`
/// (`--samples`, 2 to [`MAX_SAMPLES`]) when given, the fingerprint of the
/// text of every file read (a study file's geometry too) and the sample
/// count, and those files (no output may replace one).
pub fn tolerance_inputs(
    geometry: &Path,
    tolerances: &Path,
    samples: Option<usize>,
) -> Result<(ToleranceFile, String, Vec<PathBuf>), AnalysisError> {
    let (gfile, mut read) = load::geometry_and_inputs(geometry)?;
    let mut tf = load::tolerances(tolerances, &gfile)?;
    if let Some(n) = samples {
        if !(2..=MAX_SAMPLES).contains(&n) {
            return Err(AnalysisError::Input(format!(
                "--samples {n}: expected 2 to {MAX_SAMPLES}"
            )));
        }
        tf.samples = n;
    }
    read.push(tolerances.to_path_buf());
    let mut texts = Vec::with_capacity(read.len() + 1);
    for p in &read {
        texts.push(read_text(p)?);
    }
    texts.push(tf.samples.to_string());
    let parts: Vec<&str> = texts.iter().map(String::as_str).collect();
    let fp = fingerprint(&parts);
    Ok((tf, fp, read))
}

impl StudyShard {
    /// The shard folder's files.
    pub fn files(&self) -> Result<Files, AnalysisError> {
        Ok(vec![
            ("cases.json".to_string(), json(&self.cases)?),
            ("shard.json".to_string(), json(&self.info)?),
        ])
    }
}

impl ToleranceShard {
    /// The shard folder's files.
    pub fn files(&self) -> Result<Files, AnalysisError> {
        Ok(vec![
            ("samples.csv".to_string(), samples_csv(&self.records)),
            ("shard.json".to_string(), json(&self.info)?),
        ])
    }
}

/// A shard folder's file, read.
fn shard_file(dir: &Path, name: &str) -> Result<String, AnalysisError> {
    let p = dir.join(name);
    if !p.is_file() {
        return Err(AnalysisError::Input(format!(
            "{}: not a shard folder (no {name}); give the --out folders of `hpopt tolerance --shard K/N` or `hpopt study --shard K/N`",
            dir.display()
        )));
    }
    Ok(read_text(&p)?)
}

fn parse<T: serde::de::DeserializeOwned>(
    dir: &Path,
    name: &str,
    what: &str,
) -> Result<T, AnalysisError> {
    serde_json::from_str(&shard_file(dir, name)?).map_err(|e| {
        AnalysisError::Input(format!(
            "{}: not a shard description of {what}: {e}",
            dir.join(name).display()
        ))
    })
}

/// The whole run's result put together from its shard folders.
pub enum Merged {
    Study {
        file: Box<BoundStudyFile>,
        result: Box<BoundStudyResult>,
    },
    Tolerance {
        file: Box<ToleranceFile>,
        result: Box<ToleranceResult>,
        /// Every file the shards read: the geometry (a study file and its
        /// geometry), the tolerance file.
        inputs: Vec<PathBuf>,
    },
}

/// Merges the shard folders `dirs` (all of one run, every shard once)
/// into that run's result, checked against the inputs as they are now.
pub fn merge(dirs: &[PathBuf]) -> Result<Merged, AnalysisError> {
    let first = dirs
        .first()
        .ok_or_else(|| AnalysisError::Input("merge: give the shard folders to merge".into()))?;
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
        let result = merge_study(&bf.bound_study, &study_fingerprint(&bf)?, &labels, &shards)?;
        return Ok(Merged::Study {
            file: Box::new(bf),
            result: Box::new(result),
        });
    }
    let mut shards = Vec::new();
    for d in dirs {
        let info: ToleranceShardInfo = parse(d, "shard.json", "hpopt tolerance --shard")?;
        let text = shard_file(d, "samples.csv")?;
        let records = parse_samples(&text, info.record_len).map_err(|e| {
            AnalysisError::Input(format!("{}: {e}", d.join("samples.csv").display()))
        })?;
        shards.push(ToleranceShard { info, records });
    }
    let i0 = shards[0].info.clone();
    let (tf, fp, read) = tolerance_inputs(&i0.geometry, &i0.tolerances, Some(i0.samples))?;
    let expected = ToleranceShardInfo {
        fingerprint: fp,
        seed: tf.analysis.seed,
        record_len: tf.analysis.record_len(),
        samples: tf.samples,
        ..i0.clone()
    };
    let records = merge_tolerance(&expected, &labels, &shards)?;
    let result = tolerance_result(&tf, &records)?;
    Ok(Merged::Tolerance {
        file: Box::new(tf),
        result: Box::new(result),
        inputs: read,
    })
}
