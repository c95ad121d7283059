//! Packaging: the signed distance n·(p − q) of a hard point p from the
//! plane through q with unit normal n, mm (+ on the normal's side); its
//! gradient is n in the point's coordinates.

use super::Kind;
use crate::geometry::{Geometry, PointId};
use crate::optimise::problem::Value;
use crate::optimise::solved::Solved;

/// A hard point's distance from a plane (the limit named `name`).
#[derive(Debug, Clone, PartialEq)]
pub struct PlaneDistance {
    pub point: PointId,
    /// The unit normal.
    pub normal: [f64; 3],
    /// A point of the plane.
    pub through: [f64; 3],
    pub name: String,
}

impl Kind for PlaneDistance {
    fn name(&self) -> String {
        format!("plane[{}]", self.name)
    }

    fn unit(&self) -> &'static str {
        "mm"
    }

    fn unavailable(&self, geo: &Geometry) -> Option<String> {
        (self.point.index() >= geo.points().len()).then(|| "no such point".to_string())
    }

    fn value(&self, s: &Solved) -> Value {
        let p = s.geometry.point(self.point);
        let v: f64 = (0..3)
            .map(|i| self.normal[i] * (p[i] - self.through[i]))
            .sum();
        let gradient = s.coordinate_gradient(|c| {
            if c.point == self.point {
                self.normal[c.axis.index()]
            } else {
                0.0
            }
        });
        Value::smooth(v, gradient)
    }
}
