//! `hpopt study FILE [--out DIR] [--threads N] [--shard K/N]`, and the
//! merge of its shards.
//!
//! A shard K/N runs the cases i with i mod N = K and writes `cases.json`
//! (every case's outcome, numbers in full precision, NaN as null) and
//! `shard.json` (the input files, their fingerprint, the case count and
//! shard); `hpopt merge` checks the shards belong to one run and cover every
//! case once, reruns a case that could not run (it fails again at once, with
//! its message), and writes the files of the whole run.

use super::{ctx, say, sayln, Error};
use hpopt::config::{load_bound_study, read_text, BoundStudyFile};
use hpopt::optimise::evaluate_baseline;
use hpopt::optimise::Status;
use hpopt::report::bound_study_report::BoundStudyReport;
use hpopt::report::pages::bound_study_pages;
use hpopt::report::write_result_dir;
use hpopt::study::{run_cases, MAX_THREADS};
use hpopt::study::{CaseOutcome, CaseStatus};
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use serde::{Deserialize, Serialize};
use std::io::IsTerminal;
use std::path::{Path, PathBuf};
use std::time::Instant;

pub fn run(
    file: &Path,
    out: Option<&Path>,
    threads: usize,
    shard: Option<&str>,
) -> Result<u8, Error> {
    let shard = shard.map(super::tolerance::parse_shard).transpose()?;
    if threads > MAX_THREADS {
        return Err(Error::Usage(format!(
            "--threads {threads}: expected 0 (one per core) up to {MAX_THREADS}"
        )));
    }
    let bf = load_bound_study(file)?;
    let bs = &bf.bound_study;
    // The base study must evaluate before any case runs (same message as `run`).
    evaluate_baseline(&bs.base).map_err(|source| Error::Optimise {
        context: ctx(&bf.study_file.path),
        source: Box::new(source),
    })?;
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
    let t0 = Instant::now();
    let (k, n) = shard.unwrap_or((0, 1));
    let indices: Vec<usize> = (0..bs.cases.len()).filter(|i| i % n == k).collect();
    let outcomes = run_cases(bs, &indices, threads, &|| pb.inc(1))?;
    pb.finish_and_clear();
    if shard.is_some() {
        return write_shard(&bf, file, k, n, &outcomes, out);
    }
    let used = if threads == 0 {
        rayon::current_num_threads()
    } else {
        threads
    };
    let report = BoundStudyReport {
        study: bs,
        outcomes: &outcomes,
        wall_time_s: t0.elapsed().as_secs_f64(),
        threads: used,
    };
    let mut files = report.data_files()?;
    bound_study_pages(&report, &mut files)?;
    let dir = out
        .map(Path::to_path_buf)
        .unwrap_or_else(|| PathBuf::from("results").join(&bs.name));
    write_result_dir(
        &dir,
        &files,
        "study",
        &[file, &bf.study_file.path, &bf.study_file.geometry_file.path],
    )?;
    say!("{}", report.answer());
    sayln!("wrote {}/", dir.display());
    let all_converged = outcomes.iter().all(|o| o.status.is_converged());
    Ok(if all_converged { 0 } else { 1 })
}

/// `shard.json` of a bound-study shard.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
struct StudyShard {
    kind: String,
    file: PathBuf,
    fingerprint: String,
    cases: usize,
    shard: usize,
    shards: usize,
}

/// One case of `cases.json` (NaN written as null).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
struct ShardCase {
    index: usize,
    status: String,
    objective_baseline: Option<f64>,
    objective_optimum: Option<f64>,
    constraints: Vec<Option<f64>>,
    active_bounds: Vec<String>,
    largest_move: Option<f64>,
    iterations: usize,
    evaluations: usize,
    optimum: Vec<(String, f64)>,
}

fn some(v: f64) -> Option<f64> {
    v.is_finite().then_some(v)
}

