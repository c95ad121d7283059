//! Both front wheels on one rack: steer angles, Ackermann, steering ratio
//! and turning circle, from the steering sweep of one corner.
//!
//! The axle is the corner and its mirror image on one rack. A rack travel
//! s moves both tie rods the same way; the mirror image sees it as −s in
//! its own (mirrored) rack direction, so the other wheel at s is the mirror
//! image of this corner at −s: its steer angle (ISO 8855:2011 §7.1.1, + to
//! the left) is −δ(−s), its toe (+ in) toe(−s), its steer rate δ'(−s), its
//! contact point the mirror of this corner's at −s.
//!
//! Definitions (inner is the wheel on the side the car turns to, the left
//! one when the mean steer angle is +; Ackermann takes each wheel's steer
//! angle from straight ahead — its value at design, so static toe is not
//! counted as steer — and their magnitudes δ_i, δ_o):
//!
//! * steering-wheel angle H = σ·360°·s/c, c the rack's travel per pinion
//!   turn (`[steering] c_factor`), σ = ±1 so that H is + when the mean
//!   steer angle is + (a left turn: the wheel turned counter-clockwise);
//!   overall steering ratio dH/dδ_mean (instantaneous, from the steering
//!   twists);
//! * Ackermann: the ideal inner angle for the outer δ_o is δ_i* with
//!   cot δ_o − cot δ_i* = T/L (both wheels' normals meet on the rear axle
//!   line; L the wheelbase, T the track between the contact points at
//!   design); Ackermann error δ_i − δ_i*; Ackermann percentage
//!   100·(δ_i − δ_o)/(δ_i* − δ_o) (0 % parallel steer, 100 % ideal, < 0
//!   anti-Ackermann), undefined at the centre where both vanish;
//! * turning circle (with the outer wheel's actual heading δ_o, static toe
//!   included; undefined at the centre): the diameter through the outer
//!   wheel's contact point
//!   P_o of the circle about the turn centre on the rear axle line (the
//!   line normal to the outer wheel's heading through P_o meets the rear
//!   axle line, L behind the front axle's design wheel centre):
//!   2·(f(P_o) − f_rear)/sin δ_o, f the forward coordinate (kerb to kerb,
//!   SAE J695's turning diameter of the outer front wheel's track).

use super::{Metric, MetricRow};
use crate::conventions::DEG_PER_RAD;
use crate::geometry::Geometry;
use crate::math::Real;

/// One rack step of the axle.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct AxleSteerRow {
    pub rack_mm: f64,
    /// NaN without a c-factor.
    pub steering_wheel_deg: f64,
    pub left_steer_deg: f64,
    pub right_steer_deg: f64,
    pub left_toe_deg: f64,
    pub right_toe_deg: f64,
    pub mean_steer_deg: f64,
    /// dH/dδ_mean; NaN without a c-factor.
    pub steering_ratio: f64,
    /// NaN without a wheelbase, at the centre, or past the ideal's range.
    pub ackermann_pct: f64,
    pub ackermann_error_deg: f64,
    pub turning_circle_mm: f64,
}

/// What the axle needs besides the two sweeps.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AxleData {
    /// Rack travel per pinion turn, mm.
    pub c_factor: Option<f64>,
    /// Wheelbase, mm (a front axle).
    pub wheelbase: Option<f64>,
    /// The track between the contact points at design, mm.
    pub track: f64,
    /// Forward coordinate of the rear axle line, mm.
    pub rear_axle: f64,
    /// This corner's steer angle at design (straight ahead), deg.
    pub steer0: f64,
    /// The other wheel's at design, deg (−`steer0` for the mirror image).
    pub other_steer0: f64,
}

impl AxleData {
    /// The axle of `geo` (its `[vehicle]` wheelbase when it is a front
    /// axle; its c-factor) whose design contact point is `design`.
    pub fn of(geo: &Geometry, design: &MetricRow) -> AxleData {
        let ax = geo.axes();
        let n = nalgebra::Vector3::new(
            design[Metric::ContactPointX],
            design[Metric::ContactPointY],
            design[Metric::ContactPointZ],
        );
        let wc = geo.wheel_centre();
        let wheelbase = geo
            .vehicle()
            .filter(|v| v.axle == crate::geometry::Axle::Front)
            .map(|v| v.wheelbase);
        AxleData {
            c_factor: geo.c_factor(),
            wheelbase,
            track: 2.0 * n.dot(&ax.outward).abs(),
            rear_axle: wc.dot(&ax.forward) - wheelbase.unwrap_or(f64::NAN),
            steer0: design[Metric::SteerAngle],
            other_steer0: -design[Metric::SteerAngle],
        }
    }

