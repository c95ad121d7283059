//! A solved candidate of a study: its geometry, its exact sweep, every
//! metric at every step and at design, and the sensitivities the study's
//! measures read ([`super::measures`] computes each measure from it).

use super::ride_height::RideHeightError;
use crate::geometry::{Coordinate, Geometry, GeometryError};
use crate::kinematics::{KinematicState, NewtonSettings, SolveError, SweepWorkspace};
use crate::metrics::partner::PartnerSweep;
use crate::metrics::{evaluate_all_with, evaluate_state_with, Groups, Metric, MetricRow};
use crate::sensitivity::{CurveSensitivities, TangentWorkspace};

/// Why a candidate could not be evaluated: its geometry does not assemble.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum Rejection {
    #[error("invalid geometry: {0}")]
    Geometry(#[from] GeometryError),
    #[error("{0}")]
    Solve(#[from] SolveError),
    #[error("{0}")]
    RideHeight(#[from] RideHeightError),
    #[error("{0}")]
    Adjust(#[from] crate::kinematics::adjust::AdjustError),
}

/// A solved candidate: everything needed to compute any study metric.
#[derive(Debug, Clone)]
pub struct Solved {
    pub x: Vec<f64>,
    /// The coordinate each variable moves.
    pub coordinates: Vec<Coordinate>,
    /// Coordinates tied to variables: (variable, coordinate, factor).
    pub ties: Vec<(usize, Coordinate, f64)>,
    pub geometry: Geometry,
    /// Every metric at every sweep step.
    pub rows: Vec<MetricRow>,
    /// Every metric at design (travel 0).
    pub design: MetricRow,
    /// d(design metrics)/d(variable k) (the needed metrics only).
    pub design_tangents: Vec<MetricRow>,
    /// d(metrics at step j)/d(variable k) (the needed metrics only).
    pub sens: CurveSensitivities,
    pub ride_height: Option<(f64, Vec<f64>)>,
    /// A robust objective's σ and its (central-difference) gradient.
    pub robust: Option<(f64, Vec<f64>)>,
    /// Each articulation metric of the study by its name, with its value
    /// and (central-difference) gradient.
    pub articulation: Vec<(String, f64, Vec<f64>)>,
    /// Each axle metric of the study ([`super::axle`]) by its name, with
    /// its value and exact gradient.
    pub axle: Vec<(String, f64, Vec<f64>)>,
    /// Each adjuster variable's index with every point's velocity along
    /// it, mm/mm (its entry of `coordinates` is a placeholder).
    pub adjuster_rates: Vec<(usize, Vec<nalgebra::Vector3<f64>>)>,
}

impl Solved {
    /// The sweep of `geo` with its derivatives in `coordinates` of the
    /// mechanism as built ([`Geometry::as_built`], [`TangentWorkspace::as_built`]):
    /// every study metric of [`Solved::value`] then gives its as-built
    /// gradient, the linear tolerance analysis' input.
    pub fn as_built(
        geometry: Geometry,
        sweep: &crate::kinematics::SweepSpec,
        settings: &NewtonSettings,
        coordinates: &[Coordinate],
        groups: Groups,
        other: Option<&PartnerSweep>,
    ) -> Result<Solved, Rejection> {
        Solved::as_built_with_lengths(geometry, sweep, settings, coordinates, &[], groups, other)
    }

    /// As [`Solved::as_built`] with, after the coordinates, one variable
    /// per distance joint of `lengths` (its length, mm;
    /// [`TangentWorkspace::as_built_with_lengths`]). Its entry of
    /// `coordinates` is a placeholder (the wheel centre's x): not a
    /// coordinate to move.
    pub fn as_built_with_lengths(
        geometry: Geometry,
        sweep: &crate::kinematics::SweepSpec,
        settings: &NewtonSettings,
        coordinates: &[Coordinate],
        lengths: &[usize],
        groups: Groups,
        other: Option<&PartnerSweep>,
    ) -> Result<Solved, Rejection> {
        let geo = &geometry;
        let mut ws = SweepWorkspace::new();
        ws.solve(geo, sweep, settings)?;
        let tangents = TangentWorkspace::as_built_with_lengths(geo, coordinates, lengths);
        let lanes: Vec<Coordinate> = coordinates
            .iter()
            .copied()
            .chain(
                lengths
                    .iter()
                    .map(|_| crate::sensitivity::tangent::lane_placeholder(geo)),
            )
            .collect();
        let coordinates = &lanes[..];
        let mut sens = CurveSensitivities::default();
        let steps = other.map(|o| &o.steps[..]);
        sens.compute_with(geo, &ws.states, steps, coordinates, &tangents, groups);
        let mut rows = Vec::new();
        evaluate_all_with(geo, &ws.states, steps, &mut rows);
        let dstate = KinematicState::design(geo, settings)?;
        let design = evaluate_state_with(geo, &dstate, other.map(|o| &o.design));
        let mut design_tangents = vec![MetricRow::nan(); coordinates.len()];
        tangents.step_with(
            geo,
            &dstate,
            other.map(|o| &o.design),
            groups,
            &mut design_tangents,
        );
        let n = coordinates.len() - lengths.len();
        Ok(Solved {
            x: coordinates[..n]
                .iter()
                .map(|c| geo.coordinate(*c))
                .chain(lengths.iter().map(|j| geo.rod_length(*j)))
                .collect(),
            coordinates: coordinates.to_vec(),
            ties: Vec::new(),
            geometry,
            rows,
            design,
            design_tangents,
            sens,
            ride_height: None,
            robust: None,
            articulation: Vec::new(),
            axle: Vec::new(),
            adjuster_rates: Vec::new(),
        })
    }

    /// d/d(variable k) of a function of the points whose partial in
    /// coordinate c is `partial(c)`: the variable's own coordinate plus
    /// every coordinate tied to it, times its factor; an adjuster's, every
    /// point's partials times the point's velocity along it.
    pub fn coordinate_gradient(&self, partial: impl Fn(Coordinate) -> f64) -> Vec<f64> {
        let mut g: Vec<f64> = self.coordinates.iter().map(|c| partial(*c)).collect();
        for &(k, c, f) in &self.ties {
            g[k] += f * partial(c);
        }
        // An adjuster moves every point at its velocity.
        for (k, v) in &self.adjuster_rates {
            g[*k] = 0.0;
            for (i, v) in v.iter().enumerate() {
                for axis in crate::geometry::Axis::ALL {
                    let d = v[axis.index()];
                    if d != 0.0 {
                        let c = Coordinate {
                            point: crate::geometry::PointId(i),
                            axis,
                        };
                        g[*k] += d * partial(c);
                    }
                }
            }
        }
        g
    }

    /// The per-step residuals r_j = m_j − m_0 of a curve and their
    /// gradients (rows of the Jacobian).
    pub fn residuals(&self, metric: Metric) -> (Vec<f64>, Vec<Vec<f64>>) {
        let m0 = self.design[metric];
        let n = self.x.len();
        let r = self.rows.iter().map(|r| r[metric] - m0).collect();
        let jac = (0..self.rows.len())
            .map(|j| {
                (0..n)
                    .map(|k| self.sens.at(j, k)[metric] - self.design_tangents[k][metric])
                    .collect()
            })
            .collect();
        (r, jac)
    }

    /// A measure computed with extra solves (an articulation or an axle
    /// measure), by its name: its value and gradient, `None` when the
    /// candidate was solved without it.
    pub fn extra(&self, name: &str) -> Option<(f64, &[f64])> {
        self.articulation
            .iter()
            .chain(&self.axle)
            .find(|e| e.0 == name)
            .map(|e| (e.1, e.2.as_slice()))
    }
}
