//! Scalar study metrics of a solved corner: objectives and constraints.
//!
//! Every kind of measure is one file here with its data and one
//! implementation of [`Kind`] (its name, unit, the catalogue metrics it
//! reads, where it is available, its value with the exact gradient and its
//! structure on a [`Solved`] candidate); [`StudyMetric`] lists the kinds and
//! [`StudyMetric::kind`] is the one place that dispatches to them. Adding a
//! measure is a file, a variant and its arm there (and its key in the study
//! file's parser). The kinds: [`curve`] (a catalogue parameter reduced over
//! the sweep), [`ride_height`], [`target`], [`weighted`], [`robust`],
//! [`articulation`], [`axle`], [`link_length`], [`point`], [`plane`].
//!
//! Names: `ride_height_change`; a parameter's key (`roll_centre_height`,
//! `motion_ratio`: the value at design); `<key>_range`; `<key>_rms`;
//! `<key>_abs`; `<key>_max`; `<key>_min`; `roll_centre_range` and `wheel_centre_lateral_range`
//! stand for the roll-centre height's and the wheel centre's lateral range.

pub mod articulation;
pub mod axle;
pub mod curve;
pub mod link_length;
pub mod plane;
pub mod point;
pub mod ride_height;
pub mod robust;
pub mod target;
pub mod weighted;

pub use articulation::Articulation;
pub use axle::{AxleMeasure, AxleQuantity};
pub use curve::{Curve, Measure};
pub use link_length::LinkLength;
pub use plane::PlaneDistance;
pub use point::PointCoordinate;
pub use ride_height::RideHeightChange;
pub use robust::Robust;
pub use target::{TargetCurve, TargetShape};
pub use weighted::{Term, WeightedSum};

use super::problem::Value;
use super::solved::Solved;
use crate::geometry::Geometry;
use crate::metrics::Metric;
use std::sync::Arc;

/// What every kind of study measure gives, one implementation per kind.
pub trait Kind {
    /// The name summaries show: `camber_rms`, `link_length[toe link]`.
    fn name(&self) -> String;
    /// The unit of its value.
    fn unit(&self) -> &'static str;
    /// The catalogue metric it is a measure of, if it is one (a curve
    /// measure or a target curve).
    fn metric(&self) -> Option<Metric> {
        None
    }
    /// Every catalogue metric it reads (their sensitivities are computed).
    fn metrics(&self) -> Vec<Metric> {
        self.metric().into_iter().collect()
    }
    /// Whether it needs the ride-height change.
    fn needs_ride_height(&self) -> bool {
        false
    }
    /// Whether it is differentiable everywhere (not a range, an absolute
    /// value, a maximum or a minimum).
    fn is_smooth(&self) -> bool {
        true
    }
    /// Why it cannot be evaluated on `geo`, if it cannot.
    fn unavailable(&self, geo: &Geometry) -> Option<String>;
    /// Its value on a solved candidate, with its gradient in the variables
    /// and its structure.
    fn value(&self, s: &Solved) -> Value;
}

/// A scalar metric of a study: objective or constraint.
#[derive(Debug, Clone, PartialEq)]
pub enum StudyMetric {
    /// A catalogue parameter reduced over the sweep ([`curve`]).
    Curve(Curve),
    /// The ride-height change under the corner load ([`ride_height`]).
    RideHeightChange,
    /// Weighted mean square from a target curve ([`target`]).
    Target(Arc<TargetCurve>),
    /// Weighted sum of normalised metrics ([`weighted`]).
    Weighted(Arc<WeightedSum>),
    /// f + k·σ_f under tolerances ([`robust`]).
    Robust(Arc<Robust>),
    /// Packaging: a rod's largest angle to its joint's stud axis ([`articulation`]).
    Articulation(Articulation),
    /// The axle: Ackermann, its error or the turning circle ([`axle`]).
    Axle(AxleMeasure),
    /// Packaging: a rod's length at design ([`link_length`]).
    LinkLength(LinkLength),
    /// Packaging: a hard-point coordinate at design ([`point`]).
    Point(PointCoordinate),
    /// Packaging: a hard point's signed distance from a plane ([`plane`]).
    Plane(PlaneDistance),
}

