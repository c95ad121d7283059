//! The bodies placed at one evaluation, and the wrenches elements put on
//! them.
//!
//! Body k has a design reference point o_k (the mean of its points) and a
//! pose (c_k, R_k): a point with design position p0 sits at
//! c_k + R_k·(p0 − o_k). An evaluation is the pose moved by a spatial
//! increment (δc, φ) given as generic scalars (dual lanes for the tangent,
//! zeros for a value): c = c_k + δc, R = (I + \[φ\]×)·R_k and the rotation
//! vector θ = θ_k + J_l⁻¹(θ_k)·φ ([`super::rotation`]) — exact to first
//! order, which is all a dual number carries.
//!
//! A wrench is the force on the body and its moment about the body's
//! current reference point c; the virtual work of a wrench (F, M) through
//! the increment (δc, φ) is F·δc + M·φ, so summing the wrenches gives the
//! generalised forces of the equilibrium.

use super::rotation::{f_mat_vec, inv_left_jacobian, mat_vec_f, turned};
use crate::math::{cross, Real};
use nalgebra::{Matrix3, Vector3};

/// The most bodies a compliant model holds (the knuckle and five arms).
pub const MAX_BODIES: usize = 6;

/// What a point rides on.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum On {
    /// The vehicle body: fixed.
    Chassis,
    /// A chassis point on the steering rack: moved by the rack travel.
    Rack,
    /// Compliant-model body k (0 is the knuckle).
    Body(usize),
}

/// A body's pose (f64): its reference point and rotation from design, with
/// the rotation vector of that rotation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BodyPose {
    pub centre: Vector3<f64>,
    pub rot: Matrix3<f64>,
    pub theta: Vector3<f64>,
}

impl BodyPose {
    pub fn design(origin: Vector3<f64>) -> BodyPose {
        BodyPose {
            centre: origin,
            rot: Matrix3::identity(),
            theta: Vector3::zeros(),
        }
    }
}

/// One body at an evaluation.
#[derive(Debug, Clone, Copy)]
pub struct BodyAt<S: Real> {
    pub origin: Vector3<f64>,
    pub centre: Vector3<S>,
    pub rot: Matrix3<S>,
    /// Rotation vector of `rot`.
    pub theta: Vector3<S>,
}

/// Every body at one evaluation.
pub struct Placed<S: Real> {
    pub bodies: [BodyAt<S>; MAX_BODIES],
    pub count: usize,
    /// The rack's displacement (travel × direction), mm.
    pub rack: Vector3<f64>,
}

impl<S: Real> Placed<S> {
    /// The poses moved by the increments `dq` (six per body: δc, φ).
    pub fn new(origins: &[Vector3<f64>], poses: &[BodyPose], dq: &[S]) -> Placed<S> {
        let z = S::zero();
        let blank = BodyAt {
            origin: Vector3::zeros(),
            centre: Vector3::new(z, z, z),
            rot: Matrix3::identity(),
            theta: Vector3::new(z, z, z),
        };
        let mut bodies = [blank; MAX_BODIES];
        for (k, (o, p)) in origins.iter().zip(poses).enumerate() {
            let d = &dq[6 * k..6 * k + 6];
            let phi = Vector3::new(d[3], d[4], d[5]);
            bodies[k] = BodyAt {
                origin: *o,
                centre: p.centre.map(S::cst) + Vector3::new(d[0], d[1], d[2]),
                rot: turned(&phi, &p.rot),
                theta: p.theta.map(S::cst) + f_mat_vec(&inv_left_jacobian(&p.theta), &phi),
            };
        }
        Placed {
            bodies,
            count: origins.len(),
            rack: Vector3::zeros(),
        }
    }

    /// Where the point with design position `p0` riding on `on` is.
    #[inline]
    pub fn point(&self, on: On, p0: &Vector3<S>) -> Vector3<S> {
        match on {
            On::Chassis => *p0,
            On::Rack => p0 + self.rack.map(S::cst),
            On::Body(k) => {
                let b = &self.bodies[k];
                b.centre + b.rot * (p0 - b.origin.map(S::cst))
            }
        }
    }

    /// As [`Placed::point`] for an f64 design position.
    #[inline]
    pub fn point_f(&self, on: On, p0: &Vector3<f64>) -> Vector3<S> {
        match on {
            On::Chassis => p0.map(S::cst),
            On::Rack => (p0 + self.rack).map(S::cst),
            On::Body(k) => {
                let b = &self.bodies[k];
                b.centre + mat_vec_f(&b.rot, &(p0 - b.origin))
            }
        }
    }

    /// A direction fixed to `on` (design `d0`), now.
    #[inline]
    pub fn direction(&self, on: On, d0: &Vector3<S>) -> Vector3<S> {
        match on {
            On::Chassis | On::Rack => *d0,
            On::Body(k) => self.bodies[k].rot * d0,
        }
    }

    /// As [`Placed::direction`] for an f64 design direction.
    #[inline]
    pub fn direction_f(&self, on: On, d0: &Vector3<f64>) -> Vector3<S> {
        match on {
            On::Chassis | On::Rack => d0.map(S::cst),
            On::Body(k) => mat_vec_f(&self.bodies[k].rot, d0),
        }
    }
}

/// The wrench sums, six per body: force, then moment about the body's
/// current reference point.
pub struct Wrenches<S: Real> {
    pub w: [[S; 6]; MAX_BODIES],
}

impl<S: Real> Wrenches<S> {
    pub fn zero() -> Wrenches<S> {
        Wrenches {
            w: [[S::zero(); 6]; MAX_BODIES],
        }
    }

    /// A force `f` on `on` applied at `at` (nothing on the chassis).
    #[inline]
    pub fn force(&mut self, pl: &Placed<S>, on: On, at: &Vector3<S>, f: &Vector3<S>) {
        if let On::Body(k) = on {
            let m = cross(&(at - pl.bodies[k].centre), f);
            let w = &mut self.w[k];
            for i in 0..3 {
                w[i] += f[i];
                w[3 + i] += m[i];
            }
        }
    }

    /// A couple `m` on `on`.
    #[inline]
    pub fn couple(&mut self, on: On, m: &Vector3<S>) {
        if let On::Body(k) = on {
            for i in 0..3 {
                self.w[k][3 + i] += m[i];
            }
        }
    }
}
