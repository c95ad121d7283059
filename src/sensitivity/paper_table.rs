//! The paper's sensitivity matrix (Eqs. 20–22) and its Table 1.
//!
//! {q} = \[A\]⁻¹{f} (Eq. 20); for a hard-point coordinate s,
//! W = ∂\[A\]⁻¹/∂s = −\[A\]⁻¹(∂\[A\]/∂s)\[A\]⁻¹ (Eqs. 21–22), with ∂\[A\]/∂s from
//! [`crate::kinematics::velocity_method::assemble_derivative`]. {f} does not
//! depend on s, so ∂q/∂s = W·{f}: the change of every knuckle velocity per
//! unit bump for a unit move of s.
//!
//! Table 1 is the entry of v_B0,y, read outward: T(s) = o_y·(W·f)_{v_B0,y},
//! the change of the wheel centre's outward lateral motion per mm of bump
//! per mm of s (1/mm). Positive: moving s by +1 mm pushes the wheel-centre
//! path outward in jounce (and inward in rebound), as the paper reads it.
//! Five-link layouts only (the paper's rows B1..B5, A1..A5).

use crate::geometry::{Axis, Geometry, PointId};
use crate::kinematics::velocity_method::LINKS;
use crate::kinematics::velocity_method::{
    assemble, assemble_derivative, check_layout, Matrix20, VelocityError, V_B0Y,
};

/// The rows of Table 1: the knuckle points then the chassis points of the
/// links, each (x, y, z) in the geometry's frame, 1/mm.
#[derive(Debug, Clone, PartialEq)]
pub struct PaperTable {
    pub rows: Vec<(PointId, [f64; 3])>,
}

impl PaperTable {
    /// The entry for one point and axis.
    pub fn get(&self, point: PointId, axis: Axis) -> Option<f64> {
        self.rows
            .iter()
            .find(|(p, _)| *p == point)
            .map(|(_, v)| v[axis.index()])
    }
}

/// W = −A⁻¹ (∂A/∂s) A⁻¹ for one coordinate, at design (Eq. 22).
pub fn sensitivity_matrix(
    geo: &Geometry,
    a_inv: &Matrix20,
    point: PointId,
    axis: Axis,
) -> Matrix20 {
    -(a_inv * assemble_derivative(geo, point, axis) * a_inv)
}

/// Table 1 at design.
pub fn table1(geo: &Geometry) -> Result<PaperTable, VelocityError> {
    check_layout(geo)?;
    let knuckle = std::array::from_fn(|i| geo.point(geo.rods()[i].knuckle));
    let (a, f) = assemble(geo, &knuckle, &geo.wheel_centre());
    let a_inv = a
        .try_inverse()
        .ok_or(VelocityError::Singular { travel: 0.0 })?;
    let outward_y = geo.axes().outward.y;
    let mut rows = Vec::with_capacity(2 * LINKS);
    for knuckle_side in [true, false] {
        for i in 0..LINKS {
            let r = &geo.rods()[i];
            let p = if knuckle_side { r.knuckle } else { r.chassis };
            let v =
                Axis::ALL.map(|ax| outward_y * (sensitivity_matrix(geo, &a_inv, p, ax) * f)[V_B0Y]);
            rows.push((p, v));
        }
    }
    Ok(PaperTable { rows })
}
