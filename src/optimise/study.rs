//! The validated optimisation study: what moves, within which box, what is
//! minimised and what is constrained. Built once from the study file by
//! [`crate::config::load_study`].

use super::measures::StudyMetric;
use crate::geometry::{Coordinate, Geometry};
use crate::kinematics::SweepSpec;
use std::path::PathBuf;

/// One design variable: a hard-point coordinate within absolute bounds.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Variable {
    pub coordinate: Coordinate,
    /// The baseline value, mm.
    pub baseline: f64,
    /// Absolute bounds, mm (baseline + the file's relative bounds).
    pub lower: f64,
    pub upper: f64,
}

/// A two-sided or one-sided constraint min ≤ metric ≤ max.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Constraint {
    pub metric: StudyMetric,
    pub min: Option<f64>,
    pub max: Option<f64>,
}

/// Which optimiser runs.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SolverMethod {
    /// Projected L-BFGS (argmin `Solver`) in an augmented-Lagrangian loop.
    Lbfgs,
    /// Sequential QP trust-region steps on Clarabel.
    Qp,
}

impl SolverMethod {
    pub fn name(self) -> &'static str {
        match self {
            SolverMethod::Lbfgs => "lbfgs",
            SolverMethod::Qp => "qp",
        }
    }
}

/// Solver settings; every field has a documented default.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SolverSettings {
    pub method: SolverMethod,
    /// Iterations of the inner solver per outer iteration (L-BFGS) or of
    /// the trust-region loop (QP). Default 500.
    pub max_iterations: usize,
    /// Augmented-Lagrangian outer iterations. Default 40.
    pub max_outer_iterations: usize,
    /// First-order optimality: the projected gradient of the Lagrangian, in
    /// objective units per mm. Default 1e-7 (the solves' rounding puts the
    /// noise floor of the gradient near 1e-9).
    pub kkt_tolerance: f64,
    /// Largest constraint violation accepted, in the constraint's units. Default 1e-7.
    pub feasibility_tolerance: f64,
}

impl Default for SolverSettings {
    fn default() -> Self {
        SolverSettings {
            method: SolverMethod::Lbfgs,
            max_iterations: 500,
            max_outer_iterations: 40,
            kkt_tolerance: 1e-7,
            feasibility_tolerance: 1e-7,
        }
    }
}

/// A validated study.
#[derive(Debug, Clone)]
pub struct Study {
    pub name: String,
    /// The study file.
    pub path: PathBuf,
    /// The geometry file as written in the study (relative to the study file).
    pub geometry_ref: String,
    pub geometry: Geometry,
    pub sweep: SweepSpec,
    pub objective: StudyMetric,
    /// The objective as written: (metric, measure).
    pub objective_spec: (String, String),
    pub variables: Vec<Variable>,
    pub constraints: Vec<Constraint>,
    pub solver: SolverSettings,
}

impl Study {
    /// The geometry at the variables' values `x`.
    pub fn geometry_at(&self, x: &[f64]) -> Result<Geometry, crate::geometry::GeometryError> {
        let moves: Vec<(Coordinate, f64)> = self
            .variables
            .iter()
            .zip(x)
            .map(|(v, &x)| (v.coordinate, x))
            .collect();
        self.geometry.with_coordinates(&moves)
    }

    /// The baseline values of the variables.
    pub fn baseline(&self) -> Vec<f64> {
        self.variables.iter().map(|v| v.baseline).collect()
    }
}
