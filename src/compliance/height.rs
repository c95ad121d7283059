//! A height held, rigid: a point of a body stays at a given height (the
//! wheel pad of a K&C rig under the contact point, or the wheel centre
//! driven through its travel).
//!
//! * row c = P·z − h (z the vertical unit vector);
//! * reaction: the vertical force λ·z at P (λ is the force the rig puts
//!   on the body there, N).

use super::placed::{On, Placed, Wrenches};
use crate::math::{dot, Real};
use nalgebra::Vector3;

#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Height {
    pub name: String,
    pub on: On,
    /// Design position of the point.
    pub point: Vector3<f64>,
    pub up: Vector3<f64>,
    /// The height it is held at, mm.
    pub height: f64,
}

impl Height {
    pub const ROWS: usize = 1;

    pub fn add<S: Real>(&self, pl: &Placed<S>, lam: &[S], w: &mut Wrenches<S>, rows: &mut [S]) {
        let p = pl.point(self.on, &self.point);
        let up = self.up.map(S::cst);
        rows[0] = dot(&p, &up) - S::cst(self.height);
        w.force(pl, self.on, &p, &(up * lam[0]));
    }
}

#[cfg(test)]
mod tests {
    use super::super::testing::{check_rigid, two_bodies};
    use super::*;

    #[test]
    fn rows_and_reactions_match_differences() {
        let (origins, poses) = two_bodies();
        let h = Height {
            name: "pad".into(),
            on: On::Body(0),
            point: Vector3::new(-40.0, 910.0, -483.04),
            up: Vector3::z(),
            height: -480.0,
        };
        check_rigid(&super::super::Part::Height(h), &origins, &poses);
    }
}
