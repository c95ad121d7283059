//! The driving input of a corner: the wheel-centre height.
//!
//! The wheel centre W is the knuckle's reference point; the travel t (bump
//! positive) fixes its height above design:
//!
//! * Φ = (W′ − W₀)·z − t (one row, the knuckle stage's last);
//! * Φ̇ = v_W·z − ṫ;
//! * Jacobian for the knuckle: [zᵀ, ((W′ − c) × z)ᵀ] (= [zᵀ, 0] since the
//!   reference point is W itself);
//! * ∂Φ/∂s = 0, ∂Φ/∂t = −1: the bump twist solves J·τ = e₆.

use super::joint::row_of;
use super::{Motion, Placement};
use crate::math::{dot, Real};

/// The residual of the height row at `travel`.
#[inline(always)]
pub fn residual<S: Real>(pl: &Placement<S>, travel: S) -> S {
    let w0 = pl.design.points[pl.mech.wheel.centre.index()];
    dot(&(pl.wheel_centre() - w0), &pl.mech.wheel.up.map(S::cst)) - travel
}

/// Its motion rate.
#[inline(always)]
pub fn rate<S: Real>(pl: &Placement<S>, m: &Motion<S>) -> S {
    let w = pl.wheel_centre();
    dot(
        &m.twists[0].velocity_of(&w, &pl.poses[0].centre),
        &pl.mech.wheel.up.map(S::cst),
    ) - m.travel_rate
}

/// Its residual and Jacobian row for the knuckle.
#[inline(always)]
pub fn linearise(pl: &Placement<f64>, travel: f64) -> (f64, [f64; 6]) {
    let w = pl.wheel_centre();
    (
        residual(pl, travel),
        row_of(&pl.mech.wheel.up, &(w - pl.poses[0].centre)),
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mechanism::testing_mechanism as tm;
    use crate::mechanism::{Design, Pose, Twist};
    use nalgebra::{Vector3, Vector6};

    /// The row against differences of the residual, and its rate against
    /// the twist's vertical velocity of the wheel centre.
    #[test]
    fn row_and_rate_match_differences() {
        let (mech, points) = tm::two_bodies();
        let design = Design::<f64>::build(&mech, points);
        let mut poses = [Pose::design(design.origins[0]); 4];
        poses[0].displace(&Vector6::new(0.5, -1.0, 2.0, 0.01, 0.02, -0.015));
        let pl = Placement {
            mech: &mech,
            design: &design,
            poses: &poses,
            rack: 0.0,
        };
        let (v, row) = linearise(&pl, 1.5);
        assert!((v - (2.0 - 1.5)).abs() < 1e-12);
        let h = 1e-6;
        for col in 0..6 {
            let mut d = Vector6::zeros();
            d[col] = h;
            let (mut p, mut m) = (poses, poses);
            p[0].displace(&d);
            m[0].displace(&(-d));
            let f = |ps: &[Pose<f64>]| {
                residual(
                    &Placement {
                        mech: &mech,
                        design: &design,
                        poses: ps,
                        rack: 0.0,
                    },
                    1.5,
                )
            };
            assert!(((f(&p) - f(&m)) / (2.0 * h) - row[col]).abs() < 1e-8);
        }
        let t = [Twist {
            linear: Vector3::new(0.1, 0.2, 0.9),
            angular: Vector3::new(0.0, 0.0, 0.0),
        }; 4];
        let r = rate(
            &pl,
            &Motion {
                twists: &t,
                rack_rate: 0.0,
                travel_rate: 1.0,
            },
        );
        assert!((r - (0.9 - 1.0)).abs() < 1e-12);
    }
}
