//! The curve plots of a sweep or a comparison: every plotted quantity
//! against travel, one series per curve set (baseline, optimum, …), the
//! design point marked, constraint limits on design values drawn.

use super::plots::{line_chart, Chart, Limit, Marker, PlotError, Series};
use crate::geometry::Geometry;
use crate::metrics::evaluate::outward_of;
use crate::metrics::{Metric, MetricRow};
use crate::study::parallel::map_ordered;

/// A plotted quantity: a catalogue metric or the wheel centre's outward
/// lateral change.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Plotted {
    Metric(Metric),
    WheelCentreOutward,
}

impl Plotted {
    pub fn value(self, geo: &Geometry, r: &MetricRow) -> f64 {
        match self {
            Plotted::Metric(m) => r[m],
            Plotted::WheelCentreOutward => outward_of(geo, r),
        }
    }
    pub fn label(self) -> &'static str {
        match self {
            Plotted::Metric(m) => m.label(),
            Plotted::WheelCentreOutward => "wheel-centre lateral change (mm, + outboard)",
        }
    }
}

/// (file, quantity, title) of every curve plot, in report order.
pub const PLOTS: [(&str, Plotted, &str); 16] = [
    (
        "camber.svg",
        Plotted::Metric(Metric::Camber),
        "Camber against wheel travel",
    ),
    (
        "toe.svg",
        Plotted::Metric(Metric::Toe),
        "Toe against wheel travel",
    ),
    (
        "roll_centre.svg",
        Plotted::Metric(Metric::RollCentreHeight),
        "Roll-centre height (Eq. 18) against wheel travel",
    ),
    (
        "motion_ratio.svg",
        Plotted::Metric(Metric::MotionRatio),
        "Motion ratio against wheel travel",
    ),
    (
        "wheel_centre_lateral.svg",
        Plotted::WheelCentreOutward,
        "Wheel-centre lateral path",
    ),
    (
        "half_track_change.svg",
        Plotted::Metric(Metric::HalfTrackChange),
        "Contact-point lateral path (half-track change)",
    ),
    (
        "camber_gain.svg",
        Plotted::Metric(Metric::CamberGain),
        "Camber gain against wheel travel",
    ),
    (
        "bump_steer.svg",
        Plotted::Metric(Metric::BumpSteer),
        "Bump steer against wheel travel",
    ),
    (
        "caster.svg",
        Plotted::Metric(Metric::Caster),
        "Caster against wheel travel",
    ),
    (
        "kingpin_inclination.svg",
        Plotted::Metric(Metric::KingpinInclination),
        "Kingpin inclination against wheel travel",
    ),
    (
        "scrub_radius.svg",
        Plotted::Metric(Metric::ScrubRadius),
        "Scrub radius against wheel travel",
    ),
    (
        "strut_length.svg",
        Plotted::Metric(Metric::StrutLength),
        "Strut length against wheel travel",
    ),
    (
        "rocker_angle.svg",
        Plotted::Metric(Metric::RockerAngle),
        "Rocker angle against wheel travel",
    ),
    (
        "pushrod_arm_angle.svg",
        Plotted::Metric(Metric::PushrodArmAngle),
        "Pushrod angle to its arm against wheel travel",
    ),
    (
        "anti_dive.svg",
        Plotted::Metric(Metric::AntiDive),
        "Anti-dive against wheel travel",
    ),
    (
        "anti_squat.svg",
        Plotted::Metric(Metric::AntiSquat),
        "Anti-squat against wheel travel",
    ),
];

/// A set of curves to plot with its label.
pub struct CurveSet<'a> {
    pub label: String,
    pub rows: &'a [MetricRow],
}

/// The design row of a sweep: the step at travel 0, if the grid has one.
pub fn design_row(rows: &[MetricRow]) -> Option<&MetricRow> {
    rows.iter().find(|r| r[Metric::Travel] == 0.0)
}

/// Every curve plot the geometry makes meaningful: (file, SVG).
/// `limits(metric)` gives the constraint limits on its design value.
pub fn curve_plots(
    geo: &Geometry,
    sets: &[CurveSet],
    limits: &(dyn Fn(Metric) -> Vec<Limit> + Sync),
) -> Result<Vec<(String, String)>, PlotError> {
    let shown: Vec<_> = PLOTS
        .iter()
        .filter(|(_, q, _)| match q {
            Plotted::Metric(m) => m.available(geo),
            Plotted::WheelCentreOutward => true,
        })
        .collect();
    // The plots are independent: rendered on threads, kept in report order.
    map_ordered(&shown, |&&(file, q, title)| {
        let xs: Vec<Vec<f64>> = sets
            .iter()
            .map(|s| s.rows.iter().map(|r| r[Metric::Travel]).collect())
            .collect();
        let ys: Vec<Vec<f64>> = sets
            .iter()
            .map(|s| s.rows.iter().map(|r| q.value(geo, r)).collect())
            .collect();
        let series = sets
            .iter()
            .enumerate()
            .map(|(i, s)| Series {
                label: s.label.clone(),
                x: &xs[i],
                y: &ys[i],
                colour: None,
                dots: false,
            })
            .collect();
        let markers = sets
            .iter()
            .filter_map(|s| design_row(s.rows).map(|r| (s, r)))
            .map(|(s, r)| Marker {
                label: s.label.clone(),
                x: 0.0,
                y: q.value(geo, r),
                legend: false,
            })
            .collect();
        let chart = Chart {
            title: title.to_string(),
            x_label: Metric::Travel.label().to_string(),
            y_label: q.label().to_string(),
            series,
            markers,
            limits: match q {
                Plotted::Metric(m) => limits(m),
                _ => Vec::new(),
            },
        };
        Ok((file.to_string(), line_chart(file, &chart)?))
    })
    .into_iter()
    .collect()
}
