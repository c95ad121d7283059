//! The files of `hpopt roll`: `roll.csv` (one row per roll angle of the
//! axle made of the corner and its mirror, see [`crate::metrics::roll`])
//! and the summary (JSON, text): roll camber and roll steer at design, the
//! roll centre at design against the paper's Eq. (18), its migration.

use super::error::{json, ReportError};
use super::format::{check_numbers, csv, fixed};
use crate::analysis::roll::RollResult;
use std::fmt::Write;

/// The columns of `roll.csv`.
pub const ROLL_COLUMNS: [&str; 11] = [
    "roll_deg",
    "left_travel_mm",
    "right_travel_mm",
    "roll_centre_y_mm",
    "roll_centre_z_mm",
    "roll_centre_height_mm",
    "camber_to_ground_left_deg",
    "camber_to_ground_right_deg",
    "toe_left_deg",
    "toe_right_deg",
    "link_length_error_mm",
];

impl RollResult {
    /// The text `hpopt roll` prints.
    pub fn text(&self) -> String {
        let s = &self.summary;
        let mut t = String::new();
        let axle = match &s.other_corner {
            None => format!("the {} corner and its mirror", s.corner_side),
            Some(o) => format!("the {} corner and the given corner `{o}`", s.corner_side),
        };
        let _ = writeln!(
            t,
            "{}: {} axle ({axle}), frame {}, roll {:+.2}° to {:+.2}° in {} steps (+ left side up)",
            s.geometry, s.family, s.frame, s.roll_deg[0], s.roll_deg[1], s.steps
        );
        let other = s
            .other_roll_camber_deg_per_deg
            .map(|c| format!(", the given corner's {}", fixed(c, 5)))
            .unwrap_or_default();
        let _ = writeln!(
            t,
            "at design: roll camber {} deg/deg (wheel going into bump{other}), roll steer {} deg/deg (mean steer angle, + left)",
            fixed(s.roll_camber_deg_per_deg, 5),
            fixed(s.roll_steer_deg_per_deg, 5)
        );
        let eq18 = if s.other_corner.is_some() {
            "Eq. 18 of this corner and its mirror"
        } else {
            "Eq. 18"
        };
        let _ = write!(
            t,
            "roll centre at design: {} mm above the road ({eq18}: {} mm)",
            s.roll_centre_height_design_mm
                .map(|h| fixed(h, 4))
                .unwrap_or_else(|| "not in the range".into()),
            fixed(s.roll_centre_height_eq18_mm, 4)
        );
        let _ = writeln!(t);
        if let (Some(y), Some(h)) = (s.roll_centre_y_range_mm, s.roll_centre_height_range_mm) {
            let _ = writeln!(
                t,
                "roll centre over the sweep: lateral {} to {} mm, height {} to {} mm",
                fixed(y[0], 2),
                fixed(y[1], 2),
                fixed(h[0], 2),
                fixed(h[1], 2)
            );
        }
        if s.roll_centre_at_infinity > 0 {
            let _ = writeln!(
                t,
                "{} step(s) have no roll centre: the two instant-centre lines are parallel (empty cells in roll.csv)",
                s.roll_centre_at_infinity
            );
        }
        let _ = writeln!(
            t,
            "travel at {:+.2}°: left {:+.3} mm, right {:+.3} mm",
            s.roll_deg[1], -s.travel_at_max_roll_mm, s.travel_at_max_roll_mm
        );
        t
    }

    fn roll_csv(&self) -> Result<Vec<u8>, ReportError> {
        for st in &self.steps {
            check_numbers(
                "roll.csv",
                &[
                    (format!("left travel at {}°", st.roll_deg), st.left_travel),
                    (
                        format!("camber to ground at {}°", st.roll_deg),
                        st.camber_to_ground[0] + st.camber_to_ground[1],
                    ),
                    (format!("toe at {}°", st.roll_deg), st.toe[0] + st.toe[1]),
                ],
            )?;
        }
        let header: Vec<String> = ROLL_COLUMNS.iter().map(|s| s.to_string()).collect();
        let opt = |v: Option<f64>| v.map(|x| fixed(x, 9)).unwrap_or_default();
        Ok(csv(
            &header,
            self.steps.iter().map(|s| {
                vec![
                    fixed(s.roll_deg, 9),
                    fixed(s.left_travel, 9),
                    fixed(s.right_travel, 9),
                    opt(s.roll_centre.map(|r| r.y)),
                    opt(s.roll_centre.map(|r| r.z)),
                    opt(s.roll_centre_height),
                    fixed(s.camber_to_ground[0], 9),
                    fixed(s.camber_to_ground[1], 9),
                    fixed(s.toe[0], 9),
                    fixed(s.toe[1], 9),
                    format!("{:.3e}", s.error),
                ]
            }),
        ))
    }

    /// Every data file (no plots).
    pub fn data_files(&self) -> Result<Vec<(String, Vec<u8>)>, ReportError> {
        let s = &self.summary;
        check_numbers(
            "summary.json",
            &[
                ("roll camber".into(), s.roll_camber_deg_per_deg),
                ("roll steer".into(), s.roll_steer_deg_per_deg),
                ("roll-centre height".into(), s.roll_centre_height_eq18_mm),
                (
                    "the other corner's roll camber".into(),
                    s.other_roll_camber_deg_per_deg.unwrap_or(0.0),
                ),
            ],
        )?;
        Ok(vec![
            ("roll.csv".to_string(), self.roll_csv()?),
            ("summary.json".to_string(), json("summary.json", s)?),
        ])
    }
}
