//! The study file (TOML) of `hpopt run`, validated into a [`Study`].
//!
//! ```toml
//! geometry = "five_link.toml"     # relative to this file
//! name = "min_camber"             # results go to results/<name>/
//! [sweep]                         # optional: overrides the geometry's sweep
//! [objective]  metric = "camber", measure = "rms" | "range" | "gain" | "value"
//! [[variables]] point = "A5.z", bounds = [-5.0, 5.0]   # mm, relative to baseline
//! [[constraints]] metric = "ride_height_change", min = -1.0, max = 1.0
//! [solver] method = "lbfgs" | "qp", max_iterations, max_outer_iterations,
//!          kkt_tolerance, feasibility_tolerance
//! ```

use super::geometry_file::{check_name, parse_toml, read_text, sweep_spec};
use super::raw::RawSweep;
use super::{load_geometry, ConfigError};
use crate::geometry::{Coordinate, PointId};
use crate::optimise::measures::StudyMetric;
use crate::optimise::study::{Constraint, SolverMethod, SolverSettings, Study, Variable};
use serde::Deserialize;
use std::path::Path;

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawStudy {
    geometry: String,
    name: String,
    sweep: Option<RawSweep>,
    objective: RawObjective,
    #[serde(default)]
    variables: Vec<RawVariable>,
    #[serde(default)]
    constraints: Vec<RawConstraint>,
    solver: Option<RawSolver>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawObjective {
    metric: String,
    #[serde(default = "default_measure")]
    measure: String,
}

fn default_measure() -> String {
    "rms".into()
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawVariable {
    point: String,
    bounds: Vec<f64>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawConstraint {
    metric: String,
    min: Option<f64>,
    max: Option<f64>,
}

#[derive(Debug, Deserialize, Default)]
#[serde(deny_unknown_fields)]
struct RawSolver {
    method: Option<String>,
    max_iterations: Option<i64>,
    max_outer_iterations: Option<i64>,
    kkt_tolerance: Option<f64>,
    feasibility_tolerance: Option<f64>,
}

/// Reads and validates a study file (and the geometry it names).
pub fn load_study(path: &Path) -> Result<Study, ConfigError> {
    parse_study(&read_text(path)?, path)
}

fn count(path: &Path, key: &str, v: Option<i64>, default: usize) -> Result<usize, ConfigError> {
    match v {
        None => Ok(default),
        Some(n) if (1..=100_000).contains(&n) => Ok(n as usize),
        Some(n) => Err(ConfigError::invalid(
            path,
            key,
            n,
            "expected a whole number from 1 to 100000",
        )),
    }
}

fn tolerance(path: &Path, key: &str, v: Option<f64>, default: f64) -> Result<f64, ConfigError> {
    match v {
        None => Ok(default),
        Some(t) if t.is_finite() && t > 0.0 && t < 1.0 => Ok(t),
        Some(t) => Err(ConfigError::invalid(
            path,
            key,
            t,
            "expected a finite tolerance in (0, 1)",
        )),
    }
}

/// Validates the text of a study file; `path` names it and anchors the geometry path.
pub fn parse_study(text: &str, path: &Path) -> Result<Study, ConfigError> {
    let raw: RawStudy = parse_toml(text, path)?;
    check_name(path, &raw.name)?;
    let geo_path = path.parent().unwrap_or(Path::new(".")).join(&raw.geometry);
    let gfile = load_geometry(&geo_path)?;
    let (sweep, method) = sweep_spec(
        path,
        &raw.sweep.unwrap_or_default(),
        (gfile.sweep, gfile.method),
    )?;
    if method != crate::config::SweepMethod::Exact {
        return Err(ConfigError::invalid(
            path,
            "sweep.method",
            "velocity",
            "a study uses the exact solve; remove `method`",
        ));
    }
    let objective =
        StudyMetric::objective(&raw.objective.metric, &raw.objective.measure).map_err(|e| {
            ConfigError::invalid(
                path,
                "objective",
                format!(
                    "metric = {:?}, measure = {:?}",
                    raw.objective.metric, raw.objective.measure
                ),
                e,
            )
        })?;
    if raw.variables.is_empty() {
        return Err(ConfigError::invalid(path, "variables", "[]", "a study needs at least one [[variables]] table (point = \"A5.z\", bounds = [-5.0, 5.0])"));
    }
    let geo = &gfile.geometry;
    let mut variables: Vec<Variable> = Vec::with_capacity(raw.variables.len());
    for (i, v) in raw.variables.iter().enumerate() {
        let key = format!("variables[{i}].point");
        let c: Coordinate = v
            .point
            .parse()
            .map_err(|e: String| ConfigError::invalid(path, &key, &v.point, e))?;
        if c.point == PointId::B0 {
            return Err(ConfigError::invalid(path, &key, &v.point, "B0 (the wheel centre) is not a design variable; valid: A1..A5 and B1..B5 with .x, .y or .z"));
        }
        if variables.iter().any(|w| w.coordinate == c) {
            return Err(ConfigError::invalid(
                path,
                &key,
                &v.point,
                "this coordinate is already a variable; each may appear once",
            ));
        }
        let bkey = format!("variables[{i}].bounds");
        let b = &v.bounds;
        if b.len() != 2 || !b.iter().all(|x| x.is_finite()) {
            return Err(ConfigError::invalid(path, &bkey, b, "expected [lower, upper] in mm relative to the baseline coordinate, two finite numbers"));
        }
        if b[0] >= b[1] {
            return Err(ConfigError::invalid(
                path,
                &bkey,
                b,
                "the box is empty or inverted: expected lower < upper",
            ));
        }
        if b[0] > 0.0 || b[1] < 0.0 {
            return Err(ConfigError::invalid(
                path,
                &bkey,
                b,
                "the box must contain the baseline: expected lower ≤ 0 ≤ upper",
            ));
        }
        let base = geo.coordinate(c);
        variables.push(Variable {
            coordinate: c,
            baseline: base,
            lower: base + b[0],
            upper: base + b[1],
        });
    }
    let mut constraints = Vec::with_capacity(raw.constraints.len());
    for (i, c) in raw.constraints.iter().enumerate() {
        let key = format!("constraints[{i}]");
        let metric = StudyMetric::parse(&c.metric)
            .map_err(|e| ConfigError::invalid(path, format!("{key}.metric"), &c.metric, e))?;
        for (k, v) in [("min", c.min), ("max", c.max)] {
            if let Some(v) = v {
                if !v.is_finite() {
                    return Err(ConfigError::invalid(
                        path,
                        format!("{key}.{k}"),
                        v,
                        "expected a finite limit",
                    ));
                }
            }
        }
        match (c.min, c.max) {
            (None, None) => {
                return Err(ConfigError::invalid(
                    path,
                    &key,
                    &c.metric,
                    "a constraint needs `min`, `max` or both",
                ))
            }
            (Some(a), Some(b)) if a > b => {
                return Err(ConfigError::invalid(
                    path,
                    &key,
                    format!("min = {a}, max = {b}"),
                    "the limits are inverted: expected min ≤ max",
                ))
            }
            _ => {}
        }
        constraints.push(Constraint {
            metric,
            min: c.min,
            max: c.max,
        });
    }
    let rs = raw.solver.unwrap_or_default();
    let d = SolverSettings::default();
    let method = match rs.method.as_deref() {
        None | Some("lbfgs") => SolverMethod::Lbfgs,
        Some("qp") => SolverMethod::Qp,
        Some(other) => {
            return Err(ConfigError::invalid(
                path,
                "solver.method",
                other,
                "expected \"lbfgs\" or \"qp\"",
            ))
        }
    };
    let solver = SolverSettings {
        method,
        max_iterations: count(
            path,
            "solver.max_iterations",
            rs.max_iterations,
            d.max_iterations,
        )?,
        max_outer_iterations: count(
            path,
            "solver.max_outer_iterations",
            rs.max_outer_iterations,
            d.max_outer_iterations,
        )?,
        kkt_tolerance: tolerance(
            path,
            "solver.kkt_tolerance",
            rs.kkt_tolerance,
            d.kkt_tolerance,
        )?,
        feasibility_tolerance: tolerance(
            path,
            "solver.feasibility_tolerance",
            rs.feasibility_tolerance,
            d.feasibility_tolerance,
        )?,
    };
    Ok(Study {
        name: raw.name,
        path: path.to_path_buf(),
        geometry_ref: raw.geometry,
        geometry: gfile.geometry,
        sweep,
        objective,
        objective_spec: (raw.objective.metric, raw.objective.measure),
        variables,
        constraints,
        solver,
    })
}
