//! Sensitivities of every curve: d(metric at step j)/d(coordinate k) for
//! every step of a solved sweep and every requested coordinate.

use super::tangent::{Direction, TangentWorkspace};
use crate::geometry::{Coordinate, Geometry};
use crate::kinematics::KinematicState;
use crate::metrics::partner::Partner;
use crate::metrics::{Groups, MetricRow};

/// d(metric)/d(coordinate), `values[j * coordinates.len() + k]` for step
/// j and coordinate k, in the metric's unit per mm.
#[derive(Debug, Clone, Default)]
pub struct CurveSensitivities {
    pub coordinates: Vec<Coordinate>,
    pub steps: usize,
    pub values: Vec<MetricRow>,
}

impl CurveSensitivities {
    /// The derivatives at step `j` for coordinate `k`.
    pub fn at(&self, j: usize, k: usize) -> &MetricRow {
        &self.values[j * self.coordinates.len() + k]
    }

    /// Computes the metrics of `groups` at every state for every coordinate.
    pub fn compute(
        &mut self,
        geo: &Geometry,
        states: &[KinematicState],
        coordinates: &[Coordinate],
        groups: Groups,
    ) {
        let ws = workspace(geo, coordinates);
        self.compute_with(geo, states, None, coordinates, &ws, groups);
    }

    /// As [`CurveSensitivities::compute`] with a prepared workspace (its
    /// directions must be `coordinates`).
    /// With `partners`, the axle's given other corner at each state (one
    /// per state; [`TangentWorkspace::step_with`]).
    pub fn compute_with(
        &mut self,
        geo: &Geometry,
        states: &[KinematicState],
        partners: Option<&[Partner]>,
        coordinates: &[Coordinate],
        ws: &TangentWorkspace,
        groups: Groups,
    ) {
        let n = self.reset(states.len(), coordinates);
        let chunks = self.values.chunks_mut(n.max(1)).zip(states);
        match partners {
            None => chunks.for_each(|(out, st)| ws.step(geo, st, groups, out)),
            Some(p) => chunks
                .zip(p)
                .for_each(|((out, st), p)| ws.step_with(geo, st, Some(p), groups, out)),
        }
    }

    /// As [`CurveSensitivities::compute`], the steps shared among rayon's
    /// threads with the `parallel` feature (in order without it): each
    /// step's derivatives depend only on its solved state, so the values
    /// are the same f64s either way. For a whole sensitivity analysis, not
    /// for an optimiser's hot path (which runs on one thread).
    pub fn compute_parallel(
        &mut self,
        geo: &Geometry,
        states: &[KinematicState],
        partners: Option<&[Partner]>,
        coordinates: &[Coordinate],
        groups: Groups,
    ) {
        #[cfg(feature = "parallel")]
        {
            use rayon::prelude::*;
            let ws = workspace(geo, coordinates);
            let n = self.reset(states.len(), coordinates);
            if n > 0 {
                self.values
                    .par_chunks_mut(n)
                    .zip(states.par_iter())
                    .enumerate()
                    .for_each(|(j, (out, st))| {
                        ws.step_with(geo, st, partners.map(|p| &p[j]), groups, out)
                    });
            }
        }
        #[cfg(not(feature = "parallel"))]
        {
            let ws = workspace(geo, coordinates);
            self.compute_with(geo, states, partners, coordinates, &ws, groups);
        }
    }

    /// Sized for `steps` × `coordinates`, every value NaN; returns the
    /// number of coordinates.
    fn reset(&mut self, steps: usize, coordinates: &[Coordinate]) -> usize {
        self.coordinates.clear();
        self.coordinates.extend_from_slice(coordinates);
        self.steps = steps;
        self.values.clear();
        self.values
            .resize(steps * coordinates.len(), MetricRow::nan());
        coordinates.len()
    }
}

/// The tangent workspace along each of `coordinates`.
fn workspace(geo: &Geometry, coordinates: &[Coordinate]) -> TangentWorkspace {
    let dirs: Vec<Direction> = coordinates
        .iter()
        .map(|c| Direction::Coordinate(*c))
        .collect();
    TangentWorkspace::new(geo, &dirs)
}
