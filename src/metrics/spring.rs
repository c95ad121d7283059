//! Spring length and motion ratio (the paper's Sec. 4.4).
//!
//! For a spring between its lower end C (on a link, an arm or the knuckle)
//! and the fixed body seat S: L = |C − S|, dL/dz = (C − S)·v_C / L and the
//! motion ratio MR = −dL/dz (spring compression per unit bump). On a link
//! pivoted at A, C = A + at·(B − A) moves at v_C = v_A + at·(v_B − v_A)
//! (the paper's Eq. 19 for v_A = 0). On a strut, L = strut length + offset
//! and MR = −d(strut length)/dz. The wheel rate is rate·MR².
//!
//! MR is the installation ratio (spring per wheel travel); its inverse,
//! wheel per spring travel, is the motion ratio in the sense of the
//! race-car literature, given both as the derivative 1/MR and as the
//! secant from design, travel / (L₀ − L).

use crate::math::{dot, norm, Real};
use nalgebra::Vector3;

/// (length, motion ratio) of a spring from `c` (moving at `v_c`) to the seat `s`.
#[inline(always)]
pub fn length_and_ratio<S: Real>(c: &Vector3<S>, v_c: &Vector3<S>, s: &Vector3<S>) -> (S, S) {
    let d = c - s;
    let length = norm(&d);
    (length, -dot(&d, v_c) / length)
}

/// Below this |travel| (mm) the secant motion ratio is its limit, the
/// instantaneous ratio: L₀ − L would be all rounding (at 1e-6 mm of travel
/// its relative error is ~1e-8, the secant's own departure from the
/// derivative ~1e-9).
pub const SECANT_MIN_TRAVEL_MM: f64 = 1e-6;

/// Wheel travel per coil-over compression from design, `travel` /
/// `compression`; at design (|travel| below [`SECANT_MIN_TRAVEL_MM`]) the
/// limit 1 / `installation_ratio`.
#[inline]
pub fn secant_motion_ratio<S: Real>(travel: S, compression: S, installation_ratio: S) -> S {
    if travel.re().abs() < SECANT_MIN_TRAVEL_MM {
        S::cst(1.0) / installation_ratio
    } else {
        travel / compression
    }
}
