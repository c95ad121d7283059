//! The study file (TOML) of `hpopt run`, validated into a [`StudyFile`].
//!
//! ```toml
//! geometry = "five_link.toml"     # relative to this file
//! name = "min_camber"             # results go to results/<name>/
//! [sweep]                         # optional: overrides the geometry's sweep
//! [objective]  metric = "camber", measure = "rms" | "range" | "gain" | "abs" | "value"
//! [[variables]] point = "A5.z", bounds = [-5.0, 5.0]   # mm, relative to baseline
//! [[variables]] adjust = "tie rod", bounds = [-2.0, 2.0] # a part's length, mm from as drawn
//! [[variables]] shim = ["uca_front", "uca_rear"], direction = [0, 1, 0], bounds = [-3.0, 3.0]
//! [[constraints]] metric = "ride_height_change", min = -1.0, max = 1.0
//! [[constraints]] metric = "caster", change = [-0.25, 0.25]  # relative to the baseline
//! [solver] method = "auto" | "lbfgs" | "qp", max_iterations, max_outer_iterations,
//!          kkt_tolerance, feasibility_tolerance
//! ```

use super::geometry_file::{sweep_spec, GeometryFile, Sweeps};
use super::raw::RawSweep;
use super::text::{check_name, parse_toml, read_text};
use super::{load_geometry, ConfigError, SweepMethod};
use crate::kinematics::adjust::Adjuster;
use crate::optimise::measures::{
    Articulation, AxleMeasure, LinkLength, PlaneDistance, PointCoordinate, StudyMetric,
    TargetCurve, TargetShape, Term, WeightedSum,
};
use crate::optimise::pareto::ParetoSpec;
use crate::optimise::{
    Constraint, Objective, SolverMethod, SolverSettings, Study, StudyError, Variable,
};
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};
use std::sync::Arc;

#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct RawStudy {
    pub geometry: String,
    pub name: String,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub sweep: Option<RawSweep>,
    pub objective: RawObjective,
    #[serde(default)]
    pub variables: Vec<RawVariable>,
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub constraints: Vec<RawConstraint>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub solver: Option<RawSolver>,
    /// How to import a geometry that is not an hpopt file (`geometry =
    /// "model.sub"`); read by [`crate::load::study`].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub import: Option<RawImport>,
    /// `[pareto]`: a front of the objective against a second measure.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub pareto: Option<RawPareto>,
    /// `robust = { k = 3.0, tolerances = "tolerances.toml" }`: optimise the
    /// objective plus k linear σ under the tolerance file's bands.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub robust: Option<RawRobust>,
}

/// The `robust` table of a study.
#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct RawRobust {
    pub k: f64,
    /// A tolerance file, relative to the study file.
    pub tolerances: String,
}

/// `[pareto]` of a study: `against = "toe_range"`, `points = 20`.
#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct RawPareto {
    /// The second measure (a constraint metric name).
    pub against: String,
    #[serde(default = "default_front_points")]
    pub points: i64,
}

fn default_front_points() -> i64 {
    20
}

/// `[import]` of a study whose geometry is a foreign file.
#[derive(Debug, Clone, Default, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct RawImport {
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub format: Option<String>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub family: Option<String>,
    /// A mapping file, relative to the study file.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub map: Option<String>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub side: Option<String>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub radius: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub units: Option<String>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub camber: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub toe: Option<f64>,
}

#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct RawObjective {
    /// The catalogue metric (empty for `measure = "weighted"`).
    #[serde(default, skip_serializing_if = "String::is_empty")]
    pub metric: String,
    #[serde(default = "default_measure")]
    pub measure: String,
    /// `measure = "target"`: points `[travel_mm, value]` or `[travel_mm, value, weight]`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub target: Option<Vec<Vec<f64>>>,
    /// `measure = "target"`: the target's value at design (default: the baseline's).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub target_design: Option<f64>,
    /// `measure = "target"`: the target's gain per mm of travel.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub target_gain: Option<f64>,
    /// `measure = "weighted"`: the terms, each normalised by its baseline value.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub terms: Vec<RawTerm>,
}

/// One `[[objective.terms]]` table of a weighted objective.
#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct RawTerm {
    pub metric: String,
    #[serde(default = "default_measure")]
    pub measure: String,
    #[serde(default = "default_weight")]
    pub weight: f64,
}

fn default_weight() -> f64 {
    1.0
}

fn default_measure() -> String {
    "rms".into()
}

#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct RawVariable {
    /// A hard-point coordinate: `point = "A5.z"`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub point: Option<String>,
    /// A part's length (a turnbuckle): `adjust = "tie rod"`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub adjust: Option<String>,
    /// A shim of body points: `shim = ["uca_front", "uca_rear"]` with
    /// `direction = [0, 1, 0]` and an optional `name`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub shim: Option<Vec<String>>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub direction: Option<Vec<f64>>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub name: Option<String>,
    pub bounds: Vec<f64>,
    /// Coordinates that follow this one: `tied = [{ point = "B5.z", factor = -1.0 }]`.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub tied: Vec<RawTie>,
}

