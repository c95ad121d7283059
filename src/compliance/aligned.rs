//! Two sides that turn together, rigid: side a keeps its rotation from
//! design equal to side b's (a rod sliding in a damper tube does not turn
//! in it: with [`super::Strut`] on the same pair it makes a prismatic
//! joint).
//!
//! With e_x, e_y, e_z the design axes carried by each side:
//!
//! * rows c = ((R_a e_y)·(R_b e_z), (R_a e_z)·(R_b e_x), (R_a e_x)·(R_b e_y))
//!   (three; 0 when R_a = R_b, and independent there: their derivatives
//!   are the components of the relative rotation φ_a − φ_b);
//! * reactions: δ(R_a u · R_b v) = (φ_a − φ_b)·(R_a u × R_b v), so the
//!   couple Σ λ_i (R_a u_i × R_b v_i) on side a and its opposite on side b;
//!   no force.

use super::placed::{On, Placed, Wrenches};
use crate::math::{cross, dot, Real};
use nalgebra::Vector3;

#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Aligned {
    pub name: String,
    pub sides: [On; 2],
}

impl Aligned {
    pub const ROWS: usize = 3;

    pub fn add<S: Real>(&self, pl: &Placed<S>, lam: &[S], w: &mut Wrenches<S>, rows: &mut [S]) {
        let e = [Vector3::x(), Vector3::y(), Vector3::z()];
        let on_a = |i: usize| pl.direction_f(self.sides[0], &e[i]);
        let on_b = |i: usize| pl.direction_f(self.sides[1], &e[i]);
        let mut m = Vector3::new(S::zero(), S::zero(), S::zero());
        for (r, (i, j)) in [(1, 2), (2, 0), (0, 1)].into_iter().enumerate() {
            let (u, v) = (on_a(i), on_b(j));
            rows[r] = dot(&u, &v);
            m += cross(&u, &v) * lam[r];
        }
        w.couple(self.sides[0], &m);
        w.couple(self.sides[1], &-m);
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
            let a = super::super::Part::Aligned(Aligned {
                name: "aligned".into(),
                sides,
            });
            check_rigid(&a, &origins, &poses, &data);
        }
    }

    /// The rows vanish when the sides turn together, whatever the turn.
    #[test]
    fn turned_together_the_rows_vanish() {
        let (origins, mut poses, _) = two_bodies();
        poses[1].rot = poses[0].rot;
        poses[1].theta = poses[0].theta;
        let pl = Placed::<f64>::new(&origins, &poses, &[0.0; 12]);
        let a = Aligned {
            name: "aligned".into(),
            sides: [On::Body(1), On::Body(0)],
        };
        let mut rows = [1.0; 3];
        a.add(&pl, &[0.0; 3], &mut Wrenches::zero(), &mut rows);
        assert!(rows.iter().all(|r| r.abs() < 1e-15), "{rows:?}");
        assert!(poses[0].theta.norm() > 0.01, "a real turn");
    }
}
