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

use super::geometry_file::{check_name, parse_toml, read_text};
use super::{load_study, ConfigError};
use crate::geometry::{Coordinate, PointId};
use crate::optimise::study::SolverMethod;
use crate::study::{BoundStudy, CaseKind};
use serde::Deserialize;
use std::path::Path;

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawBoundStudy {
    study: String,
    name: String,
    solver: Option<String>,
    boxes: Option<RawBoxes>,
    subsets: Option<RawSubsets>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawBoxes {
    sizes: Option<Vec<f64>>,
    range: Option<Vec<f64>>,
    step: Option<f64>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawSubsets {
    candidates: Option<Vec<String>>,
    sizes: Option<Vec<i64>>,
    list: Option<Vec<Vec<String>>>,
    bounds: Vec<f64>,
}

/// Largest number of cases a bound study may hold.
pub const MAX_CASES: usize = 10_000;

fn coordinate(path: &Path, key: &str, s: &str) -> Result<Coordinate, ConfigError> {
    let c: Coordinate = s
        .parse()
        .map_err(|e: String| ConfigError::invalid(path, key, s, e))?;
    if c.point == PointId::B0 {
        return Err(ConfigError::invalid(
            path,
            key,
            s,
            "B0 (the wheel centre) cannot be a design variable; valid: A1..A5, B1..B5",
        ));
    }
    Ok(c)
}

/// Every k-subset of `items`, in lexicographic order.
fn combinations(items: &[Coordinate], k: usize) -> Vec<Vec<Coordinate>> {
    if k == 0 {
        return vec![Vec::new()];
    }
    let mut out = Vec::new();
    for i in 0..items.len() {
        for mut rest in combinations(&items[i + 1..], k - 1) {
            rest.insert(0, items[i]);
            out.push(rest);
        }
    }
    out
}

/// Reads and validates a bound-study file and the study it repeats.
pub fn load_bound_study(path: &Path) -> Result<BoundStudy, ConfigError> {
    let text = read_text(path)?;
    let raw: RawBoundStudy = parse_toml(&text, path)?;
    check_name(path, &raw.name)?;
    let mut base = load_study(&path.parent().unwrap_or(Path::new(".")).join(&raw.study))?;
    match raw.solver.as_deref() {
        None => {}
        Some("lbfgs") => base.solver.method = SolverMethod::Lbfgs,
        Some("qp") => base.solver.method = SolverMethod::Qp,
        Some(other) => {
            return Err(ConfigError::invalid(
                path,
                "solver",
                other,
                "expected \"lbfgs\" or \"qp\" (overrides the study's [solver] method)",
            ))
        }
    }
    let mut cases = Vec::new();
    if let Some(b) = &raw.boxes {
        let mut sizes = b.sizes.clone().unwrap_or_default();
        match (&b.range, b.step) {
            (Some(r), step) => {
                let step = step.unwrap_or(1.0);
                if r.len() != 2 || !r.iter().all(|v| v.is_finite()) || r[0] <= 0.0 || r[0] > r[1] {
                    return Err(ConfigError::invalid(
                        path,
                        "boxes.range",
                        r,
                        "expected [smallest, largest] half-widths in mm, 0 < smallest ≤ largest",
                    ));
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
        for s in &sizes {
            if !(s.is_finite() && *s > 0.0) {
                return Err(ConfigError::invalid(
                    path,
                    "boxes.sizes",
                    &sizes,
                    "every half-width must be a finite number > 0 mm",
                ));
            }
            cases.push(CaseKind::Box { half_width: *s });
        }
    }
    if let Some(s) = &raw.subsets {
        let b = &s.bounds;
        if b.len() != 2
            || !b.iter().all(|v| v.is_finite())
            || b[0] >= b[1]
            || b[0] > 0.0
            || b[1] < 0.0
        {
            return Err(ConfigError::invalid(path, "subsets.bounds", b, "expected [lower, upper] in mm relative to the baseline, lower < upper, containing 0"));
        }
        let mut cands = Vec::new();
        for (i, c) in s.candidates.iter().flatten().enumerate() {
            let c = coordinate(path, &format!("subsets.candidates[{i}]"), c)?;
            if cands.contains(&c) {
                return Err(ConfigError::invalid(
                    path,
                    format!("subsets.candidates[{i}]"),
                    c.to_string(),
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
            for sub in combinations(&cands, *k as usize) {
                cases.push(CaseKind::Subset {
                    coordinates: sub,
                    lower: b[0],
                    upper: b[1],
                });
            }
        }
        for (i, l) in s.list.iter().flatten().enumerate() {
            let mut sub = Vec::new();
            for (k, c) in l.iter().enumerate() {
                let c = coordinate(path, &format!("subsets.list[{i}][{k}]"), c)?;
                if sub.contains(&c) {
                    return Err(ConfigError::invalid(
                        path,
                        format!("subsets.list[{i}]"),
                        l,
                        "a subset names each coordinate once",
                    ));
                }
                sub.push(c);
            }
            if sub.is_empty() {
                return Err(ConfigError::invalid(
                    path,
                    format!("subsets.list[{i}]"),
                    l,
                    "a subset needs at least one coordinate",
                ));
            }
            cases.push(CaseKind::Subset {
                coordinates: sub,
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
        return Err(ConfigError::invalid(
            path,
            "cases",
            cases.len(),
            format!("at most {MAX_CASES} cases"),
        ));
    }
    Ok(BoundStudy {
        name: raw.name,
        path: path.to_path_buf(),
        base,
        cases,
    })
}
