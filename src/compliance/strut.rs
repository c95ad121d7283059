//! A MacPherson strut, rigid: the top mount T (a point of side a, the
//! body) stays on the strut axis, a line fixed to side b (the knuckle)
//! through its point B with the design direction a = (T − B)/|T − B| — the
//! geometry's point-on-line joint ([`crate::geometry::Strut`]). The damper
//! slides freely along the axis; the spring on the strut is a coil from T
//! to B ([`super::Coil`]), so it acts along the axis.
//!
//! With normals e_1 = a × s/|a × s| (s a fixed seed direction away from
//! a) and e_2 = a × e_1, carried by side b (R·e_i):
//!
//! * rows c_i = (P_T − P_B)·(R·e_i), i = 1, 2 (two: T on the line);
//! * reactions: δc_i = (δP_T − δP_B)·R·e_i + φ_b·(R·e_i × (P_T − P_B)),
//!   i.e. the force f = Σ λ_i·R·e_i on side a at P_T and −f on side b at
//!   the point of side b that is at P_T (the couple about P_B is then
//!   (P_T − P_B) × (−f)).

use super::data::Data;
use super::placed::{On, Placed, Wrenches};
use crate::math::{cross, dot, normalize, Real};
use nalgebra::Vector3;

#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Strut {
    pub name: String,
    /// The top mount: what it rides on (the body) and its point.
    pub top: (On, usize),
    /// The line's point on side b (the strut's bottom) and its side.
    pub bottom: (On, usize),
    /// The seed direction of the normals (chosen once, away from the axis).
    pub seed: Vector3<f64>,
}

impl Strut {
    pub const ROWS: usize = 2;

    pub fn new(name: &str, top: (On, usize), bottom: (On, usize), axis: Vector3<f64>) -> Strut {
        let a = axis.normalize();
        // The coordinate axis least along the strut.
        let seed = if a.x.abs() <= a.y.abs() && a.x.abs() <= a.z.abs() {
            Vector3::x()
        } else if a.y.abs() <= a.z.abs() {
            Vector3::y()
        } else {
            Vector3::z()
        };
        Strut {
            name: name.to_string(),
            top,
            bottom,
            seed,
        }
    }

    /// The design axis (B → T) and its two normals, from the points.
    pub fn frame<S: Real>(&self, d: &impl Data<S>) -> (Vector3<S>, [Vector3<S>; 2]) {
        let axis = normalize(&(d.point(self.top.1) - d.point(self.bottom.1)));
        let n1 = normalize(&cross(&axis, &self.seed.map(S::cst)));
        let n2 = cross(&axis, &n1);
        (axis, [n1, n2])
    }

    pub fn add<S: Real>(
        &self,
        pl: &Placed<S>,
        d: &impl Data<S>,
        lam: &[S],
        w: &mut Wrenches<S>,
        rows: &mut [S],
    ) {
        let (_, normals) = self.frame(d);
        let pt = d.placed(pl, self.top.0, self.top.1);
        let pb = d.placed(pl, self.bottom.0, self.bottom.1);
        let v = pt - pb;
        let mut f = Vector3::new(S::zero(), S::zero(), S::zero());
        for i in 0..2 {
            let n = pl.direction(self.bottom.0, &normals[i]);
            rows[i] = dot(&v, &n);
            f += n * lam[i];
        }
        w.force(pl, self.top.0, &pt, &f);
        w.force(pl, self.bottom.0, &pt, &-f);
    }
}

#[cfg(test)]
mod tests {
    use super::super::testing::{check_rigid, two_bodies};
    use super::*;

    #[test]
    fn rows_and_reactions_match_differences() {
        let (origins, poses, data) = two_bodies();
        // The chassis point 1 on a line of the knuckle through its point 2,
        // and an arm's point 3 on a line of the knuckle.
        for (top, bottom) in [
            ((On::Chassis, 1), (On::Body(0), 2)),
            ((On::Body(1), 3), (On::Body(0), 2)),
        ] {
            let axis = data.points[top.1] - data.points[bottom.1];
            let s = Strut::new("strut", top, bottom, axis);
            let (a, n) = s.frame::<f64>(&data);
            assert!(
                n[0].dot(&a).abs() < 1e-15
                    && n[1].dot(&a).abs() < 1e-15
                    && n[0].dot(&n[1]).abs() < 1e-15
                    && (n[1].norm() - 1.0).abs() < 1e-15
            );
            check_rigid(&super::super::Part::Strut(s), &origins, &poses, &data);
        }
    }
}
