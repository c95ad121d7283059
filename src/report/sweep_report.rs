//! The files of `hpopt sweep`: `sweep.csv` (one row per travel step, every
//! metric the geometry makes meaningful), `steer.csv` and `grid.csv` for a
//! steering sweep, the paper's Fig. 10 and Fig. 6/11 comparisons, the
//! summary (JSON, text) and the plots and report.

use super::error::{json, ReportError};
use super::format::{cell, check_rows, csv, fixed, metric_table};
use crate::geometry::Geometry;
use crate::kinematics::velocity_method::VelocityStep;
use crate::kinematics::velocity_method::LINKS;
use crate::kinematics::SweepSpec;
use crate::metrics::{velocity, Metric, MetricRow};
use serde::Serialize;
use std::fmt::Write;

/// A metric's design value.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct DesignValue {
    pub metric: &'static str,
    pub unit: &'static str,
    pub value: f64,
}

/// A metric's extremes over the sweep.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Extreme {
    pub metric: &'static str,
    pub unit: &'static str,
    pub min: f64,
    pub at_min_mm: f64,
    pub max: f64,
    pub at_max_mm: f64,
}

/// The velocity method's drift at the end of the bump travel.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Drift {
    pub step_mm: f64,
    pub travel_mm: f64,
    pub link_1_mm: f64,
    pub worst_mm: f64,
}

/// The typed summary of a sweep (`summary.json`).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SweepSummary {
    pub geometry: String,
    pub family: &'static str,
    pub frame: &'static str,
    pub side: &'static str,
    pub method: String,
    pub travel: [f64; 2],
    pub steps: usize,
    pub rack: Option<[f64; 2]>,
    pub rack_steps: Option<usize>,
    pub design: Vec<DesignValue>,
    pub extremes: Vec<Extreme>,
    /// Steps whose front- or side-view instant centre is at infinity (empty cells).
    pub instant_centre_at_infinity: usize,
    pub velocity_method_drift: Vec<Drift>,
}

/// The velocity-method runs of `--compare`.
pub struct Compare<'a> {
    pub exact: &'a [MetricRow],
    pub runs: &'a [(f64, Vec<VelocityStep>)],
}

/// What a sweep computed.
pub struct SweepData<'a> {
    pub geo: &'a Geometry,
    pub sweep: SweepSpec,
    pub rack: Option<SweepSpec>,
    /// "exact" or "velocity method, Euler steps of h mm".
    pub method: String,
    /// The bump sweep (exact, or the velocity method's).
    pub rows: &'a [MetricRow],
    /// The velocity method's steps when it is the sweep's method.
    pub velocity: Option<&'a [VelocityStep]>,
    pub design: MetricRow,
    pub steer: Option<&'a [MetricRow]>,
    pub grid: Option<&'a [MetricRow]>,
    pub compare: Option<Compare<'a>>,
}

/// Min and max of a metric over rows, with their travels.
pub fn extremes(rows: &[MetricRow], m: Metric) -> Extreme {
    let mut lo = (f64::INFINITY, f64::NAN);
    let mut hi = (f64::NEG_INFINITY, f64::NAN);
    for r in rows {
        let v = r[m];
        if v < lo.0 {
            lo = (v, r[Metric::Travel]);
        }
        if v > hi.0 {
            hi = (v, r[Metric::Travel]);
        }
    }
    Extreme {
        metric: m.header(),
        unit: m.unit(),
        min: lo.0,
        at_min_mm: lo.1,
        max: hi.0,
        at_max_mm: hi.1,
    }
}

/// The metrics of `sweep.csv`: every available one but the rack travel.
pub fn sweep_columns(geo: &Geometry) -> Vec<Metric> {
    Metric::available_for(geo)
        .into_iter()
        .filter(|m| *m != Metric::Rack)
        .collect()
}

/// The metrics a summary lists: camber, toe, roll centre, motion ratio when
/// available, then the steering axis.
const HEADLINE: [Metric; 8] = [
    Metric::Camber,
    Metric::Toe,
    Metric::RollCentreHeight,
    Metric::MotionRatio,
    Metric::Caster,
    Metric::KingpinInclination,
    Metric::ScrubRadius,
    Metric::FvsaLength,
];

