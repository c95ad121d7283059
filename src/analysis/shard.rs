//! Shards: a bound study's cases or a tolerance analysis' samples split
//! over the jobs of a cluster, and put together again.
//!
//! Shard K of N runs the items i with i mod N = K; every item depends on
//! its index alone (a case on its kind, a sample on (seed, i)), so the
//! merged shards give the very result of one run. A shard's contents are
//! values here ([`StudyShard`], [`ToleranceShard`]); the command line
//! writes and reads them as files. The merge trusts nothing it reads: the
//! shards must belong to one run (the inputs' fingerprint, the counts, the
//! seed), cover every shard once, hold only their own items (i mod N = K),
//! each once, with finite numbers.

use super::error::AnalysisError;
use crate::study::{BoundStudy, CaseOutcome};
use serde::{Deserialize, Serialize};
use std::path::PathBuf;

/// The most shards a run may be split into.
pub const MAX_SHARDS: usize = 100_000;
/// The largest size of a value in a tolerance shard's record: a metric of a
/// corner (mm, deg, their ratios) beyond it is not a computed one.
pub const MAX_RECORD_VALUE: f64 = 1e9;

/// Which slice of the items a job runs.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub struct ShardPlan {
    /// K, 0 ≤ K < N.
    pub shard: usize,
    /// N.
    pub shards: usize,
}

impl ShardPlan {
    /// Parses `K/N`; `flag` names the option in messages.
    pub fn parse(s: &str, flag: &str) -> Result<ShardPlan, AnalysisError> {
        let bad = || {
            AnalysisError::Input(format!(
                "{flag} {}: expected K/N with 0 ≤ K < N ≤ {MAX_SHARDS}, e.g. 0/4 (shard K runs the cases or samples i with i mod N = K; with a Slurm array use {flag} $SLURM_ARRAY_TASK_ID/$SLURM_ARRAY_TASK_COUNT)",
                crate::conventions::clip(s)
            ))
        };
        let (k, n) = s.split_once('/').ok_or_else(bad)?;
        let (k, n) = (
            k.trim().parse::<usize>().map_err(|_| bad())?,
            n.trim().parse::<usize>().map_err(|_| bad())?,
        );
        ShardPlan::new(k, n).ok_or_else(bad)
    }

    /// Shard `k` of `n`, if 0 ≤ k < n ≤ [`MAX_SHARDS`].
    pub fn new(k: usize, n: usize) -> Option<ShardPlan> {
        (n > 0 && k < n && n <= MAX_SHARDS).then_some(ShardPlan {
            shard: k,
            shards: n,
        })
    }

    /// The item indices of this shard among `total`.
    pub fn indices(&self, total: usize) -> Vec<usize> {
        (self.shard..total).step_by(self.shards).collect()
    }

    /// Whether item `i` belongs to this shard.
    pub fn owns(&self, i: usize) -> bool {
        i % self.shards == self.shard
    }
}

/// FNV-1a of the parts (each followed by a zero byte), hex: the inputs'
/// fingerprint a shard carries.
pub fn fingerprint(parts: &[&str]) -> String {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for p in parts {
        for b in p.bytes().chain([0u8]) {
            h ^= u64::from(b);
            h = h.wrapping_mul(0x0100_0000_01b3);
        }
    }
    format!("{h:016x}")
}

/// Checks that the shards `plans[i]` (named `labels[i]`) of one run are
/// each of 0..n exactly once.
/// The plans the shards say they ran: (K, N) each.
pub(crate) fn plans_of(kn: impl Iterator<Item = (usize, usize)>) -> Vec<ShardPlan> {
    kn.map(|(shard, shards)| ShardPlan { shard, shards })
        .collect()
}

pub fn check_cover(labels: &[String], plans: &[ShardPlan], n: usize) -> Result<(), AnalysisError> {
    if !(1..=MAX_SHARDS).contains(&n) {
        return Err(AnalysisError::Input(format!(
            "{}: shard.json says {} shards: expected 1 to {MAX_SHARDS} (a shard edited by hand?); run the shard again",
            labels.first().map(String::as_str).unwrap_or("merge"),
            n
        )));
    }
    let mut seen = vec![false; n];
    for (label, p) in labels.iter().zip(plans) {
        if p.shards != n {
            return Err(AnalysisError::Input(format!(
                "{label}: this shard is one of {} shards, not {n}: it belongs to another run",
                p.shards
            )));
        }
        match seen.get_mut(p.shard) {
            None => {
                return Err(AnalysisError::Input(format!(
                    "{label}: shard {} is not one of 0..{n}",
                    p.shard
                )))
            }
            Some(s) if *s => {
                return Err(AnalysisError::Input(format!(
                    "{label}: shard {}/{n} is given twice",
                    p.shard
                )))
            }
            Some(s) => *s = true,
        }
    }
    match seen.iter().position(|s| !s) {
        Some(k) => Err(AnalysisError::Input(format!(
            "merge: shard {k}/{n} is missing"
        ))),
        None => Ok(()),
    }
}

