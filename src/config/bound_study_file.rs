//! The bound-study file (TOML) of `hpopt study`, validated into a
//! [`BoundStudy`].
//!
//! ```toml
//! study = "min_camber.toml"      # the optimisation repeated for every case
//! name = "bound_study"           # results go to results/<name>/
//! solver = "qp"                  # optional: overrides the study's [solver] method
//! [boxes]                        # every variable of the study within ±size mm
//! sizes = [1.0, 2.0, 5.0]        # or range = [1.0, 20.0] and step = 1.0
//! [subsets]                      # subsets of candidates, each case its own variables
//! candidates = ["A1.z", "B1.z", "A5.z", "B5.z"]
//! sizes = [1, 2]                 # every single and every pair
//! list = [["A5.z", "B5.z"]]      # and/or explicit subsets
//! bounds = [-10.0, 10.0]         # mm, relative to the baseline
//! ```

use super::study_file::{geometry_path, load_study, StudyFile};
use super::text::{check_name, parse_toml, read_text};
use super::ConfigError;
use crate::geometry::Coordinate;
use crate::optimise::SolverMethod;
use crate::study::{binomial, combinations, BoundStudy, Candidate, CaseKind};
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct RawBoundStudy {
    pub study: String,
    pub name: String,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub solver: Option<String>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub boxes: Option<RawBoxes>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub subsets: Option<RawSubsets>,
}

#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct RawBoxes {
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub sizes: Option<Vec<f64>>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub range: Option<Vec<f64>>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub step: Option<f64>,
}

#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct RawSubsets {
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub candidates: Option<Vec<RawCandidate>>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub sizes: Option<Vec<i64>>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub list: Option<Vec<Vec<RawCandidate>>>,
    pub bounds: Vec<f64>,
}

/// A candidate: a coordinate `"A5.z"`, or an adjuster as a study
/// variable's table gives it: `{ adjust = "toe link" }`, `{ shim =
/// ["uca_front", "uca_rear"], direction = [0, 1, 0], name = "camber plate" }`.
#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(untagged)]
pub enum RawCandidate {
    Coordinate(String),
    Adjuster(RawAdjusterCandidate),
}

#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct RawAdjusterCandidate {
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub adjust: Option<String>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub shim: Option<Vec<String>>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub direction: Option<Vec<f64>>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub name: Option<String>,
}

/// Largest number of cases a bound study may hold.
pub const MAX_CASES: usize = 10_000;

/// A validated bound-study file.
#[derive(Debug, Clone)]
pub struct BoundStudyFile {
    pub path: PathBuf,
    pub study_file: StudyFile,
    pub bound_study: BoundStudy,
}

/// The candidate at `key`: a movable coordinate or an adjuster of the
/// study's geometry.
fn candidate(
    path: &Path,
    sf: &StudyFile,
    key: &str,
    c: &RawCandidate,
) -> Result<Candidate, ConfigError> {
    match c {
        RawCandidate::Coordinate(s) => Ok(Candidate::Coordinate(coordinate(path, sf, key, s)?)),
        RawCandidate::Adjuster(a) => {
            let v = super::study_file::RawVariable {
                point: None,
                adjust: a.adjust.clone(),
                shim: a.shim.clone(),
                direction: a.direction.clone(),
                name: a.name.clone(),
                bounds: Vec::new(),
                tied: Vec::new(),
            };
            match super::study_file::variable_target(path, key, &v, &sf.study.geometry, &[])? {
                Ok(c) => Ok(Candidate::Coordinate(c)),
                Err(a) => Ok(Candidate::Adjuster(a)),
            }
        }
    }
}

/// A candidate as the file names it (in messages).
fn candidate_name(sf: &StudyFile, c: &Candidate) -> String {
    match c {
        Candidate::Coordinate(c) => sf.study.geometry.coordinate_name(*c),
        Candidate::Adjuster(a) => a.label(),
    }
}

fn coordinate(path: &Path, sf: &StudyFile, key: &str, s: &str) -> Result<Coordinate, ConfigError> {
    let geo = &sf.study.geometry;
    let c = geo
        .parse_coordinate(s)
        .map_err(|e| ConfigError::invalid(path, key, s, e))?;
    if let Some(why) = geo.immovable_reason(c) {
        return Err(ConfigError::invalid(path, key, s, why));
    }
    Ok(c)
}

fn same_candidate(a: &Candidate, b: &Candidate) -> bool {
    match (a, b) {
        (Candidate::Coordinate(a), Candidate::Coordinate(b)) => a == b,
        (Candidate::Adjuster(a), Candidate::Adjuster(b)) => a.same_as(b),
        _ => false,
    }
}

fn too_many(path: &Path, key: &str, n: u64) -> ConfigError {
    ConfigError::invalid(
        path,
        key,
        n,
        format!("the study would have {n} cases; at most {MAX_CASES}"),
    )
}

/// Reads and validates a bound-study file and the study it repeats (an
/// hpopt geometry; [`crate::load::bound_study`] also takes a study whose
/// geometry is a foreign file).
pub fn load_bound_study(path: &Path) -> Result<BoundStudyFile, ConfigError> {
    let raw = read_raw_bound_study(path)?;
    let sf = load_study(&geometry_path(path, &raw.study))
        .map_err(|e| super::study_file::named_by(path, "study", &raw.study, e))?;
    bound_study_from_parts(raw, path, sf)
}

/// Reads a bound-study file's raw form (its name checked).
pub fn read_raw_bound_study(path: &Path) -> Result<RawBoundStudy, ConfigError> {
    let raw: RawBoundStudy = parse_toml(&read_text(path)?, path)?;
    check_name(path, &raw.name)?;
    Ok(raw)
}

