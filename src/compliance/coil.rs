//! A coil spring between two points (a point of an arm or the knuckle and
//! its seat on the body), linear, with the preload that holds the design
//! under the corner load.
//!
//! * length L = |P_a − P_b|, design length L0 = |A − B|;
//! * force (compression positive) f = f0 + k·(L0 − L), k in N/mm, f0 the
//!   preload at design; it pushes the ends apart: f·d/L on side a at P_a,
//!   d = P_a − P_b, and its opposite on side b;
//! * energy E = −f0·(L − L0) + ½k(L − L0)².
//!
//! k and f0 are entry `rate` of the design data's stiffnesses and preloads.
//! The same element is the corner's spring and a link compliant along its
//! length ([`CoilKind`]).

use super::data::Data;
use super::placed::{On, Placed, Wrenches};
use crate::math::{norm, Real};
use nalgebra::Vector3;

/// What a coil is in the corner.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum CoilKind {
    /// The corner's spring (`spring.rate`).
    Spring,
    /// A link compliant along its length in place of its rigid rod
    /// (`<link>.axial_rate`), named by the link.
    Link,
}

#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Coil {
    /// `spring`, or the link's name.
    pub name: String,
    pub kind: CoilKind,
    pub ends: [(On, usize); 2],
    /// Index of its rate (and preload) in the design data.
    pub rate: usize,
}

impl Coil {
    /// Its rate's name: `spring.rate`, `<link>.axial_rate`.
    pub fn rate_name(&self) -> String {
        match self.kind {
            CoilKind::Spring => "spring.rate".into(),
            CoilKind::Link => Coil::link_rate_name(&self.name),
        }
    }

    /// The rate name of link `link` compliant along its length.
    pub fn link_rate_name(link: &str) -> String {
        format!("{link}.axial_rate")
    }

    /// (P_a, P_b, L, L0).
    fn placed<S: Real>(&self, pl: &Placed<S>, d: &impl Data<S>) -> (Vector3<S>, Vector3<S>, S, S) {
        let (a0, b0) = (d.point(self.ends[0].1), d.point(self.ends[1].1));
        let pa = d.placed(pl, self.ends[0].0, self.ends[0].1);
        let pb = d.placed(pl, self.ends[1].0, self.ends[1].1);
        (pa, pb, norm(&(pa - pb)), norm(&(a0 - b0)))
    }

    /// The force (N, compression positive) at `pl`.
    pub fn force<S: Real>(&self, pl: &Placed<S>, d: &impl Data<S>) -> S {
        let (_, _, l, l0) = self.placed(pl, d);
        (l0 - l) * d.rate(self.rate) + d.preload(self.rate)
    }

    pub fn add<S: Real>(&self, pl: &Placed<S>, d: &impl Data<S>, w: &mut Wrenches<S>) {
        let (pa, pb, l, l0) = self.placed(pl, d);
        let f = (l0 - l) * d.rate(self.rate) + d.preload(self.rate);
        let v = (pa - pb) * (f / l);
        w.force(pl, self.ends[0].0, &pa, &v);
        w.force(pl, self.ends[1].0, &pb, &-v);
    }

    /// E, N·mm.
    pub fn energy(&self, pl: &Placed<f64>, d: &impl Data<f64>) -> f64 {
        let (_, _, l, l0) = self.placed(pl, d);
        let s = l - l0;
        -d.preload(self.rate) * s + 0.5 * d.rate(self.rate) * s * s
    }
}

#[cfg(test)]
mod tests {
    use super::super::testing::{check_compliant, two_bodies};
    use super::*;

    #[test]
    fn wrench_is_minus_the_energy_gradient() {
        let (origins, poses, mut data) = two_bodies();
        data.rates = vec![167.062];
        data.preloads = vec![4200.0];
        for b in [(On::Chassis, 7), (On::Body(0), 2)] {
            let c = Coil {
                name: "spring".into(),
                kind: CoilKind::Spring,
                ends: [(On::Body(1), 3), b],
                rate: 0,
            };
            check_compliant(&super::super::Part::Coil(c), &origins, &poses, &data);
        }
    }
}
