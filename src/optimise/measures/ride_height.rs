//! The ride-height change: how far the corner sinks or rises under its
//! load when its hard points move, the spring's preload fixed at the
//! baseline ([`crate::optimise::ride_height`] computes it and its
//! gradient with each candidate's solve).

use super::Kind;
use crate::geometry::Geometry;
use crate::optimise::problem::Value;
use crate::optimise::solved::Solved;

/// The ride-height change under the corner load, mm.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct RideHeightChange;

impl Kind for RideHeightChange {
    fn name(&self) -> String {
        "ride_height_change".into()
    }

    fn unit(&self) -> &'static str {
        "mm"
    }

    fn needs_ride_height(&self) -> bool {
        true
    }

    fn unavailable(&self, geo: &Geometry) -> Option<String> {
        geo.spring()
            .is_none_or(|s| s.rate.is_none() || s.corner_load.is_none())
            .then(|| {
                "the ride-height change needs a [spring] with its `rate` and `corner_load`".into()
            })
    }

    fn value(&self, s: &Solved) -> Value {
        match &s.ride_height {
            Some((v, g)) => Value::smooth(*v, g.clone()),
            None => Value::smooth(f64::NAN, vec![f64::NAN; s.x.len()]),
        }
    }
}
