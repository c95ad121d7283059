//! The third (heave) spring between the two rockers of an axle, in the
//! compliant model of one corner.
//!
//! The spring runs from P, a point of this corner's rocker, to the other
//! rocker's point, the mirror image M(Q) of a point Q of this rocker
//! (M: y → −y, [`crate::metrics::heave_spring`]). K&C models one corner
//! with the other its mirror image, which moves in one of two ways:
//!
//! * **symmetric** (both wheels loaded alike: the vertical, braking and
//!   traction tests, the bump sweep): the other rocker's point is M(Q), Q
//!   where this corner's pose puts it;
//! * **antisymmetric** (in-phase lateral force and aligning torque, roll, a
//!   rack steer): it moves the opposite way, M(2·Q₀ − Q), Q₀ at design.
//!
//! With b the other end, L = |P − b|, L₀ = |P₀ − M(Q₀)| (the spring at its
//! free length at design: it carries no preload; the corner spring holds
//! the corner load), the axle's energy ½·k₃·(L − L₀)² is the two corners'
//! together, so one corner's share is E = ½·κ·(L − L₀)² with κ = k₃/2.
//! Its force f = κ·(L₀ − L) (compression positive) acts along
//! u = (P − b)/L: f·u at P, and at Q the force at b carried back by the
//! mirror, −M(f·u) (symmetric) or +M(f·u) (antisymmetric).
//!
//! k₃ is entry `rate` of the design data's stiffnesses (`heave_spring.rate`,
//! N/mm). In heave its wheel rate is k₃·ratio²/2, as the catalogue's
//! `heave_spring_wheel_rate`.

use super::data::Data;
use super::placed::{On, Placed, Wrenches};
use crate::conventions::mirror;
use crate::math::{norm, Real};
use nalgebra::Vector3;

/// How the other corner moves.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Motion {
    /// As this corner's mirror image.
    Symmetric,
    /// The opposite way.
    Antisymmetric,
}

#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct MirrorSpring {
    pub name: String,
    /// The rocker both points are on.
    pub on: On,
    /// P and Q (the design data's point table).
    pub p: usize,
    pub q: usize,
    /// Index of its rate in the design data.
    pub rate: usize,
    pub motion: Motion,
}

impl MirrorSpring {
    /// The same spring with the other corner moving as `motion`.
    pub fn moving(&self, motion: Motion) -> MirrorSpring {
        MirrorSpring {
            motion,
            ..self.clone()
        }
    }

    /// (P, the other end b, L, L₀).
    fn placed<S: Real>(&self, pl: &Placed<S>, d: &impl Data<S>) -> (Vector3<S>, Vector3<S>, S, S) {
        let (p0, q0) = (d.point(self.p), d.point(self.q));
        let p = d.placed(pl, self.on, self.p);
        let q = d.placed(pl, self.on, self.q);
        let b = match self.motion {
            Motion::Symmetric => mirror(&q),
            Motion::Antisymmetric => mirror(&(q0 * S::cst(2.0) - q)),
        };
        (p, b, norm(&(p - b)), norm(&(p0 - mirror(&q0))))
    }

    /// Its force (N, compression positive): the axle's spring force k₃·(L₀ − L).
    pub fn force<S: Real>(&self, pl: &Placed<S>, d: &impl Data<S>) -> S {
        let (_, _, l, l0) = self.placed(pl, d);
        (l0 - l) * d.rate(self.rate)
    }

    pub fn add<S: Real>(&self, pl: &Placed<S>, d: &impl Data<S>, w: &mut Wrenches<S>) {
        let (p, b, l, l0) = self.placed(pl, d);
        let f = (l0 - l) * d.rate(self.rate) * S::cst(0.5);
        let v = (p - b) * (f / l);
        w.force(pl, self.on, &p, &v);
        let q = d.placed(pl, self.on, self.q);
        let back = match self.motion {
            Motion::Symmetric => -mirror(&v),
            Motion::Antisymmetric => mirror(&v),
        };
        w.force(pl, self.on, &q, &back);
    }

    /// E, N·mm (one corner's share).
    pub fn energy(&self, pl: &Placed<f64>, d: &impl Data<f64>) -> f64 {
        let (_, _, l, l0) = self.placed(pl, d);
        0.25 * d.rate(self.rate) * (l - l0) * (l - l0)
    }
}

#[cfg(test)]
mod tests {
    use super::super::testing::{check_compliant, two_bodies};
    use super::*;

    /// Both motions, P and Q apart and the same point: the wrench is minus
    /// the energy's gradient and its tangent the wrench's differences.
    #[test]
    fn wrench_is_minus_the_energy_gradient() {
        let (origins, poses, mut data) = two_bodies();
        data.rates = vec![85.0];
        data.preloads = vec![0.0];
        for motion in [Motion::Symmetric, Motion::Antisymmetric] {
            for q in [3, 7] {
                let s = MirrorSpring {
                    name: "heave spring".into(),
                    on: On::Body(1),
                    p: 3,
                    q,
                    rate: 0,
                    motion,
                };
                check_compliant(&super::super::Part::Mirror(s), &origins, &poses, &data);
            }
        }
    }

    /// At design the spring is at its free length: no force. The symmetric
    /// length is |P − M(Q)|; the antisymmetric one moves the other end
    /// against Q's move (checked on a moved pose against the formula).
    #[test]
    fn lengths_are_the_two_motions() {
        let (origins, poses, mut data) = two_bodies();
        data.rates = vec![100.0];
        data.preloads = vec![0.0];
        let design: Vec<_> = origins
            .iter()
            .map(|&o| super::super::placed::BodyPose::design(o))
            .collect();
        let at = |ps: &[super::super::placed::BodyPose], m: Motion| {
            let s = MirrorSpring {
                name: "h".into(),
                on: On::Body(1),
                p: 3,
                q: 7,
                rate: 0,
                motion: m,
            };
            let pl = Placed::<f64>::new(&origins, ps, &[0.0; 12]);
            (s.force(&pl, &data), pl, s)
        };
        for m in [Motion::Symmetric, Motion::Antisymmetric] {
            assert!(at(&design, m).0.abs() <= 1e-9, "{m:?}");
        }
        let (fs, pl, s) = at(&poses, Motion::Symmetric);
        let p = data.placed(&pl, s.on, 3);
        let q = data.placed(&pl, s.on, 7);
        let l0 = (data.points[3] - mirror(&data.points[7])).norm();
        let ls = (p - mirror(&q)).norm();
        assert!((fs - 100.0 * (l0 - ls)).abs() <= 1e-9 * fs.abs().max(1.0));
        let (fa, _, _) = at(&poses, Motion::Antisymmetric);
        let la = (p - mirror(&(data.points[7] * 2.0 - q))).norm();
        assert!((fa - 100.0 * (l0 - la)).abs() <= 1e-9 * fa.abs().max(1.0));
        assert!(
            (fa - fs).abs() > 1.0,
            "the two motions differ on a moved pose"
        );
    }
}