impl RawVariable {
    /// A coordinate variable's table.
    pub fn point(point: String, bounds: Vec<f64>, tied: Vec<RawTie>) -> RawVariable {
        RawVariable {
            point: Some(point),
            adjust: None,
            shim: None,
            direction: None,
            name: None,
            bounds,
            tied,
        }
    }

    /// The key naming what it moves (`point`, `adjust` or `shim`) and the
    /// value written there.
    pub fn written(&self) -> (&'static str, String) {
        match (&self.point, &self.adjust, &self.shim) {
            (Some(p), _, _) => ("point", p.clone()),
            (None, Some(a), _) => ("adjust", a.clone()),
            (None, None, Some(s)) => ("shim", format!("{s:?}")),
            (None, None, None) => ("point", String::new()),
        }
    }
}

/// A coordinate tied to a variable: it moves by `factor` times the
/// variable's move (default 1: alike; -1: mirrored).
#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct RawTie {
    pub point: String,
    #[serde(default = "default_weight")]
    pub factor: f64,
}

#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct RawConstraint {
    pub metric: String,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub min: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub max: Option<f64>,
    /// Limits relative to the baseline's value: `[lower, upper]` change.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub change: Option<Vec<f64>>,
    /// `metric = "link_length"`: the link's name.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub link: Option<String>,
    /// `metric = "point"`: a coordinate ("B5.z"); `metric = "plane"`: a point ("B5").
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub point: Option<String>,
    /// `metric = "plane"`: the plane's normal (normalised) and a point on it,
    /// in the geometry's frame, mm.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub normal: Option<Vec<f64>>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub through: Option<Vec<f64>>,
    /// `metric = "articulation"`: which end's ball joint ("chassis" or
    /// "knuckle") and its stud axis at design (the geometry's frame).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub end: Option<String>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub axis: Option<Vec<f64>>,
    /// `metric = "ackermann"` or `"ackermann_error"`: the rack travel (mm)
    /// at which both wheels are read.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub rack: Option<f64>,
}

#[derive(Debug, Clone, Deserialize, Serialize, Default)]
#[serde(deny_unknown_fields)]
pub struct RawSolver {
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub method: Option<String>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub max_iterations: Option<i64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub max_outer_iterations: Option<i64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub kkt_tolerance: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub feasibility_tolerance: Option<f64>,
}

/// A validated study file.
#[derive(Debug, Clone)]
pub struct StudyFile {
    pub path: PathBuf,
    /// The geometry file it names.
    pub geometry_file: GeometryFile,
    pub study: Study,
    /// The Pareto front it asks for, if any.
    pub pareto: Option<ParetoSpec>,
    /// The file as read (written back, resolved, by reports).
    pub raw: RawStudy,
}

impl StudyFile {
    /// Every file reading this study read: the study, its geometry (an
    /// imported file's source too, when it is one, and the axle's other
    /// corner) and a robust objective's tolerances. No output may replace or delete one of them.
    pub fn inputs(&self) -> Vec<PathBuf> {
        let mut v = vec![self.path.clone(), self.geometry_file.path.clone()];
        let named = geometry_path(&self.path, &self.raw.geometry);
        if !v.contains(&named) {
            v.push(named);
        }
        if let Some(rr) = &self.raw.robust {
            v.push(geometry_path(&self.path, &rr.tolerances));
        }
        // The axle's other corner ([axle] other) is read too.
        v.extend(self.geometry_file.other.as_ref().map(|o| o.path.clone()));
        v
    }
}

