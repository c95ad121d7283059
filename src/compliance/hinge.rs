//! A hinge, rigid: a body turns about a chassis axis (an arm's chassis
//! pivots when it has no bushing).
//!
//! * rows: P − H (three: the body's point at the hinge centre H stays on
//!   it) and (R·a)·e_i, i = 1, 2 (two: the body's axis stays normal to the
//!   chassis directions e_1, e_2 ⟂ a);
//! * reactions: the force λ_{0..3} at P, and the couple Σ λ_{3+i}·(R·a × e_i),
//!   since δ((R·a)·e) = (φ × R·a)·e = φ·(R·a × e).

use super::placed::{On, Placed, Wrenches};
use crate::math::{cross, dot, Real};
use nalgebra::Vector3;

#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Hinge {
    pub name: String,
    pub body: usize,
    /// Design hinge centre.
    pub centre: Vector3<f64>,
    /// Unit axis.
    pub axis: Vector3<f64>,
    /// Two chassis directions normal to the axis and to each other.
    pub normals: [Vector3<f64>; 2],
}

impl Hinge {
    pub const ROWS: usize = 5;

    pub fn new(name: &str, body: usize, a: Vector3<f64>, b: Vector3<f64>) -> Hinge {
        let axis = (b - a).normalize();
        let seed = if axis.x.abs() < 0.9 {
            Vector3::x()
        } else {
            Vector3::y()
        };
        let n1 = axis.cross(&seed).normalize();
        let n2 = axis.cross(&n1);
        Hinge {
            name: name.to_string(),
            body,
            centre: (a + b) * 0.5,
            axis,
            normals: [n1, n2],
        }
    }

    pub fn add<S: Real>(&self, pl: &Placed<S>, lam: &[S], w: &mut Wrenches<S>, rows: &mut [S]) {
        let on = On::Body(self.body);
        let p = pl.point(on, &self.centre);
        let d = p - self.centre.map(S::cst);
        rows[..3].copy_from_slice(&[d.x, d.y, d.z]);
        let a = pl.direction(on, &self.axis);
        let mut m = Vector3::new(S::zero(), S::zero(), S::zero());
        for i in 0..2 {
            let e = self.normals[i].map(S::cst);
            rows[3 + i] = dot(&a, &e);
            m += cross(&a, &e) * lam[3 + i];
        }
        w.force(pl, on, &p, &Vector3::new(lam[0], lam[1], lam[2]));
        w.couple(on, &m);
    }
}

#[cfg(test)]
mod tests {
    use super::super::testing::{check_rigid, two_bodies};
    use super::*;

    #[test]
    fn rows_and_reactions_match_differences() {
        let (origins, poses) = two_bodies();
        let h = Hinge::new(
            "hinge",
            1,
            Vector3::new(223.0, 307.0, 0.0),
            Vector3::new(-223.0, 307.0, 0.0),
        );
        assert!(h.normals[0].dot(&h.axis).abs() < 1e-15 && h.normals[1].dot(&h.axis).abs() < 1e-15);
        check_rigid(&super::super::Part::Hinge(h), &origins, &poses);
    }
}
