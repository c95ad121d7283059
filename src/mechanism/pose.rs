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

use crate::math::{Dual, Real};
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
    let k = 4.0 / (4.0 + w.norm_squared());
    Matrix3::identity() + (wm + wm * wm * 0.5) * k
}

impl<S: Real> Pose<S> {
    /// Where the knuckle point with design position `p0` is now.
    #[inline(always)]
    pub fn point(&self, r0: &Vector3<f64>, p0: &Vector3<S>) -> Vector3<S> {
        self.centre + self.rot * (p0 - r0.map(S::cst))
    }

    /// Where a knuckle-fixed direction (design `d0`) points now.
    #[inline(always)]
    pub fn direction(&self, d0: &Vector3<S>) -> Vector3<S> {
        self.rot * d0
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
            let w = Vector3::new(d[3], d[4], d[5]).cross_matrix() * self.rot;
            for i in 0..3 {
                for j in 0..3 {
                    rot[(i, j)].eps[k] = w[(i, j)];
                }
            }
        }
        Pose { centre, rot }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The Cayley map is an exact rotation and matches exp to second
    /// order: for |w| = 1e-2 the difference is ~|w|³/12 ≈ 1e-7.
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