/// Reads and validates a study file (and the geometry it names).
pub fn load_study(path: &Path) -> Result<StudyFile, ConfigError> {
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

/// The solver settings of a `[solver]` table.
pub(crate) fn solver_settings(path: &Path, rs: &RawSolver) -> Result<SolverSettings, ConfigError> {
    let d = SolverSettings::default();
    let method = match rs.method.as_deref() {
        None => d.method,
        Some(m) => SolverMethod::parse(m).ok_or_else(|| {
            ConfigError::invalid(
                path,
                "solver.method",
                m,
                "expected \"auto\", \"lbfgs\" or \"qp\"",
            )
        })?,
    };
    Ok(SolverSettings {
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
    })
}

/// The geometry file a study names, relative to the study file.
pub fn geometry_path(path: &Path, geometry: &str) -> PathBuf {
    path.parent().unwrap_or(Path::new(".")).join(geometry)
}

/// Validates the text of a study file; `path` names it and anchors the geometry path.
pub fn parse_study(text: &str, path: &Path) -> Result<StudyFile, ConfigError> {
    let raw: RawStudy = parse_toml(text, path)?;
    from_raw(raw, path)
}

/// Reads a study file's raw form (for a caller that loads its geometry itself).
pub fn read_raw_study(path: &Path) -> Result<RawStudy, ConfigError> {
    parse_toml(&read_text(path)?, path)
}

/// An unreadable file named by `key` of `path` is reported as that key's
/// error (the file that names it is the culprit); other errors are the
/// named file's own and keep its name.
pub fn named_by(path: &Path, key: &str, value: &str, e: ConfigError) -> ConfigError {
    match e {
        ConfigError::Read { .. } | ConfigError::TooLarge { .. } => ConfigError::invalid(
            path,
            key,
            value,
            format!("{e}; the path is relative to this file"),
        ),
        other => other,
    }
}

/// Validates a raw study.
pub(crate) fn from_raw(raw: RawStudy, path: &Path) -> Result<StudyFile, ConfigError> {
    check_name(path, &raw.name)?;
    let gfile = load_geometry(&geometry_path(path, &raw.geometry))
        .map_err(|e| named_by(path, "geometry", &raw.geometry, e))?;
    study_from_parts(raw, path, gfile)
}

/// Validates a raw study against a geometry already loaded (`gfile`, the
/// file `raw.geometry` names, in hpopt's format or imported).
pub fn study_from_parts(
    raw: RawStudy,
    path: &Path,
    gfile: GeometryFile,
) -> Result<StudyFile, ConfigError> {
    check_name(path, &raw.name)?;
    let sw = exact_sweep(path, raw.sweep.as_ref(), &gfile, "a study")?;
    let (mut metric, pending) = objective(path, &raw.objective, &sw.sweep)?;
    if let Some(rr) = &raw.robust {
        if !(rr.k.is_finite() && rr.k > 0.0 && rr.k <= 10.0) {
            return Err(ConfigError::invalid(
                path,
                "robust.k",
                rr.k,
                "expected k in (0, 10]: the objective plus k standard deviations",
            ));
        }
        if !matches!(metric, StudyMetric::Curve { .. }) || !metric.is_smooth() {
            return Err(ConfigError::invalid(
                path,
                "robust",
                &raw.objective.measure,
                "a robust objective takes a smooth curve measure (\"rms\" or \"value\")",
            ));
        }
        let tpath = geometry_path(path, &rr.tolerances);
        let tf = super::load_tolerances(&tpath, &gfile)
            .map_err(|e| named_by(path, "robust.tolerances", &rr.tolerances, e))?;
        let text = super::read_text(&tpath)
            .map_err(|e| named_by(path, "robust.tolerances", &rr.tolerances, e))?;
        let source = std::fs::canonicalize(&tpath)
            .unwrap_or(tpath)
            .display()
            .to_string();
        metric = StudyMetric::Robust(Arc::new(crate::optimise::measures::Robust {
            base: metric,
            k: rr.k,
            tolerances: tf
                .analysis
                .bands
                .iter()
                .map(|b| match b.on {
                    crate::study::tolerance::Toleranced::Coordinate(c) => Ok((c, b.sigma())),
                    crate::study::tolerance::Toleranced::Length { .. }
                    | crate::study::tolerance::Toleranced::Shim { .. } => Err(ConfigError::invalid(
                        path,
                        "robust.tolerances",
                        &source,
                        "a robust objective takes bands on points only (a part's length band and a shim band are for `hpopt tolerance`)",
                    )),
                })
                .collect::<Result<_, _>>()?,
            source,
            text,
        }));
    }
    if raw.variables.is_empty() {
        return Err(ConfigError::invalid(path, "variables", "[]", "a study needs at least one [[variables]] table (point = \"A5.z\", bounds = [-5.0, 5.0])"));
    }
    if raw.variables.len() > 1000 || raw.constraints.len() > 1000 {
        return Err(ConfigError::invalid(
            path,
            "variables",
            raw.variables.len(),
            "at most 1000 variables and 1000 constraints",
        ));
    }
    let geo = &gfile.geometry;
    let mut variables = Vec::with_capacity(raw.variables.len());
    let mut adjusters: Vec<Adjuster> = Vec::new();
    let mut ties: Vec<(usize, crate::geometry::Coordinate, f64, String)> = Vec::new();
    for (i, v) in raw.variables.iter().enumerate() {
        let target = variable_target(path, &format!("variables[{i}]"), v, geo, &adjusters)?;
        let b = &v.bounds;
        let bkey = format!("variables[{i}].bounds");
        if b.len() != 2 || !b.iter().all(|x| x.is_finite() && x.abs() <= 1000.0) {
            return Err(ConfigError::invalid(path, &bkey, b, "expected [lower, upper] in mm relative to the baseline coordinate, two finite numbers within ±1000"));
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
        let c = match target {
            Ok(c) => c,
            Err(a) => {
                let max = crate::kinematics::adjust::MAX_ADJUSTMENT_MM;
                if b.iter().any(|x| x.abs() > max) {
                    return Err(ConfigError::invalid(
                        path,
                        &bkey,
                        b,
                        format!("an adjuster's box is mm from the part as drawn, within ±{max}"),
                    ));
                }
                if !v.tied.is_empty() {
                    return Err(ConfigError::invalid(
                        path,
                        format!("variables[{i}].tied"),
                        v.tied.len(),
                        "coordinates follow a coordinate variable (`point`), not an adjuster",
                    ));
                }
                variables.push(Variable::adjuster(adjusters.len(), b[0], b[1]));
                adjusters.push(a);
                continue;
            }
        };
        variables.push(Variable::relative(geo, c, b[0], b[1]));
        for (t, tie) in v.tied.iter().enumerate() {
            let tkey = format!("variables[{i}].tied[{t}].point");
            let tc = geo
                .parse_coordinate(&tie.point)
                .map_err(|e| ConfigError::invalid(path, &tkey, &tie.point, e))?;
            ties.push((i, tc, tie.factor, tkey));
        }
    }
    let mut constraints = Vec::with_capacity(raw.constraints.len());
    let mut relative = Vec::new();
    for (i, c) in raw.constraints.iter().enumerate() {
        let metric = packaging_metric(path, i, c, geo)?;
        if let Some(ch) = &c.change {
            let key = format!("constraints[{i}].change");
            if c.min.is_some() || c.max.is_some() {
                return Err(ConfigError::invalid(
                    path,
                    &key,
                    ch,
                    "give either `change` (relative to the baseline) or `min`/`max` (absolute), not both",
                ));
            }
            if ch.len() != 2 || !ch.iter().all(|x| x.is_finite()) || ch[0] > 0.0 || ch[1] < 0.0 {
                return Err(ConfigError::invalid(
                    path,
                    &key,
                    ch,
                    "expected [lower, upper] change from the baseline value, finite, lower ≤ 0 ≤ upper",
                ));
            }
            relative.push((i, ch[0], ch[1]));
            // Resolved against the baseline below, once the study is valid.
            constraints.push(Constraint {
                metric,
                min: Some(-f64::MAX),
                max: Some(f64::MAX),
            });
            continue;
        }
        constraints.push(Constraint {
            metric,
            min: c.min,
            max: c.max,
        });
    }
    let solver = solver_settings(path, &raw.solver.clone().unwrap_or_default())?;
    let mut study = Study::with_adjusters(
        raw.name.clone(),
        gfile.geometry.clone(),
        sw.sweep,
        Objective {
            metric,
            written: (raw.objective.metric.clone(), raw.objective.measure.clone()),
        },
        variables,
        adjusters,
        constraints,
        solver,
    )
    .map_err(|e| study_error(path, &raw, e))?
    // The catalogue's axle metrics read the given other corner's own
    // solve, held as given.
    .with_other(gfile.other.as_ref().map(|o| o.geometry.clone()));
    if !ties.is_empty() {
        for (k, &(_, c, f, ref key)) in ties.iter().enumerate() {
            let one = [(ties[k].0, c, f)];
            study.clone().with_ties(&one).map_err(|e| {
                let why = match e {
                    StudyError::Variable { why, .. } => why,
                    other => other.to_string(),
                };
                ConfigError::invalid(path, key, study.geometry.coordinate_name(c), why)
            })?;
        }
        let all: Vec<_> = ties.iter().map(|&(i, c, f, _)| (i, c, f)).collect();
        study = study
            .with_ties(&all)
            .map_err(|e| study_error(path, &raw, e))?;
    }
    if !relative.is_empty() || pending != Pending::None {
        resolve_baseline(path, &raw, &mut study, &relative, pending)?;
    }
    let pareto = match &raw.pareto {
        None => None,
        Some(rp) => Some(pareto_spec(path, rp, &study)?),
    };
    Ok(StudyFile {
        path: path.to_path_buf(),
        geometry_file: gfile,
        study,
        pareto,
        raw,
    })
}

/// The rod a constraint's `link` names, with its name.
fn rod_named<'g>(
    path: &Path,
    key: &str,
    link: Option<&str>,
    geo: &'g crate::geometry::Geometry,
) -> Result<(usize, &'g str), ConfigError> {
    let name = link.unwrap_or("");
    let names: Vec<&str> = geo.rods().iter().map(|r| r.name.as_str()).collect();
    names
        .iter()
        .position(|n| *n == name)
        .map(|i| (i, names[i]))
        .ok_or_else(|| {
            ConfigError::invalid(
                path,
                key,
                name,
                format!("expected the name of a link: {}", names.join(", ")),
            )
        })
}

/// A constraint's metric: a packaging metric (`link_length`, `point`,
/// `plane`, with their keys) or a named study metric.
fn packaging_metric(
    path: &Path,
    i: usize,
    c: &RawConstraint,
    geo: &crate::geometry::Geometry,
) -> Result<StudyMetric, ConfigError> {
    let key = |k: &str| format!("constraints[{i}].{k}");
    let extra = |k: &str, present: bool| {
        if present {
            Err(ConfigError::invalid(
                path,
                key(k),
                "given",
                format!(
                    "`{k}` belongs to metric = \"link_length\", \"point\" or \"plane\", not {:?}",
                    c.metric
                ),
            ))
        } else {
            Ok(())
        }
    };
    if c.metric != "articulation" {
        extra("end", c.end.is_some())?;
        extra("axis", c.axis.is_some())?;
    }
    let axle = crate::optimise::axle::AxleQuantity::parse(&c.metric);
    if axle.is_none() && c.rack.is_some() {
        return Err(ConfigError::invalid(
            path,
            key("rack"),
            "given",
            format!(
                "`rack` belongs to metric = {}, not {:?}",
                crate::optimise::axle::AxleQuantity::NAMES,
                c.metric
            ),
        ));
    }
    if let Some(quantity) = axle {
        {
            extra("link", c.link.is_some())?;
            extra("point", c.point.is_some())?;
            extra("normal", c.normal.is_some() || c.through.is_some())?;
            let rack = match c.rack {
                Some(r) if r.is_finite() && r.abs() > 0.0 && r.abs() <= 1000.0 => r.abs(),
                other => {
                    return Err(ConfigError::invalid(
                        path,
                        key("rack"),
                        other.map(crate::conventions::short).unwrap_or_else(|| "missing".into()),
                        "expected the rack travel (mm, 0 < |rack| <= 1000) at which both wheels are read, e.g. rack = 30.0 (full lock)",
                    ))
                }
            };
            return Ok(StudyMetric::Axle(AxleMeasure { rack, quantity }));
        }
    }
    match c.metric.as_str() {
        "articulation" => {
            extra("point", c.point.is_some())?;
            extra("normal", c.normal.is_some() || c.through.is_some())?;
            let (rod, name) = rod_named(path, &key("link"), c.link.as_deref(), geo)?;
            let knuckle_end = match c.end.as_deref() {
                Some("knuckle") => true,
                Some("chassis") => false,
                other => {
                    return Err(ConfigError::invalid(path, key("end"), other, "expected \"chassis\" or \"knuckle\": the ball joint whose articulation is limited"))
                }
            };
            let a = match &c.axis {
                Some(v) if v.len() == 3 && v.iter().all(|x| x.is_finite()) => [v[0], v[1], v[2]],
                other => return Err(ConfigError::invalid(
                    path,
                    key("axis"),
                    other,
                    "expected the joint's stud axis [x, y, z] at design, in the geometry's frame",
                )),
            };
            let len = (a[0] * a[0] + a[1] * a[1] + a[2] * a[2]).sqrt();
            if len < 1e-9 {
                return Err(ConfigError::invalid(
                    path,
                    key("axis"),
                    a,
                    "the axis must not be zero",
                ));
            }
            Ok(StudyMetric::Articulation(Articulation {
                rod,
                knuckle_end,
                axis: [a[0] / len, a[1] / len, a[2] / len],
                name: name.to_string(),
            }))
        }
        "link_length" => {
            extra("point", c.point.is_some())?;
            extra("normal", c.normal.is_some() || c.through.is_some())?;
            let (rod, name) = rod_named(path, &key("link"), c.link.as_deref(), geo)?;
            Ok(StudyMetric::LinkLength(LinkLength {
                rod,
                name: name.to_string(),
            }))
        }
        "point" => {
            extra("link", c.link.is_some())?;
            extra("normal", c.normal.is_some() || c.through.is_some())?;
            let name = c.point.as_deref().unwrap_or("");
            let coordinate = geo
                .parse_coordinate(name)
                .map_err(|e| ConfigError::invalid(path, key("point"), name, e))?;
            Ok(StudyMetric::Point(PointCoordinate {
                coordinate,
                name: name.to_string(),
            }))
        }
        "plane" => {
            extra("link", c.link.is_some())?;
            let name = c.point.as_deref().unwrap_or("");
            let point = geo.point_id(name).ok_or_else(|| {
                ConfigError::invalid(
                    path,
                    key("point"),
                    name,
                    "expected the name of a hard point (A5, lca_outer, ...)",
                )
            })?;
            let vec3 = |k: &str, v: &Option<Vec<f64>>| -> Result<[f64; 3], ConfigError> {
                match v {
                    Some(v)
                        if v.len() == 3 && v.iter().all(|x| x.is_finite() && x.abs() <= 1e5) =>
                    {
                        Ok([v[0], v[1], v[2]])
                    }
                    other => Err(ConfigError::invalid(
                        path,
                        key(k),
                        other,
                        "expected [x, y, z], finite, within ±1e5, in the geometry's frame",
                    )),
                }
            };
            let n = vec3("normal", &c.normal)?;
            let len = (n[0] * n[0] + n[1] * n[1] + n[2] * n[2]).sqrt();
            if len < 1e-9 {
                return Err(ConfigError::invalid(
                    path,
                    key("normal"),
                    n,
                    "the normal must not be zero",
                ));
            }
            Ok(StudyMetric::Plane(PlaneDistance {
                point,
                normal: [n[0] / len, n[1] / len, n[2] / len],
                through: vec3("through", &c.through)?,
                name: name.to_string(),
            }))
        }
        _ => {
            extra("link", c.link.is_some())?;
            extra("point", c.point.is_some())?;
            extra("normal", c.normal.is_some() || c.through.is_some())?;
            StudyMetric::parse(&c.metric).map_err(|e| {
                ConfigError::invalid(path, key("metric"), &c.metric, format!("{e}; packaging: link_length (with link), point (with point = \"B5.z\"), plane (with point, normal, through), articulation (with link, end, axis); axle: ackermann, ackermann_error or turning_circle (with rack)"))
            })
        }
    }
}

/// The `[sweep]` of a study or tolerance file over its geometry's: the
/// exact solve only (`what` names the file kind in the refusal).
pub(crate) fn exact_sweep(
    path: &Path,
    sweep: Option<&RawSweep>,
    gfile: &GeometryFile,
    what: &str,
) -> Result<Sweeps, ConfigError> {
    let sw = sweep_spec(
        path,
        &sweep.cloned().unwrap_or_default(),
        Sweeps {
            sweep: gfile.sweep,
            rack: None,
            method: gfile.method,
        },
        false,
    )?;
    if sw.method != SweepMethod::Exact {
        return Err(ConfigError::invalid(
            path,
            "sweep.method",
            "velocity",
            format!("{what} uses the exact solve; remove `method` (here or in the geometry file)"),
        ));
    }
    Ok(sw)
}

/// The `[pareto]` table, checked against the study.
fn pareto_spec(path: &Path, rp: &RawPareto, study: &Study) -> Result<ParetoSpec, ConfigError> {
    let against = StudyMetric::parse(&rp.against)
        .map_err(|e| ConfigError::invalid(path, "pareto.against", &rp.against, e))?;
    if against == study.objective.metric {
        return Err(ConfigError::invalid(
            path,
            "pareto.against",
            &rp.against,
            "the second measure must differ from the objective",
        ));
    }
    if let Some(why) = against.unavailable(&study.geometry) {
        return Err(ConfigError::invalid(
            path,
            "pareto.against",
            &rp.against,
            why,
        ));
    }
    if !(2..=200).contains(&rp.points) {
        return Err(ConfigError::invalid(
            path,
            "pareto.points",
            rp.points,
            "expected a whole number of front points from 2 to 200",
        ));
    }
    Ok(ParetoSpec {
        against,
        points: rp.points as usize,
    })
}

/// What of the objective waits for the baseline's values.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Pending {
    None,
    /// A weighted sum's normalisation.
    Scales,
    /// A gain target's design value.
    TargetDesign,
}

