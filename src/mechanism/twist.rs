//! Instantaneous twists of a free body: the velocity of its reference point
//! and its angular velocity, per unit of an input.
//!
//! The paper's Eqs. (3)–(8) give, for each link, v_Bi = v_B0 + ω × r_B0Bi and
//! e_AiBi·v_Bi = 0; with the input v_B0·z = 1 (unit vertical wheel-centre
//! velocity) the 20 unknowns of its Eq. (9) reduce to the six of the rigid
//! knuckle, (v, ω), and the system to J·(v, ω) = e6 with J the stage's
//! Jacobian (see [`super::stage`]): the *bump twist*, per mm of travel. The
//! *steering twist* is the motion per mm of rack travel with the
//! wheel-centre height held: J·(v, ω) = −∂Φ/∂s, s the rack travel (for a
//! rod whose inner joint rides on the rack, ∂Φ_i/∂s = −ê_i·d). A later
//! body's twist solves its own stage with the earlier bodies' twists on the
//! right-hand side.

use crate::math::{cross, Real};
use nalgebra::{Vector3, Vector6};

/// Knuckle twist: velocity of the reference point and angular velocity, per
/// unit of the input (mm/mm and rad/mm).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Twist<S: Real> {
    pub linear: Vector3<S>,
    pub angular: Vector3<S>,
}

impl<S: Real> Twist<S> {
    /// Velocity of the knuckle point at `p`, the reference point being at `c`
    /// (the paper's Eq. 3 and Eq. 12).
    #[inline(always)]
    pub fn velocity_of(&self, p: &Vector3<S>, c: &Vector3<S>) -> Vector3<S> {
        self.linear + cross(&self.angular, &(p - c))
    }
}

impl Twist<f64> {
    pub fn zero() -> Twist<f64> {
        Twist {
            linear: Vector3::zeros(),
            angular: Vector3::zeros(),
        }
    }

    pub fn from_vector(x: &Vector6<f64>) -> Twist<f64> {
        Twist {
            linear: Vector3::new(x[0], x[1], x[2]),
            angular: Vector3::new(x[3], x[4], x[5]),
        }
    }

    pub fn to_vector(&self) -> Vector6<f64> {
        Vector6::new(
            self.linear.x,
            self.linear.y,
            self.linear.z,
            self.angular.x,
            self.angular.y,
            self.angular.z,
        )
    }

    /// The twist as a dual number with lane k moved by `deltas[k]`.
    /// The twist as a dual number with no derivative in any lane.
    #[inline]
    pub fn constant<const L: usize>(&self) -> Twist<crate::math::Dual<L>> {
        Twist {
            linear: self.linear.map(crate::math::Dual::<L>::cst),
            angular: self.angular.map(crate::math::Dual::<L>::cst),
        }
    }

    pub fn lift<const L: usize>(&self, deltas: &[Vector6<f64>; L]) -> Twist<crate::math::Dual<L>> {
        use crate::math::Dual;
        let mut linear = self.linear.map(Dual::<L>::cst);
        let mut angular = self.angular.map(Dual::<L>::cst);
        for (k, d) in deltas.iter().enumerate() {
            for i in 0..3 {
                linear[i].eps[k] = d[i];
                angular[i].eps[k] = d[3 + i];
            }
        }
        Twist { linear, angular }
    }
}
