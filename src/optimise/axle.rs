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
//!
//! With the axle's other corner given (`[axle] other`, [`crate::optimise::Study::other`])
//! the other wheel is that corner's own solve at its rack travel (± |s| as
//! its rack's sense) and at design, held as given: its steer angle, design
//! steer angle and contact point enter as constants, and the track is
//! between the two design contact points (as `axle_steer.csv`'s), the
//! axle read at this corner's rack travel +|s|.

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

/// +1 when the other corner's rack points as this one's, −1 when it is
/// the reverse (a mirrored file's): its rack travel is this × this
/// corner's (`[axle] other`'s `rack_sense`).
fn rack_sense(geo: &Geometry, other: &Geometry) -> f64 {
    match (geo.rack(), other.rack()) {
        (Some(a), Some(b)) => a.direction.dot(&b.direction).signum(),
        _ => 1.0,
    }
}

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
    other: Option<&Geometry>,
) -> Result<Vec<(String, f64, Vec<f64>)>, Rejection> {
    let mut out = Vec::new();
    let n = design_tangents.len();
    // The given other corner at design and its rack's sense.
    let given = match other {
        Some(o) => {
            let st = crate::kinematics::KinematicState::design(o, settings)?;
            Some((
                o,
                crate::metrics::evaluate_state(o, &st),
                rack_sense(geo, o),
            ))
        }
        None => None,
    };
    let data = match &given {
        Some((_, od, _)) => AxleData::with_other(geo, design, od),
        None => AxleData::of(geo, design),
    };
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
    // d T = 2·sign(n·o)·(dn·o), n the design contact point, o outward
    // (with a given other corner, T = |(n − n_other)·o|: sign·(dn·o)).
    let (side, track_factor) = match &given {
        Some((_, od, _)) => (
            if (contact(design) - contact(od)).dot(&out_dir) < 0.0 {
                -1.0
            } else {
                1.0
            },
            1.0,
        ),
        None => (
            if contact(design).dot(&out_dir) < 0.0 {
                -1.0
            } else {
                1.0
            },
            2.0,
        ),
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
        // The given other corner at its rack travel of +|s|.
        let given_at = match &given {
            Some((o, _, sense)) => {
                let mut w = SweepWorkspace::new();
                w.solve_rack(o, &rack_both_ways(*rack), settings)?;
                let k = if *sense > 0.0 { w.states.len() - 1 } else { 0 };
                let mut r = Vec::with_capacity(1);
                evaluate_groups(o, &w.states[k..k + 1], groups, &mut r);
                Some(r[0])
            }
            None => None,
        };
        // The inputs: δ(s), −δ(−s) (or the given wheel's δ), δ0, T, f(s),
        // f(−s) (or the given wheel's), the rear axle line.
        let input = |i: usize, v: f64| Dual::<7>::variable(v, i);
        let (this, steer0) = (input(0, plus[0][Metric::SteerAngle]), input(2, data.steer0));
        let (other, other_steer0, other_row) = match &given_at {
            Some(r) => (
                Dual::<7>::cst(r[Metric::SteerAngle]),
                Dual::<7>::cst(data.other_steer0),
                r,
            ),
            None => (input(1, -minus[0][Metric::SteerAngle]), -steer0, &minus[0]),
        };
        let v = match quantity {
            AxleQuantity::AckermannPct | AxleQuantity::AckermannError => {
                let (pct, err) = ackermann(
                    this,
                    other,
                    steer0,
                    other_steer0,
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
                other_steer0,
                input(4, contact(&plus[0]).dot(&fwd)),
                // The given wheel's contact point is held: a constant.
                if given_at.is_some() {
                    Dual::<7>::cst(contact(other_row).dot(&fwd))
                } else {
                    input(5, contact(other_row).dot(&fwd))
                },
                input(6, data.rear_axle),
                left_side,
            ),
        };
        let gradient = (0..n)
            .map(|k| {
                let dt = &design_tangents[k];
                let d_track = track_factor * side * contact(dt).dot(&out_dir);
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
/// [`crate::metrics::axle_steer::axle_steer`]; with `other`, the given
/// other corner at its own rack travel): for summaries.
pub fn axle_at_full_rack(
    geo: &Geometry,
    other: Option<&Geometry>,
    s: f64,
) -> Result<crate::metrics::axle_steer::AxleSteerRow, crate::kinematics::SolveError> {
    use crate::metrics::axle_steer::{axle_steer, OtherWheel};
    let settings = NewtonSettings::default();
    let spec = rack_both_ways(s);
    // Only the two locks are read: this corner's at +|s| and the other
    // wheel's (this corner's at −|s|, or the given corner's at its rack
    // travel).
    let locks =
        |g: &Geometry| -> Result<(MetricRow, MetricRow, MetricRow), crate::kinematics::SolveError> {
            let mut ws = SweepWorkspace::new();
            ws.solve_rack(g, &spec, &settings)?;
            let last = spec.steps - 1;
            let (mut minus, mut plus) = (Vec::with_capacity(1), Vec::with_capacity(1));
            crate::metrics::evaluate_all(g, &ws.states[..1], &mut minus);
            crate::metrics::evaluate_all(g, &ws.states[last..], &mut plus);
            let design = crate::metrics::evaluate_state(
                g,
                &crate::kinematics::KinematicState::design(g, &settings)?,
            );
            Ok((minus[0], plus[0], design))
        };
    let (minus, plus, design) = locks(geo)?;
    let out = match other {
        None => axle_steer(
            geo,
            &AxleData::of(geo, &design),
            &[plus],
            &[minus],
            OtherWheel::Mirror,
        ),
        Some(o) => {
            let sense = rack_sense(geo, o);
            let (o_minus, o_plus, o_design) = locks(o)?;
            axle_steer(
                geo,
                &AxleData::with_other(geo, &design, &o_design),
                &[plus],
                &[if sense > 0.0 { o_plus } else { o_minus }],
                OtherWheel::Given { sense },
            )
        }
    };
    Ok(out[0])
}