/// `shard.json` of a bound-study shard.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StudyShardInfo {
    /// "study".
    pub kind: String,
    /// The bound-study file, absolute.
    pub file: PathBuf,
    /// Of the bound-study, study and geometry files' text.
    pub fingerprint: String,
    pub cases: usize,
    pub shard: usize,
    pub shards: usize,
    /// The shard's own run.
    #[serde(default)]
    pub wall_time_s: f64,
    #[serde(default)]
    pub threads: usize,
}

/// One case of a shard's `cases.json` (a number that is not finite is null).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StudyShardCase {
    pub index: usize,
    pub status: String,
    pub objective_baseline: Option<f64>,
    pub objective_optimum: Option<f64>,
    pub constraints: Vec<Option<f64>>,
    pub active_bounds: Vec<String>,
    pub largest_move: Option<f64>,
    pub iterations: usize,
    pub evaluations: usize,
    pub optimum: Vec<(String, f64)>,
}

/// A bound-study shard's contents.
#[derive(Debug, Clone, PartialEq)]
pub struct StudyShard {
    pub info: StudyShardInfo,
    pub cases: Vec<StudyShardCase>,
}

fn some(v: f64) -> Option<f64> {
    v.is_finite().then_some(v)
}

impl StudyShard {
    /// The shard of `plan` holding `outcomes`; its file and fingerprint are
    /// the caller's to fill ([`StudyShard::of_inputs`]).
    pub fn of(
        bs: &BoundStudy,
        plan: ShardPlan,
        outcomes: &[CaseOutcome],
        wall_time_s: f64,
        threads: usize,
    ) -> StudyShard {
        StudyShard {
            info: StudyShardInfo {
                kind: "study".into(),
                file: PathBuf::new(),
                fingerprint: String::new(),
                cases: bs.cases.len(),
                shard: plan.shard,
                shards: plan.shards,
                wall_time_s,
                threads,
            },
            cases: outcomes
                .iter()
                .map(|o| StudyShardCase {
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
                        .variables
                        .iter()
                        .cloned()
                        .zip(o.optimum.iter().copied())
                        .collect(),
                })
                .collect(),
        }
    }

    /// The shard with the bound-study file it ran and its inputs' fingerprint.
    pub fn of_inputs(mut self, file: PathBuf, fingerprint: String) -> StudyShard {
        self.info.file = file;
        self.info.fingerprint = fingerprint;
        self
    }
}

/// `shard.json` of a tolerance shard.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ToleranceShardInfo {
    /// The geometry and tolerance files, absolute.
    pub geometry: PathBuf,
    pub tolerances: PathBuf,
    /// Of the two input files' text and the sample count.
    pub fingerprint: String,
    pub samples: usize,
    pub seed: u64,
    pub shard: usize,
    pub shards: usize,
    pub record_len: usize,
}

/// A tolerance shard's contents: its samples' records by index.
#[derive(Debug, Clone, PartialEq)]
pub struct ToleranceShard {
    pub info: ToleranceShardInfo,
    pub records: Vec<(u64, Vec<f64>)>,
}

