//! `hpopt tolerance GEOMETRY --tolerances FILE [--samples N] [--threads N]
//! [--shard K/N] [--out DIR]` and `hpopt merge SHARD_DIR... [--out DIR]`.
//!
//! A shard K/N (0 ≤ K < N) runs the samples i with i mod N = K and writes
//! `samples.csv` and `shard.json` (the two input files, their fingerprint,
//! the sample count, seed and shard); `merge` checks that the shards belong
//! to one run and cover every sample once, and writes the files the whole
//! run would have written, identical to the byte.

use super::{ctx, say, sayln, Error};
use hpopt::config::{load_geometry, load_tolerances, read_text, ToleranceFile};
use hpopt::report::pages::tolerance_pages;
use hpopt::report::tolerance_report::{parse_samples, samples_csv, ToleranceData};
use hpopt::report::write_result_dir;
use hpopt::study::MAX_THREADS;
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

/// The description of a shard (`shard.json`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
struct ShardInfo {
    geometry: PathBuf,
    tolerances: PathBuf,
    /// FNV-1a of the two input files' text and the sample count.
    fingerprint: String,
    samples: usize,
    seed: u64,
    shard: usize,
    shards: usize,
    record_len: usize,
}

pub(crate) fn fingerprint(parts: &[&str]) -> String {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for p in parts {
        for b in p.bytes().chain([0u8]) {
            h ^= u64::from(b);
            h = h.wrapping_mul(0x0100_0000_01b3);
        }
    }
    format!("{h:016x}")
}

/// Checks that the shards `shard[i]` (of folder `dirs[i]`) are each of
/// `0..n` exactly once.
pub(crate) fn check_cover(dirs: &[PathBuf], shard: &[usize], n: usize) -> Result<(), Error> {
    let mut seen = vec![false; n];
    for (d, &k) in dirs.iter().zip(shard) {
        match seen.get_mut(k) {
            None => {
                return Err(Error::Usage(format!(
                    "{}: shard {k} is not one of 0..{n}",
                    d.display()
                )))
            }
            Some(s) if *s => {
                return Err(Error::Usage(format!(
                    "{}: shard {k}/{n} is given twice",
                    d.display()
                )))
            }
            Some(s) => *s = true,
        }
    }
    match seen.iter().position(|s| !s) {
        Some(k) => Err(Error::Usage(format!("merge: shard {k}/{n} is missing"))),
        None => Ok(()),
    }
}

/// Parses `K/N`.
pub fn parse_shard(s: &str) -> Result<(usize, usize), Error> {
    let bad = || {
        Error::Usage(format!(
            "--shard {}: expected K/N with 0 ≤ K < N ≤ 100000, e.g. 0/4 (shard K runs the cases or samples i with i mod N = K; with a Slurm array use --shard $SLURM_ARRAY_TASK_ID/$SLURM_ARRAY_TASK_COUNT)",
            hpopt::conventions::clip(s)
        ))
    };
    let (k, n) = s.split_once('/').ok_or_else(bad)?;
    let (k, n) = (
        k.trim().parse::<usize>().map_err(|_| bad())?,
        n.trim().parse::<usize>().map_err(|_| bad())?,
    );
    if n == 0 || k >= n || n > 100_000 {
        return Err(bad());
    }
    Ok((k, n))
}

