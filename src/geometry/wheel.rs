//! The wheel: its centre (a knuckle point), spin axis and loaded radius.
//!
//! The outward unit spin axis a0 at design comes from a second point on the
//! axis, a direction, or static camber and toe; it is a property of the design pose
//! and stays fixed when hard points move (static camber and toe are kept,
//! link lengths follow). The design contact point is N0 = B0 + r·d with
//! d = normalise(−z + (a0·z)·a0), the lowest point of the wheel disc.

use super::PointId;
use nalgebra::Vector3;

/// How the spin axis was given, kept so a geometry can be written back.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum WheelAxis {
    /// A second point on the spin axis (named in `[points]` or inline).
    Point {
        name: Option<String>,
        position: Vector3<f64>,
    },
    /// Static camber and toe in degrees (+ top outboard, + toe-in).
    Angles { camber_deg: f64, toe_deg: f64 },
    /// The spin axis' direction as given.
    Direction { direction: Vector3<f64> },
}

/// The validated wheel.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Wheel {
    pub centre: PointId,
    pub axis: WheelAxis,
    /// Loaded radius, mm.
    pub radius: f64,
}
