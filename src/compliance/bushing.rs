//! A bushing: a linear six-axis spring between a body and the chassis, in
//! place of a rigid joint (an arm's chassis hinge).
//!
//! The law (hpopt's default, stated in the README): with B the bushing's
//! frame (columns x, y, z; fixed to the chassis at design), the
//! deflection is the translation u = Bᵀ(P − P0) of the body's point at the
//! bushing and the rotation θ_b = Bᵀθ of the body relative to design (θ
//! its rotation vector), and the energy is
//!
//! E = ½uᵀK_t u + ½θ_bᵀK_r θ_b + f_tᵀu + f_rᵀθ_b,
//!
//! K_t, K_r diagonal (N/mm, N·mm/rad), f = (f_t, f_r) the preload that
//! makes the design an equilibrium under the corner load
//! ([`super::Compliant::new`] solves it). A stiffness of 0 about an axis
//! leaves that motion free (Chrono's "DOF" value: the hinge's own
//! rotation), and its preload is 0. The wrench on the body is −∂E/∂q:
//! the force F = −B(K_t u + f_t) at P and the couple
//! M = −J_l⁻ᵀ(θ)·B(K_r θ_b + f_r) (J_l⁻¹ of [`super::rotation`]; for an
//! isotropic K_r it is −k·θ exactly).

use super::placed::{On, Placed, Wrenches};
use super::rotation::{f_mat_vec, inv_left_jacobian_t_times};
use crate::math::{dot, Real};
use nalgebra::{Matrix3, Vector3};

#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Bushing {
    pub name: String,
    pub body: usize,
    /// Design position of its centre.
    pub point: Vector3<f64>,
    /// Its frame: the columns are its x, y, z axes (unit, orthogonal).
    pub axes: Matrix3<f64>,
    /// N/mm along x, y, z.
    pub translational: [f64; 3],
    /// N·mm/rad about x, y, z.
    pub rotational: [f64; 3],
    /// The preload (f_t N, f_r N·mm) in the bushing's frame.
    pub preload: [f64; 6],
}

impl Bushing {
    /// The stiffness of axis k (0..3 translational, 3..6 rotational).
    pub fn stiffness(&self, k: usize) -> f64 {
        if k < 3 {
            self.translational[k]
        } else {
            self.rotational[k - 3]
        }
    }

    /// (u, θ_b): the deflection in the bushing's frame.
    fn deflection<S: Real>(&self, pl: &Placed<S>) -> (Vector3<S>, Vector3<S>, Vector3<S>) {
        let p = pl.point(On::Body(self.body), &self.point);
        let bt = self.axes.transpose();
        let u = f_mat_vec(&bt, &(p - self.point.map(S::cst)));
        let th = f_mat_vec(&bt, &pl.bodies[self.body].theta);
        (p, u, th)
    }

    pub fn add<S: Real>(&self, pl: &Placed<S>, w: &mut Wrenches<S>) {
        let (p, u, th) = self.deflection(pl);
        let mut ft = Vector3::new(S::zero(), S::zero(), S::zero());
        let mut fr = ft;
        for k in 0..3 {
            ft[k] = u[k] * self.translational[k] + self.preload[k];
            fr[k] = th[k] * self.rotational[k] + self.preload[3 + k];
        }
        let on = On::Body(self.body);
        w.force(pl, on, &p, &-f_mat_vec(&self.axes, &ft));
        let m = inv_left_jacobian_t_times(&pl.bodies[self.body].theta, &f_mat_vec(&self.axes, &fr));
        w.couple(on, &-m);
    }

    /// E, N·mm (for tests and reports).
    pub fn energy(&self, pl: &Placed<f64>) -> f64 {
        let (_, u, th) = self.deflection(pl);
        let mut e = 0.0;
        for k in 0..3 {
            e += 0.5 * self.translational[k] * u[k] * u[k] + self.preload[k] * u[k];
            e += 0.5 * self.rotational[k] * th[k] * th[k] + self.preload[3 + k] * th[k];
        }
        e
    }

    /// The deflection (u mm, θ_b rad) at `pl`.
    pub fn deflection_of(&self, pl: &Placed<f64>) -> [f64; 6] {
        let (_, u, th) = self.deflection(pl);
        [u.x, u.y, u.z, th.x, th.y, th.z]
    }
}

/// Chrono's frame of an arm's bushing (stated in Chrono's
/// `ChDoubleWishbone`): z along the chassis axis front → back, y normal to
/// the arm's plane (the plane of that axis and the outer joint, pointing
/// to the side of z × (outer − front)), x = y × z.
pub fn chrono_frame(
    front: &Vector3<f64>,
    back: &Vector3<f64>,
    outer: &Vector3<f64>,
) -> Matrix3<f64> {
    let z = (back - front).normalize();
    let y = z.cross(&(outer - front)).normalize();
    let x = y.cross(&z);
    debug_assert!(dot(&x, &z).abs() < 1e-12);
    Matrix3::from_columns(&[x, y, z])
}

#[cfg(test)]
mod tests {
    use super::super::testing::{check_compliant, two_bodies};
    use super::*;

    /// The wrench is −∂E/∂q (central differences of the energy), for an
    /// anisotropic bushing with a preload on a rotated body.
    #[test]
    fn wrench_is_minus_the_energy_gradient() {
        let (origins, poses) = two_bodies();
        let front = Vector3::new(223.0, 307.0, 0.0);
        let back = Vector3::new(-223.0, 307.0, 0.0);
        let axes = chrono_frame(&front, &back, &Vector3::new(-36.0, 787.0, -118.0));
        assert!((axes.transpose() * axes - Matrix3::identity()).amax() < 1e-15);
        assert!((axes.determinant() - 1.0).abs() < 1e-15);
        let b = Bushing {
            name: "lower arm bushing".into(),
            body: 1,
            point: (front + back) * 0.5,
            axes,
            translational: [700.0, 1100.0, 300.0],
            rotational: [2.0e6, 5.0e5, 0.0],
            preload: [10.0, -20.0, 5.0, 3000.0, -1500.0, 0.0],
        };
        check_compliant(&super::super::Part::Bushing(b), &origins, &poses);
    }
}