fn inputs_fingerprint(bf: &BoundStudyFile) -> Result<String, Error> {
    Ok(super::tolerance::fingerprint(&[
        &read_text(&bf.path)?,
        &read_text(&bf.study_file.path)?,
        &read_text(&bf.study_file.geometry_file.path)?,
    ]))
}

fn write_shard(
    bf: &BoundStudyFile,
    file: &Path,
    k: usize,
    n: usize,
    outcomes: &[CaseOutcome],
    out: Option<&Path>,
) -> Result<u8, Error> {
    let geo = &bf.bound_study.base.geometry;
    let cases: Vec<ShardCase> = outcomes
        .iter()
        .map(|o| ShardCase {
            index: o.index,
            status: o.status.name().to_string(),
            objective_baseline: some(o.objective_baseline),
            objective_optimum: some(o.objective_optimum),
            constraints: o.constraints.iter().map(|v| some(*v)).collect(),
            active_bounds: o.active_bounds.clone(),
            largest_move: some(o.largest_move),
            iterations: o.iterations,
            evaluations: o.evaluations,
            optimum: o
                .optimum
                .iter()
                .map(|(c, v)| (geo.coordinate_name(*c), *v))
                .collect(),
        })
        .collect();
    let info = StudyShard {
        kind: "study".into(),
        file: std::fs::canonicalize(file).unwrap_or_else(|_| file.to_path_buf()),
        fingerprint: inputs_fingerprint(bf)?,
        cases: bf.bound_study.cases.len(),
        shard: k,
        shards: n,
    };
    let js = |v: &dyn erased::Json| v.to_vec().map_err(Error::Usage);
    let files = vec![
        ("cases.json".to_string(), js(&cases)?),
        ("shard.json".to_string(), js(&info)?),
    ];
    let dir = out.map(Path::to_path_buf).unwrap_or_else(|| {
        PathBuf::from("results").join(format!("{}_shard_{k}_of_{n}", bf.bound_study.name))
    });
    write_result_dir(&dir, &files, "study --shard", &[file])?;
    sayln!(
        "shard {k}/{n}: {} of {} cases; wrote {}/ (merge the shards with: hpopt merge DIR...)",
        outcomes.len(),
        bf.bound_study.cases.len(),
        dir.display()
    );
    Ok(if outcomes.iter().all(|o| o.status.is_converged()) {
        0
    } else {
        1
    })
}

mod erased {
    /// Pretty JSON of a value (object-safe, for one closure over both types).
    pub trait Json {
        fn to_vec(&self) -> Result<Vec<u8>, String>;
    }
    impl<T: serde::Serialize> Json for T {
        fn to_vec(&self) -> Result<Vec<u8>, String> {
            serde_json::to_vec_pretty(self).map_err(|e| e.to_string())
        }
    }
}

/// Whether the folders are bound-study shards (their `shard.json` says so).
pub fn is_study_shard(dirs: &[PathBuf]) -> bool {
    dirs.first()
        .and_then(|d| std::fs::read_to_string(d.join("shard.json")).ok())
        .and_then(|t| serde_json::from_str::<serde_json::Value>(&t).ok())
        .is_some_and(|v| v["kind"] == "study")
}

fn status_of(name: &str) -> Option<Status> {
    [
        Status::Converged,
        Status::MaxIterations,
        Status::Infeasible,
        Status::Stalled,
        Status::NumericalFailure,
        Status::Unsolved,
    ]
    .into_iter()
    .find(|s| s.name() == name)
}

