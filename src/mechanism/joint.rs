//! Joints as data: the one trait every joint kind implements and the one
//! place that dispatches over the kinds.
//!
//! A joint contributes rows Φ(poses) = 0 to the stage of the latest free
//! body it involves ([`super::stage`]). Each kind, in its own file with its
//! own tests, gives
//!
//! * its design data, derived from the hard points (generic over the
//!   scalar, so seeded hard points carry their derivatives into it);
//! * its residual Φ (generic: values, or exact derivatives with dual
//!   numbers);
//! * its motion rates Φ̇ for body twists and input rates (generic): a
//!   solved twist makes Φ̇ = 0, and differentiating Φ̇ gives the twists'
//!   sensitivities;
//! * its Jacobian rows with respect to one body's spatial increment
//!   (δc, δθ), with the residual and the partial ∂Φ/∂s in the steering
//!   input (f64: the Newton iteration's hot path).
//!
//! A point p fixed to body k moves by δc + δθ × (p − c_k), so a row whose
//! gradient with respect to p is g has the Jacobian row [gᵀ, ((p − c_k) × g)ᵀ].
//!
//! The solver knows only this trait: adding a kind is one file and one arm
//! of each match below.

use super::placement::End;
use super::{
    Distance, DistanceDesign, LineDesign, Mechanism, Motion, Placement, PointOnLine, Revolute,
    RevoluteDesign, Role, Spherical,
};
use crate::math::Real;
use nalgebra::Vector3;

/// A joint's linearisation at a pose, written at its rows of a stage.
pub struct Linear<'a> {
    /// Φ.
    pub value: &'a mut [f64],
    /// ∂Φ/∂(δc, δθ) of the stage's body.
    pub jac: &'a mut [[f64; 6]],
    /// ∂Φ/∂s, s the steering input (every body held).
    pub ds: &'a mut [f64],
    /// Whether `jac` and `ds` are wanted (else only `value`: a chord step).
    pub rows: bool,
}

/// What every joint kind provides.
pub trait JointKind {
    /// Rows it contributes.
    const ROWS: usize;
    /// Its design data (derived from the hard points).
    type Design<S: Real>: Copy + std::fmt::Debug + PartialEq;

    fn design<S: Real>(&self, at: &DesignContext<S>) -> Self::Design<S>;
    /// Φ at the placement.
    fn residual<S: Real>(&self, d: &Self::Design<S>, pl: &Placement<S>, out: &mut [S]);
    /// Φ̇ for the motion `m`.
    fn rates<S: Real>(&self, d: &Self::Design<S>, pl: &Placement<S>, m: &Motion<S>, out: &mut [S]);
    /// Φ, its Jacobian rows for body `body` and ∂Φ/∂s.
    fn linearise(&self, d: &Self::Design<f64>, pl: &Placement<f64>, body: usize, out: Linear);
    /// The free bodies the joint's rows depend on (the latest decides its stage).
    fn bodies(
        &self,
        roles: &[Role],
        arm_body: &dyn Fn(usize) -> Option<usize>,
    ) -> [Option<usize>; 2];
}

/// What a joint's design data is derived from: the hard points at design,
/// the bodies' reference positions and the mechanism (what carries each point).
pub struct DesignContext<'a, S> {
    pub mech: &'a Mechanism,
    pub points: &'a [Vector3<S>],
    pub origins: &'a [Vector3<f64>],
}

impl<S: Real> DesignContext<'_, S> {
    /// Point `id` resolved ([`End`]).
    pub fn end(&self, id: super::PointId) -> End<S> {
        End::of(self.mech, id, self.points, self.origins)
    }
}

/// Every joint kind.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Joint {
    /// A rod with a ball joint at each end (1 row).
    Distance(Distance),
    /// A ball joint between two bodies (3 rows).
    Spherical(Spherical),
    /// A hinge between two bodies (5 rows).
    Revolute(Revolute),
    /// A point held on a line of another body: a MacPherson strut (2 rows).
    PointOnLine(PointOnLine),
}

/// A joint's design data.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum JointDesign<S: Real> {
    Distance(DistanceDesign<S>),
    Spherical,
    Revolute(RevoluteDesign<S>),
    PointOnLine(LineDesign<S>),
}

macro_rules! dispatch {
    ($self:ident, $d:ident, $j:ident, $dd:ident => $e:expr) => {
        match ($self, $d) {
            (Joint::Distance($j), JointDesign::Distance($dd)) => $e,
            (Joint::Spherical($j), JointDesign::Spherical) => {
                let $dd = &();
                $e
            }
            (Joint::Revolute($j), JointDesign::Revolute($dd)) => $e,
            (Joint::PointOnLine($j), JointDesign::PointOnLine($dd)) => $e,
            // A design is built from its own joint (`Joint::design`): the
            // kinds always agree.
            _ => debug_assert!(false, "a joint's design of another kind"),
        }
    };
}

