//! [`Design`]: the hard points and everything derived from them at the
//! design pose, generic over the scalar so the same construction yields
//! values (`f64`) or values with derivatives along chosen coordinates
//! ([`crate::math::Dual`], see [`Design::seeded`]).
//!
//! Derived: each joint's own design data ([`super::JointDesign`]: a rod's
//! length, a strut's axis and normals, a hinge's axis and normals); for an
//! arm its pivot P_1 and unit pivot axis u = (P_2 − P_1)/|P_2 − P_1|; each
//! free body's reference position r0 (a value: poses are measured from
//! it); and the wheel's design contact point N0 = B0 + r·d with
//! d = normalise(−z + (a0·z)·a0), the lowest point of the wheel disc.

use super::joint::DesignContext;
use super::{Coordinate, DistanceDesign, JointDesign, Mechanism, MAX_BODIES};
use crate::math::{normalize, Dual, Real};
use nalgebra::Vector3;

/// An arm's pivot axis.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ArmAxis<S> {
    /// The first pivot P_1.
    pub pivot: Vector3<S>,
    /// Unit axis P_1 → P_2.
    pub axis: Vector3<S>,
}

/// The design of a mechanism: hard points and derived design quantities.
#[derive(Debug, Clone, PartialEq)]
pub struct Design<S: Real> {
    /// Every point of the table at design, mm.
    pub points: Vec<Vector3<S>>,
    /// Each joint's design data, in joint order.
    pub joints: Vec<JointDesign<S>>,
    /// Each stage's rods (their design data and first row), laid out for
    /// the position solve's hot path; its other joints are in `joints`.
    pub stage_rods: Vec<Vec<StageRod<S>>>,
    /// Per stage: every constraint row is a prepared rod ([`RodKernel`]),
    /// so a residual needs nothing else (the chord iterations' fast path).
    pub kernel_stage: Vec<bool>,
    pub arms: Vec<ArmAxis<S>>,
    /// Each free body's reference position r0 at design, mm.
    pub origins: [Vector3<f64>; MAX_BODIES],
    /// Outward unit spin axis at design (a constant of the model).
    pub spin_axis: Vector3<S>,
    /// Design contact point N0.
    pub contact: Vector3<S>,
}

/// The downward direction in the wheel plane, d = −z + (a·z)·a (not unit).
pub fn disc_down(a: &Vector3<f64>, up: &Vector3<f64>) -> Vector3<f64> {
    -up + a * a.dot(up)
}

impl<S: Real> Design<S> {
    /// Derives everything from the points.
    pub fn build(mech: &Mechanism, points: Vec<Vector3<S>>) -> Design<S> {
        let mut origins = [Vector3::zeros(); MAX_BODIES];
        for (o, b) in origins.iter_mut().zip(&mech.bodies) {
            *o = points[b.reference.index()].map(|v| v.re());
        }
        let at = DesignContext {
            mech,
            points: &points,
            origins: &origins,
        };
        let joints: Vec<JointDesign<S>> = mech.joints.iter().map(|j| j.design(&at)).collect();
        let stage_rods: Vec<Vec<StageRod<S>>> = mech
            .stages
            .iter()
            .map(|st| {
                st.joints
                    .iter()
                    .filter_map(|&(j, row)| match &joints[j] {
                        JointDesign::Distance(d) => Some(StageRod::of(*d, row, j, st.body)),
                        _ => None,
                    })
                    .collect()
            })
            .collect();
        let kernel_stage = kernel_stages(mech, &stage_rods);
        let arms = mech
            .arms
            .iter()
            .map(|a| ArmAxis {
                pivot: points[a.pivots[0].index()],
                axis: normalize(&(points[a.pivots[1].index()] - points[a.pivots[0].index()])),
            })
            .collect();
        let w = &mech.wheel;
        let down = disc_down(&w.spin_axis, &w.up);
        let offset = down * (w.radius / down.norm());
        let contact = points[w.centre.index()] + offset.map(S::cst);
        Design {
            points,
            joints,
            stage_rods,
            kernel_stage,
            arms,
            origins,
            spin_axis: w.spin_axis.map(S::cst),
            contact,
        }
    }

