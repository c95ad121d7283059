//! The validated optimisation study: what moves, within which box, what is
//! minimised and what is constrained. [`Study::new`] checks a study built
//! in code the way the study file's parser checks a file.

use super::measures::StudyMetric;
use super::settings::{SettingsError, SolverSettings};
use super::solved::Rejection;
use crate::geometry::{Coordinate, Geometry};
use crate::kinematics::adjust::Adjuster;
use crate::kinematics::SweepSpec;
use crate::metrics::Metric;

/// What a design variable moves.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub enum Target {
    /// A hard-point coordinate (mm).
    Coordinate(Coordinate),
    /// The amount (mm) of adjuster `k` of [`Study::adjusters`] (a part's
    /// length, a shim; [`crate::kinematics::adjust`]), 0 as drawn.
    Adjuster(usize),
}

/// One design variable: a hard-point coordinate or an adjuster's amount
/// within absolute bounds.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Variable {
    pub target: Target,
    /// The baseline value, mm (an adjuster's is 0).
    pub baseline: f64,
    /// Absolute bounds, mm.
    pub lower: f64,
    pub upper: f64,
}

impl Variable {
    /// A variable moving `coordinate` of `geo` within [lo, hi] mm of its
    /// baseline.
    pub fn relative(geo: &Geometry, coordinate: Coordinate, lo: f64, hi: f64) -> Variable {
        let b = geo.coordinate(coordinate);
        Variable {
            target: Target::Coordinate(coordinate),
            baseline: b,
            lower: b + lo,
            upper: b + hi,
        }
    }

    /// A variable setting adjuster `k` of the study within [lo, hi] mm of
    /// the part as drawn.
    pub fn adjuster(k: usize, lo: f64, hi: f64) -> Variable {
        Variable {
            target: Target::Adjuster(k),
            baseline: 0.0,
            lower: lo,
            upper: hi,
        }
    }

    /// The coordinate it moves, `None` for an adjuster.
    pub fn coordinate(&self) -> Option<Coordinate> {
        match self.target {
            Target::Coordinate(c) => Some(c),
            Target::Adjuster(_) => None,
        }
    }
}

/// A coordinate tied to a variable: it moves by `factor` times the
/// variable's move from the baseline (symmetric moves: `factor = 1` moves
/// both alike, `-1` mirrors).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Tie {
    /// Index of the variable it follows.
    pub variable: usize,
    pub coordinate: Coordinate,
    pub factor: f64,
    /// Its baseline value, mm.
    pub baseline: f64,
}

/// A two-sided or one-sided constraint min ≤ metric ≤ max.
#[derive(Debug, Clone, PartialEq)]
pub struct Constraint {
    pub metric: StudyMetric,
    pub min: Option<f64>,
    pub max: Option<f64>,
}

/// The objective: a study metric and how it was written.
#[derive(Debug, Clone, PartialEq)]
pub struct Objective {
    pub metric: StudyMetric,
    /// As written in the file: (metric, measure).
    pub written: (String, String),
}

/// Why a study is not valid.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum StudyError {
    #[error("a study needs at least one variable")]
    NoVariables,
    #[error("variable {index} ({name}): {why}")]
    Variable {
        index: usize,
        name: String,
        why: String,
    },
    #[error("constraint {index} ({name}): {why}")]
    Constraint {
        index: usize,
        name: String,
        why: String,
    },
    #[error("the objective {name}: {why}")]
    Objective { name: String, why: String },
    #[error(transparent)]
    Settings(#[from] SettingsError),
}

/// A validated study.
#[derive(Debug, Clone)]
pub struct Study {
    pub name: String,
    pub geometry: Geometry,
    pub sweep: SweepSpec,
    pub objective: Objective,
    pub variables: Vec<Variable>,
    pub constraints: Vec<Constraint>,
    pub solver: SolverSettings,
    /// Coordinates tied to variables (none unless [`Study::with_ties`]).
    pub ties: Vec<Tie>,
    /// The adjusters the [`Target::Adjuster`] variables set
    /// ([`Study::with_adjusters`]). A candidate is the baseline geometry
    /// with the adjusters set first (the design pose solved again,
    /// [`crate::kinematics::adjust::adjusted`]) and then every coordinate
    /// variable's move from its baseline made on that adjusted corner (as
    /// `hpopt relocate --adjust … --move …`).
    pub adjusters: Vec<Adjuster>,
    /// The axle's other corner when the geometry file gives it (`[axle]
    /// other`): the catalogue's axle metrics (roll camber and steer, the
    /// anti-roll bar's roll figures, the heave spring across the rockers)
    /// read its own solve at each step, held as given (the variables move
    /// this corner only). `None`: the corner's mirror image, moved alike.
    pub other: Option<std::sync::Arc<Geometry>>,
}

