//! Study metrics of the axle: the Ackermann percentage and error and the
//! turning circle of the corner and its mirror image on one rack
//! ([`crate::metrics::axle_steer`]'s definitions) at a rack travel ±s at
//! design height, with exact gradients.
//!
//! The value reads three solved poses: this corner at +s (its steer angle
//! δ(s) and contact point), at −s (the other wheel's, −δ(−s), and its
//! contact point's forward coordinate) and at design (δ0, the contact
//! point giving the track T, the wheel centre giving the rear axle line).
//! Its gradient is the chain rule through
//! [`crate::metrics::axle_steer::ackermann`] and
//! [`crate::metrics::axle_steer::turning_circle`] evaluated in dual numbers
//! of those seven inputs, each input's derivative in the coordinates from
//! the exact tangents of its pose. The values at +s and at −s are the same
//! numbers (the axle is symmetric), so s is taken as |s|.

pub use super::measures::axle::{unavailable, AxleMeasure, AxleQuantity, AXLE_METRICS};
use super::measures::Kind;
use super::solved::Rejection;
use crate::geometry::Geometry;
use crate::kinematics::{NewtonSettings, SweepSpec, SweepWorkspace};
use crate::math::{Dual, Real};
use crate::metrics::axle_steer::{ackermann, turning_circle, AxleData};
use crate::metrics::{evaluate_groups, Groups, Metric, MetricRow};
use crate::sensitivity::TangentWorkspace;

/// The largest rack step (mm) of the march from design to ±s.
pub const RACK_STEP_MM: f64 = 2.5;

/// The rack march from −|s| to +|s| through the centre, in steps of at
/// most [`RACK_STEP_MM`] (its first and last states are the two locks).
fn rack_both_ways(s: f64) -> SweepSpec {
    let s = s.abs();
    let half = (s / RACK_STEP_MM).ceil().max(1.0) as usize;
    SweepSpec {
        min: -s,
        max: s,
        steps: 2 * half + 1,
    }
}

/// Every axle metric of `metrics` by its name, with its value and gradient in the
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
    metrics: &[AxleMeasure],
) -> Result<Vec<(String, f64, Vec<f64>)>, Rejection> {
    let mut out = Vec::new();
    let n = design_tangents.len();
    let data = AxleData::of(geo, design);
    let ax = geo.axes();
    let left_side = ax.outward.dot(&geo.frame().left()) > 0.0;
    let (out_dir, fwd) = (ax.outward, ax.forward);
    let point =
        |r: &MetricRow, x: Metric, y: Metric, z: Metric| nalgebra::Vector3::new(r[x], r[y], r[z]);
    let contact = |r: &MetricRow| {
        point(
            r,
            Metric::ContactPointX,
            Metric::ContactPointY,
            Metric::ContactPointZ,
        )
    };
    let centre = |r: &MetricRow| {
        point(
            r,
            Metric::WheelCentreX,
            Metric::WheelCentreY,
            Metric::WheelCentreZ,
        )
    };
    // d T = 2·sign(n·o)·(dn·o), n the design contact point, o outward.
    let side = if contact(design).dot(&out_dir) < 0.0 {
        -1.0
    } else {
        1.0
    };
    for m in metrics {
        let (rack, quantity) = (&m.rack, &m.quantity);
        let Some(wheelbase) = data.wheelbase else {
            continue;
        };
        let spec = rack_both_ways(*rack);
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
        // The inputs: δ(s), −δ(−s), δ0, T, f(s), f(−s), the rear axle line.
        let input = |i: usize, v: f64| Dual::<7>::variable(v, i);
        let (this, other, steer0) = (
            input(0, plus[0][Metric::SteerAngle]),
            input(1, -minus[0][Metric::SteerAngle]),
            input(2, data.steer0),
        );
        let v = match quantity {
            AxleQuantity::AckermannPct | AxleQuantity::AckermannError => {
                let (pct, err) = ackermann(
                    this,
                    other,
                    steer0,
                    -steer0,
                    input(3, data.track),
                    wheelbase,
                    left_side,
                );
                if *quantity == AxleQuantity::AckermannPct {
                    pct
                } else {
                    err
                }
            }
            AxleQuantity::TurningCircle => turning_circle(
                this,
                other,
                steer0,
                -steer0,
                input(4, contact(&plus[0]).dot(&fwd)),
                input(5, contact(&minus[0]).dot(&fwd)),
                input(6, data.rear_axle),
                left_side,
            ),
        };
        let gradient = (0..n)
            .map(|k| {
                let dt = &design_tangents[k];
                let d_track = 2.0 * side * contact(dt).dot(&out_dir);
                v.eps[0] * t_plus[k][Metric::SteerAngle] - v.eps[1] * t_minus[k][Metric::SteerAngle]
                    + v.eps[2] * dt[Metric::SteerAngle]
                    + v.eps[3] * d_track
                    + v.eps[4] * contact(&t_plus[k]).dot(&fwd)
                    + v.eps[5] * contact(&t_minus[k]).dot(&fwd)
                    + v.eps[6] * centre(dt).dot(&fwd)
            })
            .collect();
        out.push((m.name(), v.re(), gradient));
    }
    Ok(out)
}

/// The axle's row at rack travel +|s| at design height (both wheels,
/// [`crate::metrics::axle_steer::axle_steer`]): for summaries.
pub fn axle_at_full_rack(
    geo: &Geometry,
    s: f64,
) -> Result<crate::metrics::axle_steer::AxleSteerRow, crate::kinematics::SolveError> {
    let settings = NewtonSettings::default();
    let spec = rack_both_ways(s);
    let mut ws = SweepWorkspace::new();
    ws.solve_rack(geo, &spec, &settings)?;
    // Only the two locks are read.
    let last = spec.steps - 1;
    let (mut minus, mut plus) = (Vec::with_capacity(1), Vec::with_capacity(1));
    crate::metrics::evaluate_all(geo, &ws.states[..1], &mut minus);
    crate::metrics::evaluate_all(geo, &ws.states[last..], &mut plus);
    let design = crate::metrics::evaluate_state(
        geo,
        &crate::kinematics::KinematicState::design(geo, &settings)?,
    );
    let data = AxleData::of(geo, &design);
    let out = crate::metrics::axle_steer::axle_steer(
        geo,
        &data,
        &plus,
        &minus,
        crate::metrics::axle_steer::OtherWheel::Mirror,
    );
    Ok(out[0])
}
