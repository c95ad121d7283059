//! A rocker's angle and its pushrod's angle to the arm it acts on.
//!
//! * Rocker angle: the rotation R of the rocker from design is a turn about
//!   its hinge axis u (the design axis from its first to its second point;
//!   the hinge keeps R·u = u). With n ⊥ u a unit normal, the angle is
//!   θ = atan2(u·(n × R n), n·R n), signed by the rocker's sense (+ in the
//!   sense bump travel turns it at design,
//!   [`crate::geometry::Rocker::sense`]).
//! * Pushrod angle to its arm: with d the rod from its wheel end to its
//!   rocker end and m the normal of the arm's plane (its two pivots and its
//!   outer joint, now) turned upward, asin(d·m / (|d||m|)): + when the
//!   rocker end lies above the arm's plane.

use super::evaluate::StepInput;
use crate::geometry::{Pushrod, Rocker};
use crate::math::{cross, dot, norm, normalize, Real};
use crate::mechanism::joint::normals_of;
use crate::mechanism::{Arm, Joint, Placement};
use nalgebra::Vector3;

/// The rocker's angle from design, radians.
pub fn angle<S: Real>(inp: &StepInput<S>, r: &Rocker) -> S {
    let geo = inp.geo;
    let hint = match &geo.mechanism().joints[r.joint] {
        Joint::Revolute(h) => h.hint,
        _ => 0,
    };
    let p = |k: usize| inp.design.points[r.axis[k].index()];
    let u = normalize(&(p(1) - p(0)));
    let [n, _] = normals_of(&u, hint);
    let rn = inp.poses[r.body].rot * n;
    dot(&u, &cross(&n, &rn)).atan2(dot(&n, &rn)) * S::cst(r.sense)
}

/// The rocker's angle per mm of travel, rad/mm (its bump twist about its
/// axis, signed like [`angle`]).
pub fn angle_rate<S: Real>(inp: &StepInput<S>, r: &Rocker) -> S {
    turn_about(inp, r, &inp.bumps[r.body].angular)
}

/// An angular velocity's component about the rocker's axis, signed like
/// [`angle`] (another body's turn about the same hinge line: the other end
/// of a U-bar).
pub fn turn_about<S: Real>(inp: &StepInput<S>, r: &Rocker, angular: &Vector3<S>) -> S {
    let p = |k: usize| inp.design.points[r.axis[k].index()];
    let u0 = normalize(&(p(1) - p(0)));
    // The axis now (the hinge keeps it; turned for rounding's sake).
    let u = inp.poses[r.body].rot * u0;
    dot(angular, &u) * S::cst(r.sense)
}

/// The rod's angle to the plane of `arm`, radians.
pub fn rod_arm_angle<S: Real>(pl: &Placement<S>, rod: &Pushrod, arm: &Arm, up: &Vector3<f64>) -> S {
    let d = pl.point(rod.rocker) - pl.point(rod.outer);
    let p0 = pl.point(arm.pivots[0]);
    let m = cross(&(pl.point(arm.pivots[1]) - p0), &(pl.point(arm.outer) - p0));
    let up = up.map(S::cst);
    let m = if dot(&m, &up).re() < 0.0 { -m } else { m };
    (dot(&d, &m) / (norm(&d) * norm(&m)))
        .clamp(-1.0, 1.0)
        .asin()
}
