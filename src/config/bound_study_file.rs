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
//!
//! `study` may name a K&C study file (`kc = …`): its cases repeat the K&C
//! optimisation. Its candidates are coordinates and bushing or compliant-link
//! rates, `{ rate = "lower arm bushing.rotational_y" }`, each within
//! `[subsets] factor = [lower, upper]` of its baseline rate; a box widens its
//! point variables and keeps its rates' factor bounds.

use super::study_file::{geometry_path, load_study, StudyFile};
use super::text::{check_name, parse_toml, read_text};
use super::{ConfigError, KcStudyFile};
use crate::compliance::Compliant;
use crate::geometry::{Coordinate, Geometry};
use crate::optimise::kc_study::{rate_variable, KcStudy};
use crate::optimise::SolverMethod;
use crate::study::{binomial, combinations, Base, BoundStudy, Candidate, CaseKind};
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
    /// mm from the baseline, for coordinates and adjusters (a K&C study's
    /// subsets of rates only may leave it out).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub bounds: Vec<f64>,
    /// A K&C bound study's rate candidates: [lower, upper] factor on the
    /// baseline rate.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub factor: Option<Vec<f64>>,
}

/// A candidate: a coordinate `"A5.z"`, an adjuster as a study variable's
/// table gives it: `{ adjust = "toe link" }`, `{ shim = ["uca_front",
/// "uca_rear"], direction = [0, 1, 0], name = "camber plate" }`, or in a
/// K&C bound study a rate: `{ rate = "lower arm bushing.rotational_y" }`.
#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(untagged)]
pub enum RawCandidate {
    Coordinate(String),
    Table(RawTableCandidate),
}

#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct RawTableCandidate {
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub rate: Option<String>,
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
    /// The study (or K&C study) file it repeats.
    pub study_path: PathBuf,
    /// Every file that study reads, its own first.
    pub study_inputs: Vec<PathBuf>,
    pub bound_study: BoundStudy,
}

impl BoundStudyFile {
    /// Every file read: the study's, then this file (no output may replace
    /// one).
    pub fn inputs(&self) -> Vec<PathBuf> {
        let mut v = self.study_inputs.clone();
        v.push(self.path.clone());
        v
    }
}

/// What candidates are parsed against: the study's geometry and, for a
/// K&C study, its compliant model and the rate candidates' factor bounds.
struct Context<'a> {
    geometry: &'a Geometry,
    kc: Option<(&'a KcStudy, Compliant)>,
    factor: Option<[f64; 2]>,
}

/// The candidate at `key`: a movable coordinate, an adjuster of the
/// study's geometry, or a K&C study's rate.
fn candidate(
    path: &Path,
    cx: &Context,
    key: &str,
    c: &RawCandidate,
) -> Result<Candidate, ConfigError> {
    match c {
        RawCandidate::Coordinate(s) => {
            if let Some((k, _)) = &cx.kc {
                if k.kinematic.is_none() {
                    return Err(ConfigError::invalid(path, key, s, "the K&C study moves no points (it has no [[variables]]), so a case has no kinematic sweep to hold them; add a point variable to the K&C study, or use rate candidates `{ rate = \"…\" }`"));
                }
            }
            Ok(Candidate::Coordinate(coordinate(
                path,
                cx.geometry,
                key,
                s,
            )?))
        }
        RawCandidate::Table(a) if a.rate.is_some() => {
            let n = a.rate.as_deref().unwrap_or_default();
            let Some((k, model)) = &cx.kc else {
                return Err(ConfigError::invalid(path, format!("{key}.rate"), n, "a rate candidate needs a K&C study (`study = ` a file with `kc = …`); this study has no bushings"));
            };
            if a.adjust.is_some() || a.shim.is_some() || a.direction.is_some() || a.name.is_some() {
                return Err(ConfigError::invalid(
                    path,
                    key,
                    n,
                    "a rate candidate is `{ rate = \"NAME\" }` alone",
                ));
            }
            let Some([lo, hi]) = cx.factor else {
                return Err(ConfigError::invalid(path, "subsets.factor", "missing", "rate candidates need `factor = [lower, upper]` in [subsets]: the factor on the baseline rate, 0 < lower <= 1 <= upper <= 1000"));
            };
            rate_variable(model, &k.spec, n, lo, hi)
                .map(Candidate::Rate)
                .map_err(|why| ConfigError::invalid(path, format!("{key}.rate"), n, why))
        }
        RawCandidate::Table(a) => {
            if cx.kc.is_some() {
                return Err(ConfigError::invalid(path, key, a.adjust.clone().or(a.name.clone()).unwrap_or_else(|| "an adjuster".into()), "a K&C study moves points and rates; an adjuster is a candidate of a bound study over `hpopt run` studies (or set it first with `hpopt relocate --adjust`)"));
            }
            let v = super::study_file::RawVariable {
                point: None,
                adjust: a.adjust.clone(),
                shim: a.shim.clone(),
                direction: a.direction.clone(),
                name: a.name.clone(),
                bounds: Vec::new(),
                tied: Vec::new(),
            };
            match super::study_file::variable_target(path, key, &v, cx.geometry, &[])? {
                Ok(c) => Ok(Candidate::Coordinate(c)),
                Err(a) => Ok(Candidate::Adjuster(a)),
            }
        }
    }
}

