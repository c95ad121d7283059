//! The knuckle pose: wheel-centre position and rotation from design.

use nalgebra::{Matrix3, Quaternion, UnitQuaternion, Vector3, Vector6};

/// Pose of the knuckle relative to its design pose. A knuckle-fixed point
/// with design position p0 is at `centre + rot·(p0 − centre_design)`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct KnucklePose {
    /// Wheel-centre position B0.
    pub centre: Vector3<f64>,
    /// Rotation from design.
    pub rotation: UnitQuaternion<f64>,
    /// `rotation` as a matrix, kept in step with it.
    pub rot: Matrix3<f64>,
}

impl KnucklePose {
    /// The design pose of a knuckle whose wheel centre is at `centre`.
    pub fn design(centre: Vector3<f64>) -> KnucklePose {
        KnucklePose {
            centre,
            rotation: UnitQuaternion::identity(),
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

    /// Moves the pose by a spatial increment (δc, δθ): the wheel centre
    /// by δc, the body rotated by about δθ about the centre.
    ///
    /// The rotation is the retraction q ← normalise(q + ½·(0, δθ)⊗q), which
    /// agrees with exp(δθ) to second order (error O(|δθ|³)) and is an exact
    /// rotation: the pose stays rigid, and Newton's method converges
    /// quadratically with any such retraction.
    pub fn displace(&mut self, delta: &Vector6<f64>) {
        self.centre += Vector3::new(delta[0], delta[1], delta[2]);
        let half = Quaternion::from_parts(0.0, Vector3::new(delta[3], delta[4], delta[5]) * 0.5);
        let q = self.rotation.into_inner();
        self.rotation = UnitQuaternion::new_normalize(q + half * q);
        self.rot = self.rotation.to_rotation_matrix().into_inner();
    }
}
