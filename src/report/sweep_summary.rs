//! The short text summary `hpopt sweep` prints: design values, then min and
//! max (with the travel where they occur) of camber, toe, roll-centre
//! height and motion ratio.

use super::columns::column;
use crate::geometry::Geometry;
use crate::kinematics::SweepSpec;
use crate::metrics::StepMetrics;
use std::fmt::Write;

/// Min and max of a column over the rows, with their travels.
pub fn extremes(rows: &[StepMetrics], get: fn(&StepMetrics) -> f64) -> ((f64, f64), (f64, f64)) {
    let mut lo = (f64::INFINITY, f64::NAN);
    let mut hi = (f64::NEG_INFINITY, f64::NAN);
    for m in rows {
        let v = get(m);
        if v < lo.0 {
            lo = (v, m.travel);
        }
        if v > hi.0 {
            hi = (v, m.travel);
        }
    }
    (lo, hi)
}

pub fn summary_text(geo: &Geometry, spec: &SweepSpec, rows: &[StepMetrics]) -> String {
    let mut s = String::new();
    let _ = writeln!(
        s,
        "{}: {} corner, frame {}, {} steps from {:+.1} to {:+.1} mm",
        geo.name,
        geo.side.name(),
        geo.frame,
        spec.steps,
        spec.travel_min,
        spec.travel_max
    );
    let design = crate::metrics::evaluate(
        geo,
        &match crate::kinematics::KinematicState::design(geo, &Default::default()) {
            Ok(st) => st,
            Err(e) => {
                let _ = writeln!(s, "design state failed: {e}");
                return s;
            }
        },
    );
    let _ = writeln!(
        s,
        "design: camber {:+.4} deg, toe {:+.4} deg, roll centre {:.2} mm, motion ratio {:.4}, spring {:.3} mm",
        design.camber_deg, design.toe_deg, design.roll_centre_height, design.motion_ratio, design.spring_length
    );
    let _ = writeln!(
        s,
        "{:<24} {:>12} {:>10} {:>12} {:>10}",
        "", "min", "at mm", "max", "at mm"
    );
    for h in [
        "camber_deg",
        "toe_deg",
        "roll_centre_height_mm",
        "motion_ratio",
    ] {
        if let Some(c) = column(h) {
            let ((lo, tlo), (hi, thi)) = extremes(rows, c.get);
            let _ = writeln!(
                s,
                "{:<24} {:>12.4} {:>+10.1} {:>12.4} {:>+10.1}",
                h, lo, tlo, hi, thi
            );
        }
    }
    s
}