impl Joint {
    pub fn name(&self) -> &str {
        match self {
            Joint::Distance(j) => &j.name,
            Joint::Spherical(j) => &j.name,
            Joint::Revolute(j) => &j.name,
            Joint::PointOnLine(j) => &j.name,
        }
    }

    /// How the joint is named in messages: `link "tie rod"`, `the strut axis`.
    pub fn describe(&self) -> String {
        match self {
            Joint::Distance(j) => format!("link \"{}\"", j.name),
            Joint::Spherical(j) => format!("ball joint \"{}\"", j.name),
            Joint::Revolute(j) => format!("hinge \"{}\"", j.name),
            Joint::PointOnLine(_) => "the strut axis".to_string(),
        }
    }

    /// Rows it contributes.
    pub fn rows(&self) -> usize {
        match self {
            Joint::Distance(_) => Distance::ROWS,
            Joint::Spherical(_) => Spherical::ROWS,
            Joint::Revolute(_) => Revolute::ROWS,
            Joint::PointOnLine(_) => PointOnLine::ROWS,
        }
    }

    pub fn design<S: Real>(&self, at: &DesignContext<S>) -> JointDesign<S> {
        match self {
            Joint::Distance(j) => JointDesign::Distance(j.design(at)),
            Joint::Spherical(_) => JointDesign::Spherical,
            Joint::Revolute(j) => JointDesign::Revolute(j.design(at)),
            Joint::PointOnLine(j) => JointDesign::PointOnLine(j.design(at)),
        }
    }

    #[inline(always)]
    pub fn residual<S: Real>(&self, d: &JointDesign<S>, pl: &Placement<S>, out: &mut [S]) {
        dispatch!(self, d, j, dd => j.residual(dd, pl, out))
    }

    #[inline]
    pub fn rates<S: Real>(
        &self,
        d: &JointDesign<S>,
        pl: &Placement<S>,
        m: &Motion<S>,
        out: &mut [S],
    ) {
        dispatch!(self, d, j, dd => j.rates(dd, pl, m, out))
    }

    #[inline(always)]
    pub fn linearise(&self, d: &JointDesign<f64>, pl: &Placement<f64>, body: usize, out: Linear) {
        dispatch!(self, d, j, dd => j.linearise(dd, pl, body, out))
    }

    /// The latest free body the joint depends on (`None`: it joins chassis
    /// points only).
    pub fn stage_body(
        &self,
        roles: &[Role],
        arm_body: &dyn Fn(usize) -> Option<usize>,
    ) -> Option<usize> {
        let b = match self {
            Joint::Distance(j) => j.bodies(roles, arm_body),
            Joint::Spherical(j) => j.bodies(roles, arm_body),
            Joint::Revolute(j) => j.bodies(roles, arm_body),
            Joint::PointOnLine(j) => j.bodies(roles, arm_body),
        };
        match b {
            [Some(x), Some(y)] => Some(x.max(y)),
            [x, None] | [None, x] => x,
        }
    }
}

impl<S: Real> JointDesign<S> {
    /// Keeps `nominal`'s part dimensions ([`super::Design::keep_parts_of`]).
    pub fn keep_parts_of(&mut self, nominal: &JointDesign<S>) {
        match (self, nominal) {
            (JointDesign::Distance(d), JointDesign::Distance(n)) => d.length = n.length,
            (JointDesign::PointOnLine(d), JointDesign::PointOnLine(n)) => {
                d.axis = n.axis;
                d.normals = n.normals;
                d.length = n.length;
            }
            (JointDesign::Revolute(d), JointDesign::Revolute(n)) => {
                d.point_moving = n.point_moving;
                d.axis_moving = n.axis_moving;
            }
            _ => {}
        }
    }
}

impl<const L: usize> JointDesign<crate::math::Dual<L>> {
    /// Clears derivative lane `k`: of every derived quantity, or with
    /// `parts_only` of the part dimensions (those [`JointDesign::keep_parts_of`] keeps).
    pub fn clear_lane(&mut self, k: usize, parts_only: bool) {
        let mut c = |d: &mut crate::math::Dual<L>| d.eps[k] = 0.0;
        match self {
            JointDesign::Distance(d) => {
                c(&mut d.length);
                if !parts_only {
                    for e in &mut d.ends {
                        match e {
                            End::Chassis { p, .. } | End::Rack { p } | End::Arm { p, .. } => {
                                p.iter_mut().for_each(&mut c)
                            }
                            End::Body { rel, .. } => rel.iter_mut().for_each(&mut c),
                        }
                    }
                }
            }
            JointDesign::Spherical => {}
            JointDesign::PointOnLine(d) => {
                d.axis.iter_mut().for_each(&mut c);
                for n in &mut d.normals {
                    n.iter_mut().for_each(&mut c);
                }
                c(&mut d.length);
            }
            JointDesign::Revolute(d) => {
                d.point_moving.iter_mut().for_each(&mut c);
                d.axis_moving.iter_mut().for_each(&mut c);
                if !parts_only {
                    d.point_fixed.iter_mut().for_each(&mut c);
                    for n in &mut d.normals {
                        n.iter_mut().for_each(&mut c);
                    }
                }
            }
        }
    }
}

