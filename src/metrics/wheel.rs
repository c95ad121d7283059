//! Wheel orientation and contact point.
//!
//! The outward unit spin axis is knuckle-fixed: a = R·a0, so da/dz = ω × a.
//! With the corner axes f (forward), o (outward), z (up) of
//! [`crate::conventions`]:
//!
//! * camber γ = −asin(a·z), dγ/dz = −(ȧ·z)/√(1 − (a·z)²);
//! * toe τ = atan2(a·f, a·o), dτ/dz = ((ȧ·f)(a·o) − (a·f)(ȧ·o))/((a·f)² + (a·o)²);
//! * contact point N = B0 + r·d with d = normalise(−z + (a·z)·a), the lowest
//!   point of the wheel disc;
//! * the paper's Eq. (13), γ13 = asin((B0 − N)·o / r): the front-view
//!   camber from the wheel-centre and contact-point lateral positions.

use crate::conventions::CornerAxes;
use crate::geometry::Geometry;
use nalgebra::Vector3;

/// Orientation values of the wheel at one pose (radians, mm).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WheelState {
    pub spin_axis: Vector3<f64>,
    pub camber: f64,
    pub toe: f64,
    pub camber_eq13: f64,
    pub contact_point: Vector3<f64>,
    /// dγ/dz, rad/mm.
    pub camber_rate: f64,
    /// dτ/dz, rad/mm.
    pub toe_rate: f64,
}

/// The lowest point of a disc of radius `r` at `centre` with unit axis `a`.
pub fn lowest_point(
    centre: &Vector3<f64>,
    a: &Vector3<f64>,
    up: &Vector3<f64>,
    r: f64,
) -> Vector3<f64> {
    let down = -up + a * a.dot(up);
    centre + down * (r / down.norm())
}

/// First-order changes (dγ, dτ) of camber and toe for a change `da` of the
/// unit spin axis `a` (the formulas of the module docs with ȧ → da).
pub fn angle_changes(ax: &CornerAxes, a: &Vector3<f64>, da: &Vector3<f64>) -> (f64, f64) {
    let az = a.dot(&ax.up);
    let d_camber = -da.dot(&ax.up) / (1.0 - az * az).sqrt();
    let (af, ao) = (a.dot(&ax.forward), a.dot(&ax.outward));
    let d_toe = (da.dot(&ax.forward) * ao - af * da.dot(&ax.outward)) / (af * af + ao * ao);
    (d_camber, d_toe)
}

/// Wheel values for the wheel centre `centre`, outward unit spin axis `a`
/// and knuckle angular velocity per unit travel `omega`.
pub fn wheel_state(
    geo: &Geometry,
    centre: &Vector3<f64>,
    a: &Vector3<f64>,
    omega: &Vector3<f64>,
) -> WheelState {
    let ax = &geo.axes;
    let a = *a;
    let a_dot = omega.cross(&a);
    let camber = ax.camber(&a);
    let toe = ax.toe(&a);
    let (camber_rate, toe_rate) = angle_changes(ax, &a, &a_dot);
    let contact_point = lowest_point(centre, &a, &ax.up, geo.radius);
    let camber_eq13 = ((centre - contact_point).dot(&ax.outward) / geo.radius)
        .clamp(-1.0, 1.0)
        .asin();
    WheelState {
        spin_axis: a,
        camber,
        toe,
        camber_eq13,
        contact_point,
        camber_rate,
        toe_rate,
    }
}
