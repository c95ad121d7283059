//! The files of `hpopt sweep`: `sweep.csv` (one row per travel step, every
//! metric the geometry makes meaningful), `steer.csv` and `grid.csv` for a
//! steering sweep, the paper's Fig. 10 and Fig. 6/11 comparisons, the
//! summary (JSON, text) and the plots and report.

use super::error::{json, ReportError};
use super::format::{cell, check_numbers, check_rows, csv, fixed, metric_table};
use crate::analysis::sweep::{sweep_columns, Compare, SweepResult, HEADLINE};
use crate::kinematics::velocity_method::VelocityStep;
use crate::kinematics::velocity_method::LINKS;
use crate::metrics::axle_steer::AxleSteerRow;
use crate::metrics::Metric;
use std::fmt::Write;

impl SweepResult {
    /// The text `hpopt sweep` prints.
    pub fn text(&self) -> String {
        let s = &self.summary;
        let mut t = String::new();
        let _ = writeln!(
            t,
            "{}: {} {} corner, frame {}, {} steps from {:+.1} to {:+.1} mm ({})",
            s.geometry, s.family, s.side, s.frame, s.steps, s.travel[0], s.travel[1], s.method
        );
        let design: Vec<String> = HEADLINE
            .iter()
            .filter_map(|m| s.design.iter().find(|d| d.metric == m.header()))
            .map(|d| format!("{} {} {}", d.metric, fixed(d.value, 4), d.unit))
            .collect();
        let _ = writeln!(t, "design: {}", design.join(", "));
        let _ = writeln!(
            t,
            "{:<28} {:>12} {:>10} {:>12} {:>10}",
            "", "min", "at mm", "max", "at mm"
        );
        for e in &s.extremes {
            let _ = writeln!(
                t,
                "{:<28} {:>12} {:>+10.1} {:>12} {:>+10.1}",
                e.metric,
                fixed(e.min, 4),
                e.at_min_mm,
                fixed(e.max, 4),
                e.at_max_mm
            );
        }
        if s.instant_centre_at_infinity > 0 {
            let _ = writeln!(
                t,
                "{} step(s) have an instant centre at infinity (empty cells in sweep.csv)",
                s.instant_centre_at_infinity
            );
        }
        for [a, b] in &s.coil_over_reversals {
            let at = if a == b {
                format!("at {a:+.3} mm")
            } else {
                format!("between {a:+.3} and {b:+.3} mm")
            };
            let _ = writeln!(
                t,
                "the coil-over stops and reverses {at} of travel (installation ratio 0: a rocker at its dead point); the motion ratio is unbounded there (empty where it is exactly 0)"
            );
        }
        if let Some(o) = &s.other_corner {
            let _ = writeln!(
                t,
                "axle: this corner and the given other corner \"{o}\" ([axle] other), each its own solve: roll camber and roll steer, the anti-roll bar's roll figures, the heave spring and the rack table read both"
            );
        }
        if let Some(a) = &s.axle_steer {
            let mut line = format!("axle on the rack (track {} mm", fixed(a.track_mm, 1));
            if let Some(r) = a.steering_ratio_at_centre {
                let _ = write!(line, ", steering ratio {}:1 at centre", fixed(r, 2));
            }
            if let Some(t) = a.steering_wheel_turns {
                let _ = write!(
                    line,
                    ", {} steering-wheel turns over the rack range",
                    fixed(t, 2)
                );
            }
            let _ = writeln!(t, "{line}):");
            for r in &a.full_rack {
                let mut l = format!(
                    "  rack {:+.1} mm: steer left {} deg, right {} deg",
                    r.rack_mm,
                    fixed(r.left_steer_deg, 3),
                    fixed(r.right_steer_deg, 3)
                );
                if r.ackermann_pct.is_finite() {
                    let _ = write!(
                        l,
                        ", Ackermann {} % (error {} deg), turning circle {} m",
                        fixed(r.ackermann_pct, 1),
                        fixed(r.ackermann_error_deg, 3),
                        fixed(r.turning_circle_mm / 1000.0, 2)
                    );
                }
                let _ = writeln!(t, "{l}");
            }
        }
        for d in &s.velocity_method_drift {
            let _ = writeln!(
                t,
                "velocity method, {} mm steps: at {:+.0} mm link 1 is off by {:+.5} mm (worst link {:.5} mm)",
                d.step_mm, d.travel_mm, d.link_1_mm, d.worst_mm
            );
        }
        t
    }