    /// Keeps the part dimensions of `nominal` (rod lengths, a strut's axis
    /// on the knuckle, a hinge's bearing on its moving body): the mechanism
    /// as built from parts made to drawing whose locating points are off.
    pub fn keep_parts_of(&mut self, nominal: &Design<S>) {
        for (j, n) in self.joints.iter_mut().zip(&nominal.joints) {
            j.keep_parts_of(n);
        }
        self.resync();
    }

    /// A copy with distance joint `joint`'s length set to `length`, mm
    /// (its end points where they are).
    pub fn with_length(&self, joint: usize, length: f64) -> Design<S> {
        let mut d = self.clone();
        if let Some(JointDesign::Distance(j)) = d.joints.get_mut(joint) {
            j.length = S::cst(length);
        }
        d.resync();
        d
    }

    /// Copies the rods' design data into the stages' layout after a change.
    fn resync(&mut self) {
        for stage in &mut self.stage_rods {
            for r in stage.iter_mut() {
                if let JointDesign::Distance(d) = &self.joints[r.joint] {
                    *r = StageRod::of(*d, r.row, r.joint, r.body);
                }
            }
        }
    }
}

/// Which stages consist of prepared rods alone.
fn kernel_stages<S: Real>(mech: &Mechanism, stage_rods: &[Vec<StageRod<S>>]) -> Vec<bool> {
    mech.stages
        .iter()
        .zip(stage_rods)
        .map(|(st, rods)| rods.len() == st.joints.len() && rods.iter().all(|r| r.kernel.is_some()))
        .collect()
}

/// A rod of a stage: its design data, the stage row it writes and its joint.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StageRod<S: Real> {
    pub design: DistanceDesign<S>,
    pub row: usize,
    pub joint: usize,
    /// The stage's body.
    pub body: usize,
    /// The common case prepared: a chassis or rack end A and an end B on
    /// the stage's own body.
    pub kernel: Option<RodKernel<S>>,
}

/// A rod from a chassis or rack point A to a point B of the stage's body,
/// prepared for the position solve's inner loop.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RodKernel<S> {
    /// A at design (at rack travel 0).
    pub a: Vector3<S>,
    /// A rides on the rack (its position moves with the input).
    pub on_rack: bool,
    /// A moves with the steering input (in velocity: a rack point or a
    /// toe link's chassis point).
    pub input: bool,
    /// B − r0 of the stage's body at design.
    pub b_rel: Vector3<S>,
    pub length: S,
}

impl RodKernel<f64> {
    /// B's offset R·b_rel from the body's reference point and the rod's
    /// span B − A at `pose` (A shifted by the rack when it rides on it).
    #[inline(always)]
    pub fn span(
        &self,
        pose: &super::Pose<f64>,
        shift: Option<Vector3<f64>>,
    ) -> (Vector3<f64>, Vector3<f64>) {
        let rel = pose.rot * self.b_rel;
        let b = pose.centre + rel;
        let a = match (self.on_rack, shift) {
            (true, Some(sh)) => self.a + sh,
            _ => self.a,
        };
        (rel, b - a)
    }
}

impl<S: Real> StageRod<S> {
    fn of(design: DistanceDesign<S>, row: usize, joint: usize, body: usize) -> StageRod<S> {
        use super::placement::End;
        let kernel = match design.ends {
            [End::Chassis { p, input }, End::Body { b, rel }] if b == body => Some(RodKernel {
                a: p,
                on_rack: false,
                input,
                b_rel: rel,
                length: design.length,
            }),
            [End::Rack { p }, End::Body { b, rel }] if b == body => Some(RodKernel {
                a: p,
                on_rack: true,
                input: true,
                b_rel: rel,
                length: design.length,
            }),
            _ => None,
        };
        StageRod {
            design,
            row,
            joint,
            body,
            kernel,
        }
    }
}

