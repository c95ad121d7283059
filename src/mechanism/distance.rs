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

use super::joint::{add_row, row_of, DesignContext, JointKind, Linear};
use super::placement::End;
use super::{Motion, Placement, PointId, Role};
use crate::math::{dot, norm, Real};

/// A rod between two points.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Distance {
    pub name: String,
    /// End A (for a knuckle link: the chassis or rack end).
    pub a: PointId,
    /// End B (for a knuckle link: the knuckle end).
    pub b: PointId,
}

/// The rod's design length and its two ends resolved.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DistanceDesign<S> {
    /// |B − A| at design, mm.
    pub length: S,
    pub ends: [End<S>; 2],
}

impl DistanceDesign<f64> {
    /// Φ and, with `rows`, the Jacobian row for `body` and ∂Φ/∂s (the
    /// rod's data alone: [`super::stage`] calls it for a stage's rods
    /// without the dispatch).
    #[inline(always)]
    pub fn linearise(&self, pl: &Placement<f64>, body: usize, rows: bool) -> (f64, [f64; 6], f64) {
        let (pa, ra) = pl.end(&self.ends[0], body);
        let (pb, rb) = pl.end(&self.ends[1], body);
        let e = pb - pa;
        let len = e.norm();
        let value = len - self.length;
        if !rows {
            return (value, [0.0; 6], 0.0);
        }
        let u = e / len;
        let mut row = [0.0; 6];
        if let Some(rel) = rb {
            add_row(&mut row, &row_of(&u, &rel));
        }
        if let Some(rel) = ra {
            add_row(&mut row, &row_of(&(-u), &rel));
        }
        let (da, db) = (pl.end_input(&self.ends[0]), pl.end_input(&self.ends[1]));
        (value, row, u.dot(&(db - da)))
    }
}

impl JointKind for Distance {
    const ROWS: usize = 1;
    type Design<S: Real> = DistanceDesign<S>;

    fn design<S: Real>(&self, at: &DesignContext<S>) -> DistanceDesign<S> {
        let points = at.points;
        DistanceDesign {
            length: norm(&(points[self.b.index()] - points[self.a.index()])),
            ends: [at.end(self.a), at.end(self.b)],
        }
    }

    #[inline]
    fn residual<S: Real>(&self, d: &DistanceDesign<S>, pl: &Placement<S>, out: &mut [S]) {
        let (pa, _) = pl.end(&d.ends[0], usize::MAX);
        let (pb, _) = pl.end(&d.ends[1], usize::MAX);
        out[0] = norm(&(pb - pa)) - d.length;
    }

    #[inline]
    fn rates<S: Real>(
        &self,
        d: &DistanceDesign<S>,
        pl: &Placement<S>,
        m: &Motion<S>,
        out: &mut [S],
    ) {
        let (pa, va) = pl.end_and_velocity(&d.ends[0], m);
        let (pb, vb) = pl.end_and_velocity(&d.ends[1], m);
        let e = pb - pa;
        out[0] = dot(&e, &(vb - va)) / norm(&e);
    }

    #[inline(always)]
    fn linearise(&self, d: &DistanceDesign<f64>, pl: &Placement<f64>, body: usize, out: Linear) {
        let (value, row, ds) = d.linearise(pl, body, out.rows);
        out.value[0] = value;
        if out.rows {
            out.jac[0] = row;
            out.ds[0] = ds;
        }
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
        let origins = [points[2]; 4];
        let at = |points: &[nalgebra::Vector3<f64>]| {
            d.design(&crate::mechanism::joint::DesignContext {
                mech: &mech,
                points,
                origins: &origins,
            })
        };
        let length = at(&points).length;
        let dir = (points[1] - points[0]).normalize();
        points[1] += dir;
        // The moved ends with the design length.
        let design = DistanceDesign {
            length,
            ..at(&points)
        };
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
