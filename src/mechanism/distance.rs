//! A rod with a ball joint at each end: the distance |B − A| between two
//! points (on any bodies) stays at its design length L.
//!
//! * Φ = |B − A| − L (one row; the paper's link constraint);
//! * Φ̇ = ê·(v_B − v_A), ê = (B − A)/|B − A| (the paper's Eq. 4,
//!   e_AiBi·v_Bi = 0 for a chassis end A);
//! * the gradient of Φ is ê at B and −ê at A, so for body k the Jacobian
//!   row is Σ ±[êᵀ, ((P − c_k) × ê)ᵀ] over the ends P fixed to k;
//! * ∂Φ/∂s = ê·(d_B − d_A), d_P the steering input's direction for a point
//!   it carries (0 otherwise).
//!
//! An end on an arm follows the arm (a pullrod or a drop link on a
//! wishbone); only the stage of a later body may use it.

use super::joint::{add_row, row_of, JointKind, Linear};
use super::{Motion, Placement, PointId, Role};
use crate::math::{dot, norm, Real};
use nalgebra::Vector3;

/// A rod between two points.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Distance {
    pub name: String,
    /// End A (for a knuckle link: the chassis or rack end).
    pub a: PointId,
    /// End B (for a knuckle link: the knuckle end).
    pub b: PointId,
}

/// The rod's design length.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DistanceDesign<S> {
    /// |B − A| at design, mm.
    pub length: S,
}

impl JointKind for Distance {
    const ROWS: usize = 1;
    type Design<S: Real> = DistanceDesign<S>;

    fn design<S: Real>(&self, points: &[Vector3<S>]) -> DistanceDesign<S> {
        DistanceDesign {
            length: norm(&(points[self.b.index()] - points[self.a.index()])),
        }
    }

    #[inline]
    fn residual<S: Real>(&self, d: &DistanceDesign<S>, pl: &Placement<S>, out: &mut [S]) {
        out[0] = norm(&(pl.point(self.b) - pl.point(self.a))) - d.length;
    }

    #[inline]
    fn rates<S: Real>(
        &self,
        _: &DistanceDesign<S>,
        pl: &Placement<S>,
        m: &Motion<S>,
        out: &mut [S],
    ) {
        let (pa, va) = pl.point_and_velocity(self.a, m);
        let (pb, vb) = pl.point_and_velocity(self.b, m);
        let e = pb - pa;
        out[0] = dot(&e, &(vb - va)) / norm(&e);
    }

    #[inline]
    fn linearise(&self, d: &DistanceDesign<f64>, pl: &Placement<f64>, body: usize, out: Linear) {
        let (pa, ra) = pl.point_rel(self.a, body);
        let (pb, rb) = pl.point_rel(self.b, body);
        let e = pb - pa;
        let len = e.norm();
        out.value[0] = len - d.length;
        if !out.rows {
            return;
        }
        let u = e / len;
        let mut row = [0.0; 6];
        if let Some(rel) = rb {
            add_row(&mut row, &row_of(&u, &rel));
        }
        if let Some(rel) = ra {
            add_row(&mut row, &row_of(&(-u), &rel));
        }
        out.jac[0] = row;
        let (da, db) = (
            pl.input_velocity(self.a, 1.0),
            pl.input_velocity(self.b, 1.0),
        );
        out.ds[0] = u.dot(&(db - da));
    }

    fn bodies(
        &self,
        roles: &[Role],
        arm_body: &dyn Fn(usize) -> Option<usize>,
    ) -> [Option<usize>; 2] {
        let of = |p: PointId| match roles[p.index()] {
            Role::Arm(k) => arm_body(k),
            r => r.free_body(),
        };
        [of(self.a), of(self.b)]
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mechanism::testing_mechanism as tm;

    /// Jacobian rows, rates and dual derivatives against central
    /// differences (tolerances in [`crate::mechanism::joint`]'s checker):
    /// a knuckle link to a rack point, a link between the knuckle and a
    /// second body, and a pullrod from an arm point.
    #[test]
    fn rows_rates_and_derivatives_match_differences() {
        let (mech, points) = tm::two_bodies();
        for j in 0..mech.joints.len() {
            if matches!(mech.joints[j], super::super::Joint::Distance(_)) {
                super::super::joint::testing::check(&mech, points.clone(), j);
            }
        }
    }

    /// The residual is the length change: a rod stretched by 1 mm reads 1.
    #[test]
    fn the_residual_is_the_length_change() {
        let (mech, mut points) = tm::two_bodies();
        let d = Distance {
            name: "r".into(),
            a: PointId(0),
            b: PointId(1),
        };
        let design = d.design(&points);
        let dir = (points[1] - points[0]).normalize();
        points[1] += dir;
        let des = crate::mechanism::Design::<f64>::build(&mech, points);
        let poses = [crate::mechanism::Pose::design(des.origins[0]); 4];
        let pl = Placement {
            mech: &mech,
            design: &des,
            poses: &poses,
            rack: 0.0,
        };
        let mut out = [0.0];
        d.residual(&design, &pl, &mut out);
        assert!((out[0] - 1.0).abs() < 1e-12);
    }
}
