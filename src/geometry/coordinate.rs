//! Names of hard points (`A1`..`A5`, `B1`..`B5`, `B0`) and of their
//! coordinates (`A5.z`), as used on the command line, in study files and in
//! reports.

use std::fmt;
use std::str::FromStr;

/// A named hard point.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum PointId {
    /// Chassis joint of link `i` (0-based).
    A(usize),
    /// Knuckle joint of link `i` (0-based).
    B(usize),
    /// Wheel centre.
    B0,
}

/// A coordinate axis of the geometry's frame.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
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
}

impl fmt::Display for PointId {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            PointId::A(i) => write!(f, "A{}", i + 1),
            PointId::B(i) => write!(f, "B{}", i + 1),
            PointId::B0 => f.write_str("B0"),
        }
    }
}

impl FromStr for PointId {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        let bad = || format!("unknown hard point `{s}`; valid: A1..A5, B1..B5, B0");
        let mut chars = s.chars();
        let kind = chars.next().ok_or_else(bad)?;
        let n: usize = chars.as_str().parse().map_err(|_| bad())?;
        match (kind, n) {
            ('B', 0) => Ok(PointId::B0),
            ('A', 1..=5) => Ok(PointId::A(n - 1)),
            ('B', 1..=5) => Ok(PointId::B(n - 1)),
            _ => Err(bad()),
        }
    }
}

/// One coordinate of one hard point, written `A5.z`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct Coordinate {
    pub point: PointId,
    pub axis: Axis,
}

impl Coordinate {
    /// The 30 link-joint coordinates in the paper's order for Table 1's
    /// parameter vector S: A1.x, A1.y, A1.z, …, A5.z, then B1.x … B5.z.
    pub fn link_coordinates() -> Vec<Coordinate> {
        let mut v = Vec::with_capacity(30);
        for make in [PointId::A as fn(usize) -> PointId, PointId::B] {
            for i in 0..5 {
                for axis in Axis::ALL {
                    v.push(Coordinate {
                        point: make(i),
                        axis,
                    });
                }
            }
        }
        v
    }

    /// Index of this coordinate in [`Coordinate::link_coordinates`], `None` for B0.
    pub fn link_index(&self) -> Option<usize> {
        match self.point {
            PointId::A(i) => Some(3 * i + self.axis.index()),
            PointId::B(i) => Some(15 + 3 * i + self.axis.index()),
            PointId::B0 => None,
        }
    }
}

impl fmt::Display for Coordinate {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}.{}", self.point, self.axis.name())
    }
}

impl FromStr for Coordinate {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        let bad = || {
            format!("unknown coordinate `{s}`; valid: a hard point and an axis, like A5.z (points A1..A5, B1..B5, B0; axes x, y, z)")
        };
        let (p, a) = s.split_once('.').ok_or_else(bad)?;
        let point: PointId = p.parse().map_err(|_| bad())?;
        let axis = match a {
            "x" => Axis::X,
            "y" => Axis::Y,
            "z" => Axis::Z,
            _ => return Err(bad()),
        };
        Ok(Coordinate { point, axis })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_round_trip() {
        for c in Coordinate::link_coordinates() {
            let back: Coordinate = c.to_string().parse().expect("a written name parses back");
            assert_eq!(back, c);
            assert_eq!(
                Coordinate::link_coordinates()
                    [c.link_index().expect("a link coordinate has an index")],
                c
            );
        }
        assert_eq!(
            "A5.z"
                .parse::<Coordinate>()
                .expect("A5.z is valid")
                .link_index(),
            Some(14)
        );
        assert!("A6.z".parse::<Coordinate>().is_err());
        assert!("B0.w".parse::<Coordinate>().is_err());
    }
}