/// A candidate as the file names it (in messages).
fn candidate_name(geo: &Geometry, c: &Candidate) -> String {
    match c {
        Candidate::Coordinate(c) => geo.coordinate_name(*c),
        Candidate::Adjuster(a) => a.label(),
        Candidate::Rate(r) => r.name.clone(),
    }
}

fn coordinate(path: &Path, geo: &Geometry, key: &str, s: &str) -> Result<Coordinate, ConfigError> {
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
        (Candidate::Rate(a), Candidate::Rate(b)) => a.rate == b.rate,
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
    if let Some(m) = solver(path, &raw)? {
        sf.study.solver.method = m;
    }
    let cx = Context {
        geometry: &sf.study.geometry,
        kc: None,
        factor: None,
    };
    if let Some(f) = raw.subsets.as_ref().and_then(|s| s.factor.as_ref()) {
        return Err(ConfigError::invalid(path, "subsets.factor", f, "a factor bounds rate candidates, which only a K&C study has (`study = ` a file with `kc = …`); remove it"));
    }
    let cases = cases(&raw, path, &cx)?;
    Ok(BoundStudyFile {
        path: path.to_path_buf(),
        study_path: sf.path.clone(),
        study_inputs: sf.inputs(),
        bound_study: BoundStudy {
            name: raw.name,
            base: Base::Kinematic(Box::new(sf.study)),
            cases,
        },
    })
}

