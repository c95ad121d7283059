//! The immutable model of a five-link corner: hard points, the link table,
//! the knuckle-fixed points and the spring.
//!
//! Links are numbered 1..5 as in the paper (Fig. 1): link i joins the
//! chassis point A_i to the knuckle point B_i by ball joints. B0 is the wheel
//! centre. Internally links are indexed 0..4.

mod coordinate;
mod model;

pub use coordinate::{Axis, Coordinate, PointId};
pub use model::{Geometry, GeometryError, Spring, WheelAxis, LINKS};
