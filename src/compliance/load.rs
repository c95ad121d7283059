//! A load case on the knuckle, fixed in the road frame (the geometry's
//! frame): a force at the contact patch, a force at the wheel centre and a
//! couple about the vertical.
//!
//! The contact patch is a point fixed to the knuckle at the loaded radius
//! below the wheel centre at design, P0 = W0 − r·z (it moves with the
//! knuckle: the tyre's own deflection is in series and carries the same
//! force, so it does not change the equilibrium under a given force).
//! Braking acts at the patch (the brake reacts on the knuckle); traction at
//! the wheel centre (through the drive shaft, no reaction on the knuckle).

use super::data::Data;
use super::placed::{On, Placed, Wrenches};
use crate::math::Real;
use nalgebra::Vector3;

/// Forces (N) and the couple (N·mm) on the knuckle.
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize)]
pub struct Load {
    /// Force at the contact patch, N, frame axes.
    pub patch: Vector3<f64>,
    /// Force at the wheel centre, N, frame axes.
    pub centre: Vector3<f64>,
    /// Couple about the vertical (+ by the right-hand rule about up), N·mm.
    pub couple: f64,
}

/// Where the loads act on the knuckle (body 0): the wheel centre (a point
/// of the table) and the patch `radius` below it along `up`.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct LoadPoints {
    pub centre: usize,
    pub radius: f64,
    pub up: Vector3<f64>,
}

impl LoadPoints {
    /// The patch's offset from the wheel centre.
    pub fn patch_offset(&self) -> Vector3<f64> {
        -self.up * self.radius
    }
}

impl Load {
    pub fn add<S: Real>(
        &self,
        at: &LoadPoints,
        d: &impl Data<S>,
        pl: &Placed<S>,
        w: &mut Wrenches<S>,
    ) {
        let k = On::Body(0);
        let centre = d.point(at.centre);
        let p = pl.point(k, &(centre + at.patch_offset().map(S::cst)));
        w.force(pl, k, &p, &self.patch.map(S::cst));
        let c = pl.point(k, &centre);
        w.force(pl, k, &c, &self.centre.map(S::cst));
        w.couple(k, &(at.up * self.couple).map(S::cst));
    }

    /// The sum of two load cases.
    pub fn plus(&self, o: &Load) -> Load {
        Load {
            patch: self.patch + o.patch,
            centre: self.centre + o.centre,
            couple: self.couple + o.couple,
        }
    }
}
