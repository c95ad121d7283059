//! A height held, rigid: a point of a body stays at a given height (the
//! wheel pad of a K&C rig under the contact point, or the wheel centre
//! driven through its travel).
//!
//! The point is P0 = X + o (X a point of the table, o a fixed offset: the
//! contact patch is the wheel centre less the loaded radius along up); its
//! height is held at P0·z + t (t the travel driven, 0 for the pad).
//!
//! * row c = P·z − (P0·z + t), z the vertical unit vector;
//! * reaction: the vertical force λ·z at P (λ is the force the rig puts
//!   on the body there, N).

use super::data::Data;
use super::placed::{On, Placed, Wrenches};
use crate::math::{dot, Real};
use nalgebra::Vector3;

#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Height {
    pub name: String,
    pub on: On,
    /// The point of the table it is fixed to, and the offset from it.
    pub point: usize,
    pub offset: Vector3<f64>,
    pub up: Vector3<f64>,
    /// Travel from the design height, mm.
    pub travel: f64,
}

impl Height {
    pub const ROWS: usize = 1;

    pub fn add<S: Real>(
        &self,
        pl: &Placed<S>,
        d: &impl Data<S>,
        lam: &[S],
        w: &mut Wrenches<S>,
        rows: &mut [S],
    ) {
        let p0 = d.point(self.point) + self.offset.map(S::cst);
        let p = d.placed(pl, self.on, self.point) + pl.direction_f(self.on, &self.offset);
        let up = self.up.map(S::cst);
        rows[0] = dot(&(p - p0), &up) - S::cst(self.travel);
        w.force(pl, self.on, &p, &(up * lam[0]));
    }
}

#[cfg(test)]
mod tests {
    use super::super::testing::{check_rigid, two_bodies};
    use super::*;

    #[test]
    fn rows_and_reactions_match_differences() {
        let (origins, poses, data) = two_bodies();
        let h = Height {
            name: "pad".into(),
            on: On::Body(0),
            point: 6,
            offset: Vector3::new(0.0, 0.0, -457.04),
            up: Vector3::z(),
            travel: 3.0,
        };
        check_rigid(&super::super::Part::Height(h), &origins, &poses, &data);
    }
}
