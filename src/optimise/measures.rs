//! Scalar study metrics of a solved corner.
//!
//! A study metric is a kinematic parameter of the catalogue reduced over
//! the sweep by a [`Measure`], or the ride-height change of
//! [`super::ride_height`]. With m_j the parameter at step j, m_0 its value
//! at design (travel 0) and N steps:
//!
//! * `AtDesign`: m_0;
//! * `Range`: max_j m_j − min_j m_j (gradient: that of the arg-max step
//!   minus that of the arg-min step, a one-sided derivative where they tie;
//!   the SQP method uses the exact epigraph form instead);
//! * `Rms`: √(Σ_j (m_j − m_0)²/N), gradient Σ_j (m_j − m_0)(∇m_j − ∇m_0)/(N·rms)
//!   — it depends on the step count and range of the sweep it is taken over;
//! * `AbsAtDesign`: |m_0| (e.g. |camber gain| at design);
//! * `Max`, `Min`: max_j m_j, min_j m_j — the curve's extremes, for a band
//!   a curve must stay in ("motion ratio 1.2 ± 0.02 over the travel":
//!   `_max ≤ 1.22`, `_min ≥ 1.18`). Gradient: that of the extreme step; the
//!   SQP method takes an upper limit on a maximum (a lower limit on a
//!   minimum) as one inequality per step, exact and convex, and the other
//!   sides (a maximum held above a value) linearised at the extreme step.
//!
//! Names: `ride_height_change`; a parameter's key (`roll_centre_height`,
//! `motion_ratio`: the value at design); `<key>_range`; `<key>_rms`;
//! `<key>_abs`; `<key>_max`; `<key>_min`; `roll_centre_range` and `wheel_centre_lateral_range`
//! stand for the roll-centre height's and the wheel centre's lateral range.

use super::target::{TargetCurve, WeightedSum};
use crate::geometry::{Coordinate, PointId};
use crate::metrics::Metric;
use std::sync::Arc;

/// How a parameter's curve is reduced to one number.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Measure {
    AtDesign,
    Range,
    Rms,
    AbsAtDesign,
    Max,
    Min,
}

/// A scalar metric of a study: objective or constraint.
#[derive(Debug, Clone, PartialEq)]
pub enum StudyMetric {
    Curve {
        metric: Metric,
        measure: Measure,
    },
    RideHeightChange,
    /// Weighted mean square from a target curve ([`super::target`]).
    Target(Arc<TargetCurve>),
    /// Weighted sum of normalised metrics ([`super::target`]).
    Weighted(Arc<WeightedSum>),
    /// f + k·σ_f under tolerances ([`super::robust`]).
    Robust(Arc<super::robust::Robust>),
    /// Packaging: the largest angle over the sweep between a rod and the
    /// stud axis of its ball joint at one end (`knuckle_end`: the axis turns
    /// with the knuckle; else fixed in the body), deg.
    Articulation {
        rod: usize,
        knuckle_end: bool,
        axis: [f64; 3],
        name: String,
    },
    /// The axle: the corner and its mirror image on one rack at rack travel
    /// ±`rack` mm at design height ([`super::axle`]): Ackermann, its error
    /// or the turning circle.
    Axle {
        rack: f64,
        quantity: super::axle::AxleQuantity,
    },
    /// Packaging: a rod's length at design, mm (the rod `rod`, named `name`).
    LinkLength {
        rod: usize,
        name: String,
    },
    /// Packaging: a hard-point coordinate at design, mm (a box is one per axis).
    Point {
        coordinate: Coordinate,
        name: String,
    },
    /// Packaging: the signed distance n·(p − q) of a hard point p from the
    /// plane through q with unit normal n, mm (+ on the normal's side).
    Plane {
        point: PointId,
        normal: [f64; 3],
        through: [f64; 3],
        name: String,
    },
}

/// The constraint and summary metric names, for error messages.
pub const METRIC_HELP: &str = "ride_height_change, a parameter at design (roll_centre_height, motion_ratio, camber, toe, camber_gain, caster, scrub_radius, anti_dive, ...), <parameter>_range (toe_range, camber_range, roll_centre_range, wheel_centre_lateral_range, ...), <parameter>_rms, <parameter>_abs, <parameter>_max or <parameter>_min (the curve's largest or smallest value over the sweep)";