impl Study {
    /// The same study with another objective and constraints, validated
    /// again; its variables, ties and settings are kept.
    pub fn rebuilt(
        &self,
        name: String,
        objective: Objective,
        constraints: Vec<Constraint>,
    ) -> Result<Study, StudyError> {
        let s = Study::with_adjusters(
            name,
            self.geometry.clone(),
            self.sweep,
            objective,
            self.variables.clone(),
            self.adjusters.clone(),
            constraints,
            self.solver,
        )?;
        Ok(Study {
            ties: self.ties.clone(),
            other: self.other.clone(),
            ..s
        })
    }

    /// The study with coordinates tied to its variables: each `(variable
    /// index, coordinate, factor)`; a tied coordinate must be movable, not a
    /// variable and tied once.
    pub fn with_ties(mut self, ties: &[(usize, Coordinate, f64)]) -> Result<Study, StudyError> {
        let mut out: Vec<Tie> = Vec::with_capacity(ties.len());
        for &(variable, c, factor) in ties {
            let name = self.geometry.coordinate_name(c);
            let bad = |why: String| StudyError::Variable {
                index: variable,
                name: name.clone(),
                why,
            };
            if variable >= self.variables.len() {
                return Err(bad("no such variable".into()));
            }
            if let Some(why) = self.geometry.immovable_reason(c) {
                return Err(bad(why));
            }
            if let Some(Target::Adjuster(_)) = self.variables.get(variable).map(|v| v.target) {
                return Err(bad(
                    "a coordinate follows a coordinate variable, not an adjuster".into(),
                ));
            }
            if self.variables.iter().any(|v| v.coordinate() == Some(c))
                || out.iter().any(|t| t.coordinate == c)
            {
                return Err(bad(format!(
                    "`{name}` is already a variable or tied; a coordinate follows one variable"
                )));
            }
            if !(factor.is_finite() && factor != 0.0 && factor.abs() <= 10.0) {
                return Err(bad(format!(
                    "tie factor {factor}: expected a non-zero number within ±10"
                )));
            }
            out.push(Tie {
                variable,
                coordinate: c,
                factor,
                baseline: self.geometry.coordinate(c),
            });
        }
        self.ties = out;
        Ok(self)
    }

    /// Checks a study: variables movable, unique, bounds ordered around the
    /// baseline; metrics available on the geometry; limits ordered; settings.
    pub fn new(
        name: String,
        geometry: Geometry,
        sweep: SweepSpec,
        objective: Objective,
        variables: Vec<Variable>,
        constraints: Vec<Constraint>,
        solver: SolverSettings,
    ) -> Result<Study, StudyError> {
        Study::with_adjusters(
            name,
            geometry,
            sweep,
            objective,
            variables,
            Vec::new(),
            constraints,
            solver,
        )
    }

