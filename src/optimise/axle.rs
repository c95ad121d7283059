//! Study metrics of the axle: the Ackermann percentage and error of the
//! corner and its mirror image on one rack ([`crate::metrics::axle_steer`]'s
//! definitions) at a rack travel ±s at design height, with exact gradients.
//!
//! The value reads three solved poses: this corner at +s (its steer angle
//! δ(s)), at −s (the other wheel's, −δ(−s)) and at design (δ0 and the
//! contact point giving the track T). Its gradient is the chain rule
//! through [`crate::metrics::axle_steer::ackermann`] evaluated in dual
//! numbers of those four inputs, each input's derivative in the
//! coordinates from the exact tangents of its pose. Ackermann at +s and at
//! −s are the same number (the axle is symmetric), so s is taken as |s|.

use super::evaluator::Rejection;
use super::measures::StudyMetric;
use crate::geometry::Geometry;
use crate::kinematics::{NewtonSettings, SweepSpec, SweepWorkspace};
use crate::math::{Dual, Real};
use crate::metrics::axle_steer::{ackermann, AxleData};
use crate::metrics::{evaluate_groups, Groups, Metric, MetricRow};
use crate::sensitivity::TangentWorkspace;

/// The largest rack step (mm) of the march from design to ±s.
pub const RACK_STEP_MM: f64 = 2.5;

/// The catalogue metrics an axle metric reads (their derivatives too).
pub const AXLE_METRICS: [Metric; 4] = [
    Metric::SteerAngle,
    Metric::ContactPointX,
    Metric::ContactPointY,
    Metric::ContactPointZ,
];

/// Why a geometry has no axle metric, if it has none.
pub fn unavailable(geo: &Geometry) -> Option<String> {
    if geo.rack().is_none() {
        return Some("Ackermann needs a [rack] (both wheels steered by one rack)".into());
    }
    match geo.vehicle() {
        Some(v) if v.axle == crate::geometry::Axle::Front => None,
        Some(_) => Some("Ackermann needs a front axle: [vehicle] axle = \"front\"".into()),
        None => Some("Ackermann needs the wheelbase: [vehicle] wheelbase (a front axle)".into()),
    }
}

/// Every axle metric among `metrics` with its value and gradient in the
/// `n` directions of `tangents` (the study's coordinates, ties not yet
/// folded): `design` and `design_tangents` are the design pose's metrics
/// and their derivatives (with [`AXLE_METRICS`] among them).
#[allow(clippy::too_many_arguments)]
pub fn axle_values(
    geo: &Geometry,
    ws: &mut SweepWorkspace,
    settings: &NewtonSettings,
    tangents: &TangentWorkspace,
    groups: Groups,
    design: &MetricRow,
    design_tangents: &[MetricRow],
    metrics: &[StudyMetric],
) -> Result<Vec<(StudyMetric, f64, Vec<f64>)>, Rejection> {
    let mut out = Vec::new();
    let n = design_tangents.len();
    let data = AxleData::of(geo, design);
    let ax = geo.axes();
    let left_side = ax.outward.dot(&geo.frame().left()) > 0.0;
    let out_dir = [ax.outward.x, ax.outward.y, ax.outward.z];
    // d T = 2·sign(n·o)·(dn·o), n the design contact point, o outward.
    let n_out = out_dir[0] * design[Metric::ContactPointX]
        + out_dir[1] * design[Metric::ContactPointY]
        + out_dir[2] * design[Metric::ContactPointZ];
    let side = if n_out < 0.0 { -1.0 } else { 1.0 };
    for m in metrics {
        let StudyMetric::Ackermann { rack, error } = m else {
            continue;
        };
        let Some(wheelbase) = data.wheelbase else {
            continue;
        };
        let s = rack.abs();
        let half = (s / RACK_STEP_MM).ceil().max(1.0) as usize;
        let spec = SweepSpec {
            min: -s,
            max: s,
            steps: 2 * half + 1,
        };
        ws.solve_rack(geo, &spec, settings)?;
        let last = spec.steps - 1;
        let ends = [&ws.states[0], &ws.states[last]];
        let (mut minus, mut plus) = (Vec::with_capacity(1), Vec::with_capacity(1));
        evaluate_groups(geo, &ws.states[..1], groups, &mut minus);
        evaluate_groups(geo, &ws.states[last..], groups, &mut plus);
        let mut t_minus = vec![MetricRow::nan(); n];
        let mut t_plus = vec![MetricRow::nan(); n];
        tangents.step(geo, ends[0], groups, &mut t_minus);
        tangents.step(geo, ends[1], groups, &mut t_plus);
        let input = |i: usize, v: f64| Dual::<4>::variable(v, i);
        let (pct, err) = ackermann(
            input(0, plus[0][Metric::SteerAngle]),
            input(1, -minus[0][Metric::SteerAngle]),
            input(2, data.steer0),
            input(3, data.track),
            wheelbase,
            left_side,
        );
        let v = if *error { err } else { pct };
        let gradient = (0..n)
            .map(|k| {
                let dt = &design_tangents[k];
                let d_track = 2.0
                    * side
                    * (out_dir[0] * dt[Metric::ContactPointX]
                        + out_dir[1] * dt[Metric::ContactPointY]
                        + out_dir[2] * dt[Metric::ContactPointZ]);
                v.eps[0] * t_plus[k][Metric::SteerAngle] - v.eps[1] * t_minus[k][Metric::SteerAngle]
                    + v.eps[2] * dt[Metric::SteerAngle]
                    + v.eps[3] * d_track
            })
            .collect();
        out.push((m.clone(), v.re(), gradient));
    }
    Ok(out)
}
