//! The files of `hpopt sensitivity`: the paper's Table 1 (`joint,x,y,z`,
//! 1/mm; five-link layouts), the long-form matrix of every metric
//! (`travel_mm,metric,coordinate,value`), the paper's validation by moved
//! joints, and the ranking of the coordinates for one metric.

use super::error::{json, ReportError};
use super::format::{check_numbers, csv};
use crate::analysis::sensitivity::SensitivityResult;
use crate::geometry::Geometry;
use crate::metrics::Metric;
use crate::sensitivity::paper_table::PaperTable;
use std::fmt::Write;

pub const TABLE1_CAPTION: &str = "Table 1 (the paper's Eq. 22 at design): sensitivity of the wheel centre's outward lateral motion per unit bump, d(outward y of B0)/dz, to each hard-point coordinate, in 1/mm (per mm of coordinate move). Positive: moving the coordinate +1 mm pushes the wheel-centre path outward in jounce.";

impl SensitivityResult {
    fn name(&self, c: crate::geometry::Coordinate) -> String {
        self.geometry.coordinate_name(c)
    }

    pub fn table1_csv(t: &PaperTable, geo: &Geometry) -> Vec<u8> {
        csv(
            &["joint", "x", "y", "z"].map(String::from),
            t.rows.iter().map(|(p, v)| {
                vec![
                    geo.point_name(*p).to_string(),
                    format!("{:.6e}", v[0]),
                    format!("{:.6e}", v[1]),
                    format!("{:.6e}", v[2]),
                ]
            }),
        )
    }

    pub fn table1_text(t: &PaperTable, geo: &Geometry) -> String {
        let mut s = String::new();
        let _ = writeln!(
            s,
            "{TABLE1_CAPTION}\nCoordinates in the geometry's frame ({}).",
            geo.frame()
        );
        let _ = writeln!(s, "{:<8} {:>11} {:>11} {:>11}", "joint", "x", "y", "z");
        for (p, v) in &t.rows {
            let _ = writeln!(
                s,
                "{:<8} {:>11.4e} {:>11.4e} {:>11.4e}",
                geo.point_name(*p),
                v[0],
                v[1],
                v[2]
            );
        }
        s
    }

    /// The long form of every metric's sensitivity at every step.
    pub fn long_csv(&self) -> Vec<u8> {
        let names: Vec<String> = self
            .sens
            .coordinates
            .iter()
            .map(|c| self.name(*c))
            .collect();
        let metrics: Vec<Metric> = Metric::available_for(&self.geometry)
            .into_iter()
            .filter(|m| m.is_parameter())
            .collect();
        let mut rows = Vec::new();
        for (j, t) in self.travels.iter().enumerate() {
            let travel = format!("{t:.6}");
            for m in &metrics {
                for (k, name) in names.iter().enumerate() {
                    let v = self.sens.at(j, k)[*m];
                    rows.push(vec![
                        travel.clone(),
                        m.header().to_string(),
                        name.clone(),
                        if v.is_nan() {
                            String::new()
                        } else {
                            format!("{v:.9e}")
                        },
                    ]);
                }
            }
        }
        csv(
            &["travel_mm", "metric", "coordinate", "value"].map(String::from),
            rows,
        )
    }

    pub fn ranking_csv(&self) -> Vec<u8> {
        csv(
            &[
                "rank",
                "coordinate",
                "metric",
                "rms_per_mm",
                "mean_per_mm",
                "at_first_step_per_mm",
                "at_last_step_per_mm",
            ]
            .map(String::from),
            self.ranking.iter().enumerate().map(|(r, i)| {
                vec![
                    (r + 1).to_string(),
                    self.name(i.coordinate),
                    self.metric.header().to_string(),
                    format!("{:.9e}", i.rms),
                    format!("{:.9e}", i.mean),
                    format!("{:.9e}", i.first),
                    format!("{:.9e}", i.last),
                ]
            }),
        )
    }

