//! Packaging: a rod's length at design, mm, with its exact gradient
//! (the unit vector along the rod at each of its two points).

use super::Kind;
use crate::geometry::Geometry;
use crate::optimise::problem::Value;
use crate::optimise::solved::Solved;

/// The length of rod `rod` (named `name`) at design.
#[derive(Debug, Clone, PartialEq)]
pub struct LinkLength {
    pub rod: usize,
    pub name: String,
}

impl Kind for LinkLength {
    fn name(&self) -> String {
        format!("link_length[{}]", self.name)
    }

    fn unit(&self) -> &'static str {
        "mm"
    }

    fn unavailable(&self, geo: &Geometry) -> Option<String> {
        (self.rod >= geo.rods().len()).then(|| format!("no link number {}", self.rod))
    }

    fn value(&self, s: &Solved) -> Value {
        let g = &s.geometry;
        let r = &g.rods()[self.rod];
        let d = g.point(r.knuckle) - g.point(r.chassis);
        let len = d.norm();
        let gradient = s.coordinate_gradient(|c| {
            let u = d[c.axis.index()] / len;
            if c.point == r.knuckle {
                u
            } else if c.point == r.chassis {
                -u
            } else {
                0.0
            }
        });
        Value::smooth(len, gradient)
    }
}