/// The objective of an `[objective]` table.
fn objective(
    path: &Path,
    o: &RawObjective,
    sweep: &crate::kinematics::SweepSpec,
) -> Result<(StudyMetric, Pending), ConfigError> {
    let curve_only = |key: &str, present: bool| {
        if present {
            Err(ConfigError::invalid(
                path,
                format!("objective.{key}"),
                "given",
                format!(
                    "`{key}` belongs to measure = \"target\" or \"weighted\", not measure = {:?}",
                    o.measure
                ),
            ))
        } else {
            Ok(())
        }
    };
    match o.measure.as_str() {
        "weighted" => {
            curve_only(
                "target",
                o.target.is_some() || o.target_design.is_some() || o.target_gain.is_some(),
            )?;
            if !o.metric.is_empty() {
                return Err(ConfigError::invalid(path, "objective.metric", &o.metric, "a weighted objective names its metrics in [[objective.terms]] (metric, measure, weight); remove objective.metric"));
            }
            if o.terms.is_empty() || o.terms.len() > 50 {
                return Err(ConfigError::invalid(path, "objective.terms", o.terms.len(), "measure = \"weighted\" needs 1 to 50 [[objective.terms]] tables (metric = \"camber\", measure = \"rms\", weight = 1.0)"));
            }
            let mut terms = Vec::with_capacity(o.terms.len());
            for (i, t) in o.terms.iter().enumerate() {
                let m = StudyMetric::objective(&t.metric, &t.measure).map_err(|e| {
                    ConfigError::invalid(
                        path,
                        format!("objective.terms[{i}]"),
                        format!("metric = {:?}, measure = {:?}", t.metric, t.measure),
                        e,
                    )
                })?;
                if !m.is_smooth() {
                    return Err(ConfigError::invalid(path, format!("objective.terms[{i}].measure"), &t.measure, "a weighted sum takes smooth terms (\"rms\" or \"value\"); a range or absolute value belongs in a constraint or a [pareto] front"));
                }
                if !(t.weight.is_finite() && t.weight > 0.0 && t.weight <= 1e6) {
                    return Err(ConfigError::invalid(
                        path,
                        format!("objective.terms[{i}].weight"),
                        t.weight,
                        "expected a weight in (0, 1e6]",
                    ));
                }
                terms.push(Term {
                    metric: m,
                    weight: t.weight,
                    scale: 1.0,
                    written: (t.metric.clone(), t.measure.clone()),
                });
            }
            Ok((
                StudyMetric::Weighted(Arc::new(WeightedSum { terms })),
                Pending::Scales,
            ))
        }
        "target" => {
            curve_only("terms", !o.terms.is_empty())?;
            let metric = crate::metrics::Metric::parse(&o.metric)
                .map_err(|e| ConfigError::invalid(path, "objective.metric", &o.metric, e))?;
            let (shape, pending) = match (&o.target, o.target_design, o.target_gain) {
                (Some(points), None, None) => (
                    TargetShape::Points(target_points(path, points, sweep)?),
                    Pending::None,
                ),
                (None, design, Some(gain)) => {
                    if !(gain.is_finite() && gain.abs() <= 1e6) {
                        return Err(ConfigError::invalid(
                            path,
                            "objective.target_gain",
                            gain,
                            "expected a finite gain per mm within ±1e6",
                        ));
                    }
                    match design {
                        Some(d) if !(d.is_finite() && d.abs() <= 1e6) => {
                            return Err(ConfigError::invalid(
                                path,
                                "objective.target_design",
                                d,
                                "expected a finite value within ±1e6",
                            ));
                        }
                        Some(d) => (TargetShape::Gain { design: d, gain }, Pending::None),
                        None => (
                            TargetShape::Gain { design: 0.0, gain },
                            Pending::TargetDesign,
                        ),
                    }
                }
                _ => {
                    return Err(ConfigError::invalid(path, "objective.target", "missing or mixed", "measure = \"target\" needs either `target = [[travel_mm, value], ...]` (optionally a third column: weight) or `target_gain` (per mm) with an optional `target_design` (default: the baseline's value)"));
                }
            };
            Ok((
                StudyMetric::Target(Arc::new(TargetCurve { metric, shape })),
                pending,
            ))
        }
        _ => {
            curve_only(
                "target",
                o.target.is_some() || o.target_design.is_some() || o.target_gain.is_some(),
            )?;
            curve_only("terms", !o.terms.is_empty())?;
            let m = StudyMetric::objective(&o.metric, &o.measure).map_err(|e| {
                ConfigError::invalid(
                    path,
                    "objective",
                    format!("metric = {:?}, measure = {:?}", o.metric, o.measure),
                    e,
                )
            })?;
            Ok((m, Pending::None))
        }
    }
}