pub fn merge(dirs: &[PathBuf], out: Option<&Path>) -> Result<u8, Error> {
    let mut infos = Vec::new();
    for d in dirs {
        let p = d.join("shard.json");
        let info: StudyShard = serde_json::from_str(&read_text(&p)?).map_err(|e| {
            Error::Usage(format!(
                "{}: not a shard description of hpopt study --shard: {e}",
                p.display()
            ))
        })?;
        infos.push(info);
    }
    let first = infos[0].clone();
    let bf = load_bound_study(&first.file)?;
    let fp = inputs_fingerprint(&bf)?;
    let bs = &bf.bound_study;
    for (d, i) in dirs.iter().zip(&infos) {
        if i.kind != "study"
            || i.fingerprint != fp
            || i.shards != first.shards
            || i.cases != bs.cases.len()
        {
            return Err(Error::Usage(format!(
                "{}: this shard belongs to another run (its inputs or shard count differ from {}, or the input files changed since)",
                d.display(),
                dirs[0].display()
            )));
        }
    }
    super::tolerance::check_cover(
        dirs,
        &infos.iter().map(|i| i.shard).collect::<Vec<_>>(),
        first.shards,
    )?;
    let geo = &bs.base.geometry;
    let mut outcomes: Vec<Option<CaseOutcome>> = vec![None; bs.cases.len()];
    for d in dirs {
        let p = d.join("cases.json");
        let text = std::fs::read_to_string(&p).map_err(|e| {
            Error::Usage(format!(
                "{}: cannot read the shard's cases: {e}",
                p.display()
            ))
        })?;
        let cases: Vec<ShardCase> = serde_json::from_str(&text)
            .map_err(|e| Error::Usage(format!("{}: {e}", p.display())))?;
        for c in cases {
            let bad =
                |why: String| Error::Usage(format!("{}: case {}: {why}", p.display(), c.index));
            let kind = bs
                .cases
                .get(c.index)
                .ok_or_else(|| bad("beyond the study's cases".into()))?;
            let outcome = match status_of(&c.status) {
                // A case that could not run is rerun: it fails again at once, with its error.
                None => run_cases(bs, &[c.index], 1, &|| {})?.remove(0),
                Some(st) => {
                    let mut optimum = Vec::with_capacity(c.optimum.len());
                    for (name, v) in &c.optimum {
                        let coord = geo.parse_coordinate(name).map_err(bad)?;
                        optimum.push((coord, *v));
                    }
                    let study = hpopt::study::case_study(&bs.base, kind);
                    CaseOutcome {
                        index: c.index,
                        kind: kind.clone(),
                        label: kind.label(&bs.base),
                        variables: study
                            .variables
                            .iter()
                            .map(|v| geo.coordinate_name(v.coordinate))
                            .collect(),
                        status: CaseStatus::Solved(st),
                        objective_baseline: c.objective_baseline.unwrap_or(f64::NAN),
                        objective_optimum: c.objective_optimum.unwrap_or(f64::NAN),
                        constraints: c
                            .constraints
                            .iter()
                            .map(|v| v.unwrap_or(f64::NAN))
                            .collect(),
                        active_bounds: c.active_bounds.clone(),
                        largest_move: c.largest_move.unwrap_or(f64::NAN),
                        iterations: c.iterations,
                        evaluations: c.evaluations,
                        optimum,
                    }
                }
            };
            outcomes[c.index] = Some(outcome);
        }
    }
    let outcomes: Option<Vec<CaseOutcome>> = outcomes.into_iter().collect();
    let outcomes = outcomes.ok_or_else(|| {
        Error::Usage("merge: some cases are missing from the shards' cases.json".into())
    })?;
    let report = BoundStudyReport {
        study: bs,
        outcomes: &outcomes,
        wall_time_s: 0.0,
        threads: 0,
    };
    let mut files = report.data_files()?;
    bound_study_pages(&report, &mut files)?;
    let dir = out
        .map(Path::to_path_buf)
        .unwrap_or_else(|| PathBuf::from("results").join(&bs.name));
    write_result_dir(&dir, &files, "merge", &[&first.file])?;
    say!("{}", report.answer());
    sayln!(
        "wrote {}/ (merged from {} shards)",
        dir.display(),
        first.shards
    );
    Ok(if outcomes.iter().all(|o| o.status.is_converged()) {
        0
    } else {
        1
    })
}
