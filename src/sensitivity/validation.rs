//! The paper's check of its sensitivity table (Fig. 15–16): move single
//! joints by a few mm, re-solve, and compare the actual change of the
//! wheel-centre path and of camber with the linear prediction.
//!
//! Predicted: m_j(p + Δ) ≈ m_j(p) + (dm_j/dp)·Δ with the exact sensitivities;
//! for the design slope of the outward wheel-centre path the prediction of
//! Table 1 (T·Δ) is reported beside the actual change.

use super::paper_table::PaperTable;
use super::CurveSensitivities;
use crate::geometry::{Coordinate, Geometry, GeometryError};
use crate::kinematics::{KinematicState, NewtonSettings, SolveError, SweepSpec, SweepWorkspace};
use crate::metrics::evaluate::outward_of;
use crate::metrics::{evaluate_state, Groups, Metric};

/// Why a validation could not run: the moved joint is named.
#[derive(Debug, thiserror::Error)]
pub enum ValidationError {
    #[error("moving {coordinate} by {delta:+} mm for the validation gives an invalid geometry: {source}")]
    Geometry {
        coordinate: String,
        delta: f64,
        #[source]
        source: GeometryError,
    },
    #[error("with {coordinate} moved by {delta:+} mm for the validation, {source}")]
    Solve {
        coordinate: String,
        delta: f64,
        #[source]
        source: SolveError,
    },
    #[error(transparent)]
    Baseline(#[from] SolveError),
}

/// One compared value.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct ValidationRow {
    pub travel: f64,
    pub metric: &'static str,
    pub baseline: f64,
    pub predicted: f64,
    pub actual: f64,
}

/// One moved coordinate.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct ValidationCase {
    pub coordinate: Coordinate,
    pub delta: f64,
    /// Table 1 entry, 1/mm.
    pub table_entry: f64,
    /// Predicted (T·Δ) and actual change of the outward design slope dy/dz.
    pub slope_predicted: f64,
    pub slope_actual: f64,
    pub rows: Vec<ValidationRow>,
}

/// The coordinates the paper's way picks from Table 1: the most influential,
/// the most influential of the opposite sign, and the least influential.
pub fn pick(geo: &Geometry, table: &PaperTable) -> Vec<Coordinate> {
    let mut all: Vec<(Coordinate, f64)> = geo
        .joint_coordinates()
        .into_iter()
        .filter_map(|c| table.get(c.point, c.axis).map(|v| (c, v)))
        .collect();
    all.sort_by(|a, b| b.1.abs().total_cmp(&a.1.abs()).then(a.0.cmp(&b.0)));
    let mut out = Vec::new();
    if let Some(&(top, v)) = all.first() {
        out.push(top);
        if let Some(&(opp, _)) = all.iter().find(|(_, w)| w * v < 0.0) {
            out.push(opp);
        }
    }
    if let Some(&(least, _)) = all.last() {
        out.push(least);
    }
    out
}

/// Moves each coordinate by `delta` and compares predicted with actual.
pub fn validate(
    geo: &Geometry,
    spec: &SweepSpec,
    s: &NewtonSettings,
    table: &PaperTable,
    coords: &[Coordinate],
    delta: f64,
) -> Result<Vec<ValidationCase>, ValidationError> {
    let mut base = SweepWorkspace::new();
    base.solve(geo, spec, s)?;
    let design = KinematicState::design(geo, s)?;
    let mut sens = CurveSensitivities::default();
    sens.compute(geo, &base.states, coords, Groups::ALL);
    let out_y = geo.axes().outward;
    let mut cases = Vec::new();
    for (k, &c) in coords.iter().enumerate() {
        let name = || geo.coordinate_name(c);
        let moved = geo
            .with_coordinates(&[(c, geo.coordinate(c) + delta)])
            .map_err(|source| ValidationError::Geometry {
                coordinate: name(),
                delta,
                source,
            })?;
        let solve_err = |source| ValidationError::Solve {
            coordinate: name(),
            delta,
            source,
        };
        let mut ws = SweepWorkspace::new();
        ws.solve(&moved, spec, s).map_err(solve_err)?;
        let moved_design = KinematicState::design(&moved, s).map_err(solve_err)?;
        let table_entry = table.get(c.point, c.axis).unwrap_or(f64::NAN);
        let mut rows = Vec::new();
        for (j, (st0, st1)) in base.states.iter().zip(&ws.states).enumerate() {
            let (m0, m1) = (evaluate_state(geo, st0), evaluate_state(&moved, st1));
            let d = sens.at(j, k);
            let d_out = out_y.x * d[Metric::WheelCentreX]
                + out_y.y * d[Metric::WheelCentreY]
                + out_y.z * d[Metric::WheelCentreZ];
            rows.push(ValidationRow {
                travel: st0.travel,
                metric: "wheel_centre_outward_mm",
                baseline: outward_of(geo, &m0),
                predicted: outward_of(geo, &m0) + d_out * delta,
                actual: outward_of(geo, &m1),
            });
            rows.push(ValidationRow {
                travel: st0.travel,
                metric: "camber_deg",
                baseline: m0[Metric::Camber],
                predicted: m0[Metric::Camber] + d[Metric::Camber] * delta,
                actual: m1[Metric::Camber],
            });
        }
        cases.push(ValidationCase {
            coordinate: c,
            delta,
            table_entry,
            slope_predicted: table_entry * delta,
            slope_actual: (moved_design.bump().linear - design.bump().linear).dot(&out_y),
            rows,
        });
    }
    Ok(cases)
}
