//! A ball joint, rigid: the point P carried by side a and by side b stays
//! one point.
//!
//! * rows c = P_a − P_b (three);
//! * reaction: the force λ on side a at P_a and −λ on side b at P_b —
//!   (∂c/∂q)ᵀλ, since δP = δc + φ × (P − c_k) on each side.

use super::data::Data;
use super::placed::{On, Placed, Wrenches};
use crate::math::Real;
use nalgebra::Vector3;

#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Ball {
    pub name: String,
    /// The joint's centre (a point of the table).
    pub point: usize,
    pub sides: [On; 2],
}

impl Ball {
    pub const ROWS: usize = 3;

    pub fn add<S: Real>(
        &self,
        pl: &Placed<S>,
        d: &impl Data<S>,
        lam: &[S],
        w: &mut Wrenches<S>,
        rows: &mut [S],
    ) {
        let pa = d.placed(pl, self.sides[0], self.point);
        let pb = d.placed(pl, self.sides[1], self.point);
        let v = pa - pb;
        rows[..3].copy_from_slice(&[v.x, v.y, v.z]);
        let f = Vector3::new(lam[0], lam[1], lam[2]);
        w.force(pl, self.sides[0], &pa, &f);
        w.force(pl, self.sides[1], &pb, &-f);
    }
}

#[cfg(test)]
mod tests {
    use super::super::testing::{check_rigid, two_bodies};
    use super::*;

    #[test]
    fn rows_and_reactions_match_differences() {
        let (origins, poses, data) = two_bodies();
        for sides in [[On::Body(1), On::Body(0)], [On::Chassis, On::Body(1)]] {
            let b = super::super::Part::Ball(Ball {
                name: "ball".into(),
                point: 0,
                sides,
            });
            check_rigid(&b, &origins, &poses, &data);
        }
    }
}
