//! The named elements of a corner, as the geometry file declares them, and
//! the joints they become ([`crate::mechanism`]).
//!
//! * [`Rod`]: a link with a ball joint at each end; |B − A| stays at its
//!   design length (one equation, a distance joint). An A-arm is two rods
//!   sharing their outer joint ([`crate::mechanism::Arm`]).
//! * [`Strut`]: a MacPherson strut. The body-side top mount T stays on the
//!   strut axis, a line fixed to the knuckle that runs through the knuckle
//!   point B (the strut bottom) and, at design, through T: two equations
//!   (a point-on-line joint). The strut length d·(T − B) is an output.
//! * [`Hinge`]: the knuckle on one hinge to the chassis (a trailing or
//!   semi-trailing arm, the knuckle rigid with the arm): five equations
//!   (a revolute joint).
//!
//! * [`BallJoint`]: the knuckle on a ball joint to the chassis (a
//!   three-link IRS's trailing arm): three equations (a spherical joint).
//!
//! * [`Rocker`]: a rocker (bellcrank) on a chassis hinge axis, a free
//!   body of its own (five equations, a revolute joint), turned by its
//!   [`Pushrod`] (one equation, a distance joint from a knuckle or arm
//!   point to a rocker point).
//!
//! Each element's index into [`crate::mechanism::Mechanism::joints`] is
//! kept with it: rods first (rod i is joint i), then the strut, then hinges,
//! then ball joints, then each rocker's hinge, then the pushrods.

use super::PointId;
use crate::math::{cross, dot, normalize, Real};
use crate::mechanism::{Motion, Placement};

/// A rod (link) between a chassis point and a knuckle point.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Rod {
    pub name: String,
    /// Body (or rack) end A.
    pub chassis: PointId,
    /// Knuckle end B.
    pub knuckle: PointId,
}

/// A MacPherson strut: top mount on the body, bottom on the knuckle.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Strut {
    pub top: PointId,
    pub bottom: PointId,
    /// Its joint.
    pub joint: usize,
}

/// A hinge of the knuckle on the chassis: the axis through two chassis points.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Hinge {
    pub name: String,
    pub points: [PointId; 2],
    /// Its joint.
    pub joint: usize,
}

/// A ball joint of the knuckle on the chassis: the point stays at its
/// design place (three equations, a spherical joint).
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct BallJoint {
    pub name: String,
    pub point: PointId,
    /// Its joint.
    pub joint: usize,
}

/// A half-shaft between a body and a knuckle point.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Driveshaft {
    pub inboard: PointId,
    pub outboard: PointId,
    /// The inboard joint's unit axis, pointing outward.
    pub inboard_axis: nalgebra::Vector3<f64>,
}

/// A third (heave) spring: from `point` on this corner's rocker to the
/// mirror image of `other` (a point of the same rocker).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct HeaveSpring {
    pub point: PointId,
    pub other: PointId,
    /// A T-bar's third spring: its seat on the body (`point` on the
    /// T-bar's shaft axis, `other` = `point`, unused).
    pub seat: Option<PointId>,
    /// N/mm.
    pub rate: Option<f64>,
}

/// A T-bar's shaft: two points on its axis (design positions, fixed to
/// the lever, which pitches about the pivot), and the sense of its twist.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct TBar {
    pub shaft: [PointId; 2],
    /// +1 or −1: the twist is read about ±(shaft\[1\] − shaft\[0\]), in
    /// the sense bump travel of this wheel in roll turns the lever at
    /// design (so that it reads alike on either side of the car).
    pub sense: f64,
}

impl TBar {
    /// The twist per mm of this wheel's travel in roll, rad/mm, at the
    /// heave position of `pl`, `m` the bump motion, `lever` the bar's
    /// lever body and `link` its drop link.
    ///
    /// The lever (a body on the pivot's lateral axis e through P₀, pitched
    /// to this heave position by the drop link) turns with ω = θ̇·e + ψ̇·b,
    /// b the shaft's unit axis through S₀, both fixed to the lever; ψ̇ is
    /// the twist. A drop link from P (velocity ṗ) to the lever end Q keeps
    /// its length, d = P − Q: d·ṗ = θ̇·e·((Q − P₀) × d) + ψ̇·b·((Q − S₀) × d).
    /// The other side's link is the mirror image M of this one, moving as
    /// M·ṗ in heave and −M·ṗ in roll; with M·e = −e, M·b = b, M(P₀) = P₀,
    /// M(S₀) = S₀ and M x × M y = −M(x × y), its equation has the same e
    /// term and the b term negated. In roll (this wheel +1 mm, the other
    /// −1 mm) the two equations give θ̇ = 0 and
    ///
    /// ψ̇ = d·ṗ / (b·((Q − S₀) × d)),
    ///
    /// in heave ψ̇ = 0: a T-bar does not twist when both wheels move
    /// together. Signed by [`TBar::sense`].
    pub fn twist_rate<S: Real>(
        &self,
        pl: &Placement<S>,
        m: &Motion<S>,
        lever: &Rocker,
        link: &Pushrod,
    ) -> S {
        let on = |k: usize| pl.on_body(lever.body, &pl.design.points[self.shaft[k].index()]);
        let s0 = on(0);
        let b = normalize(&(on(1) - s0)) * S::cst(self.sense);
        let q = pl.point(link.rocker);
        let (p, v) = pl.point_and_velocity(link.outer, m);
        let d = p - q;
        dot(&d, &v) / dot(&b, &cross(&(q - s0), &d))
    }
}

/// A rocker: a free body on a chassis hinge axis.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Rocker {
    pub name: String,
    /// Two chassis points on its axis, the pivot first.
    pub axis: [PointId; 2],
    /// Points fixed to it.
    pub points: Vec<PointId>,
    /// Its free body (≥ 1).
    pub body: usize,
    /// Its hinge joint.
    pub joint: usize,
    /// +1 or −1: the sense (about the axis from `axis[0]` to `axis[1]`) in
    /// which bump travel turns it at design, so that its angle reads + in
    /// bump on either side of the car.
    pub sense: f64,
}

/// A pushrod or pullrod from a knuckle or arm point to a rocker point.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Pushrod {
    pub name: String,
    /// The wheel end (a knuckle or arm point).
    pub outer: PointId,
    /// The rocker end.
    pub rocker: PointId,
    /// The arm the rod acts on: the arm carrying `outer`, else (a rod on
    /// the knuckle) the arm whose outer ball joint is nearest `outer`.
    pub arm: Option<usize>,
    /// Its distance joint.
    pub joint: usize,
}
