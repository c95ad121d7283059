//! A ball joint between two bodies: the hard point P, carried by both,
//! stays one point.
//!
//! * Φ = P₁ − P₀ (three rows), P_i the point as carried by side i;
//! * Φ̇ = v₁(P₁) − v₀(P₀);
//! * row r has gradient ±e_r at P_i, so for body k the Jacobian rows are
//!   ±[e_rᵀ, ((P − c_k) × e_r)ᵀ] (+ for side 1, − for side 0);
//! * ∂Φ/∂s = 0 (neither side is the steering input).

use super::joint::{add_row, row_of, DesignContext, JointKind, Linear};
use super::{Motion, Placement, PointId, Role, Side};
use crate::math::Real;
use nalgebra::Vector3;

/// A ball joint at a hard point between two bodies.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Spherical {
    pub name: String,
    /// The joint's centre (its design position).
    pub point: PointId,
    pub sides: [Side; 2],
}

impl JointKind for Spherical {
    const ROWS: usize = 3;
    type Design<S: Real> = ();

    fn design<S: Real>(&self, _: &DesignContext<S>) {}

    #[inline]
    fn residual<S: Real>(&self, _: &(), pl: &Placement<S>, out: &mut [S]) {
        let p0 = pl.design.points[self.point.index()];
        let d = pl.on_side(self.sides[1], &p0) - pl.on_side(self.sides[0], &p0);
        out[..3].copy_from_slice(&[d.x, d.y, d.z]);
    }

    #[inline]
    fn rates<S: Real>(&self, _: &(), pl: &Placement<S>, m: &Motion<S>, out: &mut [S]) {
        let p0 = pl.design.points[self.point.index()];
        let (q0, q1) = (
            pl.on_side(self.sides[0], &p0),
            pl.on_side(self.sides[1], &p0),
        );
        let v = pl.side_velocity(self.sides[1], &q1, m) - pl.side_velocity(self.sides[0], &q0, m);
        out[..3].copy_from_slice(&[v.x, v.y, v.z]);
    }

    #[inline(always)]
    fn linearise(&self, _: &(), pl: &Placement<f64>, body: usize, out: Linear) {
        let p0 = pl.design.points[self.point.index()];
        let q = [
            pl.on_side_rel(self.sides[0], &p0, body),
            pl.on_side_rel(self.sides[1], &p0, body),
        ];
        let d = q[1].0 - q[0].0;
        for r in 0..3 {
            out.value[r] = d[r];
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
    }

    fn bodies(&self, _: &[Role], _: &dyn Fn(usize) -> Option<usize>) -> [Option<usize>; 2] {
        [self.sides[0].free_body(), self.sides[1].free_body()]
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
            if matches!(joint, Joint::Spherical(_)) {
                check(&mech, points.clone(), j);
                checked += 1;
            }
        }
        assert!(checked > 0);
    }
}