/// The frame axis least aligned with `d` (a fixed choice per model, so the
/// normals built from it are smooth in the hard points).
pub fn least_aligned_axis(d: &Vector3<f64>) -> usize {
    (0..3)
        .min_by(|a, c| d[*a].abs().total_cmp(&d[*c].abs()))
        .unwrap_or(0)
}

/// Two unit normals of the unit axis `u`, from the frame axis `hint`:
/// n_1 = normalise(e × u), n_2 = u × n_1.
pub fn normals_of<S: Real>(u: &Vector3<S>, hint: usize) -> [Vector3<S>; 2] {
    let mut e = Vector3::<S>::zeros();
    e[hint] = S::cst(1.0);
    let n1 = crate::math::normalize(&crate::math::cross(&e, u));
    let n2 = crate::math::cross(u, &n1);
    [n1, n2]
}

/// The Jacobian row of a row with gradient `g` at a point of a body whose
/// offset from the body's reference point is `rel` (p − c): [gᵀ, (rel × g)ᵀ].
#[inline(always)]
pub fn row_of(g: &Vector3<f64>, rel: &Vector3<f64>) -> [f64; 6] {
    let m = rel.cross(g);
    [g.x, g.y, g.z, m.x, m.y, m.z]
}

/// Adds `r` into `acc`.
#[inline(always)]
pub fn add_row(acc: &mut [f64; 6], r: &[f64; 6]) {
    for (a, v) in acc.iter_mut().zip(r) {
        *a += v;
    }
}

#[cfg(test)]
pub(crate) mod testing {
    //! A common check of every joint kind: its Jacobian rows and motion
    //! rates against central differences of its residual, and its dual
    //! residual against differences in a hard-point coordinate.
    use super::*;
    use crate::math::Dual;
    use crate::mechanism::{Design, Mechanism, Pose, Twist, MAX_BODIES};
    use nalgebra::Vector6;

    /// Central-difference step: 1e-6 in mm and rad; the errors are
    /// O(h²·curvature) ≈ 1e-12 plus rounding ≈ 1e-16/h = 1e-10.
    const H: f64 = 1e-6;
    /// Tolerance on derivatives of O(1) (rows) to O(100 mm) (moments).
    const TOL: f64 = 1e-6;

    /// Poses of every body away from its design pose (its origin), so no
    /// term vanishes by symmetry.
    fn poses(design: &Design<f64>) -> [Pose<f64>; MAX_BODIES] {
        std::array::from_fn(|b| {
            let mut p = Pose::design(design.origins[b]);
            p.displace(&Vector6::new(
                0.3,
                -0.2,
                0.4,
                0.011,
                -0.007,
                0.013 * (b + 1) as f64,
            ));
            p
        })
    }