impl<const L: usize> Design<Dual<L>> {
    /// The design of `design`'s points with derivative lane k seeded along
    /// `coordinates[k]` (at most `L` of them): every derived quantity then
    /// carries its derivative with respect to those hard-point coordinates.
    pub fn seeded(
        mech: &Mechanism,
        design: &Design<f64>,
        coordinates: &[Coordinate],
    ) -> Design<Dual<L>> {
        let mut points: Vec<Vector3<Dual<L>>> =
            design.points.iter().map(|p| p.map(Dual::cst)).collect();
        for (lane, c) in coordinates.iter().enumerate().take(L) {
            points[c.point.index()][c.axis.index()].eps[lane] = 1.0;
        }
        Design::build(mech, points)
    }

    /// The design of `design`'s points with derivative lane k seeded along
    /// `seeds[k]` (at most `L`): every point p moving as p + ε·v_p and the
    /// spin axis as a + ε·ȧ (`seeds[k] = (v, ȧ)`, v one velocity per
    /// point). Every derived quantity (rod lengths, arm axes, the contact
    /// point) follows, as for a geometry whose points and wheel axis are
    /// those moved: the derivative of [`crate::geometry::Geometry`] along a
    /// rigid re-placement of its bodies (an adjuster's re-solved design).
    pub fn seeded_along(
        mech: &Mechanism,
        design: &Design<f64>,
        seeds: &[(&[Vector3<f64>], Vector3<f64>)],
    ) -> Design<Dual<L>> {
        let mut points: Vec<Vector3<Dual<L>>> =
            design.points.iter().map(|p| p.map(Dual::cst)).collect();
        let mut axis = design.spin_axis.map(Dual::<L>::cst);
        for (lane, (v, a)) in seeds.iter().enumerate().take(L) {
            for (p, vp) in points.iter_mut().zip(v.iter()) {
                for i in 0..3 {
                    p[i].eps[lane] = vp[i];
                }
            }
            for i in 0..3 {
                axis[i].eps[lane] = a[i];
            }
        }
        let mut d = Design::build(mech, points);
        // The contact point N0 = B0 + r·d̂(a) with the turned axis.
        let w = &mech.wheel;
        let up = w.up.map(Dual::<L>::cst);
        let down = -up + axis * crate::math::dot(&axis, &up);
        let offset = down * (Dual::cst(w.radius) / crate::math::norm(&down));
        d.contact = d.points[w.centre.index()] + offset;
        d.spin_axis = axis;
        d
    }

    /// Lane `k` of the length of distance joint `joint` set to 1: the part
    /// lengthened, its end points where they are.
    pub fn seed_length(&mut self, joint: usize, k: usize) {
        if let Some(JointDesign::Distance(d)) = self.joints.get_mut(joint) {
            d.length.eps[k] = 1.0;
        }
        self.resync();
    }

    /// Clears derivative lane `k` everywhere (a direction that is not a
    /// hard-point coordinate: travel, rack travel).
    pub fn clear_lane(&mut self, k: usize) {
        let mut clear = |d: &mut Dual<L>| d.eps[k] = 0.0;
        for p in &mut self.points {
            p.iter_mut().for_each(&mut clear);
        }
        for j in &mut self.joints {
            j.clear_lane(k, false);
        }
        self.resync();
        for a in &mut self.arms {
            a.pivot.iter_mut().for_each(&mut clear);
            a.axis.iter_mut().for_each(&mut clear);
        }
        self.contact.iter_mut().for_each(&mut clear);
    }

    /// Clears lane `k` of the part dimensions only (as built: the parts do
    /// not follow the moved points).
    pub fn freeze_parts(&mut self, k: usize) {
        for j in &mut self.joints {
            j.clear_lane(k, true);
        }
        self.resync();
    }
}
