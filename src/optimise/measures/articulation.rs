//! Packaging: the largest angle over the sweep between a rod and the stud
//! axis of its ball joint at one end, deg. At the chassis end the rod
//! points to the knuckle end and the axis is fixed in the body; at the
//! knuckle end the rod points to the chassis end and the axis turns with
//! the knuckle (R·a). The value is a maximum of smooth functions; its
//! gradient is taken by central differences of whole sweeps
//! (h = [`ARTICULATION_STEP_MM`]) at the current argmax, with the
//! candidate's solve ([`crate::optimise::evaluator`]).

use super::Kind;
use crate::geometry::Geometry;
use crate::kinematics::KinematicState;
use crate::optimise::problem::Value;
use crate::optimise::solved::Solved;

/// Central-difference step of the articulation gradients, mm.
pub const ARTICULATION_STEP_MM: f64 = 1e-3;

/// A rod's articulation at one end.
#[derive(Debug, Clone, PartialEq)]
pub struct Articulation {
    /// The rod, by its index in the geometry.
    pub rod: usize,
    /// At the knuckle end (the axis turns with the knuckle), else at the
    /// chassis end (the axis fixed in the body).
    pub knuckle_end: bool,
    /// The stud axis at design.
    pub axis: [f64; 3],
    /// The rod's name.
    pub name: String,
}

impl Articulation {
    /// The largest angle over `states` between the rod and the stud axis, deg.
    pub fn angle(&self, geo: &Geometry, states: &[KinematicState]) -> f64 {
        let Some(r) = geo.rods().get(self.rod) else {
            return f64::NAN;
        };
        let a = nalgebra::Vector3::from(self.axis);
        states
            .iter()
            .map(|st| {
                let pl = st.placement(geo);
                let (pa, pb) = (pl.point(r.chassis), pl.point(r.knuckle));
                let (u, ax) = if self.knuckle_end {
                    ((pa - pb).normalize(), st.pose().rot * a)
                } else {
                    ((pb - pa).normalize(), a)
                };
                u.dot(&ax).clamp(-1.0, 1.0).acos().to_degrees()
            })
            .fold(f64::NEG_INFINITY, f64::max)
    }
}

impl Kind for Articulation {
    fn name(&self) -> String {
        format!(
            "articulation[{}, {} end]",
            self.name,
            if self.knuckle_end {
                "knuckle"
            } else {
                "chassis"
            }
        )
    }

    fn unit(&self) -> &'static str {
        "deg"
    }

    fn unavailable(&self, geo: &Geometry) -> Option<String> {
        (self.rod >= geo.rods().len()).then(|| format!("no link number {}", self.rod))
    }

    fn value(&self, s: &Solved) -> Value {
        super::solved_with(s, &self.name())
    }
}