    /// The axle of `geo` and a given other corner (`[axle] other`) whose
    /// design rows are `design` and `other_design`: the track between the
    /// two design contact points, the other wheel's own design steer angle.
    pub fn with_other(geo: &Geometry, design: &MetricRow, other_design: &MetricRow) -> AxleData {
        let ax = geo.axes();
        let n = |r: &MetricRow| {
            nalgebra::Vector3::new(
                r[Metric::ContactPointX],
                r[Metric::ContactPointY],
                r[Metric::ContactPointZ],
            )
        };
        AxleData {
            track: (n(design) - n(other_design)).dot(&ax.outward).abs(),
            other_steer0: other_design[Metric::SteerAngle],
            ..AxleData::of(geo, design)
        }
    }
}

/// The axle's other wheel in [`axle_steer`]'s `opposite` rows.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum OtherWheel {
    /// This corner's mirror image: `opposite[j]` is this corner at −s_j.
    Mirror,
    /// A given corner: `opposite[j]` is that corner at `sense`·s_j of its
    /// own rack (`sense` = ±1, its rack direction against this one's).
    Given { sense: f64 },
}

/// The axle's rows: `rows[j]` this corner at rack s_j, `opposite[j]` the
/// other wheel's row at the same rack displacement as `other` says (both
/// from the steering sweep at design height).
pub fn axle_steer(
    geo: &Geometry,
    data: &AxleData,
    rows: &[MetricRow],
    opposite: &[MetricRow],
    other: OtherWheel,
) -> Vec<AxleSteerRow> {
    // The other wheel's steer angle (+ left) and its rate per mm of this
    // corner's rack travel.
    let (steer_sign, rate_sign) = match other {
        OtherWheel::Mirror => (-1.0, 1.0),
        OtherWheel::Given { sense } => (1.0, sense),
    };
    let ax = geo.axes();
    let left_side = ax.outward.dot(&geo.frame().left()) > 0.0;
    // σ: the sign that makes the steering-wheel angle + with the mean steer.
    let centre = rows
        .iter()
        .zip(opposite)
        .min_by(|a, b| a.0[Metric::Rack].abs().total_cmp(&b.0[Metric::Rack].abs()));
    let sigma = match centre {
        Some((r, o)) if r[Metric::SteerRate] + rate_sign * o[Metric::SteerRate] < 0.0 => -1.0,
        _ => 1.0,
    };
    rows.iter()
        .zip(opposite)
        .map(|(r, o)| {
            let s = r[Metric::Rack];
            let (this, other) = (r[Metric::SteerAngle], steer_sign * o[Metric::SteerAngle]);
            let (left, right) = if left_side {
                (this, other)
            } else {
                (other, this)
            };
            let (toe_this, toe_other) = (r[Metric::Toe], o[Metric::Toe]);
            let (left_toe, right_toe) = if left_side {
                (toe_this, toe_other)
            } else {
                (toe_other, toe_this)
            };
            let mean = 0.5 * (left + right);
            let mean_rate = 0.5 * (r[Metric::SteerRate] + rate_sign * o[Metric::SteerRate]);
            let (hwa, ratio) = match data.c_factor {
                Some(c) => (sigma * 360.0 * s / c, sigma * 360.0 / c / mean_rate),
                None => (f64::NAN, f64::NAN),
            };
            // The outer wheel's contact point is this corner's when this
            // corner is outer, else the mirror of this corner's at −s (the
            // same forward coordinate).
            let forward = |row: &MetricRow| {
                nalgebra::Vector3::new(
                    row[Metric::ContactPointX],
                    row[Metric::ContactPointY],
                    row[Metric::ContactPointZ],
                )
                .dot(&ax.forward)
            };
            let (pct, err, circle) = match data.wheelbase {
                Some(l) => {
                    let (pct, err) = ackermann(
                        this,
                        other,
                        data.steer0,
                        data.other_steer0,
                        data.track,
                        l,
                        left_side,
                    );
                    let circle = turning_circle(
                        this,
                        other,
                        data.steer0,
                        data.other_steer0,
                        forward(r),
                        forward(o),
                        data.rear_axle,
                        left_side,
                    );
                    (pct, err, circle)
                }
                None => (f64::NAN, f64::NAN, f64::NAN),
            };
            AxleSteerRow {
                rack_mm: s,
                steering_wheel_deg: hwa,
                left_steer_deg: left,
                right_steer_deg: right,
                left_toe_deg: left_toe,
                right_toe_deg: right_toe,
                mean_steer_deg: mean,
                steering_ratio: ratio,
                ackermann_pct: pct,
                ackermann_error_deg: err,
                turning_circle_mm: circle,
            }
        })
        .collect()
}

