//! A coil spring between two points (a point of an arm or the knuckle and
//! its seat on the body), linear, with the preload that holds the design
//! under the corner load.
//!
//! * length L = |P_a − P_b|, design length L0;
//! * force (compression positive) f = f0 + k·(L0 − L), k in N/mm, f0 the
//!   preload at design; it pushes the ends apart: f·d/L on side a at P_a,
//!   d = P_a − P_b, and its opposite on side b;
//! * energy E = −f0·(L − L0) + ½k(L − L0)².

use super::placed::{On, Placed, Wrenches};
use crate::math::{norm, Real};
use nalgebra::Vector3;

#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Coil {
    pub name: String,
    pub ends: [(On, Vector3<f64>); 2],
    /// N/mm.
    pub rate: f64,
    /// Design length, mm.
    pub length: f64,
    /// Force at design, N (compression positive).
    pub preload: f64,
}

impl Coil {
    fn placed<S: Real>(&self, pl: &Placed<S>) -> (Vector3<S>, Vector3<S>, S) {
        let pa = pl.point(self.ends[0].0, &self.ends[0].1);
        let pb = pl.point(self.ends[1].0, &self.ends[1].1);
        let l = norm(&(pa - pb));
        (pa, pb, l)
    }

    /// The force (N, compression positive) at `pl`.
    pub fn force<S: Real>(&self, pl: &Placed<S>) -> S {
        let (_, _, l) = self.placed(pl);
        (S::cst(self.length) - l) * self.rate + self.preload
    }

    pub fn add<S: Real>(&self, pl: &Placed<S>, w: &mut Wrenches<S>) {
        let (pa, pb, l) = self.placed(pl);
        let f = (S::cst(self.length) - l) * self.rate + self.preload;
        let v = (pa - pb) * (f / l);
        w.force(pl, self.ends[0].0, &pa, &v);
        w.force(pl, self.ends[1].0, &pb, &-v);
    }

    /// E, N·mm.
    pub fn energy(&self, pl: &Placed<f64>) -> f64 {
        let (_, _, l) = self.placed(pl);
        let s = l - self.length;
        -self.preload * s + 0.5 * self.rate * s * s
    }
}

#[cfg(test)]
mod tests {
    use super::super::testing::{check_compliant, two_bodies};
    use super::*;

    #[test]
    fn wrench_is_minus_the_energy_gradient() {
        let (origins, poses) = two_bodies();
        let a = (On::Body(1), Vector3::new(97.0, 543.0, -47.0));
        for b in [
            (On::Chassis, Vector3::new(104.0, 510.0, 197.0)),
            (On::Body(0), Vector3::new(-40.0, 800.0, 60.0)),
        ] {
            let c = Coil {
                name: "spring".into(),
                ends: [a, b],
                rate: 167.062,
                length: (a.1 - b.1).norm() + 3.0,
                preload: 4200.0,
            };
            check_compliant(&super::super::Part::Coil(c), &origins, &poses);
        }
    }
}