/// The points of `objective.target`, checked: 2 to 10000 rows of
/// `[travel, value(, weight)]`, travel increasing, covering the sweep.
fn target_points(
    path: &Path,
    points: &[Vec<f64>],
    sweep: &crate::kinematics::SweepSpec,
) -> Result<Vec<[f64; 3]>, ConfigError> {
    let key = "objective.target";
    if points.len() < 2 || points.len() > 10_000 {
        return Err(ConfigError::invalid(
            path,
            key,
            format!("{} points", points.len()),
            "expected 2 to 10000 points [travel_mm, value] or [travel_mm, value, weight]",
        ));
    }
    let mut out = Vec::with_capacity(points.len());
    for (i, p) in points.iter().enumerate() {
        let k = format!("{key}[{i}]");
        if !(p.len() == 2 || p.len() == 3) || !p.iter().all(|v| v.is_finite() && v.abs() <= 1e6) {
            return Err(ConfigError::invalid(path, &k, p, "expected [travel_mm, value] or [travel_mm, value, weight], finite numbers within ±1e6"));
        }
        let w = p.get(2).copied().unwrap_or(1.0);
        if w < 0.0 {
            return Err(ConfigError::invalid(path, &k, p, "a weight must be ≥ 0"));
        }
        if let Some(prev) = out.last().map(|q: &[f64; 3]| q[0]) {
            if p[0] <= prev {
                return Err(ConfigError::invalid(
                    path,
                    &k,
                    p,
                    format!("travel must increase from point to point (the previous is {prev} mm)"),
                ));
            }
        }
        out.push([p[0], p[1], w]);
    }
    let (lo, hi) = (out[0][0], out[out.len() - 1][0]);
    if sweep.min < lo || sweep.max > hi {
        return Err(ConfigError::invalid(
            path,
            key,
            format!("travel {lo} to {hi} mm"),
            format!(
                "the target must cover the sweep, {} to {} mm; add points or narrow [sweep] travel",
                sweep.min, sweep.max
            ),
        ));
    }
    if out.iter().all(|p| p[2] == 0.0) {
        return Err(ConfigError::invalid(
            path,
            key,
            "all weights 0",
            "at least one point needs a positive weight",
        ));
    }
    Ok(out)
}

