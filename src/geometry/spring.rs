//! The spring: where its lower end sits, its body seat, rate and load.
//!
//! * on a rod at a fraction: C = A + at·(B − A), moving with the rod;
//! * on a point of an arm, the knuckle or a moving part: C is that point;
//! * on the strut: spring length = strut length + `length_offset`.
//!
//! Spring length L = |S − C| with S the fixed body seat; motion ratio
//! MR = −dL/d(travel); wheel rate = rate·MR² (with a rate). The rate and
//! the corner load are optional: the geometry alone gives length and
//! motion ratio.

use super::PointId;

/// Where the spring's lower end is, with its seat.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum SpringMount {
    /// On rod `rod` at the fraction `at` from its chassis end; `seat` on the body.
    Link { rod: usize, at: f64, seat: PointId },
    /// At a point fixed to an arm, the knuckle or a moving part; `seat` on the body.
    Point { point: PointId, seat: PointId },
    /// Along the strut: length = strut length + `length_offset` (mm).
    Strut { length_offset: f64 },
}

/// A validated spring.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Spring {
    pub mount: SpringMount,
    /// N/mm, when given.
    pub rate: Option<f64>,
    /// Wheel load at design, N, when given.
    pub corner_load: Option<f64>,
}

impl Spring {
    /// The body seat (none for a strut spring).
    pub fn seat(&self) -> Option<PointId> {
        match self.mount {
            SpringMount::Link { seat, .. } | SpringMount::Point { seat, .. } => Some(seat),
            SpringMount::Strut { .. } => None,
        }
    }
}
