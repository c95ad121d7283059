//! A hinge (revolute joint) between two bodies: side 1 turns about an axis
//! fixed in side 0 (a trailing arm on its chassis pivots, a rocker on its
//! pivot).
//!
//! The axis runs through the hard point P along u = (Q − P)/|Q − P| (Q a
//! second point on the axis). Side 0 carries P₀ and u₀ with two unit
//! normals n₁, n₂ of u₀; side 1 carries its own bearing P₁, u₁, equal to
//! P₀, u₀ at design.
//!
//! * Φ = (P₁′ − P₀′, u₁′·n₁′, u₁′·n₂′) (five rows; ′: placed by the poses);
//! * Φ̇ = (v₁(P₁′) − v₀(P₀′), (ω₁ − ω₀)·(u₁′ × n_k′));
//! * position rows as a ball joint's; the axis rows have no translational
//!   part: [0, ±(u₁′ × n_k′)ᵀ] (+ for side 1, − for side 0);
//! * ∂Φ/∂s = 0.
//!
//! As built ([`super::Design::keep_parts_of`]), side 1's bearing P₁, u₁
//! keeps its nominal place (the moving part is made to drawing) while the
//! chassis side follows its measured points.

use super::joint::{add_row, normals_of, row_of, DesignContext, JointKind, Linear};
use super::{Motion, Placement, PointId, Role, Side};
use crate::math::{cross, dot, normalize, Real};
use nalgebra::Vector3;

/// A hinge between two bodies.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Revolute {
    pub name: String,
    /// A point on the axis.
    pub point: PointId,
    /// A second point on the axis.
    pub axis_point: PointId,
    /// Side 0 (the housing, usually the chassis) and side 1 (the moving body).
    pub sides: [Side; 2],
    /// The frame axis its normals are built from.
    pub hint: usize,
}

/// The hinge's design data.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RevoluteDesign<S> {
    /// P₀ and u₀ with its normals, fixed in side 0.
    pub point_fixed: Vector3<S>,
    pub normals: [Vector3<S>; 2],
    /// P₁ and u₁, fixed in side 1.
    pub point_moving: Vector3<S>,
    pub axis_moving: Vector3<S>,
}

impl JointKind for Revolute {
    const ROWS: usize = 5;
    type Design<S: Real> = RevoluteDesign<S>;

    fn design<S: Real>(&self, at: &DesignContext<S>) -> RevoluteDesign<S> {
        let points = at.points;
        let p = points[self.point.index()];
        let u = normalize(&(points[self.axis_point.index()] - p));
        RevoluteDesign {
            point_fixed: p,
            normals: normals_of(&u, self.hint),
            point_moving: p,
            axis_moving: u,
        }
    }

    #[inline]
    fn residual<S: Real>(&self, d: &RevoluteDesign<S>, pl: &Placement<S>, out: &mut [S]) {
        let [s0, s1] = self.sides;
        let dp = pl.on_side(s1, &d.point_moving) - pl.on_side(s0, &d.point_fixed);
        let u = direction(pl, s1, &d.axis_moving);
        out[..3].copy_from_slice(&[dp.x, dp.y, dp.z]);
        for k in 0..2 {
            out[3 + k] = dot(&u, &direction(pl, s0, &d.normals[k]));
        }
    }

    #[inline]
    fn rates<S: Real>(
        &self,
        d: &RevoluteDesign<S>,
        pl: &Placement<S>,
        m: &Motion<S>,
        out: &mut [S],
    ) {
        let [s0, s1] = self.sides;
        let (q0, q1) = (
            pl.on_side(s0, &d.point_fixed),
            pl.on_side(s1, &d.point_moving),
        );
        let v = pl.side_velocity(s1, &q1, m) - pl.side_velocity(s0, &q0, m);
        out[..3].copy_from_slice(&[v.x, v.y, v.z]);
        let w = angular(m, s1) - angular(m, s0);
        let u = direction(pl, s1, &d.axis_moving);
        for k in 0..2 {
            out[3 + k] = dot(&w, &cross(&u, &direction(pl, s0, &d.normals[k])));
        }
    }

    #[inline(always)]
    fn linearise(&self, d: &RevoluteDesign<f64>, pl: &Placement<f64>, body: usize, out: Linear) {
        let [s0, s1] = self.sides;
        let q = [
            pl.on_side_rel(s0, &d.point_fixed, body),
            pl.on_side_rel(s1, &d.point_moving, body),
        ];
        let dp = q[1].0 - q[0].0;
        for r in 0..3 {
            out.value[r] = dp[r];
            if !out.rows {
                continue;
            }
            out.ds[r] = 0.0;
            let mut row = [0.0; 6];
            for (i, sign) in [(0, -1.0), (1, 1.0)] {
                if let Some(rel) = q[i].1 {
                    let mut g = Vector3::zeros();
                    g[r] = sign;
                    add_row(&mut row, &row_of(&g, &rel));
                }
            }
            out.jac[r] = row;
        }
        let u = direction(pl, s1, &d.axis_moving);
        for k in 0..2 {
            let n = direction(pl, s0, &d.normals[k]);
            out.value[3 + k] = u.dot(&n);
            if !out.rows {
                continue;
            }
            out.ds[3 + k] = 0.0;
            let m = u.cross(&n);
            let sign = if s1.free_body() == Some(body) {
                1.0
            } else if s0.free_body() == Some(body) {
                -1.0
            } else {
                0.0
            };
            out.jac[3 + k] = [0.0, 0.0, 0.0, sign * m.x, sign * m.y, sign * m.z];
        }
    }

    fn bodies(&self, _: &[Role], _: &dyn Fn(usize) -> Option<usize>) -> [Option<usize>; 2] {
        [self.sides[0].free_body(), self.sides[1].free_body()]
    }
}

/// A direction fixed in a side, turned by its pose.
#[inline(always)]
fn direction<S: Real>(pl: &Placement<S>, side: Side, d0: &Vector3<S>) -> Vector3<S> {
    match side {
        Side::Chassis => *d0,
        Side::Body(b) => pl.poses[b].direction(d0),
    }
}

#[inline(always)]
fn angular<S: Real>(m: &Motion<S>, side: Side) -> Vector3<S> {
    match side {
        Side::Chassis => Vector3::zeros(),
        Side::Body(b) => m.twists[b].angular,
    }
}

#[cfg(test)]
mod tests {
    use crate::mechanism::joint::testing::check;
    use crate::mechanism::testing_mechanism as tm;
    use crate::mechanism::Joint;

    /// Jacobian rows, rates and dual derivatives against central
    /// differences: a hinge to the chassis and a hinge between two bodies.
    #[test]
    fn rows_rates_and_derivatives_match_differences() {
        let (mech, points) = tm::two_bodies();
        let mut checked = 0;
        for (j, joint) in mech.joints.iter().enumerate() {
            if matches!(joint, Joint::Revolute(_)) {
                check(&mech, points.clone(), j);
                checked += 1;
            }
        }
        assert!(checked >= 2);
    }
}
