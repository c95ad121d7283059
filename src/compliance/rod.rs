//! A rod, rigid: a distance between two points (ball joints at both ends).
//!
//! * row c = (|d|² − L²)/(2L), d = P_a − P_b, L the design length |A − B|
//!   (zero when the length holds; ∂c/∂P_a = dᵀ/L, about the unit
//!   direction);
//! * reaction: λ·d/L on side a at P_a and its opposite on side b at P_b.

use super::data::Data;
use super::placed::{On, Placed, Wrenches};
use crate::math::{dot, Real};

#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Rod {
    pub name: String,
    /// Its ends: what each rides on, and its point.
    pub ends: [(On, usize); 2],
}

impl Rod {
    pub const ROWS: usize = 1;

    pub fn add<S: Real>(
        &self,
        pl: &Placed<S>,
        d: &impl Data<S>,
        lam: &[S],
        w: &mut Wrenches<S>,
        rows: &mut [S],
    ) {
        let (a0, b0) = (d.point(self.ends[0].1), d.point(self.ends[1].1));
        let l2 = dot(&(a0 - b0), &(a0 - b0));
        let l = l2.sqrt();
        let pa = d.placed(pl, self.ends[0].0, self.ends[0].1);
        let pb = d.placed(pl, self.ends[1].0, self.ends[1].1);
        let v = pa - pb;
        rows[0] = (dot(&v, &v) - l2) / (l * 2.0);
        let f = v * (lam[0] / l);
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
        let (origins, poses, data) = two_bodies();
        let (a, b, c) = ((On::Chassis, 1), (On::Body(0), 2), (On::Body(1), 3));
        for (x, y) in [(a, b), (b, c)] {
            let r = Rod {
                name: "rod".into(),
                ends: [x, y],
            };
            check_rigid(&super::super::Part::Rod(r), &origins, &poses, &data);
        }
    }
}
