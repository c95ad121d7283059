//! The pose of a free body: the position of its reference point and its
//! rotation from design.
//!
//! A point fixed to the body with design position p0 sits at
//! c + R·(p0 − r0), r0 the design position of the body's reference point
//! (for the knuckle the design wheel centre,
//! [`crate::geometry::Geometry::reference`]).
//! Increments are spatial: (δc, δθ) moves c by δc and turns the body by
//! the rotation vector δθ. The rotation is applied by the Cayley transform
//! R(w) = I + 4/(4 + |w|²)·(W + W²/2), W = \[w\]×: an exact rotation (the
//! pose stays rigid) that agrees with exp(W) to second order, which is all
//! Newton's method and the predictor need, at a fraction of the cost of
//! trigonometric maps. For derivatives the pose is lifted to dual numbers:
//! c + ε·δc, (I + ε·\[δθ\]×)·R.

use crate::math::{cross, mul3, Dual, Real};
use nalgebra::{Matrix3, Vector3, Vector6};

/// Pose of a free body relative to its design pose.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Pose<S: Real> {
    /// Position of the reference point (for the knuckle, the wheel centre).
    pub centre: Vector3<S>,
    /// Rotation from design.
    pub rot: Matrix3<S>,
}

/// The f64 pose of the solver.
pub type KnucklePose = Pose<f64>;

/// The Cayley rotation of the rotation vector `w`.
#[inline]
pub fn cayley(w: &Vector3<f64>) -> Matrix3<f64> {
    let wm = w.cross_matrix();
    let w2 = w.norm_squared();
    // 4/(4 + |w|²) rounds to 1 below |w|² = 2⁻⁵¹: skip the division (a
    // Newton correction's rotation is usually that small), same bits.
    let k = if w2 < 4.4e-16 { 1.0 } else { 4.0 / (4.0 + w2) };
    Matrix3::identity() + (wm + wm * wm * 0.5) * k
}

impl<S: Real> Pose<S> {
    /// Where the knuckle point with design position `p0` is now.
    #[inline(always)]
    pub fn point(&self, r0: &Vector3<f64>, p0: &Vector3<S>) -> Vector3<S> {
        self.centre + mul3(&self.rot, &(p0 - r0.map(S::cst)))
    }

    /// Where a knuckle-fixed direction (design `d0`) points now.
    #[inline(always)]
    pub fn direction(&self, d0: &Vector3<S>) -> Vector3<S> {
        mul3(&self.rot, d0)
    }
}

impl Pose<f64> {
    /// The design pose of a knuckle whose reference point is at `centre`.
    pub fn design(centre: Vector3<f64>) -> KnucklePose {
        Pose {
            centre,
            rot: Matrix3::identity(),
        }
    }

    /// Moves the pose by a spatial increment (δc, δθ).
    #[inline]
    pub fn displace(&mut self, delta: &Vector6<f64>) {
        self.centre += Vector3::new(delta[0], delta[1], delta[2]);
        self.rot = cayley(&Vector3::new(delta[3], delta[4], delta[5])) * self.rot;
    }

    /// The increment δ with `self.displace(δ)` = `to` (to rounding): the
    /// centre's difference and the inverse Cayley map of to.R·selfᵀ,
    /// w = 2·vee(M − Mᵀ)/(1 + tr M).
    #[inline]
    pub fn difference(&self, to: &Pose<f64>) -> Vector6<f64> {
        let dc = to.centre - self.centre;
        let m = to.rot * self.rot.transpose();
        let k = 2.0 / (1.0 + m.trace());
        Vector6::new(
            dc.x,
            dc.y,
            dc.z,
            (m[(2, 1)] - m[(1, 2)]) * k,
            (m[(0, 2)] - m[(2, 0)]) * k,
            (m[(1, 0)] - m[(0, 1)]) * k,
        )
    }

    /// Moves the pose by the rotation exp(\[δθ\]×) to fourth order: the
    /// Cayley map of δθ·(1 + |δθ|²/12) turns by |δθ| + O(|δθ|⁵) (the
    /// Cayley map alone turns by 2·atan(|δθ|/2) = |δθ| − |δθ|³/12 + …).
    /// The predictor integrates rotation vectors, so it needs this; Newton's
    /// corrections do not.
    #[inline]
    pub fn exp_displace(&mut self, delta: &Vector6<f64>) {
        let w = Vector3::new(delta[3], delta[4], delta[5]);
        let w = w * (1.0 + w.norm_squared() / 12.0);
        self.centre += Vector3::new(delta[0], delta[1], delta[2]);
        self.rot = cayley(&w) * self.rot;
    }

    /// The pose as a dual number with lane k moved by the spatial increment
    /// `deltas[k]`: c + Σ ε_k·δc_k, (I + Σ ε_k·\[δθ_k\]×)·R.
    pub fn lift<const L: usize>(&self, deltas: &[Vector6<f64>; L]) -> Pose<Dual<L>> {
        let mut centre = self.centre.map(Dual::<L>::cst);
        let mut rot = self.rot.map(Dual::<L>::cst);
        for (k, d) in deltas.iter().enumerate() {
            for i in 0..3 {
                centre[i].eps[k] = d[i];
            }
            // [δθ]×·R column by column: δθ × R_j (the product's sums,
            // written out).
            let w = Vector3::new(d[3], d[4], d[5]);
            for j in 0..3 {
                let r = Vector3::new(self.rot[(0, j)], self.rot[(1, j)], self.rot[(2, j)]);
                let c = cross(&w, &r);
                for i in 0..3 {
                    rot[(i, j)].eps[k] = c[i];
                }
            }
        }
        Pose { centre, rot }
    }

    /// The pose as a dual number with no derivative in any lane.
    #[inline]
    pub fn constant<const L: usize>(&self) -> Pose<Dual<L>> {
        Pose {
            centre: self.centre.map(Dual::<L>::cst),
            rot: self.rot.map(Dual::<L>::cst),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The Cayley map is an exact rotation and matches exp to second
    /// order: for |w| = 1e-2 the difference is ~|w|³/12 ≈ 1e-7.
    #[test]
    fn difference_is_the_increment_displace_applies() {
        let mut a = Pose::design(Vector3::new(10.0, -20.0, 30.0));
        a.displace(&Vector6::new(1.0, 2.0, 3.0, 0.02, -0.01, 0.03));
        let mut b = a;
        let d = Vector6::new(-0.4, 0.7, 0.1, -0.012, 0.025, 0.004);
        b.displace(&d);
        let back = a.difference(&b);
        // Both maps are closed forms of the same Cayley parameter: they
        // agree to rounding: the rotation to 1e-15, the centre to a few
        // units in the last place of its ~30 mm coordinates (3.6e-15 each).
        let rot = (back.fixed_rows::<3>(3) - d.fixed_rows::<3>(3)).amax();
        let centre = (back.fixed_rows::<3>(0) - d.fixed_rows::<3>(0)).amax();
        assert!(rot < 1e-15 && centre < 2e-14, "{back} vs {d}");
    }

    #[test]
    fn cayley_is_a_rotation_close_to_exp() {
        let w = Vector3::new(0.004, -0.007, 0.0055);
        let r = cayley(&w);
        assert!((r.transpose() * r - Matrix3::identity()).amax() < 1e-15);
        assert!((r.determinant() - 1.0).abs() < 1e-15);
        let e = nalgebra::Rotation3::from_scaled_axis(w).into_inner();
        assert!((r - e).amax() < 2e-7);
        assert!((r - e).amax() > 1e-9, "second order, not exact");
    }
}
