//! The knuckle pose: wheel-centre position and rotation from design.
//!
//! Increments are spatial: (δc, δθ) moves the wheel centre by δc and turns
//! the body by the rotation vector δθ about it. The rotation is applied by
//! the Cayley transform R(w) = I + 4/(4 + |w|²)·(W + W²/2), W = [w]×: an
//! exact rotation (so the pose stays rigid) that agrees with exp(W) to
//! second order, which is all Newton's method and the second-order
//! predictor need, at a fraction of the cost of trigonometric maps.

use nalgebra::{Matrix3, Vector3, Vector6};

/// Pose of the knuckle relative to its design pose. A knuckle-fixed point
/// with design position p0 is at `centre + rot·(p0 − centre_design)`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct KnucklePose {
    /// Wheel-centre position B0.
    pub centre: Vector3<f64>,
    /// Rotation from design.
    pub rot: Matrix3<f64>,
}

/// The Cayley rotation of the rotation vector `w`.
#[inline]
pub fn cayley(w: &Vector3<f64>) -> Matrix3<f64> {
    let wm = w.cross_matrix();
    let k = 4.0 / (4.0 + w.norm_squared());
    Matrix3::identity() + (wm + wm * wm * 0.5) * k
}

impl KnucklePose {
    /// The design pose of a knuckle whose wheel centre is at `centre`.
    pub fn design(centre: Vector3<f64>) -> KnucklePose {
        KnucklePose {
            centre,
            rot: Matrix3::identity(),
        }
    }

    /// Where the knuckle point with design position `p0` is now.
    #[inline]
    pub fn point(&self, centre_design: &Vector3<f64>, p0: &Vector3<f64>) -> Vector3<f64> {
        self.centre + self.rot * (p0 - centre_design)
    }

    /// Where a knuckle-fixed direction (design `d0`) points now.
    #[inline]
    pub fn direction(&self, d0: &Vector3<f64>) -> Vector3<f64> {
        self.rot * d0
    }

    /// Moves the pose by a spatial increment (δc, δθ).
    #[inline]
    pub fn displace(&mut self, delta: &Vector6<f64>) {
        self.centre += Vector3::new(delta[0], delta[1], delta[2]);
        self.rot = cayley(&Vector3::new(delta[3], delta[4], delta[5])) * self.rot;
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