    /// As [`Study::new`] with the adjusters that [`Target::Adjuster`]
    /// variables set: each set by exactly one variable, whose box (mm from
    /// the part as drawn) contains 0 and stays within ±
    /// [`crate::kinematics::adjust::MAX_ADJUSTMENT_MM`].
    #[allow(clippy::too_many_arguments)]
    pub fn with_adjusters(
        name: String,
        geometry: Geometry,
        sweep: SweepSpec,
        objective: Objective,
        variables: Vec<Variable>,
        adjusters: Vec<Adjuster>,
        constraints: Vec<Constraint>,
        solver: SolverSettings,
    ) -> Result<Study, StudyError> {
        if variables.is_empty() {
            return Err(StudyError::NoVariables);
        }
        for (k, a) in adjusters.iter().enumerate() {
            let users = variables
                .iter()
                .filter(|v| v.target == Target::Adjuster(k))
                .count();
            if users != 1 {
                return Err(StudyError::Variable {
                    index: k,
                    name: a.name().to_string(),
                    why: format!("adjuster {k} is set by {users} variables; each by one"),
                });
            }
            if adjusters[..k].iter().any(|b| b.same_as(a)) {
                return Err(StudyError::Variable {
                    index: k,
                    name: a.name().to_string(),
                    why: "this adjuster is already a variable; each may appear once".into(),
                });
            }
        }
        for (i, v) in variables.iter().enumerate() {
            let c = match v.target {
                Target::Coordinate(c) => c,
                Target::Adjuster(k) => {
                    let name = adjusters.get(k).map_or("", |a| a.name()).to_string();
                    let bad = |why: String| StudyError::Variable {
                        index: i,
                        name: name.clone(),
                        why,
                    };
                    if k >= adjusters.len() {
                        return Err(bad("no such adjuster".into()));
                    }
                    let max = crate::kinematics::adjust::MAX_ADJUSTMENT_MM;
                    if !(v.lower.is_finite()
                        && v.upper.is_finite()
                        && v.lower < v.upper
                        && v.lower >= -max
                        && v.upper <= max)
                    {
                        return Err(bad(format!(
                            "bounds [{}, {}] must be finite with lower < upper, within ±{max} mm",
                            v.lower, v.upper
                        )));
                    }
                    if !(v.baseline == 0.0 && v.lower <= 0.0 && 0.0 <= v.upper) {
                        return Err(bad(format!(
                            "an adjuster's baseline is 0 (as drawn) and its box [{}, {}] must contain it",
                            v.lower, v.upper
                        )));
                    }
                    continue;
                }
            };
            let name = geometry.coordinate_name(c);
            let bad = |why: String| StudyError::Variable {
                index: i,
                name: name.clone(),
                why,
            };
            if c.point.index() >= geometry.points().len() {
                return Err(bad("no such point in the geometry".into()));
            }
            if let Some(why) = geometry.immovable_reason(c) {
                return Err(bad(why));
            }
            if variables[..i].iter().any(|w| w.coordinate() == Some(c)) {
                return Err(bad(
                    "this coordinate is already a variable; each may appear once".into(),
                ));
            }
            if !(v.lower.is_finite() && v.upper.is_finite() && v.lower < v.upper) {
                return Err(bad(format!(
                    "bounds [{}, {}] must be finite with lower < upper",
                    v.lower, v.upper
                )));
            }
            if !(v.lower <= v.baseline && v.baseline <= v.upper) {
                return Err(bad(format!(
                    "the box [{}, {}] must contain the baseline {}",
                    v.lower, v.upper, v.baseline
                )));
            }
            if (v.baseline - geometry.coordinate(c)).abs() > 1e-9 {
                return Err(bad(format!(
                    "the baseline {} is not the geometry's value {}",
                    v.baseline,
                    geometry.coordinate(c)
                )));
            }
        }
        if let Some(why) = objective.metric.unavailable(&geometry) {
            return Err(StudyError::Objective {
                name: objective.metric.name(),
                why,
            });
        }
        for (i, c) in constraints.iter().enumerate() {
            let bad = |why: String| StudyError::Constraint {
                index: i,
                name: c.metric.name(),
                why,
            };
            if let Some(why) = c.metric.unavailable(&geometry) {
                return Err(bad(why));
            }
            for v in [c.min, c.max].into_iter().flatten() {
                if !v.is_finite() {
                    return Err(bad(format!(
                        "the limit {} must be finite",
                        crate::conventions::short(v)
                    )));
                }
            }
            match (c.min, c.max) {
                (None, None) => return Err(bad("a constraint needs a min, a max or both".into())),
                (Some(a), Some(b)) if a > b => {
                    return Err(bad(format!(
                        "the limits are inverted: min {} > max {}",
                        crate::conventions::short(a),
                        crate::conventions::short(b)
                    )))
                }
                _ => {}
            }
        }
        solver.validate()?;
        Ok(Study {
            name,
            geometry,
            sweep,
            objective,
            variables,
            constraints,
            solver,
            ties: Vec::new(),
            adjusters,
            other: None,
        })
    }

