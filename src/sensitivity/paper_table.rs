//! The paper's sensitivity matrix (Eqs. 20–22) and its Table 1.
//!
//! {q} = [A]⁻¹{f} (Eq. 20); for a hard-point coordinate s,
//! W = ∂[A]⁻¹/∂s = −[A]⁻¹(∂[A]/∂s)[A]⁻¹ (Eqs. 21–22), with ∂[A]/∂s from
//! [`crate::kinematics::velocity_method::assemble_derivative`]. {f} does not
//! depend on s, so ∂q/∂s = W·{f}: the change of every knuckle velocity per
//! unit bump for a unit move of s.
//!
//! Table 1 is the entry of v_B0,y, read outward: T(s) = o_y·(W·f)_{v_B0,y},
//! the change of the wheel centre's outward lateral motion per mm of bump
//! per mm of s (1/mm). Positive: moving s by +1 mm pushes the wheel-centre
//! path outward in jounce (and inward in rebound), as the paper reads it.

use crate::geometry::{Axis, Geometry, PointId, LINKS};
use crate::kinematics::velocity_method::{
    assemble, assemble_derivative, Matrix20, SingularSystem, V_B0Y,
};

/// The rows of Table 1: B1..B5 then A1..A5, each (x, y, z) in the
/// geometry's frame, 1/mm.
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
pub fn sensitivity_matrix(a_inv: &Matrix20, point: PointId, axis: Axis) -> Matrix20 {
    -(a_inv * assemble_derivative(point, axis) * a_inv)
}

/// Table 1 at design.
pub fn table1(geo: &Geometry) -> Result<PaperTable, SingularSystem> {
    let (a, f) = assemble(geo, &geo.knuckle, &geo.wheel_centre);
    let a_inv = a.try_inverse().ok_or(SingularSystem { travel: 0.0 })?;
    let outward_y = geo.axes.outward.y;
    let mut rows = Vec::with_capacity(2 * LINKS);
    for make in [PointId::B as fn(usize) -> PointId, PointId::A] {
        for i in 0..LINKS {
            let p = make(i);
            let v = Axis::ALL.map(|ax| outward_y * (sensitivity_matrix(&a_inv, p, ax) * f)[V_B0Y]);
            rows.push((p, v));
        }
    }
    Ok(PaperTable { rows })
}
