//! Hard-point identity: a point of a model's point table ([`PointId`]) and
//! one coordinate of it ([`Coordinate`], written `lca_outer.z` or `A5.z`).
//! Names belong to the model ([`crate::geometry::Geometry::point_name`],
//! [`crate::geometry::Geometry::parse_coordinate`]); these types are indices.

use std::fmt;

/// A point of a model's point table, by index (table order: the order the
/// geometry file names them).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, serde::Serialize)]
pub struct PointId(pub(crate) usize);

impl PointId {
    /// The index into the model's point table.
    pub fn index(self) -> usize {
        self.0
    }
}

/// A coordinate axis of the geometry's frame.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, serde::Serialize)]
pub enum Axis {
    X,
    Y,
    Z,
}

impl Axis {
    pub const ALL: [Axis; 3] = [Axis::X, Axis::Y, Axis::Z];

    pub fn index(self) -> usize {
        match self {
            Axis::X => 0,
            Axis::Y => 1,
            Axis::Z => 2,
        }
    }

    pub fn name(self) -> &'static str {
        match self {
            Axis::X => "x",
            Axis::Y => "y",
            Axis::Z => "z",
        }
    }

    /// Parses `x`, `y` or `z`.
    pub fn parse(s: &str) -> Option<Axis> {
        match s {
            "x" => Some(Axis::X),
            "y" => Some(Axis::Y),
            "z" => Some(Axis::Z),
            _ => None,
        }
    }
}

impl fmt::Display for Axis {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// One coordinate of one hard point.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, serde::Serialize)]
pub struct Coordinate {
    pub point: PointId,
    pub axis: Axis,
}