/// Validates a raw bound study over the study it repeats, loaded.
pub fn bound_study_from_parts(
    raw: RawBoundStudy,
    path: &Path,
    mut sf: StudyFile,
) -> Result<BoundStudyFile, ConfigError> {
    if let Some(m) = &raw.solver {
        sf.study.solver.method = SolverMethod::parse(m).ok_or_else(|| {
            ConfigError::invalid(
                path,
                "solver",
                m,
                "expected \"auto\", \"lbfgs\" or \"qp\" (overrides the study's [solver] method)",
            )
        })?;
    }
    let mut cases = Vec::new();
    if let Some(b) = &raw.boxes {
        let mut sizes = b.sizes.clone().unwrap_or_default();
        match (&b.range, b.step) {
            (Some(r), step) => {
                let step = step.unwrap_or(1.0);
                if r.len() != 2
                    || !r.iter().all(|v| v.is_finite() && *v <= 1000.0)
                    || r[0] <= 0.0
                    || r[0] > r[1]
                {
                    return Err(ConfigError::invalid(path, "boxes.range", r, "expected [smallest, largest] half-widths in mm, 0 < smallest ≤ largest ≤ 1000"));
                }
                if !(step.is_finite() && step > 0.0) || (r[1] - r[0]) / step > MAX_CASES as f64 {
                    return Err(ConfigError::invalid(
                        path,
                        "boxes.step",
                        step,
                        format!("expected a step > 0 mm giving at most {MAX_CASES} boxes"),
                    ));
                }
                let n = ((r[1] - r[0]) / step + 1e-9).floor() as usize;
                sizes.extend((0..=n).map(|i| r[0] + step * i as f64));
            }
            (None, Some(s)) => {
                return Err(ConfigError::invalid(
                    path,
                    "boxes.step",
                    s,
                    "applies only with `boxes.range`",
                ))
            }
            (None, None) => {}
        }
        if sizes.is_empty() {
            return Err(ConfigError::invalid(
                path,
                "boxes",
                "{}",
                "give `sizes` or `range` (half-widths in mm)",
            ));
        }
        if sizes.len() > MAX_CASES {
            return Err(too_many(path, "boxes.sizes", sizes.len() as u64));
        }
        for s in &sizes {
            if !(s.is_finite() && *s > 0.0 && *s <= 1000.0) {
                return Err(ConfigError::invalid(
                    path,
                    "boxes.sizes",
                    &sizes,
                    "every half-width must be a finite number in (0, 1000] mm",
                ));
            }
            cases.push(CaseKind::Box { half_width: *s });
        }
    }
    if let Some(s) = &raw.subsets {
        let b = &s.bounds;
        if b.len() != 2
            || !b.iter().all(|v| v.is_finite() && v.abs() <= 1000.0)
            || b[0] >= b[1]
            || b[0] > 0.0
            || b[1] < 0.0
        {
            return Err(ConfigError::invalid(path, "subsets.bounds", b, "expected [lower, upper] in mm relative to the baseline, lower < upper, containing 0, within ±1000"));
        }
        let mut cands = Vec::new();
        for (i, c) in s.candidates.iter().flatten().enumerate() {
            let key = format!("subsets.candidates[{i}]");
            let c = candidate(path, &sf, &key, c)?;
            if cands.iter().any(|d| same_candidate(d, &c)) {
                return Err(ConfigError::invalid(
                    path,
                    key,
                    candidate_name(&sf, &c),
                    "each candidate may appear once",
                ));
            }
            cands.push(c);
        }
        for k in s.sizes.iter().flatten() {
            if *k < 1 || *k as usize > cands.len() {
                return Err(ConfigError::invalid(
                    path,
                    "subsets.sizes",
                    *k,
                    format!(
                        "expected subset sizes from 1 to the number of candidates ({})",
                        cands.len()
                    ),
                ));
            }
            let count = binomial(cands.len(), *k as usize);
            if count.saturating_add(cases.len() as u64) > MAX_CASES as u64 {
                return Err(too_many(
                    path,
                    "subsets.sizes",
                    count.saturating_add(cases.len() as u64),
                ));
            }
            let picks: Vec<usize> = (0..cands.len()).collect();
            for sub in combinations(&picks, *k as usize) {
                cases.push(CaseKind::Subset {
                    candidates: sub.iter().map(|&i| cands[i].clone()).collect(),
                    lower: b[0],
                    upper: b[1],
                });
            }
        }
        for (i, l) in s.list.iter().flatten().enumerate() {
            let mut sub = Vec::new();
            for (k, c) in l.iter().enumerate() {
                let c = candidate(path, &sf, &format!("subsets.list[{i}][{k}]"), c)?;
                if sub.iter().any(|d| same_candidate(d, &c)) {
                    return Err(ConfigError::invalid(
                        path,
                        format!("subsets.list[{i}]"),
                        candidate_name(&sf, &c),
                        "a subset names each candidate once",
                    ));
                }
                sub.push(c);
            }
            if sub.is_empty() {
                return Err(ConfigError::invalid(
                    path,
                    format!("subsets.list[{i}]"),
                    l,
                    "a subset needs at least one candidate",
                ));
            }
            cases.push(CaseKind::Subset {
                candidates: sub,
                lower: b[0],
                upper: b[1],
            });
        }
    }
    if cases.is_empty() {
        return Err(ConfigError::invalid(
            path,
            "boxes / subsets",
            "none",
            "a bound study needs a [boxes] table, a [subsets] table, or both",
        ));
    }
    if cases.len() > MAX_CASES {
        return Err(too_many(path, "cases", cases.len() as u64));
    }
    let bound_study = BoundStudy {
        name: raw.name,
        base: sf.study.clone(),
        cases,
    };
    Ok(BoundStudyFile {
        path: path.to_path_buf(),
        study_file: sf,
        bound_study,
    })
}