impl StudyMetric {
    /// Parses a constraint (or summary) metric name.
    pub fn parse(name: &str) -> Result<StudyMetric, String> {
        if name == "ride_height_change" {
            return Ok(StudyMetric::RideHeightChange);
        }
        if name == "roll_centre_range" {
            return Ok(StudyMetric::Curve {
                metric: Metric::RollCentreHeight,
                measure: Measure::Range,
            });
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
            .map(|metric| StudyMetric::Curve { metric, measure })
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
                return Ok(StudyMetric::Curve {
                    metric: gain,
                    measure: Measure::AbsAtDesign,
                });
            }
            other => {
                return Err(format!(
                    "objective.measure = \"{}\": expected \"rms\", \"range\", \"gain\", \"abs\", \"max\" (the curve's largest value) or \"value\"",
                    crate::conventions::clip(other)
                ))
            }
        };
        Ok(StudyMetric::Curve { metric: m, measure })
    }

    /// The metric's name as written in summaries: `camber_rms`, `toe_range`,
    /// `roll_centre_height`, `ride_height_change`, `camber_gain_abs`.
    pub fn name(&self) -> String {
        match self {
            StudyMetric::RideHeightChange => "ride_height_change".into(),
            StudyMetric::Target(t) => format!("{}_target", t.metric.key()),
            StudyMetric::Weighted(_) => "weighted_sum".into(),
            StudyMetric::Robust(r) => format!("{}_plus_{}_sigma", r.base.name(), r.k),
            StudyMetric::LinkLength { name, .. } => format!("link_length[{name}]"),
            StudyMetric::Articulation {
                name, knuckle_end, ..
            } => format!(
                "articulation[{name}, {} end]",
                if *knuckle_end { "knuckle" } else { "chassis" }
            ),
            StudyMetric::Point { name, .. } => format!("point[{name}]"),
            StudyMetric::Axle { rack, quantity } => format!(
                "{}[rack={}]",
                quantity.key(),
                crate::conventions::short(rack.abs())
            ),
            StudyMetric::Plane { name, .. } => format!("plane[{name}]"),
            StudyMetric::Curve { metric, measure } => {
                let base = metric.key();
                match measure {
                    Measure::AtDesign => base.to_string(),
                    Measure::Range => format!("{base}_range"),
                    Measure::Rms => format!("{base}_rms"),
                    Measure::AbsAtDesign => format!("{base}_abs"),
                    Measure::Max => format!("{base}_max"),
                    Measure::Min => format!("{base}_min"),
                }
            }
        }
    }

    /// The unit of the metric's value.
    pub fn unit(&self) -> &'static str {
        match self {
            StudyMetric::RideHeightChange => "mm",
            StudyMetric::Curve { metric, .. } => metric.unit(),
            StudyMetric::Target(t) => match t.metric.unit() {
                "deg" => "deg²",
                "mm" => "mm²",
                "deg/mm" => "(deg/mm)²",
                "deg/deg" => "(deg/deg)²",
                "%" => "%²",
                "N/mm" => "(N/mm)²",
                "mm/rad" => "(mm/rad)²",
                _ => "-",
            },
            StudyMetric::Weighted(_) => "-",
            StudyMetric::Robust(r) => r.base.unit(),
            StudyMetric::Articulation { .. } => "deg",
            StudyMetric::Axle { quantity, .. } => quantity.unit(),
            StudyMetric::LinkLength { .. }
            | StudyMetric::Point { .. }
            | StudyMetric::Plane { .. } => "mm",
        }
    }

    /// The catalogue metric it reads, if it reads one.
    pub fn metric(&self) -> Option<Metric> {
        match self {
            StudyMetric::Curve { metric, .. } => Some(*metric),
            StudyMetric::Target(t) => Some(t.metric),
            _ => None,
        }
    }

    /// Every catalogue metric it reads.
    pub fn metrics(&self) -> Vec<Metric> {
        match self {
            StudyMetric::Weighted(w) => w.terms.iter().flat_map(|t| t.metric.metrics()).collect(),
            StudyMetric::Robust(r) => r.base.metrics(),
            StudyMetric::Axle { .. } => super::axle::AXLE_METRICS.to_vec(),
            other => other.metric().into_iter().collect(),
        }
    }

    /// Whether it needs the ride-height change.
    pub fn needs_ride_height(&self) -> bool {
        match self {
            StudyMetric::RideHeightChange => true,
            StudyMetric::Weighted(w) => w.terms.iter().any(|t| t.metric.needs_ride_height()),
            StudyMetric::Robust(r) => r.base.needs_ride_height(),
            _ => false,
        }
    }

    /// Whether it can be non-differentiable (a range or an absolute value).
    pub fn is_smooth(&self) -> bool {
        match self {
            StudyMetric::Curve { measure, .. } => !matches!(
                measure,
                Measure::Range | Measure::AbsAtDesign | Measure::Max | Measure::Min
            ),
            StudyMetric::Weighted(w) => w.terms.iter().all(|t| t.metric.is_smooth()),
            StudyMetric::Robust(r) => r.base.is_smooth(),
            _ => true,
        }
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