/// Puts tolerance shards back together: every sample's record in order.
/// `expected` is the run's own description (its fingerprint, counts and
/// seed as the inputs are now).
pub fn merge_tolerance(
    expected: &ToleranceShardInfo,
    labels: &[String],
    shards: &[ToleranceShard],
) -> Result<Vec<Vec<f64>>, AnalysisError> {
    let Some(first) = shards.first() else {
        return Err(AnalysisError::Input(
            "merge: give the shard folders to merge".into(),
        ));
    };
    let n = first.info.shards;
    for (label, s) in labels.iter().zip(shards) {
        let i = &s.info;
        if i.fingerprint != expected.fingerprint
            || i.samples != expected.samples
            || i.seed != expected.seed
            || i.record_len != expected.record_len
        {
            return Err(AnalysisError::Input(format!(
                "{label}: this shard belongs to another run (its inputs, sample count or seed differ from {}, or the input files changed since)",
                labels[0]
            )));
        }
    }
    let plans = plans_of(shards.iter().map(|s| (s.info.shard, s.info.shards)));
    check_cover(labels, &plans, n)?;
    let mut records: Vec<Option<Vec<f64>>> = vec![None; expected.samples];
    for ((label, s), plan) in labels.iter().zip(shards).zip(&plans) {
        for (i, r) in &s.records {
            let bad = |why: String| AnalysisError::Input(format!("{label}: sample {i}: {why}"));
            let idx = usize::try_from(*i).map_err(|_| bad("not an index".into()))?;
            if !plan.owns(idx) {
                return Err(bad(format!(
                    "it belongs to shard {} of {n}, not to this shard {} (a shard edited by hand?)",
                    idx % n,
                    plan.shard
                )));
            }
            if r.len() != expected.record_len {
                return Err(bad(format!(
                    "{} values, expected {}",
                    r.len(),
                    expected.record_len
                )));
            }
            if let Some(v) = r.iter().find(|v| !(v.abs() <= MAX_RECORD_VALUE)) {
                return Err(bad(format!(
                    "the value {} is not a value a sample can have (finite, at most {MAX_RECORD_VALUE:e} in size: mm, deg and their ratios; a shard edited by hand?); run the shard again",
                    crate::conventions::short(*v)
                )));
            }
            let slot = records
                .get_mut(idx)
                .ok_or_else(|| bad(format!("beyond the {} samples", expected.samples)))?;
            if slot.is_some() {
                return Err(bad("given twice".into()));
            }
            *slot = Some(r.clone());
        }
    }
    let records: Option<Vec<Vec<f64>>> = records.into_iter().collect();
    records.ok_or_else(|| {
        AnalysisError::Input("merge: some samples are missing from the shards' samples".into())
    })
}

/// `samples.csv` of a shard: sample index, then every record value at
/// full precision (shortest round-trip form).
pub fn samples_csv(records: &[(u64, Vec<f64>)]) -> Vec<u8> {
    let mut s = String::from("sample,values\n");
    for (i, r) in records {
        s.push_str(&i.to_string());
        for v in r {
            s.push(',');
            s.push_str(&format!("{v:?}"));
        }
        s.push('\n');
    }
    s.into_bytes()
}

/// Reads `samples.csv` back: (index, record) rows, or the line that is wrong.
pub fn parse_samples(text: &str, width: usize) -> Result<Vec<(u64, Vec<f64>)>, String> {
    let mut out = Vec::new();
    for (n, line) in text.lines().enumerate().skip(1) {
        let mut it = line.split(',');
        let i = it
            .next()
            .and_then(|v| v.parse::<u64>().ok())
            .ok_or_else(|| format!("line {}: expected a sample index", n + 1))?;
        let r: Result<Vec<f64>, _> = it.map(|v| v.parse::<f64>()).collect();
        let r = r.map_err(|e| format!("line {}: {e}", n + 1))?;
        if r.len() != width {
            return Err(format!(
                "line {}: {} values, expected {width}",
                n + 1,
                r.len()
            ));
        }
        out.push((i, r));
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_plan_owns_every_nth_item() {
        let p = ShardPlan::parse("1/3", "--shard").expect("valid");
        assert_eq!(p.indices(8), vec![1, 4, 7]);
        assert!(p.owns(7) && !p.owns(6));
        for bad in ["3/3", "1", "a/2", "0/0", "0/100001", "-1/2"] {
            assert!(ShardPlan::parse(bad, "--shard").is_err(), "{bad}");
        }
    }

    #[test]
    fn the_cover_names_a_missing_or_repeated_shard() {
        let l = |n: usize| (0..n).map(|i| format!("s{i}")).collect::<Vec<_>>();
        let p = |k| ShardPlan {
            shard: k,
            shards: 3,
        };
        assert!(check_cover(&l(3), &[p(0), p(1), p(2)], 3).is_ok());
        let e = check_cover(&l(2), &[p(0), p(2)], 3)
            .unwrap_err()
            .to_string();
        assert!(e.contains("shard 1/3 is missing"), "{e}");
        let e = check_cover(&l(3), &[p(0), p(0), p(1)], 3)
            .unwrap_err()
            .to_string();
        assert!(e.contains("given twice"), "{e}");
    }
}
