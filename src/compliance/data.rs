//! The design data the elements read — hard-point positions, stiffnesses
//! and preloads — by index, so that the same element code runs on the
//! model's own values ([`Values`], lifted to constants) or on values that
//! carry derivatives with respect to a hard point or a rate ([`Seeded`]).
//!
//! Everything an element derives from them (a rod's length, a hinge's
//! axis, a bushing's frame, the wheel pad's height) is computed from the
//! points at each evaluation, so a moved point moves all of it.

use super::placed::{On, Placed};
use crate::math::Real;
use nalgebra::Vector3;

/// Design data as an element reads it.
pub trait Data<S: Real> {
    /// Design position of point `i` (the geometry's point table).
    fn point(&self, i: usize) -> Vector3<S>;
    /// Stiffness `i` (N/mm or N·mm/rad).
    fn rate(&self, i: usize) -> S;
    /// Preload `i` (N or N·mm), matching stiffness `i`.
    fn preload(&self, i: usize) -> S;
    /// Where point `i` riding on `on` is at `pl` (for constant data, a
    /// product with f64 positions: half the work).
    #[inline(always)]
    fn placed(&self, pl: &Placed<S>, on: On, i: usize) -> Vector3<S> {
        pl.point(on, &self.point(i))
    }
}

/// The model's own design data.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Values {
    pub points: Vec<Vector3<f64>>,
    pub rates: Vec<f64>,
    pub preloads: Vec<f64>,
}

impl<S: Real> Data<S> for Values {
    #[inline(always)]
    fn point(&self, i: usize) -> Vector3<S> {
        self.points[i].map(S::cst)
    }
    #[inline(always)]
    fn rate(&self, i: usize) -> S {
        S::cst(self.rates[i])
    }
    #[inline(always)]
    fn preload(&self, i: usize) -> S {
        S::cst(self.preloads[i])
    }
    #[inline(always)]
    fn placed(&self, pl: &Placed<S>, on: On, i: usize) -> Vector3<S> {
        pl.point_f(on, &self.points[i])
    }
}

/// Design data in generic scalars (carrying derivatives).
#[derive(Debug, Clone)]
pub struct Seeded<S: Real> {
    pub points: Vec<Vector3<S>>,
    pub rates: Vec<S>,
    pub preloads: Vec<S>,
}

impl<S: Real> Seeded<S> {
    /// `v` as constants.
    pub fn of(v: &Values) -> Seeded<S> {
        Seeded {
            points: v.points.iter().map(|p| p.map(S::cst)).collect(),
            rates: v.rates.iter().map(|&r| S::cst(r)).collect(),
            preloads: v.preloads.iter().map(|&r| S::cst(r)).collect(),
        }
    }
}

impl<S: Real> Data<S> for Seeded<S> {
    #[inline(always)]
    fn point(&self, i: usize) -> Vector3<S> {
        self.points[i]
    }
    #[inline(always)]
    fn rate(&self, i: usize) -> S {
        self.rates[i]
    }
    #[inline(always)]
    fn preload(&self, i: usize) -> S {
        self.preloads[i]
    }
}
