//! Every element kind of a compliant model, dispatched in one place: the
//! rigid joints ([`Ball`], [`Rod`], [`Hinge`], [`Strut`], [`Aligned`], [`Height`]) with their
//! constraint rows and reactions, and the compliant elements ([`Bushing`],
//! [`Coil`], [`Stop`], the heave spring [`MirrorSpring`]) with their
//! wrenches and energy.

use super::data::Data;
use super::placed::{Placed, Wrenches};
use super::{Aligned, Ball, Bushing, Coil, Height, Hinge, MirrorSpring, Rod, Stop, Strut};
use crate::math::Real;

#[derive(Debug, Clone, PartialEq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Part {
    Ball(Ball),
    Rod(Rod),
    Hinge(Hinge),
    Strut(Strut),
    Aligned(Aligned),
    Height(Height),
    Bushing(Bushing),
    Coil(Coil),
    Stop(Stop),
    Mirror(MirrorSpring),
}

impl Part {
    /// Its constraint rows (0 for a compliant element).
    pub fn rows(&self) -> usize {
        match self {
            Part::Ball(_) => Ball::ROWS,
            Part::Rod(_) => Rod::ROWS,
            Part::Hinge(_) => Hinge::ROWS,
            Part::Strut(_) => Strut::ROWS,
            Part::Aligned(_) => Aligned::ROWS,
            Part::Height(_) => Height::ROWS,
            Part::Bushing(_) | Part::Coil(_) | Part::Stop(_) | Part::Mirror(_) => 0,
        }
    }

    pub fn name(&self) -> &str {
        match self {
            Part::Ball(p) => &p.name,
            Part::Rod(p) => &p.name,
            Part::Hinge(p) => &p.name,
            Part::Strut(p) => &p.name,
            Part::Aligned(p) => &p.name,
            Part::Height(p) => &p.name,
            Part::Bushing(p) => &p.name,
            Part::Coil(p) => &p.name,
            Part::Stop(p) => &p.name,
            Part::Mirror(p) => &p.name,
        }
    }

    /// Adds its wrenches (a rigid joint's reactions for the multipliers
    /// `lam`) and writes its constraint rows.
    #[inline]
    pub fn add<S: Real>(
        &self,
        pl: &Placed<S>,
        d: &impl Data<S>,
        lam: &[S],
        w: &mut Wrenches<S>,
        rows: &mut [S],
    ) {
        match self {
            Part::Ball(p) => p.add(pl, d, lam, w, rows),
            Part::Rod(p) => p.add(pl, d, lam, w, rows),
            Part::Hinge(p) => p.add(pl, d, lam, w, rows),
            Part::Strut(p) => p.add(pl, d, lam, w, rows),
            Part::Aligned(p) => p.add(pl, lam, w, rows),
            Part::Height(p) => p.add(pl, d, lam, w, rows),
            Part::Bushing(p) => p.add(pl, d, w),
            Part::Coil(p) => p.add(pl, d, w),
            Part::Stop(p) => p.add(pl, d, w),
            Part::Mirror(p) => p.add(pl, d, w),
        }
    }

    /// The stored energy, N·mm (0 for a rigid joint).
    pub fn energy(&self, pl: &Placed<f64>, d: &impl Data<f64>) -> f64 {
        match self {
            Part::Bushing(p) => p.energy(pl, d),
            Part::Coil(p) => p.energy(pl, d),
            Part::Stop(p) => p.energy(pl, d),
            Part::Mirror(p) => p.energy(pl, d),
            _ => 0.0,
        }
    }
}
