//! A point held on a line of another body: the MacPherson strut. The
//! top mount T (on the point's side, the chassis) stays on the strut axis,
//! a line fixed to the line's side (the knuckle) through its point B (the
//! strut bottom) and, at design, through T: a cylindrical joint whose
//! rotation about and slide along the axis are free, two equations.
//!
//! * design: d0 = (T − B)/|T − B|, normals n₁ = normalise(e × d0),
//!   n₂ = d0 × n₁ (e the frame axis least aligned with d0, fixed per
//!   model so the normals are smooth in the hard points);
//! * Φ = n_k′·(T′ − B′), n_k′ = R·n_k (two rows);
//! * Φ̇ = (ω_line × n_k′)·(T′ − B′) + n_k′·(v_T − v_B);
//! * Jacobian for the line's body: [−n_k′ᵀ, (n_k′ × (T′ − c))ᵀ]; for the
//!   point's body: [n_k′ᵀ, ((T′ − c) × n_k′)ᵀ];
//! * ∂Φ/∂s = 0.
//!
//! As built the axis direction on the knuckle and the design length are
//! part dimensions (kept nominal).

use super::joint::{add_row, normals_of, row_of, DesignContext, JointKind, Linear};
use super::{Motion, Placement, PointId, Role, Side};
use crate::math::{cross, dot, norm, Real};
use nalgebra::Vector3;

/// A point held on a line of another body.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct PointOnLine {
    pub name: String,
    /// T: the point held on the line (the strut's top mount).
    pub point: PointId,
    pub point_side: Side,
    /// B: the line's point on its body (the strut bottom).
    pub base: PointId,
    pub line_side: Side,
    /// The frame axis the normals are built from.
    pub hint: usize,
}

/// The line's design data.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LineDesign<S> {
    /// Unit axis from B toward T.
    pub axis: Vector3<S>,
    /// Two unit normals of the axis.
    pub normals: [Vector3<S>; 2],
    /// |T − B| at design, mm.
    pub length: S,
}

impl PointOnLine {
    /// T′ and B′ placed, and the two normals turned.
    #[inline(always)]
    fn placed<S: Real>(
        &self,
        d: &LineDesign<S>,
        pl: &Placement<S>,
    ) -> (Vector3<S>, Vector3<S>, [Vector3<S>; 2]) {
        let t = pl.on_side(self.point_side, &pl.design.points[self.point.index()]);
        let b = pl.on_side(self.line_side, &pl.design.points[self.base.index()]);
        let n = match self.line_side {
            Side::Chassis => d.normals,
            Side::Body(k) => [
                pl.poses[k].direction(&d.normals[0]),
                pl.poses[k].direction(&d.normals[1]),
            ],
        };
        (t, b, n)
    }

    /// The current line direction and the distance of T along it from B
    /// (the strut length).
    pub fn axis_and_length<S: Real>(
        &self,
        d: &LineDesign<S>,
        pl: &Placement<S>,
    ) -> (Vector3<S>, S) {
        let (t, b, _) = self.placed(d, pl);
        let a = match self.line_side {
            Side::Chassis => d.axis,
            Side::Body(k) => pl.poses[k].direction(&d.axis),
        };
        (a, dot(&a, &(t - b)))
    }
}

impl JointKind for PointOnLine {
    const ROWS: usize = 2;
    type Design<S: Real> = LineDesign<S>;

    fn design<S: Real>(&self, at: &DesignContext<S>) -> LineDesign<S> {
        let points = at.points;
        let d = points[self.point.index()] - points[self.base.index()];
        let length = norm(&d);
        let axis = Vector3::new(d.x / length, d.y / length, d.z / length);
        LineDesign {
            axis,
            normals: normals_of(&axis, self.hint),
            length,
        }
    }

    #[inline]
    fn residual<S: Real>(&self, d: &LineDesign<S>, pl: &Placement<S>, out: &mut [S]) {
        let (t, b, n) = self.placed(d, pl);
        for k in 0..2 {
            out[k] = dot(&n[k], &(t - b));
        }
    }

    #[inline]
    fn rates<S: Real>(&self, d: &LineDesign<S>, pl: &Placement<S>, m: &Motion<S>, out: &mut [S]) {
        let (t, b, n) = self.placed(d, pl);
        let v_t = pl.side_velocity(self.point_side, &t, m);
        let v_b = pl.side_velocity(self.line_side, &b, m);
        let w = match self.line_side {
            Side::Chassis => Vector3::zeros(),
            Side::Body(k) => m.twists[k].angular,
        };
        for k in 0..2 {
            out[k] = dot(&cross(&w, &n[k]), &(t - b)) + dot(&n[k], &(v_t - v_b));
        }
    }

    #[allow(clippy::needless_range_loop)]
    #[inline(always)]
    fn linearise(&self, d: &LineDesign<f64>, pl: &Placement<f64>, body: usize, out: Linear) {
        let (t, b, n) = self.placed(d, pl);
        let c = pl.poses[body].centre;
        for k in 0..2 {
            out.value[k] = n[k].dot(&(t - b));
            if !out.rows {
                continue;
            }
            out.ds[k] = 0.0;
            let mut row = [0.0; 6];
            if self.line_side.free_body() == Some(body) {
                let m = n[k].cross(&(t - c));
                add_row(&mut row, &[-n[k].x, -n[k].y, -n[k].z, m.x, m.y, m.z]);
            }
            if self.point_side.free_body() == Some(body) {
                add_row(&mut row, &row_of(&n[k], &(t - c)));
            }
            out.jac[k] = row;
        }
    }

    fn bodies(&self, _: &[Role], _: &dyn Fn(usize) -> Option<usize>) -> [Option<usize>; 2] {
        [self.point_side.free_body(), self.line_side.free_body()]
    }
}

#[cfg(test)]
mod tests {
    use crate::mechanism::joint::testing::check;
    use crate::mechanism::testing_mechanism as tm;
    use crate::mechanism::Joint;

    /// Jacobian rows, rates and dual derivatives against central differences.
    #[test]
    fn rows_rates_and_derivatives_match_differences() {
        let (mech, points) = tm::two_bodies();
        let mut checked = 0;
        for (j, joint) in mech.joints.iter().enumerate() {
            if matches!(joint, Joint::PointOnLine(_)) {
                check(&mech, points.clone(), j);
                checked += 1;
            }
        }
        assert!(checked > 0);
    }
}
