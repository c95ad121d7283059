//! Wheel orientation and contact point.
//!
//! The outward unit spin axis is knuckle-fixed: a = R·a0, so da/dz = ω × a.
//! With the corner axes f (forward), o (outward), z (up) of
//! [`crate::conventions`]:
//!
//! * camber (the wheel's *inclination angle*, ISO 8855:2011 §7.1.16: the
//!   true angle between the wheel plane and the vertical, + top outboard)
//!   γ = −asin(a·z), dγ/dz = −(ȧ·z)/√(1 − (a·z)²);
//! * front-view camber (the *camber angle* of §7.1.17, resolved in the
//!   lateral–vertical plane) γ_fv = −atan2(a·z, a·o): equal to γ at zero
//!   toe, larger by 1/cos(toe) in its tangent otherwise;
//! * toe (§7.1.6) τ = atan2(a·f, a·o), + toe-in,
//!   dτ/dz = ((ȧ·f)(a·o) − (a·f)(ȧ·o))/((a·f)² + (a·o)²);
//! * steer angle (§7.1.1, + toward the vehicle's left on either side)
//!   δ = −(o·l)·τ, l the frame's left unit vector;
//! * contact point N = B0 + r·d with d = normalise(−z + (a·z)·a), the
//!   lowest point of the wheel disc;
//! * its rate ṅ for a wheel moving with the knuckle ([`lowest_point_rate`]);
//! * the paper's Eq. (13), γ13 = asin((B0 − N)·o / r).

use crate::conventions::CornerAxes;
use crate::math::{cross, dot, norm, normalize, Real};
use crate::mechanism::Pose;
use nalgebra::Vector3;

/// Camber (radians, + top outboard) of the outward unit spin axis `a`.
#[inline(always)]
pub fn camber<S: Real>(ax: &CornerAxes, a: &Vector3<S>) -> S {
    -(dot(a, &ax.up.map(S::cst)).clamp(-1.0, 1.0).asin())
}

/// Toe (radians, + toe-in) of the outward unit spin axis `a`.
#[inline(always)]
pub fn toe<S: Real>(ax: &CornerAxes, a: &Vector3<S>) -> S {
    dot(a, &ax.forward.map(S::cst)).atan2(dot(a, &ax.outward.map(S::cst)))
}

/// The lowest point of a disc of radius `r` at `centre` with unit axis `a`.
#[inline(always)]
pub fn lowest_point<S: Real>(
    centre: &Vector3<S>,
    a: &Vector3<S>,
    up: &Vector3<f64>,
    r: f64,
) -> Vector3<S> {
    let up = up.map(S::cst);
    let down = -up + a * dot(a, &up);
    centre + down * (S::cst(r) / norm(&down))
}

/// Rate of the lowest point of [`lowest_point`] for a centre moving at
/// `centre_rate` and an axis turning at `a_dot`: with u = −z + (a·z)a and
/// d = u/|u|, u̇ = (ȧ·z)a + (a·z)ȧ, ḋ = (u̇ − d(d·u̇))/|u| and ṅ = ċ + r·ḋ.
#[inline(always)]
pub fn lowest_point_rate<S: Real>(
    centre_rate: &Vector3<S>,
    a: &Vector3<S>,
    a_dot: &Vector3<S>,
    up: &Vector3<f64>,
    r: f64,
) -> Vector3<S> {
    let up = up.map(S::cst);
    let az = dot(a, &up);
    let u = -up + a * az;
    let len = norm(&u);
    let d = u / len;
    let u_dot = a * dot(a_dot, &up) + a_dot * az;
    centre_rate + (u_dot - d * dot(&d, &u_dot)) * (S::cst(r) / len)
}

/// First-order changes (dγ, dτ) of camber and toe for a change `da` of the
/// unit spin axis `a` (the formulas of the module docs with ȧ → da).
#[inline(always)]
pub fn angle_changes<S: Real>(ax: &CornerAxes, a: &Vector3<S>, da: &Vector3<S>) -> (S, S) {
    let (up, f, o) = (
        ax.up.map(S::cst),
        ax.forward.map(S::cst),
        ax.outward.map(S::cst),
    );
    let az = dot(a, &up);
    let d_camber = -dot(da, &up) / (S::cst(1.0) - az * az).sqrt();
    let (af, ao) = (dot(a, &f), dot(a, &o));
    let d_toe = (dot(da, &f) * ao - af * dot(da, &o)) / (af * af + ao * ao);
    (d_camber, d_toe)
}

/// The knuckle's rotation about the wheel's spin axis from design, rad, +
/// when its top turns forward: with `a0` the design spin axis, u0 the
/// wheel plane's upward direction at design (up less its part along a0,
/// normalised), the knuckle's copy of it R·u0 is turned from the wheel
/// plane's upward direction now (up less its part along a = R·a0) by
/// atan2(a·(u × R·u0), u·R·u0) about a; signed so that + is top forward on
/// either side.
#[inline]
pub fn knuckle_pitch<S: Real>(ax: &CornerAxes, pose: &Pose<S>, a0: &Vector3<S>) -> S {
    let up = ax.up.map(S::cst);
    let in_plane = |a: &Vector3<S>| normalize(&(up - a * dot(a, &up)));
    let a = crate::math::mul3(&pose.rot, a0);
    let turned = crate::math::mul3(&pose.rot, &in_plane(a0));
    let now = in_plane(&a);
    let design = a0.map(|v| v.re());
    let sense = if design.cross(&ax.up).dot(&ax.forward) < 0.0 {
        -1.0
    } else {
        1.0
    };
    dot(&a, &cross(&now, &turned)).atan2(dot(&now, &turned)) * S::cst(sense)
}
