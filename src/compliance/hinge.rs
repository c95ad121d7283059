//! A hinge, rigid: a body turns about a chassis axis (an arm's chassis
//! pivots when it has no bushing).
//!
//! With A, B the pivots: centre H = (A + B)/2, axis a = (B − A)/|B − A|,
//! normals e_1 = a × s/|a × s| (s a fixed seed direction not along a) and
//! e_2 = a × e_1.
//!
//! * rows: P − H (three: the body's point at H stays there) and
//!   (R·a)·e_i, i = 1, 2 (two: the body's axis stays normal to e_1, e_2);
//! * reactions: the force λ_{0..3} at P, and the couple Σ λ_{3+i}·(R·a × e_i),
//!   since δ((R·a)·e) = (φ × R·a)·e = φ·(R·a × e).

use super::data::Data;
use super::placed::{On, Placed, Wrenches};
use crate::math::{cross, dot, normalize, Real};
use nalgebra::Vector3;

#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Hinge {
    pub name: String,
    pub body: usize,
    /// The two pivots (points of the table).
    pub pivots: [usize; 2],
    /// The seed direction of the normals (chosen once, away from the axis).
    pub seed: Vector3<f64>,
}

impl Hinge {
    pub const ROWS: usize = 5;

    pub fn new(
        name: &str,
        body: usize,
        pivots: [usize; 2],
        a: Vector3<f64>,
        b: Vector3<f64>,
    ) -> Hinge {
        let axis = (b - a).normalize();
        let seed = if axis.x.abs() < 0.9 {
            Vector3::x()
        } else {
            Vector3::y()
        };
        Hinge {
            name: name.to_string(),
            body,
            pivots,
            seed,
        }
    }

    /// Centre, axis and the two normals, from the pivots.
    pub fn frame<S: Real>(&self, d: &impl Data<S>) -> (Vector3<S>, Vector3<S>, [Vector3<S>; 2]) {
        let (a, b) = (d.point(self.pivots[0]), d.point(self.pivots[1]));
        let axis = normalize(&(b - a));
        let n1 = normalize(&cross(&axis, &self.seed.map(S::cst)));
        let n2 = cross(&axis, &n1);
        ((a + b) * S::cst(0.5), axis, [n1, n2])
    }

    pub fn add<S: Real>(
        &self,
        pl: &Placed<S>,
        d: &impl Data<S>,
        lam: &[S],
        w: &mut Wrenches<S>,
        rows: &mut [S],
    ) {
        let (h, axis, normals) = self.frame(d);
        let on = On::Body(self.body);
        let p = pl.point(on, &h);
        let v = p - h;
        rows[..3].copy_from_slice(&[v.x, v.y, v.z]);
        let a = pl.direction(on, &axis);
        let mut m = Vector3::new(S::zero(), S::zero(), S::zero());
        for i in 0..2 {
            rows[3 + i] = dot(&a, &normals[i]);
            m += cross(&a, &normals[i]) * lam[3 + i];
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
        let (origins, poses, data) = two_bodies();
        let h = Hinge::new("hinge", 1, [4, 5], data.points[4], data.points[5]);
        let (_, axis, n) = h.frame::<f64>(&data);
        assert!(
            n[0].dot(&axis).abs() < 1e-15
                && n[1].dot(&axis).abs() < 1e-15
                && n[0].dot(&n[1]).abs() < 1e-15
        );
        check_rigid(&super::super::Part::Hinge(h), &origins, &poses, &data);
    }
}
