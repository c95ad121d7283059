//! A rod, rigid: a distance between two points (ball joints at both ends).
//!
//! * row c = (|d|² − L²)/(2L), d = P_a − P_b, L the design length (zero
//!   when the length holds; ∂c/∂P_a = dᵀ/L, about the unit direction);
//! * reaction: λ·d/L on side a at P_a and its opposite on side b at P_b.

use super::placed::{On, Placed, Wrenches};
use crate::math::{dot, Real};
use nalgebra::Vector3;

#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Rod {
    pub name: String,
    /// Design positions of its ends, and what each rides on.
    pub ends: [(On, Vector3<f64>); 2],
    pub length: f64,
}

impl Rod {
    pub const ROWS: usize = 1;

    pub fn new(name: &str, a: (On, Vector3<f64>), b: (On, Vector3<f64>)) -> Rod {
        Rod {
            name: name.to_string(),
            length: (a.1 - b.1).norm(),
            ends: [a, b],
        }
    }

    pub fn add<S: Real>(&self, pl: &Placed<S>, lam: &[S], w: &mut Wrenches<S>, rows: &mut [S]) {
        let pa = pl.point(self.ends[0].0, &self.ends[0].1);
        let pb = pl.point(self.ends[1].0, &self.ends[1].1);
        let d = pa - pb;
        let l = self.length;
        rows[0] = (dot(&d, &d) - S::cst(l * l)) / (2.0 * l);
        let f = d * (lam[0] / l);
        w.force(pl, self.ends[0].0, &pa, &f);
        w.force(pl, self.ends[1].0, &pb, &-f);
    }
}

#[cfg(test)]
mod tests {
    use super::super::testing::{check_rigid, two_bodies};
    use super::*;

    #[test]
    fn rows_and_reactions_match_differences() {
        let (origins, poses) = two_bodies();
        let a = (On::Chassis, Vector3::new(-250.0, 448.0, 54.0));
        let b = (On::Body(0), Vector3::new(-176.0, 821.0, -16.0));
        let c = (On::Body(1), Vector3::new(97.0, 543.0, -47.0));
        for (x, y) in [(a, b), (b, c)] {
            check_rigid(
                &super::super::Part::Rod(Rod::new("rod", x, y)),
                &origins,
                &poses,
            );
        }
    }
}
