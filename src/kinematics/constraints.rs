//! The constraint equations Φ(x) = 0 of the position solve and their
//! analytic Jacobian.
//!
//! With e_i = B_i − A_i, ê_i = e_i/|e_i| and r_i = B_i − c:
//!
//! * Φ_i = |e_i| − L_i, i = 1..5 (each link keeps its design length);
//! * Φ_6 = c·z − (B0,design·z + travel) (the wheel centre at the target height).
//!
//! For a spatial increment (δc, δθ), δB_i = δc + δθ × r_i, so
//! δΦ_i = ê_i·δc + (r_i × ê_i)·δθ and δΦ_6 = z·δc: the rows of J are
//! [ê_iᵀ, (r_i × ê_i)ᵀ] and [zᵀ, 0]. The same rows, with e_i the link
//! vector, are the paper's Eq. (4) e_AiBi·v_Bi = 0 after substituting Eq. (3).

use super::lu6::JacobianRows;
use super::KnucklePose;
use crate::geometry::{Geometry, LINKS};
use nalgebra::{Vector3, Vector6};

/// The knuckle joints B_i at `pose`.
#[inline]
pub fn knuckle_points(geo: &Geometry, pose: &KnucklePose) -> [Vector3<f64>; LINKS] {
    std::array::from_fn(|i| pose.point(&geo.wheel_centre, &geo.knuckle[i]))
}

/// The links' current unit vectors ê_i and lengths |e_i|, computed once
/// for both the residual and the Jacobian.
#[derive(Debug, Clone, Copy)]
pub struct Links {
    pub unit: [Vector3<f64>; LINKS],
    pub length: [f64; LINKS],
}

/// ê_i and |e_i| for the knuckle joints `b`.
#[inline]
pub fn links(geo: &Geometry, b: &[Vector3<f64>; LINKS]) -> Links {
    let mut unit = [Vector3::zeros(); LINKS];
    let mut length = [0.0; LINKS];
    for i in 0..LINKS {
        let e = b[i] - geo.chassis[i];
        length[i] = e.norm();
        unit[i] = e / length[i];
    }
    Links { unit, length }
}

/// Residual Φ at `pose` for the target `travel`.
pub fn residual(geo: &Geometry, l: &Links, pose: &KnucklePose, travel: f64) -> Vector6<f64> {
    let mut r = Vector6::zeros();
    for i in 0..LINKS {
        r[i] = l.length[i] - geo.link_lengths[i];
    }
    r[5] = (pose.centre - geo.wheel_centre).dot(&geo.axes.up) - travel;
    r
}

/// Jacobian dΦ/d(δc, δθ) at `pose`: its five link rows (the height row
/// [zᵀ, 0] is implied by [`super::lu6`]).
pub fn jacobian(l: &Links, b: &[Vector3<f64>; LINKS], pose: &KnucklePose) -> JacobianRows {
    let mut j = [[0.0; 6]; LINKS];
    for (i, row) in j.iter_mut().enumerate() {
        let e = l.unit[i];
        let m = (b[i] - pose.centre).cross(&e);
        *row = [e.x, e.y, e.z, m.x, m.y, m.z];
    }
    JacobianRows(j)
}

/// Largest absolute link-length error among the first five residuals, and its link (0-based).
pub fn worst_link(r: &Vector6<f64>) -> (usize, f64) {
    let mut worst = (0, r[0].abs());
    for i in 1..LINKS {
        if r[i].abs() > worst.1 || r[i].is_nan() {
            worst = (i, r[i].abs());
        }
    }
    worst
}