/// The constraint and summary metric names, for error messages.
pub const METRIC_HELP: &str = "ride_height_change, a parameter at design (roll_centre_height, motion_ratio, camber, toe, camber_gain, caster, scrub_radius, anti_dive, ...), <parameter>_range (toe_range, camber_range, roll_centre_range, wheel_centre_lateral_range, ...), <parameter>_rms, <parameter>_abs, <parameter>_max or <parameter>_min (the curve's largest or smallest value over the sweep)";

impl StudyMetric {
    /// The kind's implementation: the one place the kinds are dispatched.
    pub fn kind(&self) -> &dyn Kind {
        match self {
            StudyMetric::Curve(k) => k,
            StudyMetric::RideHeightChange => &RideHeightChange,
            StudyMetric::Target(k) => &**k,
            StudyMetric::Weighted(k) => &**k,
            StudyMetric::Robust(k) => &**k,
            StudyMetric::Articulation(k) => k,
            StudyMetric::Axle(k) => k,
            StudyMetric::LinkLength(k) => k,
            StudyMetric::Point(k) => k,
            StudyMetric::Plane(k) => k,
        }
    }

    /// A curve measure of a catalogue parameter.
    pub fn curve(metric: Metric, measure: Measure) -> StudyMetric {
        StudyMetric::Curve(Curve { metric, measure })
    }

    /// Parses a constraint (or summary) metric name.
    pub fn parse(name: &str) -> Result<StudyMetric, String> {
        if name == "ride_height_change" {
            return Ok(StudyMetric::RideHeightChange);
        }
        if name == "roll_centre_range" {
            return Ok(StudyMetric::curve(Metric::RollCentreHeight, Measure::Range));
        }
        let (base, measure) = if let Some(b) = name.strip_suffix("_range") {
            (b, Measure::Range)
        } else if let Some(b) = name.strip_suffix("_rms") {
            (b, Measure::Rms)
        } else if let Some(b) = name.strip_suffix("_abs") {
            (b, Measure::AbsAtDesign)
        } else if let Some(b) = name.strip_suffix("_max") {
            (b, Measure::Max)
        } else if let Some(b) = name.strip_suffix("_min") {
            (b, Measure::Min)
        } else {
            (name, Measure::AtDesign)
        };
        Metric::parse(base)
            .map(|metric| StudyMetric::curve(metric, measure))
            .map_err(|_| {
                format!(
                    "unknown metric `{}`; valid: {METRIC_HELP}",
                    crate::conventions::clip(name)
                )
            })
    }

    /// The objective: a parameter and a measure (`rms`, `range`, `gain`, `value`).
    pub fn objective(metric: &str, measure: &str) -> Result<StudyMetric, String> {
        let m = Metric::parse(metric).map_err(|e| format!("objective.metric: {e}"))?;
        let measure = match measure {
            "rms" => Measure::Rms,
            "range" => Measure::Range,
            "value" => Measure::AtDesign,
            "abs" => Measure::AbsAtDesign,
            "max" => Measure::Max,
            "gain" => {
                let gain = match m {
                    Metric::Camber => Metric::CamberGain,
                    Metric::Toe => Metric::BumpSteer,
                    other => {
                        return Err(format!(
                            "objective.measure = \"gain\" applies to camber or toe, not `{}`",
                            other.key()
                        ))
                    }
                };
                return Ok(StudyMetric::curve(gain, Measure::AbsAtDesign));
            }
            other => {
                return Err(format!(
                    "objective.measure = \"{}\": expected \"rms\", \"range\", \"gain\", \"abs\", \"max\" (the curve's largest value) or \"value\"",
                    crate::conventions::clip(other)
                ))
            }
        };
        Ok(StudyMetric::curve(m, measure))
    }

