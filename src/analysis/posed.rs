//! A design solved for drawing: the geometry, its design state and every
//! metric there. Reports draw from it and never solve.

use crate::geometry::Geometry;
use crate::kinematics::{KinematicState, NewtonSettings, SolveError};
use crate::metrics::{evaluate_state, MetricRow};

/// A design to draw.
#[derive(Debug, Clone)]
pub struct Posed {
    pub label: String,
    pub geometry: Geometry,
    pub state: KinematicState,
    pub row: MetricRow,
}

impl Posed {
    /// The design state of `geometry`, labelled.
    pub fn design(label: impl Into<String>, geometry: &Geometry) -> Result<Posed, SolveError> {
        let state = KinematicState::design(geometry, &NewtonSettings::default())?;
        Ok(Posed {
            label: label.into(),
            row: evaluate_state(geometry, &state),
            geometry: geometry.clone(),
            state,
        })
    }
}
