//! [`StudyBuilder`]: a study built in code, step by step, checked once at
//! [`StudyBuilder::build`] the way a study file is (the first bad step is
//! the error, naming what was given).
//!
//! ```
//! use hpopt::config::load_geometry;
//! use hpopt::optimise::{optimise, Status, Study};
//!
//! let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("configs/five_link.toml");
//! let geo = load_geometry(&path)?.geometry;
//! let study = Study::builder(geo)
//!     .name("a5_b5")
//!     .sweep(-100.0, 100.0, 41)
//!     .objective("camber", "rms")
//!     .variable("A5.z", -5.0, 5.0)
//!     .variable("B5.z", -5.0, 5.0)
//!     .constraint("ride_height_change", Some(-2.0), Some(2.0))
//!     .build()?;
//! let run = optimise(&study)?;
//! assert_eq!(run.result.status, Status::Converged);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

use super::measures::StudyMetric;
use super::settings::SolverSettings;
use super::study::{Constraint, Objective, Study, StudyError, Variable};
use crate::geometry::{Coordinate, Geometry};
use crate::kinematics::SweepSpec;

/// A study under construction.
#[derive(Debug, Clone)]
pub struct StudyBuilder {
    geometry: Geometry,
    name: String,
    sweep: SweepSpec,
    objective: Option<Objective>,
    variables: Vec<Variable>,
    ties: Vec<(usize, Coordinate, f64)>,
    constraints: Vec<Constraint>,
    solver: SolverSettings,
    error: Option<StudyError>,
}

impl Study {
    /// A study of `geometry` built in code: by default named "study", over
    /// ±100 mm in 41 steps, with the default solver; an objective and at
    /// least one variable are required.
    pub fn builder(geometry: Geometry) -> StudyBuilder {
        StudyBuilder {
            geometry,
            name: "study".into(),
            sweep: SweepSpec {
                min: -100.0,
                max: 100.0,
                steps: 41,
            },
            objective: None,
            variables: Vec::new(),
            ties: Vec::new(),
            constraints: Vec::new(),
            solver: SolverSettings::default(),
            error: None,
        }
    }
}

impl StudyBuilder {
    fn fail(mut self, e: StudyError) -> StudyBuilder {
        if self.error.is_none() {
            self.error = Some(e);
        }
        self
    }

    fn coordinate(&self, s: &str, index: usize) -> Result<Coordinate, StudyError> {
        self.geometry
            .parse_coordinate(s)
            .map_err(|why| StudyError::Variable {
                index,
                name: crate::conventions::clip(s),
                why,
            })
    }

    /// The study's name (its results folder).
    pub fn name(mut self, name: impl Into<String>) -> StudyBuilder {
        self.name = name.into();
        self
    }

    /// The sweep the measures are taken over: travel `min`..`max` mm in `steps`.
    pub fn sweep(mut self, min: f64, max: f64, steps: usize) -> StudyBuilder {
        if !(min.is_finite()
            && max.is_finite()
            && min < max
            && max - min <= 2000.0
            && (2..=100_001).contains(&steps))
        {
            return self.fail(StudyError::Objective {
                name: "sweep".into(),
                why: format!(
                    "[{}, {}] in {steps} steps: expected finite min < max within 2000 mm and 2 to 100001 steps",
                    crate::conventions::short(min),
                    crate::conventions::short(max)
                ),
            });
        }
        self.sweep = SweepSpec { min, max, steps };
        self
    }

    /// The objective: a catalogue metric and a measure (`rms`, `range`,
    /// `gain`, `abs`, `value`), as in a study file.
    pub fn objective(mut self, metric: &str, measure: &str) -> StudyBuilder {
        match StudyMetric::objective(metric, measure) {
            Ok(m) => {
                self.objective = Some(Objective {
                    metric: m,
                    written: (metric.into(), measure.into()),
                });
                self
            }
            Err(why) => self.fail(StudyError::Objective {
                name: format!("{metric}, {measure}"),
                why,
            }),
        }
    }

    /// The objective as a study metric built in code.
    pub fn objective_metric(mut self, metric: StudyMetric) -> StudyBuilder {
        let written = (metric.name(), "value".to_string());
        self.objective = Some(Objective { metric, written });
        self
    }

    /// A design variable: `coordinate` (`A5.z`, `lca_outer.y`) within
    /// [`lo`, `hi`] mm of its baseline.
    pub fn variable(mut self, coordinate: &str, lo: f64, hi: f64) -> StudyBuilder {
        let index = self.variables.len();
        match self.coordinate(coordinate, index) {
            Ok(c) => {
                self.variables
                    .push(Variable::relative(&self.geometry, c, lo, hi));
                self
            }
            Err(e) => self.fail(e),
        }
    }

    /// `coordinate` follows the last variable by `factor` times its move.
    pub fn tied(mut self, coordinate: &str, factor: f64) -> StudyBuilder {
        let Some(index) = self.variables.len().checked_sub(1) else {
            return self.fail(StudyError::NoVariables);
        };
        match self.coordinate(coordinate, index) {
            Ok(c) => {
                self.ties.push((index, c, factor));
                self
            }
            Err(e) => self.fail(e),
        }
    }

    /// A constraint `min ≤ metric ≤ max` (either limit optional); `metric`
    /// as in a study file (`ride_height_change`, `toe_range`, `caster`, …).
    pub fn constraint(mut self, metric: &str, min: Option<f64>, max: Option<f64>) -> StudyBuilder {
        match StudyMetric::parse(metric) {
            Ok(m) => {
                self.constraints.push(Constraint {
                    metric: m,
                    min,
                    max,
                });
                self
            }
            Err(why) => {
                let index = self.constraints.len();
                self.fail(StudyError::Constraint {
                    index,
                    name: crate::conventions::clip(metric),
                    why,
                })
            }
        }
    }

    /// The solver settings.
    pub fn solver(mut self, s: SolverSettings) -> StudyBuilder {
        self.solver = s;
        self
    }

    /// The study, checked: the first bad step's error, or what
    /// [`Study::new`] refuses.
    pub fn build(self) -> Result<Study, StudyError> {
        if let Some(e) = self.error {
            return Err(e);
        }
        let objective = self.objective.ok_or_else(|| StudyError::Objective {
            name: "objective".into(),
            why: "a study needs an objective (StudyBuilder::objective)".into(),
        })?;
        let study = Study::new(
            self.name,
            self.geometry,
            self.sweep,
            objective,
            self.variables,
            self.constraints,
            self.solver,
        )?;
        study.with_ties(&self.ties)
    }
}