impl SweepData<'_> {
    fn columns(&self) -> Vec<Metric> {
        match self.velocity {
            Some(_) => velocity::METRICS.to_vec(),
            None => sweep_columns(self.geo),
        }
    }

    pub fn summary(&self) -> SweepSummary {
        let geo = self.geo;
        let cols = self.columns();
        let ic_inf = self
            .rows
            .iter()
            .filter(|r| {
                cols.contains(&Metric::FvicY)
                    && (r[Metric::FvicY].is_nan() || r[Metric::SvicX].is_nan())
            })
            .count();
        SweepSummary {
            geometry: geo.name().to_string(),
            family: geo.family().name(),
            frame: geo.frame().name(),
            side: geo.side().name(),
            method: self.method.clone(),
            travel: [self.sweep.min, self.sweep.max],
            steps: self.sweep.steps,
            rack: self.rack.map(|r| [r.min, r.max]),
            rack_steps: self.rack.map(|r| r.steps),
            design: cols
                .iter()
                .filter(|m| m.is_parameter() && !self.design[**m].is_nan())
                .map(|m| DesignValue {
                    metric: m.header(),
                    unit: m.unit(),
                    value: self.design[*m],
                })
                .collect(),
            extremes: HEADLINE
                .iter()
                .filter(|m| cols.contains(m))
                .map(|m| extremes(self.rows, *m))
                .collect(),
            instant_centre_at_infinity: ic_inf,
            velocity_method_drift: self
                .compare
                .iter()
                .flat_map(|c| c.runs.iter())
                .filter_map(|(h, v)| {
                    let last = v.last()?;
                    Some(Drift {
                        step_mm: *h,
                        travel_mm: last.points.travel,
                        link_1_mm: last.drift[0],
                        worst_mm: last.drift.iter().fold(0.0, |m: f64, d| m.max(d.abs())),
                    })
                })
                .collect(),
        }
    }

    /// The text `hpopt sweep` prints.
    pub fn text(&self) -> String {
        let s = self.summary();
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
        for d in &s.velocity_method_drift {
            let _ = writeln!(
                t,
                "velocity method, {} mm steps: at {:+.0} mm link 1 is off by {:+.5} mm (worst link {:.5} mm)",
                d.step_mm, d.travel_mm, d.link_1_mm, d.worst_mm
            );
        }
        t
    }

    fn sweep_csv(&self) -> Result<Vec<u8>, ReportError> {
        let cols = self.columns();
        check_rows("sweep.csv", &cols, self.rows)?;
        Ok(match self.velocity {
            None => metric_table(&cols, self.rows),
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
        let geo = self.geo;
        let mut files = vec![("sweep.csv".to_string(), self.sweep_csv()?)];
        let all = sweep_columns(geo);
        if let Some(steer) = self.steer {
            let mut cols = vec![Metric::Rack];
            cols.extend(all.iter().copied());
            check_rows("steer.csv", &cols, steer)?;
            files.push(("steer.csv".to_string(), metric_table(&cols, steer)));
        }
        if let Some(grid) = self.grid {
            let mut cols = vec![Metric::Travel, Metric::Rack];
            cols.extend(all.iter().copied().filter(|m| *m != Metric::Travel));
            check_rows("grid.csv", &cols, grid)?;
            files.push(("grid.csv".to_string(), metric_table(&cols, grid)));
        }
        if let Some(c) = &self.compare {
            files.push(("fig10_link_drift.csv".to_string(), drift_csv(c.runs)));
            files.push(("fig6_11_paths.csv".to_string(), paths_csv(geo, c)));
        }
        files.push((
            "summary.json".to_string(),
            json("summary.json", &self.summary())?,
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
fn paths_csv(geo: &Geometry, c: &Compare) -> Vec<u8> {
    let cols = [
        Metric::WheelCentreX,
        Metric::WheelCentreY,
        Metric::ContactPointX,
        Metric::ContactPointY,
    ];
    let mut header = vec!["travel_mm".to_string()];
    header.extend(cols.iter().map(|m| format!("exact_{}", m.header())));
    for (h, _) in c.runs {
        header.extend(
            cols.iter()
                .map(|m| format!("velocity_h{}_{}", step_name(*h), m.header())),
        );
    }
    let vel: Vec<Vec<MetricRow>> = c
        .runs
        .iter()
        .map(|(_, v)| v.iter().map(|s| velocity::evaluate(geo, s)).collect())
        .collect();
    csv(
        &header,
        c.exact.iter().enumerate().map(|(j, m)| {
            let mut rec = vec![format!("{:.6}", m[Metric::Travel])];
            rec.extend(cols.iter().map(|k| format!("{:.9}", m[*k])));
            for v in &vel {
                rec.extend(cols.iter().map(|k| format!("{:.9}", v[j][*k])));
            }
            rec
        }),
    )
}
