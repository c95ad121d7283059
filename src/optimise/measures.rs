//! Scalar study metrics of a solved corner, with their gradients.
//!
//! A study metric is a kinematic parameter (a sweep column) reduced over
//! the sweep by a [`Measure`], or the ride-height change of
//! [`super::ride_height`]. With m_j the parameter at step j, m_0 its value
//! at design (travel 0) and N steps:
//!
//! * `AtDesign`: m_0;
//! * `Range`: max_j m_j − min_j m_j (gradient: that of the arg-max step
//!   minus that of the arg-min step, a one-sided derivative where they tie);
//! * `Rms`: √(Σ_j (m_j − m_0)²/N), gradient Σ_j (m_j − m_0)(∇m_j − ∇m_0)/(N·rms);
//! * `AbsAtDesign`: |m_0| (e.g. |camber gain| at design).
//!
//! Names: `ride_height_change`; a parameter (`roll_centre_height`,
//! `motion_ratio`: the value at design); `<parameter>_range`;
//! `<parameter>_rms`; `wheel_centre_lateral` and `contact_point_lateral`
//! stand for the lateral (y) coordinates.

use crate::report::columns::{parameter, Column};

/// How a parameter's curve is reduced to one number.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Measure {
    AtDesign,
    Range,
    Rms,
    AbsAtDesign,
}

/// A scalar metric of a study: objective or constraint.
#[derive(Debug, Clone, Copy)]
pub enum StudyMetric {
    Curve {
        column: &'static Column,
        measure: Measure,
    },
    RideHeightChange,
}

impl PartialEq for StudyMetric {
    fn eq(&self, other: &Self) -> bool {
        self.name() == other.name()
    }
}

const ALIASES: [(&str, &str); 2] = [
    ("wheel_centre_lateral", "wheel_centre_y_mm"),
    ("contact_point_lateral", "contact_point_y_mm"),
];

fn resolve(name: &str) -> Result<&'static Column, String> {
    let name = ALIASES
        .iter()
        .find(|(a, _)| *a == name)
        .map(|(_, h)| *h)
        .unwrap_or(name);
    parameter(name)
}

/// The constraint and summary metric names, for error messages.
pub const METRIC_HELP: &str = "ride_height_change, a parameter at design (roll_centre_height, motion_ratio, camber, toe, camber_gain, ...), <parameter>_range (toe_range, camber_range, roll_centre_range via roll_centre_height_range, wheel_centre_lateral_range, ...) or <parameter>_rms";

impl StudyMetric {
    /// Parses a constraint (or summary) metric name.
    pub fn parse(name: &str) -> Result<StudyMetric, String> {
        if name == "ride_height_change" {
            return Ok(StudyMetric::RideHeightChange);
        }
        if name == "roll_centre_range" {
            return Ok(StudyMetric::Curve {
                column: resolve("roll_centre_height")?,
                measure: Measure::Range,
            });
        }
        let (base, measure) = if let Some(b) = name.strip_suffix("_range") {
            (b, Measure::Range)
        } else if let Some(b) = name.strip_suffix("_rms") {
            (b, Measure::Rms)
        } else {
            (name, Measure::AtDesign)
        };
        resolve(base)
            .map(|column| StudyMetric::Curve { column, measure })
            .map_err(|_| format!("unknown metric `{name}`; valid: {METRIC_HELP}"))
    }

    /// The objective: a parameter and a measure (`rms`, `range`, `gain`).
    pub fn objective(metric: &str, measure: &str) -> Result<StudyMetric, String> {
        let column = resolve(metric).map_err(|e| format!("objective.metric: {e}"))?;
        let measure = match measure {
            "rms" => Measure::Rms,
            "range" => Measure::Range,
            "value" => Measure::AtDesign,
            "gain" => {
                let gain = match column.header {
                    "camber_deg" => "camber_gain_deg_per_mm",
                    "toe_deg" => "bump_steer_deg_per_mm",
                    other => return Err(format!("objective.measure = \"gain\" applies to camber or toe, not `{other}`")),
                };
                return Ok(StudyMetric::Curve { column: resolve(gain)?, measure: Measure::AbsAtDesign });
            }
            other => return Err(format!("objective.measure = \"{other}\": expected \"rms\", \"range\", \"gain\" or \"value\"")),
        };
        Ok(StudyMetric::Curve { column, measure })
    }

    /// The metric's name as written in summaries: `camber_rms`, `toe_range`,
    /// `roll_centre_height`, `ride_height_change`, `camber_gain_abs`.
    pub fn name(&self) -> String {
        match self {
            StudyMetric::RideHeightChange => "ride_height_change".into(),
            StudyMetric::Curve { column, measure } => {
                let base = column
                    .header
                    .strip_suffix("_deg_per_mm")
                    .or_else(|| column.header.strip_suffix("_deg"))
                    .or_else(|| column.header.strip_suffix("_mm"))
                    .unwrap_or(column.header);
                match measure {
                    Measure::AtDesign => base.to_string(),
                    Measure::Range => format!("{base}_range"),
                    Measure::Rms => format!("{base}_rms"),
                    Measure::AbsAtDesign => format!("{base}_abs"),
                }
            }
        }
    }

    /// The unit of the metric's value.
    pub fn unit(&self) -> &'static str {
        match self {
            StudyMetric::RideHeightChange => "mm",
            StudyMetric::Curve { column, .. } => {
                let h = column.header;
                if h.ends_with("_deg_per_mm") {
                    "deg/mm"
                } else if h.ends_with("_deg") {
                    "deg"
                } else if h.ends_with("_mm") {
                    "mm"
                } else {
                    "-"
                }
            }
        }
    }
}

/// Metrics every summary reports, constrained or not.
pub const SUMMARY_METRICS: [&str; 10] = [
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
];