    /// `axle_steer.csv`: both wheels on the rack, the steering-wheel columns
    /// with a c-factor, Ackermann and the turning circle with a wheelbase;
    /// an empty cell where a value is undefined by definition (Ackermann at
    /// the centre, where both wheels point straight ahead).
    fn axle_csv(&self, rows: &[AxleSteerRow]) -> Result<Vec<u8>, ReportError> {
        type Col = (&'static str, fn(&AxleSteerRow) -> f64, bool);
        let c = self.geometry.c_factor().is_some();
        let l = rows
            .iter()
            .any(|r| r.ackermann_pct.is_finite() || r.turning_circle_mm.is_finite());
        let all: [Col; 11] = [
            ("rack_mm", |r| r.rack_mm, true),
            ("steering_wheel_angle_deg", |r| r.steering_wheel_deg, c),
            ("left_steer_angle_deg", |r| r.left_steer_deg, true),
            ("right_steer_angle_deg", |r| r.right_steer_deg, true),
            ("mean_steer_angle_deg", |r| r.mean_steer_deg, true),
            ("left_toe_deg", |r| r.left_toe_deg, true),
            ("right_toe_deg", |r| r.right_toe_deg, true),
            ("steering_ratio", |r| r.steering_ratio, c),
            ("ackermann_pct", |r| r.ackermann_pct, l),
            ("ackermann_error_deg", |r| r.ackermann_error_deg, l),
            ("turning_circle_mm", |r| r.turning_circle_mm, l),
        ];
        let cols: Vec<&Col> = all.iter().filter(|c| c.2).collect();
        let mut numbers = Vec::new();
        for r in rows {
            for (name, f, _) in &cols {
                let v = f(r);
                // Only Ackermann may be undefined (at the centre).
                if !v.is_nan() || !name.starts_with("ackermann") && *name != "turning_circle_mm" {
                    numbers.push((format!("{name} at rack {:+.3} mm", r.rack_mm), v));
                }
            }
        }
        check_numbers("axle_steer.csv", &numbers)?;
        let header: Vec<String> = cols.iter().map(|c| c.0.to_string()).collect();
        Ok(csv(
            &header,
            rows.iter().map(|r| {
                cols.iter()
                    .map(|(_, f, _)| {
                        let v = f(r);
                        if v.is_nan() {
                            String::new()
                        } else {
                            fixed(v, 9)
                        }
                    })
                    .collect()
            }),
        ))
    }

    fn sweep_csv(&self) -> Result<Vec<u8>, ReportError> {
        let cols = self.columns();
        check_rows("sweep.csv", &cols, &self.rows)?;
        Ok(match &self.velocity {
            None => metric_table(&cols, &self.rows),
            Some(steps) => {
                let mut header: Vec<String> = cols.iter().map(|m| m.header().to_string()).collect();
                header.extend((1..=LINKS).map(|i| format!("link_{i}_drift_mm")));
                csv(
                    &header,
                    self.rows.iter().zip(steps).map(|(r, s)| {
                        let mut rec: Vec<String> = cols.iter().map(|m| cell(*m, r[*m])).collect();
                        rec.extend(s.drift.iter().map(|d| format!("{d:.9e}")));
                        rec
                    }),
                )
            }
        })
    }

    /// Every data file (no plots): (name, contents).
    pub fn data_files(&self) -> Result<Vec<(String, Vec<u8>)>, ReportError> {
        let mut files = vec![("sweep.csv".to_string(), self.sweep_csv()?)];
        let all = sweep_columns(&self.geometry);
        if let Some(steer) = &self.steer {
            let mut cols = vec![Metric::Rack];
            cols.extend(all.iter().copied());
            check_rows("steer.csv", &cols, steer)?;
            files.push(("steer.csv".to_string(), metric_table(&cols, steer)));
        }
        if let Some(axle) = &self.axle {
            files.push(("axle_steer.csv".to_string(), self.axle_csv(axle)?));
        }
        if let Some(grid) = &self.grid {
            let mut cols = vec![Metric::Travel, Metric::Rack];
            cols.extend(all.iter().copied().filter(|m| *m != Metric::Travel));
            check_rows("grid.csv", &cols, grid)?;
            files.push(("grid.csv".to_string(), metric_table(&cols, grid)));
        }
        if let Some(c) = &self.compare {
            files.push(("fig10_link_drift.csv".to_string(), drift_csv(&c.runs)));
            files.push(("fig6_11_paths.csv".to_string(), paths_csv(c)));
        }
        files.push((
            "summary.json".to_string(),
            json("summary.json", &self.summary)?,
        ));
        Ok(files)
    }
}

fn step_name(h: f64) -> String {
    format!("{h}mm")
}

/// `travel_mm`, then per step h: `link_1_drift_h<h>_mm` and `max_drift_h<h>_mm`.
fn drift_csv(runs: &[(f64, Vec<VelocityStep>)]) -> Vec<u8> {
    let mut header = vec!["travel_mm".to_string()];
    for (h, _) in runs {
        header.push(format!("link_1_drift_h{}_mm", step_name(*h)));
        header.push(format!("max_drift_h{}_mm", step_name(*h)));
    }
    let n = runs.first().map(|r| r.1.len()).unwrap_or(0);
    csv(
        &header,
        (0..n).map(|j| {
            let mut rec = vec![format!("{:.6}", runs[0].1[j].points.travel)];
            for (_, v) in runs {
                rec.push(format!("{:.9e}", v[j].drift[0]));
                rec.push(format!(
                    "{:.9e}",
                    v[j].drift.iter().fold(0.0_f64, |m, d| m.max(d.abs()))
                ));
            }
            rec
        }),
    )
}

/// `travel_mm`, exact wheel centre and contact point x, y, then the same
/// for each velocity-method step.
fn paths_csv(c: &Compare) -> Vec<u8> {
    let cols = [
        Metric::WheelCentreX,
        Metric::WheelCentreY,
        Metric::ContactPointX,
        Metric::ContactPointY,
    ];
    let mut header = vec!["travel_mm".to_string()];
    header.extend(cols.iter().map(|m| format!("exact_{}", m.header())));
    for (h, _) in &c.runs {
        header.extend(
            cols.iter()
                .map(|m| format!("velocity_h{}_{}", step_name(*h), m.header())),
        );
    }
    let vel = &c.metrics;
    csv(
        &header,
        c.exact.iter().enumerate().map(|(j, m)| {
            let mut rec = vec![format!("{:.6}", m[Metric::Travel])];
            rec.extend(cols.iter().map(|k| format!("{:.9}", m[*k])));
            for v in vel {
                rec.extend(cols.iter().map(|k| format!("{:.9}", v[j][*k])));
            }
            rec
        }),
    )
}