/// Resolves what waits for the baseline: the limits of `change`
/// constraints, a weighted sum's scales, a gain target's design value.
fn resolve_baseline(
    path: &Path,
    raw: &RawStudy,
    study: &mut Study,
    relative: &[(usize, f64, f64)],
    pending: Pending,
) -> Result<(), ConfigError> {
    let (_, base) = crate::optimise::evaluate_baseline(study).map_err(|e| {
        ConfigError::invalid(
            path,
            "constraints",
            "change = [...]",
            format!("the baseline must evaluate to resolve `change` limits: {e}"),
        )
    })?;
    let mut objective = study.objective.clone();
    match (&objective.metric, pending) {
        (StudyMetric::Weighted(w), Pending::Scales) => {
            let mut w = (**w).clone();
            for (i, t) in w.terms.iter_mut().enumerate() {
                let v = base.value(&t.metric).value;
                if !v.is_finite() {
                    return Err(ConfigError::invalid(path, format!("objective.terms[{i}]"), t.metric.name(), format!("the baseline's value is not a finite number ({v}), so it cannot normalise the term")));
                }
                t.scale = if v.abs() > 1e-12 { v.abs() } else { 1.0 };
            }
            objective.metric = StudyMetric::Weighted(Arc::new(w));
        }
        (StudyMetric::Target(t), Pending::TargetDesign) => {
            let v = base.design[t.metric];
            if !v.is_finite() {
                return Err(ConfigError::invalid(
                    path,
                    "objective.target_design",
                    "(baseline)",
                    format!(
                        "the baseline's {} at design is not a finite number; give target_design",
                        t.metric.key()
                    ),
                ));
            }
            let mut t = (**t).clone();
            if let TargetShape::Gain { design, .. } = &mut t.shape {
                *design = v;
            }
            objective.metric = StudyMetric::Target(Arc::new(t));
        }
        _ => {}
    }
    let mut constraints = study.constraints.clone();
    for &(i, lo, hi) in relative {
        let v = base.value(&constraints[i].metric).value;
        if !v.is_finite() {
            return Err(ConfigError::invalid(
                path,
                format!("constraints[{i}].change"),
                format!("[{lo}, {hi}]"),
                format!(
                    "the baseline's {} is not a finite number ({v}); give absolute min/max",
                    raw.constraints[i].metric
                ),
            ));
        }
        constraints[i].min = Some(v + lo);
        constraints[i].max = Some(v + hi);
    }
    *study = study
        .rebuilt(study.name.clone(), objective, constraints)
        .map_err(|e| study_error(path, raw, e))?;
    Ok(())
}