/// Validates a raw bound study over the K&C study it repeats, loaded;
/// `study_inputs` are every file that study reads, its own first.
pub fn kc_bound_study_from_parts(
    raw: RawBoundStudy,
    path: &Path,
    mut kf: KcStudyFile,
    study_inputs: Vec<PathBuf>,
) -> Result<BoundStudyFile, ConfigError> {
    if let Some(m) = solver(path, &raw)? {
        kf.study.solver.method = m;
    }
    let factor = match raw.subsets.as_ref().and_then(|s| s.factor.as_ref()) {
        None => None,
        Some(f) => {
            if f.len() != 2
                || !f.iter().all(|v| v.is_finite())
                || !(f[0] > 0.0 && f[0] <= 1.0 && f[1] >= 1.0 && f[1] <= 1e3)
            {
                return Err(ConfigError::invalid(path, "subsets.factor", f, "expected [lower, upper], a factor on the baseline rate with 0 < lower <= 1 <= upper <= 1000"));
            }
            Some([f[0], f[1]])
        }
    };
    if let (Some(b), None) = (&raw.boxes, &kf.study.kinematic) {
        return Err(ConfigError::invalid(path, "boxes", b.sizes.clone().unwrap_or_default(), "the K&C study moves no points (it has no [[variables]]), and a box widens the point variables; use [subsets] of rates, or add point variables to the K&C study"));
    }
    let model = Compliant::new(&kf.study.geometry, &kf.study.spec)
        .map_err(|e| ConfigError::invalid(&kf.path, "kc", kf.raw.kc.clone(), e.to_string()))?;
    let cx = Context {
        geometry: &kf.study.geometry,
        kc: Some((&kf.study, model)),
        factor,
    };
    let cases = cases(&raw, path, &cx)?;
    if factor.is_some()
        && !cases.iter().any(|c| {
            matches!(c, CaseKind::Subset { candidates, .. } if candidates.iter().any(|c| matches!(c, Candidate::Rate(_))))
        })
    {
        return Err(ConfigError::invalid(path, "subsets.factor", raw.subsets.as_ref().and_then(|s| s.factor.clone()).unwrap_or_default(), "no candidate is a rate (`{ rate = \"…\" }`), so nothing reads the factor; remove it or add rate candidates"));
    }
    Ok(BoundStudyFile {
        path: path.to_path_buf(),
        study_path: kf.path.clone(),
        study_inputs,
        bound_study: BoundStudy {
            name: raw.name,
            base: Base::Kc(Box::new(kf.study)),
            cases,
        },
    })
}

/// The `solver` override of the study's [solver] method.
fn solver(path: &Path, raw: &RawBoundStudy) -> Result<Option<SolverMethod>, ConfigError> {
    raw.solver
        .as_ref()
        .map(|m| {
            SolverMethod::parse(m).ok_or_else(|| {
                ConfigError::invalid(
                    path,
                    "solver",
                    m,
                    "expected \"auto\", \"lbfgs\" or \"qp\" (overrides the study's [solver] method)",
                )
            })
        })
        .transpose()
}

/// The cases of [boxes] and [subsets].
fn cases(raw: &RawBoundStudy, path: &Path, cx: &Context) -> Result<Vec<CaseKind>, ConfigError> {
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
        // Bounds in mm hold the coordinates and adjusters; a K&C subset of
        // rates only may leave them out (its factors are `factor`).
        let b = &s.bounds;
        if !b.is_empty()
            && (b.len() != 2
                || !b.iter().all(|v| v.is_finite() && v.abs() <= 1000.0)
                || b[0] >= b[1]
                || b[0] > 0.0
                || b[1] < 0.0)
        {
            return Err(ConfigError::invalid(path, "subsets.bounds", b, "expected [lower, upper] in mm relative to the baseline, lower < upper, containing 0, within ±1000"));
        }
        let b = if b.is_empty() {
            vec![0.0, 0.0]
        } else {
            b.clone()
        };
        let mut cands = Vec::new();
        for (i, c) in s.candidates.iter().flatten().enumerate() {
            let key = format!("subsets.candidates[{i}]");
            let c = candidate(path, cx, &key, c)?;
            if cands.iter().any(|d| same_candidate(d, &c)) {
                return Err(ConfigError::invalid(
                    path,
                    key,
                    candidate_name(cx.geometry, &c),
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
                let c = candidate(path, cx, &format!("subsets.list[{i}][{k}]"), c)?;
                if sub.iter().any(|d| same_candidate(d, &c)) {
                    return Err(ConfigError::invalid(
                        path,
                        format!("subsets.list[{i}]"),
                        candidate_name(cx.geometry, &c),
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
    let lengths = cases.iter().any(|c| {
        matches!(c, CaseKind::Subset { candidates, .. } if candidates.iter().any(|c| !matches!(c, Candidate::Rate(_))))
    });
    if lengths && raw.subsets.as_ref().is_some_and(|s| s.bounds.is_empty()) {
        return Err(ConfigError::invalid(path, "subsets.bounds", "missing", "expected [lower, upper] in mm relative to the baseline for the coordinate and adjuster candidates, lower < upper, containing 0, within ±1000"));
    }
    Ok(cases)
}