/// Each wheel's steer angle from straight ahead, (left, right), deg:
/// `steer0` this corner's at design, `other0` the other's.
fn deltas<R: Real>(this: R, other: R, steer0: R, other0: R, left_side: bool) -> (R, R) {
    if left_side {
        (this - steer0, other - other0)
    } else {
        (other - other0, this - steer0)
    }
}

/// Ackermann percentage and error (deg) at one rack position, generic so a
/// study differentiates it exactly: `this` this corner's steer angle at s,
/// `other` the other wheel's (−δ(−s), the mirror image at −s), `steer0`
/// this corner's at design and `other0` the other's (−`steer0` for the
/// mirror image) (deg), `track` the track between the design contact
/// points and `wheelbase` (mm); definitions in the module notes.
/// NaN where undefined: at the centre, or an outer angle past the ideal's
/// range (cot δo ≤ T/L).
pub fn ackermann<R: Real>(
    this: R,
    other: R,
    steer0: R,
    other0: R,
    track: R,
    wheelbase: f64,
    left_side: bool,
) -> (R, R) {
    let nan = (R::cst(f64::NAN), R::cst(f64::NAN));
    let (dl, dr) = deltas(this, other, steer0, other0, left_side);
    let sum = (dl + dr).re();
    let (inner, outer) = if sum > 0.0 {
        (dl.abs(), dr.abs())
    } else {
        (dr.abs(), dl.abs())
    };
    if !(outer.re() > 0.0 && sum != 0.0) {
        return nan;
    }
    let (di, d_o) = (inner / DEG_PER_RAD, outer / DEG_PER_RAD);
    let cot_ideal = R::one() / d_o.tan() - track / wheelbase;
    if !(cot_ideal.re() > 0.0) {
        return nan;
    }
    let ideal = (R::one() / cot_ideal).atan();
    (
        (di - d_o) * 100.0 / (ideal - d_o),
        (di - ideal) * DEG_PER_RAD,
    )
}

/// The turning circle (mm, kerb to kerb) at one rack position, generic:
/// `this`, `other`, `steer0`, `other0` as for [`ackermann`]; `forward_this` the
/// forward coordinate of this corner's contact point at s, `forward_other`
/// that of this corner at −s (the other wheel's: a mirror image keeps the
/// forward coordinate), `rear_axle` the rear axle line's. NaN at the
/// centre.
#[allow(clippy::too_many_arguments)]
pub fn turning_circle<R: Real>(
    this: R,
    other: R,
    steer0: R,
    other0: R,
    forward_this: R,
    forward_other: R,
    rear_axle: R,
    left_side: bool,
) -> R {
    let (dl, dr) = deltas(this, other, steer0, other0, left_side);
    let sum = (dl + dr).re();
    let turning_left = sum > 0.0;
    let outer = if turning_left { dr.abs() } else { dl.abs() };
    if !(outer.re() > 0.0 && sum != 0.0) {
        return R::cst(f64::NAN);
    }
    let (left, right) = if left_side {
        (this, other)
    } else {
        (other, this)
    };
    // The outer wheel's heading, static toe included.
    let outer_heading = if turning_left {
        right.abs()
    } else {
        left.abs()
    };
    let this_is_outer = turning_left != left_side;
    let forward = if this_is_outer {
        forward_this
    } else {
        forward_other
    } - rear_axle;
    forward * 2.0 / (outer_heading / DEG_PER_RAD).sin()
}
