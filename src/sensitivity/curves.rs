//! Sensitivities of every curve: d(parameter at step j)/d(coordinate k) for
//! every step of a solved sweep and every requested coordinate.

use super::tangent::{Direct, StepBasis};
use crate::geometry::{Coordinate, Geometry};
use crate::kinematics::SweepWorkspace;
use crate::metrics::StepMetrics;

/// d(parameter)/d(coordinate), `values[j * coordinates.len() + k]` for step
/// j and coordinate k, in the units of [`StepMetrics`] per mm.
#[derive(Debug, Clone, Default)]
pub struct CurveSensitivities {
    pub coordinates: Vec<Coordinate>,
    pub steps: usize,
    pub values: Vec<StepMetrics>,
}

impl CurveSensitivities {
    /// The derivative at step `j` for coordinate `k`.
    pub fn at(&self, j: usize, k: usize) -> &StepMetrics {
        &self.values[j * self.coordinates.len() + k]
    }

    /// Computes every step × coordinate of the solved sweep `ws`. B0
    /// coordinates are skipped (they are not link joints). Reuses the
    /// buffers: no allocation once they have the capacity.
    pub fn compute(&mut self, geo: &Geometry, ws: &SweepWorkspace, coordinates: &[Coordinate]) {
        self.coordinates.clear();
        self.coordinates.extend(
            coordinates
                .iter()
                .copied()
                .filter(|c| Direct::of(*c).is_some()),
        );
        self.steps = ws.states.len();
        self.values.clear();
        for st in &ws.states {
            let basis = StepBasis::new(geo, st);
            for c in &self.coordinates {
                if let Some(d) = Direct::of(*c) {
                    self.values.push(basis.coordinate(d).metrics);
                }
            }
        }
    }
}