    pub fn ranking_text(&self) -> String {
        let mut s = String::new();
        let (first, last) = (
            self.travels.first().copied().unwrap_or(0.0),
            self.travels.last().copied().unwrap_or(0.0),
        );
        let _ = writeln!(s, "Influence on {} ({}) over the sweep, per mm of coordinate move; ranked by RMS over the steps:", self.metric.header(), self.metric.label());
        let _ = writeln!(
            s,
            "{:>4} {:<16} {:>12} {:>12} {:>14} {:>14}",
            "rank",
            "coordinate",
            "rms",
            "mean",
            format!("at {first:+.0} mm"),
            format!("at {last:+.0} mm")
        );
        for (r, i) in self.ranking.iter().take(self.top).enumerate() {
            let _ = writeln!(
                s,
                "{:>4} {:<16} {:>12.4e} {:>+12.4e} {:>+14.4e} {:>+14.4e}",
                r + 1,
                self.name(i.coordinate),
                i.rms,
                i.mean,
                i.first,
                i.last
            );
        }
        s
    }

    pub fn validation_csv(&self) -> Vec<u8> {
        let mut rows = Vec::new();
        for c in &self.validation {
            for r in &c.rows {
                rows.push(vec![
                    self.name(c.coordinate),
                    format!("{:.3}", c.delta),
                    format!("{:.6}", r.travel),
                    r.metric.to_string(),
                    format!("{:.9}", r.baseline),
                    format!("{:.9}", r.predicted),
                    format!("{:.9}", r.actual),
                ]);
            }
        }
        csv(
            &[
                "coordinate",
                "delta_mm",
                "travel_mm",
                "metric",
                "baseline",
                "predicted_linear",
                "actual",
            ]
            .map(String::from),
            rows,
        )
    }

    pub fn validation_text(&self) -> String {
        let mut s = String::new();
        let _ = writeln!(s, "Validation the paper's way (Fig. 15-16): joints moved, predicted (linear) against actual change:");
        for c in &self.validation {
            let _ = writeln!(
                s,
                "  {} {:+.1} mm (Table 1 {:+.4e}/mm): design slope d(outward y)/dz change predicted {:+.4e}, actual {:+.4e}",
                self.name(c.coordinate),
                c.delta,
                c.table_entry,
                c.slope_predicted,
                c.slope_actual
            );
            for metric in ["wheel_centre_outward_mm", "camber_deg"] {
                for r in c.rows.iter().filter(|r| r.metric == metric) {
                    if r.travel == c.rows[0].travel || r.travel == c.rows[c.rows.len() - 1].travel {
                        let _ = writeln!(
                            s,
                            "      {metric} at {:+.0} mm: change predicted {:+.4}, actual {:+.4}",
                            r.travel,
                            r.predicted - r.baseline,
                            r.actual - r.baseline
                        );
                    }
                }
            }
        }
        s
    }

    /// The text `hpopt sensitivity` prints.
    pub fn text(&self) -> String {
        let mut t = String::new();
        if let Some(tab) = &self.table {
            t.push_str(&Self::table1_text(tab, &self.geometry));
            t.push('\n');
        }
        t.push_str(&self.ranking_text());
        if !self.validation.is_empty() {
            t.push('\n');
            t.push_str(&self.validation_text());
        }
        if self.table.is_none() {
            t.push_str(&format!(
                "(the paper's Table 1 and its validation are for five-link layouts; this is a {})\n",
                self.geometry.family().name()
            ));
        }
        t
    }

    /// Every data file (no plots).
    pub fn data_files(&self) -> Result<Vec<(String, Vec<u8>)>, ReportError> {
        let numbers: Vec<(String, f64)> = self
            .ranking
            .iter()
            .map(|i| {
                (
                    format!("rms influence of {}", self.name(i.coordinate)),
                    i.rms,
                )
            })
            .collect();
        check_numbers("sensitivity_ranking.csv", &numbers)?;
        let mut files = Vec::new();
        if let Some(t) = &self.table {
            files.push((
                "sensitivity_table1.csv".to_string(),
                Self::table1_csv(t, &self.geometry),
            ));
        }
        files.push(("sensitivity.csv".to_string(), self.long_csv()));
        if !self.validation.is_empty() {
            files.push((
                "sensitivity_validation.csv".to_string(),
                self.validation_csv(),
            ));
        }
        files.push(("sensitivity_ranking.csv".to_string(), self.ranking_csv()));
        files.push((
            "summary.json".to_string(),
            json("summary.json", &self.summary)?,
        ));
        Ok(files)
    }
}