/// What the variable table at key `at` (`variables[3]`) moves: a
/// coordinate (`Ok`) or an adjuster (`Err`), refused by its key when it
/// names nothing valid or an adjuster already in `earlier`.
pub(crate) fn variable_target(
    path: &Path,
    at: &str,
    v: &RawVariable,
    geo: &crate::geometry::Geometry,
    earlier: &[Adjuster],
) -> Result<Result<crate::geometry::Coordinate, Adjuster>, ConfigError> {
    let given = [v.point.is_some(), v.adjust.is_some(), v.shim.is_some()];
    if given.iter().filter(|g| **g).count() != 1 {
        return Err(ConfigError::invalid(
            path,
            at.to_string(),
            format!("point = {:?}, adjust = {:?}, shim = {:?}", v.point, v.adjust, v.shim),
            "give exactly one of `point = \"A5.z\"` (a coordinate), `adjust = \"tie rod\"` (a part's length) or `shim = [\"p1\", …]` with `direction` (body points moved together)",
        ));
    }
    if v.shim.is_none() && (v.direction.is_some() || v.name.is_some()) {
        let (k, val) = if v.direction.is_some() {
            ("direction", format!("{:?}", v.direction))
        } else {
            ("name", format!("{:?}", v.name))
        };
        return Err(ConfigError::invalid(
            path,
            format!("{at}.{k}"),
            val,
            "`direction` and `name` belong to a `shim` variable",
        ));
    }
    let a = if let Some(p) = &v.point {
        let key = format!("{at}.point");
        return geo
            .parse_coordinate(p)
            .map(Ok)
            .map_err(|e| ConfigError::invalid(path, &key, p, e));
    } else if let Some(part) = &v.adjust {
        let key = format!("{at}.adjust");
        Adjuster::length(geo, part)
            .map_err(|e| ConfigError::invalid(path, &key, part, e.to_string()))?
    } else {
        let points = v.shim.clone().unwrap_or_default();
        let key = format!("{at}.shim");
        let d = v.direction.clone().unwrap_or_default();
        if d.len() != 3 || !d.iter().all(|x| x.is_finite()) || d.iter().all(|x| *x == 0.0) {
            return Err(ConfigError::invalid(path, format!("{at}.direction"), format!("{d:?}"), "a shim needs `direction = [x, y, z]`: three finite numbers, not all 0 (any length: it is made unit), in the geometry's frame"));
        }
        let name = v.name.clone().unwrap_or_else(|| points.join("+"));
        let refs: Vec<&str> = points.iter().map(|s| s.as_str()).collect();
        Adjuster::shim(geo, &name, &refs, nalgebra::Vector3::new(d[0], d[1], d[2]))
            .map_err(|e| ConfigError::invalid(path, &key, format!("{points:?}"), e.to_string()))?
    };
    let (k, val) = v.written();
    if earlier.iter().any(|b| b.same_as(&a)) {
        return Err(ConfigError::invalid(
            path,
            format!("{at}.{k}"),
            val,
            "this adjuster is already a variable; each may appear once",
        ));
    }
    Ok(Err(a))
}