fn load(
    geometry: &Path,
    tolerances: &Path,
    samples: Option<usize>,
) -> Result<(ToleranceFile, String), Error> {
    let gfile = load_geometry(geometry)?;
    let mut tf = load_tolerances(tolerances, &gfile)?;
    if let Some(n) = samples {
        if !(2..=hpopt::study::tolerance::MAX_SAMPLES).contains(&n) {
            return Err(Error::Usage(format!(
                "--samples {n}: expected 2 to {}",
                hpopt::study::tolerance::MAX_SAMPLES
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

fn write_report(
    tf: &ToleranceFile,
    records: &[Vec<f64>],
    out: Option<&Path>,
    inputs: &[&Path],
) -> Result<u8, Error> {
    let a = &tf.analysis;
    let linear = a
        .linear()
        .map_err(|e| Error::Usage(format!("{}: {e}", ctx(&tf.path))))?;
    let data = ToleranceData {
        name: &tf.name,
        analysis: a,
        spec_names: &tf.spec_names,
        linear: &linear,
        records,
    };
    let mut files = data.data_files()?;
    tolerance_pages(&data, &mut files)?;
    let dir = out
        .map(Path::to_path_buf)
        .unwrap_or_else(|| PathBuf::from("results").join(&tf.name));
    write_result_dir(&dir, &files, "tolerance", inputs)?;
    say!("{}", data.text());
    sayln!("wrote {}/", dir.display());
    Ok(0)
}

pub fn run(
    geometry: &Path,
    tolerances: &Path,
    samples: Option<usize>,
    threads: usize,
    shard: Option<&str>,
    out: Option<&Path>,
) -> Result<u8, Error> {
    if threads > MAX_THREADS {
        return Err(Error::Usage(format!(
            "--threads {threads}: expected 0 (one per core) up to {MAX_THREADS}"
        )));
    }
    let shard = shard.map(parse_shard).transpose()?;
    let (tf, fp) = load(geometry, tolerances, samples)?;
    let a = &tf.analysis;
    // The nominal design must sweep before any sample runs.
    a.linear()
        .map_err(|e| Error::Usage(format!("{}: {e}", ctx(geometry))))?;
    let (k, n) = shard.unwrap_or((0, 1));
    let indices: Vec<u64> = (0..tf.samples as u64)
        .filter(|i| (*i as usize) % n == k)
        .collect();
    let records = a
        .run(&indices, threads)
        .map_err(|e| Error::Usage(e.to_string()))?;
    if shard.is_none() {
        return write_report(&tf, &records, out, &[geometry, tolerances]);
    }
    let abs = |p: &Path| std::fs::canonicalize(p).unwrap_or_else(|_| p.to_path_buf());
    let info = ShardInfo {
        geometry: abs(geometry),
        tolerances: abs(tolerances),
        fingerprint: fp,
        samples: tf.samples,
        seed: a.seed,
        shard: k,
        shards: n,
        record_len: a.record_len(),
    };
    let files = vec![
        ("samples.csv".to_string(), samples_csv(&indices, &records)),
        (
            "shard.json".to_string(),
            serde_json::to_vec_pretty(&info).map_err(|e| Error::Usage(e.to_string()))?,
        ),
    ];
    let dir = out
        .map(Path::to_path_buf)
        .unwrap_or_else(|| PathBuf::from("results").join(format!("{}_shard_{k}_of_{n}", tf.name)));
    write_result_dir(&dir, &files, "tolerance --shard", &[geometry, tolerances])?;
    sayln!(
        "shard {k}/{n}: {} of {} samples; wrote {}/ (merge the shards with: hpopt merge DIR...)",
        indices.len(),
        tf.samples,
        dir.display()
    );
    Ok(0)
}

pub fn merge(dirs: &[PathBuf], out: Option<&Path>) -> Result<u8, Error> {
    let mut infos = Vec::new();
    for d in dirs {
        let p = d.join("shard.json");
        if !p.is_file() {
            return Err(Error::Usage(format!(
                "{}: not a shard folder (no shard.json); give the --out folders of `hpopt tolerance --shard K/N` or `hpopt study --shard K/N`",
                d.display()
            )));
        }
        let text = read_text(&p)?;
        let info: ShardInfo = serde_json::from_str(&text).map_err(|e| {
            Error::Usage(format!(
                "{}: not a shard description of hpopt tolerance --shard: {e}",
                p.display()
            ))
        })?;
        infos.push(info);
    }
    let Some(first) = infos.first().cloned() else {
        return Err(Error::Usage(
            "merge: give the shard folders to merge".into(),
        ));
    };
    let (tf, fp) = load(&first.geometry, &first.tolerances, Some(first.samples))?;
    for (d, i) in dirs.iter().zip(&infos) {
        if i.fingerprint != fp
            || i.shards != first.shards
            || i.samples != first.samples
            || i.seed != first.seed
        {
            return Err(Error::Usage(format!(
                "{}: this shard belongs to another run (its inputs, sample count, seed or shard count differ from {}, or the input files changed since)",
                d.display(),
                dirs[0].display()
            )));
        }
    }
    check_cover(
        dirs,
        &infos.iter().map(|i| i.shard).collect::<Vec<_>>(),
        first.shards,
    )?;
    let width = tf.analysis.record_len();
    let mut records: Vec<Option<Vec<f64>>> = vec![None; tf.samples];
    for d in dirs {
        let p = d.join("samples.csv");
        let text = std::fs::read_to_string(&p).map_err(|e| {
            Error::Usage(format!(
                "{}: cannot read the shard's samples: {e}",
                p.display()
            ))
        })?;
        let rows = parse_samples(&text, width)
            .map_err(|e| Error::Usage(format!("{}: {e}", p.display())))?;
        for (i, r) in rows {
            let slot = records.get_mut(i as usize).ok_or_else(|| {
                Error::Usage(format!(
                    "{}: sample {i} is beyond the {} samples",
                    p.display(),
                    tf.samples
                ))
            })?;
            *slot = Some(r);
        }
    }
    let records: Option<Vec<Vec<f64>>> = records.into_iter().collect();
    let records = records.ok_or_else(|| {
        Error::Usage("merge: some samples are missing from the shards' samples.csv".into())
    })?;
    write_report(&tf, &records, out, &[&first.geometry, &first.tolerances])
}
