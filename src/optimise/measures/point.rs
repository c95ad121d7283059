//! Packaging: a hard-point coordinate at design, mm (a box is one limit
//! per axis); its gradient is 1 in its own coordinate.

use super::Kind;
use crate::geometry::{Coordinate, Geometry};
use crate::optimise::problem::Value;
use crate::optimise::solved::Solved;

/// A hard-point coordinate (named `name`, `B5.z`).
#[derive(Debug, Clone, PartialEq)]
pub struct PointCoordinate {
    pub coordinate: Coordinate,
    pub name: String,
}

impl Kind for PointCoordinate {
    fn name(&self) -> String {
        format!("point[{}]", self.name)
    }

    fn unit(&self) -> &'static str {
        "mm"
    }

    fn unavailable(&self, geo: &Geometry) -> Option<String> {
        (self.coordinate.point.index() >= geo.points().len()).then(|| "no such point".to_string())
    }

    fn value(&self, s: &Solved) -> Value {
        let c0 = self.coordinate;
        let gradient = s.coordinate_gradient(|c| if c == c0 { 1.0 } else { 0.0 });
        Value::smooth(s.geometry.coordinate(c0), gradient)
    }
}