    /// The metric's name as written in summaries: `camber_rms`, `toe_range`,
    /// `roll_centre_height`, `ride_height_change`, `camber_gain_abs`.
    pub fn name(&self) -> String {
        self.kind().name()
    }

    /// The unit of the metric's value.
    pub fn unit(&self) -> &'static str {
        self.kind().unit()
    }

    /// The catalogue metric it is a measure of, if it is one.
    pub fn metric(&self) -> Option<Metric> {
        self.kind().metric()
    }

    /// Every catalogue metric it reads.
    pub fn metrics(&self) -> Vec<Metric> {
        self.kind().metrics()
    }

    /// Whether it needs the ride-height change.
    pub fn needs_ride_height(&self) -> bool {
        self.kind().needs_ride_height()
    }

    /// Whether it is differentiable everywhere (not a range or an absolute value).
    pub fn is_smooth(&self) -> bool {
        self.kind().is_smooth()
    }

    /// Why it cannot be evaluated on `geo`, if it cannot.
    pub fn unavailable(&self, geo: &Geometry) -> Option<String> {
        self.kind().unavailable(geo)
    }
}

impl Solved {
    /// A study metric with its gradient and structure.
    pub fn value(&self, m: &StudyMetric) -> Value {
        m.kind().value(self)
    }
}

/// A measure solved with the candidate by its name ([`Solved::extra`]):
/// NaN when the candidate was solved without it.
fn solved_with(s: &Solved, name: &str) -> Value {
    match s.extra(name) {
        Some((v, g)) => Value::smooth(v, g.to_vec()),
        None => Value::smooth(f64::NAN, vec![f64::NAN; s.x.len()]),
    }
}

/// Metrics every summary reports, constrained or not (those the geometry
/// makes meaningful): the curve measures, then every design parameter of
/// the catalogue, so a change shows all its side effects (caster, scrub,
/// anti-dive, …) and not only the objective.
pub const SUMMARY_METRICS: [&str; 39] = [
    "camber_rms",
    "camber_range",
    "toe_range",
    "roll_centre_height",
    "roll_centre_range",
    "ride_height_change",
    "motion_ratio",
    "camber_gain",
    "bump_steer",
    "wheel_centre_lateral_range",
    "camber",
    "toe",
    "caster",
    "kingpin_inclination",
    "mechanical_trail",
    "scrub_radius",
    "kingpin_offset",
    "virtual_caster",
    "virtual_kingpin_inclination",
    "virtual_mechanical_trail",
    "virtual_scrub_radius",
    "virtual_kingpin_offset",
    "fvsa_length",
    "svsa_length",
    "anti_dive",
    "anti_lift",
    "anti_squat",
    "wheel_rate",
    "spring_length",
    "strut_length",
    "steer_rate",
    "steering_ratio",
    "motion_ratio_instantaneous",
    "rocker_angle_range",
    "arb_roll_stiffness",
    "arb_roll_share",
    "heave_spring_wheel_rate",
    "half_shaft_plunge_range",
    "knuckle_pitch_range",
];

/// Whether a metric's change from `baseline` to `candidate` is large: more
/// than a tenth of the larger of |baseline| and the unit's scale (1 deg,
/// 10 mm, 10 %, 0.1 of a ratio, 0.01 deg/mm, 1 N/mm).
pub fn notable_change(unit: &str, baseline: f64, candidate: f64) -> bool {
    let scale = match unit {
        "deg" => 1.0,
        "mm" => 10.0,
        "%" => 10.0,
        "deg/mm" => 0.01,
        "N/mm" => 1.0,
        _ => 0.1,
    };
    (candidate - baseline).abs() > 0.1 * baseline.abs().max(scale)
}
