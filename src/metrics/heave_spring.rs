//! The third (heave) spring across the axle, between the two rockers (or
//! on a T-bar's shaft, [`to_seat`]).
//!
//! It runs from P, a point of this corner's rocker, to M(Q), the mirror
//! image (y → −y in the file's frame, the axle's centre plane) of a point Q
//! of the same rocker: the other corner's rocker is this one's mirror
//! image. With d = P − M(Q), L = |d| and u = d/L:
//!
//! * heave (both wheels at travel s): Q's mirror moves as M(v_Q), so
//!   dL/ds = u·(v_P − M v_Q);
//! * roll (this wheel at s0 + δ, the other at s0 − δ): the mirror point
//!   moves the opposite way, dL/dδ = u·(v_P + M v_Q) — identically 0 when
//!   Q = P (d is then lateral and v_P + M v_P has no lateral part);
//!
//! v the rocker points' velocities per mm of travel. The ratios are −dL/ds
//! (+ when bump compresses the spring), the convention of the corner
//! spring's installation ratio. Its wheel rate in heave: the energy
//! ½·k₃·(ratio·s)² is shared by the two wheels, k₃·ratio²/2 each.

use crate::math::{dot, norm, Real};
use nalgebra::Vector3;

/// The heave spring's length, its ratios in heave and roll and its wheel
/// rate in heave (when it has a rate).
#[derive(Debug, Clone, Copy)]
pub struct HeaveSpringValues<S> {
    pub length: S,
    pub heave_ratio: S,
    pub roll_ratio: S,
    pub wheel_rate: Option<S>,
}

/// From P and Q (this corner's rocker points) and their velocities per mm
/// of travel, `rate` the spring's (N/mm).
#[inline]
pub fn values<S: Real>(
    p: &Vector3<S>,
    v_p: &Vector3<S>,
    q: &Vector3<S>,
    v_q: &Vector3<S>,
    rate: Option<f64>,
) -> HeaveSpringValues<S> {
    between(
        p,
        v_p,
        &crate::conventions::mirror(q),
        &crate::conventions::mirror(v_q),
        rate,
    )
}

/// From P on this corner's rocker and Q on the other corner's, with their
/// velocities per mm of each corner's own travel (`values` with Q and its
/// velocity already the other corner's: the mirror image's, or a given
/// corner's, `[axle] other`).
#[inline]
pub fn between<S: Real>(
    p: &Vector3<S>,
    v_p: &Vector3<S>,
    q: &Vector3<S>,
    v_q: &Vector3<S>,
    rate: Option<f64>,
) -> HeaveSpringValues<S> {
    let d = p - q;
    let length = norm(&d);
    let heave_ratio = -dot(&d, &(v_p - v_q)) / length;
    let roll_ratio = -dot(&d, &(v_p + v_q)) / length;
    HeaveSpringValues {
        length,
        heave_ratio,
        roll_ratio,
        wheel_rate: rate.map(|k| heave_ratio * heave_ratio * S::cst(0.5 * k)),
    }
}

/// A T-bar's third spring, from P (a point of the T-bar's shaft, which
/// pitches with the lever) to its seat B on the body, `v_p` P's velocity
/// per mm of travel in heave: L = |P − B|, heave ratio −u·v_P. In roll
/// the lever does not pitch and P, on the shaft's axis, does not move as
/// the lever turns about it (`TBar::twist_rate`): the roll ratio is 0.
#[inline]
pub fn to_seat<S: Real>(
    p: &Vector3<S>,
    v_p: &Vector3<S>,
    seat: &Vector3<S>,
    rate: Option<f64>,
) -> HeaveSpringValues<S> {
    let d = p - seat;
    let length = norm(&d);
    let heave_ratio = -dot(&d, v_p) / length;
    HeaveSpringValues {
        length,
        heave_ratio,
        roll_ratio: S::cst(0.0),
        wheel_rate: rate.map(|k| heave_ratio * heave_ratio * S::cst(0.5 * k)),
    }
}
