//! The axle's measures: the Ackermann percentage and error and the turning
//! circle of the corner and its mirror image on one rack at rack travel
//! ±s at design height ([`crate::metrics::axle_steer`]'s definitions).
//! Their values and exact gradients come with the candidate's solve
//! ([`crate::optimise::axle::axle_values`]); the values at +s and at −s
//! are the same numbers (the axle is symmetric), so s is taken as |s| and
//! the name shows |s|.

use super::Kind;
use crate::geometry::Geometry;
use crate::metrics::Metric;
use crate::optimise::problem::Value;
use crate::optimise::solved::Solved;

/// What an axle metric gives.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum AxleQuantity {
    /// Ackermann percentage, %.
    AckermannPct,
    /// Ackermann error δi − δi*, deg.
    AckermannError,
    /// Kerb-to-kerb turning circle, mm.
    TurningCircle,
}

impl AxleQuantity {
    /// The constraint metric names.
    pub const NAMES: &'static str = "\"ackermann\", \"ackermann_error\" or \"turning_circle\"";

    pub fn parse(name: &str) -> Option<AxleQuantity> {
        match name {
            "ackermann" => Some(AxleQuantity::AckermannPct),
            "ackermann_error" => Some(AxleQuantity::AckermannError),
            "turning_circle" => Some(AxleQuantity::TurningCircle),
            _ => None,
        }
    }
    pub fn key(self) -> &'static str {
        match self {
            AxleQuantity::AckermannPct => "ackermann",
            AxleQuantity::AckermannError => "ackermann_error",
            AxleQuantity::TurningCircle => "turning_circle",
        }
    }
    pub fn unit(self) -> &'static str {
        match self {
            AxleQuantity::AckermannPct => "%",
            AxleQuantity::AckermannError => "deg",
            AxleQuantity::TurningCircle => "mm",
        }
    }
}

/// The catalogue metrics an axle metric reads (their derivatives too).
pub const AXLE_METRICS: [Metric; 7] = [
    Metric::SteerAngle,
    Metric::ContactPointX,
    Metric::ContactPointY,
    Metric::ContactPointZ,
    Metric::WheelCentreX,
    Metric::WheelCentreY,
    Metric::WheelCentreZ,
];

/// Why a geometry has no axle metric, if it has none.
pub fn unavailable(geo: &Geometry) -> Option<String> {
    if geo.rack().is_none() {
        return Some(
            "Ackermann and the turning circle need a [rack] (both wheels steered by one rack)"
                .into(),
        );
    }
    match geo.vehicle() {
        Some(v) if v.axle == crate::geometry::Axle::Front => None,
        Some(_) => Some(
            "Ackermann and the turning circle need a front axle: [vehicle] axle = \"front\""
                .into(),
        ),
        None => Some(
            "Ackermann and the turning circle need the wheelbase: [vehicle] wheelbase (a front axle)"
                .into(),
        ),
    }
}

/// An axle measure at rack travel ±`rack` mm.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AxleMeasure {
    pub rack: f64,
    pub quantity: AxleQuantity,
}

impl Kind for AxleMeasure {
    fn name(&self) -> String {
        format!(
            "{}[rack={}]",
            self.quantity.key(),
            crate::conventions::short(self.rack.abs())
        )
    }

    fn unit(&self) -> &'static str {
        self.quantity.unit()
    }

    fn metrics(&self) -> Vec<Metric> {
        AXLE_METRICS.to_vec()
    }

    fn unavailable(&self, geo: &Geometry) -> Option<String> {
        let rack = self.rack;
        unavailable(geo).or_else(|| {
            (!(rack.is_finite() && rack.abs() > 0.0 && rack.abs() <= 1000.0)).then(|| {
                format!(
                    "rack = {}: expected a rack travel with 0 < |rack| <= 1000 mm",
                    crate::conventions::short(rack)
                )
            })
        })
    }

    fn value(&self, s: &Solved) -> Value {
        super::solved_with(s, &self.name())
    }
}