    /// Checks joint `j` of `mech` with design points `points`.
    pub fn check(mech: &Mechanism, points: Vec<Vector3<f64>>, j: usize) {
        let design = Design::<f64>::build(mech, points.clone());
        let poses = poses(&design);
        let joint = &mech.joints[j];
        let rows = joint.rows();
        let rack = 3.0;
        let res = |poses: &[Pose<f64>], rack: f64| {
            let pl = Placement {
                mech,
                design: &design,
                poses,
                rack,
            };
            let mut out = vec![0.0; rows];
            joint.residual(&design.joints[j], &pl, &mut out);
            out
        };
        let pl = Placement {
            mech,
            design: &design,
            poses: &poses,
            rack,
        };
        let r0 = res(&poses, rack);
        // Rows are linearised for the bodies that carry the joint's points
        // directly (a point on an arm moves with an earlier body: the
        // joint then belongs to a later stage and that motion enters
        // through its rates).
        let direct = match joint {
            Joint::Distance(j) => j.bodies(&mech.roles, &|_| None),
            Joint::Spherical(j) => j.bodies(&mech.roles, &|_| None),
            Joint::Revolute(j) => j.bodies(&mech.roles, &|_| None),
            Joint::PointOnLine(j) => j.bodies(&mech.roles, &|_| None),
        };
        for b in direct.into_iter().flatten() {
            let mut value = vec![0.0; rows];
            let mut jac = vec![[0.0; 6]; rows];
            let mut ds = vec![0.0; rows];
            joint.linearise(
                &design.joints[j],
                &pl,
                b,
                Linear {
                    value: &mut value,
                    jac: &mut jac,
                    ds: &mut ds,
                    rows: true,
                },
            );
            for r in 0..rows {
                assert!((value[r] - r0[r]).abs() < 1e-12, "{}: value", joint.name());
            }
            for col in 0..6 {
                let mut delta = Vector6::zeros();
                delta[col] = H;
                let (mut p, mut m) = (poses, poses);
                p[b].displace(&delta);
                m[b].displace(&(-delta));
                let (rp, rm) = (res(&p, rack), res(&m, rack));
                for r in 0..rows {
                    let fd = (rp[r] - rm[r]) / (2.0 * H);
                    assert!(
                        (fd - jac[r][col]).abs() < TOL * (1.0 + fd.abs()),
                        "{}: row {r}, body {b}, column {col}: {} against {fd}",
                        joint.name(),
                        jac[r][col]
                    );
                }
            }
            let (rp, rm) = (res(&poses, rack + H), res(&poses, rack - H));
            for r in 0..rows {
                let fd = (rp[r] - rm[r]) / (2.0 * H);
                assert!((fd - ds[r]).abs() < TOL, "{}: ∂Φ/∂s", joint.name());
            }
        }
        // Motion rates: d/dt Φ along twists of every body and the input.
        let twists: Vec<Twist<f64>> = (0..MAX_BODIES)
            .map(|b| {
                Twist::from_vector(&Vector6::new(
                    0.2,
                    -0.4 + b as f64 * 0.1,
                    0.7,
                    0.003,
                    -0.002 * b as f64,
                    0.005,
                ))
            })
            .collect();
        let mut rates = vec![0.0; rows];
        joint.rates(
            &design.joints[j],
            &pl,
            &Motion {
                twists: &twists,
                rack_rate: 0.7,
                travel_rate: 0.0,
            },
            &mut rates,
        );
        let moved = |t: f64| {
            let mut p = poses;
            for (b, pose) in p.iter_mut().enumerate() {
                // Along the twist: the reference point at v, the body turning at ω.
                pose.exp_displace(&(twists[b].to_vector() * t));
            }
            res(&p, rack + 0.7 * t)
        };
        let (rp, rm) = (moved(H), moved(-H));
        for r in 0..rows {
            let fd = (rp[r] - rm[r]) / (2.0 * H);
            assert!(
                (fd - rates[r]).abs() < TOL * (1.0 + fd.abs()),
                "{}: rate of row {r}: {} against {fd}",
                joint.name(),
                rates[r]
            );
        }
        // Dual residual: derivative in every coordinate of every point
        // against central differences of the design.
        let still: Vec<Pose<Dual<1>>> = poses.iter().map(|p| p.lift(&[Vector6::zeros()])).collect();
        for (i, _) in points.iter().enumerate() {
            for axis in 0..3 {
                let c = crate::mechanism::Coordinate {
                    point: crate::mechanism::PointId(i),
                    axis: crate::mechanism::Axis::ALL[axis],
                };
                let dd = Design::<Dual<1>>::seeded(mech, &design, &[c]);
                let mut out = vec![Dual::<1>::cst(0.0); rows];
                let pl = Placement {
                    mech,
                    design: &dd,
                    poses: &still,
                    rack: Dual::cst(rack),
                };
                joint.residual(&dd.joints[j], &pl, &mut out);
                let shifted = |h: f64| {
                    let mut pts = points.clone();
                    pts[i][axis] += h;
                    let d2 = Design::<f64>::build(mech, pts);
                    let mut p = poses;
                    // Poses are measured from the design origins: keep the
                    // same absolute poses when an origin moves.
                    for (b, pose) in p.iter_mut().enumerate().take(mech.bodies.len()) {
                        pose.centre += d2.origins[b] - design.origins[b];
                    }
                    let pl = Placement {
                        mech,
                        design: &d2,
                        poses: &p,
                        rack,
                    };
                    let mut o = vec![0.0; rows];
                    joint.residual(&d2.joints[j], &pl, &mut o);
                    o
                };
                let (rp, rm) = (shifted(H), shifted(-H));
                for r in 0..rows {
                    let fd = (rp[r] - rm[r]) / (2.0 * H);
                    // An origin's move also moves every point of its body
                    // (poses are relative), which the seeded design does not
                    // see: compare only points that are no body's origin.
                    if mech.bodies.iter().any(|b| b.reference.index() == i) {
                        continue;
                    }
                    assert!(
                        (fd - out[r].eps[0]).abs() < TOL * (1.0 + fd.abs()),
                        "{}: d(row {r})/d(point {i}.{axis}): {} against {fd}",
                        joint.name(),
                        out[r].eps[0]
                    );
                }
            }
        }
    }
}
