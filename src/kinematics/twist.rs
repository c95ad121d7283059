//! The knuckle's instantaneous twist per unit wheel travel.
//!
//! The paper's Eqs. (3)–(8) give, for each link, v_Bi = v_B0 + ω × r_B0Bi and
//! e_AiBi·v_Bi = 0; with the input v_B0·z = 1 (unit vertical wheel-centre
//! velocity) the 20 unknowns of its Eq. (9) reduce to the six of the rigid
//! knuckle, (v_B0, ω), and the system to J·(v_B0, ω) = e6 with J the
//! position Jacobian of [`super::constraints`]. Every velocity below is a
//! derivative with respect to travel (mm/mm, rad/mm).

use super::lu6::Lu6;
use nalgebra::{Vector3, Vector6};

/// Knuckle twist: wheel-centre velocity and angular velocity, per mm of travel.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Twist {
    /// dB0/dz.
    pub linear: Vector3<f64>,
    /// dθ/dz, rad/mm.
    pub angular: Vector3<f64>,
}

impl Twist {
    pub fn zero() -> Twist {
        Twist {
            linear: Vector3::zeros(),
            angular: Vector3::zeros(),
        }
    }

    /// Solves J·(v, ω) = e6 with the factorised Jacobian.
    pub fn solve(lu: &Lu6) -> Twist {
        Twist::from_vector(&lu.solve(&Vector6::new(0.0, 0.0, 0.0, 0.0, 0.0, 1.0)))
    }

    pub fn from_vector(x: &Vector6<f64>) -> Twist {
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

    /// Velocity of the knuckle point at `p`, with the wheel centre at `centre`
    /// (the paper's Eq. 3 and Eq. 12).
    #[inline]
    pub fn velocity_of(&self, p: &Vector3<f64>, centre: &Vector3<f64>) -> Vector3<f64> {
        self.linear + self.angular.cross(&(p - centre))
    }
}