    /// The same study with the axle's other corner given ([`Study::other`]).
    pub fn with_other(self, other: Option<Geometry>) -> Study {
        Study {
            other: other.map(std::sync::Arc::new),
            ..self
        }
    }

    /// The geometry at the variables' values `x`.
    pub fn geometry_at(&self, x: &[f64]) -> Result<Geometry, Rejection> {
        let adjusted = self.adjusted_at(x)?;
        self.moved(adjusted.as_ref().unwrap_or(&self.geometry), x)
    }

    /// The baseline geometry with the adjusters set as `x` says, `None`
    /// when the study has none.
    pub fn adjusted_at(&self, x: &[f64]) -> Result<Option<Geometry>, Rejection> {
        if self.adjusters.is_empty() {
            return Ok(None);
        }
        let amounts: Vec<(Adjuster, f64)> = self
            .variables
            .iter()
            .zip(x)
            .filter_map(|(v, &x)| match v.target {
                Target::Adjuster(k) => Some((self.adjusters[k].clone(), x)),
                Target::Coordinate(_) => None,
            })
            .collect();
        Ok(Some(crate::kinematics::adjust::adjusted(
            &self.geometry,
            &amounts,
            &crate::kinematics::NewtonSettings::default(),
        )?))
    }

    /// `base` (the baseline geometry, or it adjusted by
    /// [`Study::adjusted_at`]) with every coordinate variable and tie moved
    /// from its baseline by what `x` says.
    pub fn moved(&self, base: &Geometry, x: &[f64]) -> Result<Geometry, Rejection> {
        // Without adjusters `base` is the baseline: the values as they are.
        let plain = self.adjusters.is_empty();
        let moves: Vec<(Coordinate, f64)> = self
            .variables
            .iter()
            .zip(x)
            .filter_map(|(v, &x)| {
                v.coordinate().map(|c| {
                    if plain {
                        (c, x)
                    } else {
                        (c, base.coordinate(c) + (x - v.baseline))
                    }
                })
            })
            .chain(self.ties.iter().map(|t| {
                let v = &self.variables[t.variable];
                let from = if plain {
                    t.baseline
                } else {
                    base.coordinate(t.coordinate)
                };
                (t.coordinate, from + t.factor * (x[t.variable] - v.baseline))
            }))
            .collect();
        Ok(base.with_coordinates(&moves)?)
    }

    /// Variable `i`'s name: its coordinate's (`A5.z`) or its adjuster's
    /// label (`length of "tie rod"`).
    pub fn variable_name(&self, i: usize) -> String {
        match self.variables[i].target {
            Target::Coordinate(c) => self.geometry.coordinate_name(c),
            Target::Adjuster(k) => self.adjusters[k].label(),
        }
    }

    /// The baseline values of the variables.
    pub fn baseline(&self) -> Vec<f64> {
        self.variables.iter().map(|v| v.baseline).collect()
    }

    /// Every study metric the study evaluates: objective, then constraints.
    pub fn metrics(&self) -> Vec<StudyMetric> {
        std::iter::once(self.objective.metric.clone())
            .chain(self.constraints.iter().map(|c| c.metric.clone()))
            .collect()
    }

    /// Whether any study metric needs the ride-height change.
    pub fn needs_ride_height(&self) -> bool {
        self.metrics().iter().any(|m| m.needs_ride_height())
    }

    /// The catalogue metrics whose derivatives the study needs.
    pub fn needed(&self) -> Vec<Metric> {
        let mut v: Vec<Metric> = self.metrics().iter().flat_map(|m| m.metrics()).collect();
        if self.needs_ride_height() {
            v.extend([Metric::SpringLength, Metric::MotionRatio]);
        }
        v
    }

    /// The solver method to run: `auto` resolved.
    pub fn method(&self) -> super::SolverMethod {
        match self.solver.method {
            super::SolverMethod::Auto => {
                if self.metrics().iter().all(|m| m.is_smooth()) {
                    super::SolverMethod::Lbfgs
                } else {
                    super::SolverMethod::Qp
                }
            }
            m => m,
        }
    }
}