/// A study error with the file's key.
fn study_error(path: &Path, raw: &RawStudy, e: StudyError) -> ConfigError {
    match e {
        StudyError::Variable { index, why, .. } => {
            let (k, v) = raw
                .variables
                .get(index)
                .map_or(("point", String::new()), |v| v.written());
            ConfigError::invalid(path, format!("variables[{index}].{k}"), v, why)
        }
        StudyError::Constraint { index, why, .. } => {
            let c = raw.constraints.get(index);
            ConfigError::invalid(
                path,
                format!("constraints[{index}]"),
                c.map(|c| {
                    let lim = |v: Option<f64>| v.map(crate::conventions::short);
                    let mut s = format!("metric = {:?}", c.metric);
                    for (k, v) in [("min", lim(c.min)), ("max", lim(c.max))] {
                        if let Some(v) = v {
                            s += &format!(", {k} = {v}");
                        }
                    }
                    s
                })
                .unwrap_or_default(),
                why,
            )
        }
        StudyError::Objective { name, why } => {
            ConfigError::invalid(path, "objective.metric", name, why)
        }
        StudyError::NoVariables => ConfigError::invalid(
            path,
            "variables",
            "[]",
            "a study needs at least one [[variables]] table",
        ),
        StudyError::Settings(s) => {
            ConfigError::invalid(path, format!("solver.{}", s.field), s.value, s.expected)
        }
    }
}
