//! Anti-dive, anti-lift and anti-squat (Milliken & Milliken, *Race Car
//! Vehicle Dynamics*, SAE 1995, ch. 17; Gillespie, *Fundamentals of Vehicle
//! Dynamics*, SAE 1992, ch. 9).
//!
//! The reaction line runs from the contact point (outboard brakes or hub
//! drive) or the wheel centre (inboard brakes; drive through half-shafts)
//! to the side-view instant centre. θ is its side-view angle to the road,
//! positive when it rises toward the vehicle's centre of gravity (forward
//! for a rear axle, rearward for a front one): tan θ = s·slope, with the
//! slope of [`super::instant_centre::side_slope`] (rising forward) and
//! s = +1 for a rear axle, −1 for a front one. With wheelbase L, centre of
//! gravity height h and front brake share f_b:
//!
//! * anti-dive (front, braking) = 100·f_b·(L/h)·tan θ;
//! * anti-lift (rear, braking) = 100·(1 − f_b)·(L/h)·tan θ;
//! * anti-squat (rear, drive) = 100·(L/h)·tan θ;
//! * anti-lift (front, drive) = 100·(L/h)·tan θ.
//!
//! The side-view instant centre is that of the knuckle's bump motion as
//! hpopt solves it: the wheel-centre height driven, the rack held (the
//! steering wheel held, as on a rig). The tie rod is one of the knuckle's
//! constraints, so moving only the tie-rod points changes the knuckle's
//! motion, its side-view pitch rate and so θ: a bump-steer change also
//! changes anti-dive (configs/dw_bump_steer.toml: 25.1 → 26.8 %). A
//! definition from the arms' side-view poles alone (ignoring the tie rod)
//! would not see this; hpopt uses the knuckle's true motion because that is
//! what the brake reaction acts through.

use super::instant_centre::side_slope;
use crate::geometry::{Axle, Vehicle};
use crate::math::Real;
use nalgebra::Vector3;

/// An anti percentage: `share` of the longitudinal force on this axle,
/// reaction-point velocity `v` (knuckle velocity there, per mm of travel).
pub fn percent<S: Real>(
    v: &Vehicle,
    share: f64,
    forward: &Vector3<f64>,
    up: &Vector3<f64>,
    vel: &Vector3<S>,
) -> S {
    let s = match v.axle {
        Axle::Rear => 1.0,
        Axle::Front => -1.0,
    };
    side_slope(forward, up, vel) * (100.0 * share * s * v.wheelbase / v.cg_height)
}
