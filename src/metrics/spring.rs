//! Spring point, spring length and motion ratio (the paper's Sec. 4.4).
//!
//! C = A + at·(B − A) on the spring link, moving with it, so
//! v_C = at·v_B (the paper's Eq. 19 for a point on a link pivoted at A).
//! The spring runs from C to the fixed body seat S: length L = |S − C|,
//! dL/dz = (C − S)·v_C / L, and the motion ratio MR = −dL/dz (spring
//! compression per unit bump).

use crate::geometry::Geometry;
use nalgebra::Vector3;

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SpringState {
    pub point: Vector3<f64>,
    pub length: f64,
    pub motion_ratio: f64,
}

/// Spring values for the spring link's knuckle joint at `b` moving at `v_b`
/// per unit travel.
pub fn spring_state(geo: &Geometry, b: &Vector3<f64>, v_b: &Vector3<f64>) -> SpringState {
    let a = geo.chassis[geo.spring.link];
    let point = a + (b - a) * geo.spring.at;
    let v_c = v_b * geo.spring.at;
    let d = point - geo.spring.body;
    let length = d.norm();
    SpringState {
        point,
        length,
        motion_ratio: -d.dot(&v_c) / length,
    }
}
