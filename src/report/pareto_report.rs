//! The Pareto files of `hpopt run` on a study with `[pareto]`:
//! `pareto.csv` (one row per front point, the two measures first, then
//! the ε bound, the point's status, KKT measure, violation, iterations,
//! whether it is the knee, and the variables), `pareto.json` (the
//! [`Front`] serialised) and `pareto.svg` (the front with the baseline and
//! the knee marked). See [`crate::optimise::pareto`] for the method.

use super::error::{json, ReportError};
use super::format::{check_numbers, csv, fixed};
use super::html::{esc, table};
#[cfg(feature = "plots")]
use super::plots::{line_chart, Chart, Marker, Series};
use crate::optimise::pareto::Front;
use crate::optimise::Study;
use std::fmt::Write;

/// A study's front, for its report.
pub struct ParetoData<'a> {
    pub study: &'a Study,
    pub front: &'a Front,
}

impl ParetoData<'_> {
    fn units(&self) -> (&'static str, &'static str) {
        (self.front.objective_unit, self.front.against_unit)
    }

    fn header(&self) -> Vec<String> {
        let f = self.front;
        let (u1, u2) = self.units();
        let mut h = vec![
            format!("{}_{}", f.objective_name, unit_key(u1)),
            format!("{}_{}", f.against_name, unit_key(u2)),
            format!("epsilon_{}", unit_key(u2)),
            "status".into(),
            "kkt".into(),
            "max_violation".into(),
            "iterations".into(),
            "knee".into(),
        ];
        h.extend(
            self.study
                .variables
                .iter()
                .enumerate()
                .map(|(i, _)| format!("{}_mm", self.study.variable_name(i))),
        );
        h
    }

    /// `pareto.csv`.
    pub fn csv(&self) -> Vec<u8> {
        let f = self.front;
        csv(
            &self.header(),
            f.points.iter().enumerate().map(|(i, p)| {
                let mut r = vec![
                    fixed(p.objective, 9),
                    fixed(p.against, 9),
                    p.epsilon.map(|e| fixed(e, 9)).unwrap_or_default(),
                    p.status.name().into(),
                    format!("{:.3e}", p.kkt),
                    format!("{:.3e}", p.max_violation),
                    p.iterations.to_string(),
                    (i == f.knee).to_string(),
                ];
                r.extend(p.x.iter().map(|x| fixed(*x, 9)));
                r
            }),
        )
    }

    /// `pareto.svg`.
    #[cfg(feature = "plots")]
    pub fn svg(&self) -> Result<String, ReportError> {
        let f = self.front;
        let (u1, u2) = self.units();
        let x: Vec<f64> = f.points.iter().map(|p| p.against).collect();
        let y: Vec<f64> = f.points.iter().map(|p| p.objective).collect();
        let knee = &f.points[f.knee];
        let chart = Chart {
            title: format!(
                "Pareto front: {} against {}",
                f.objective_name, f.against_name
            ),
            x_label: format!("{} ({u2})", f.against_name),
            y_label: format!("{} ({u1})", f.objective_name),
            series: vec![Series {
                label: format!("front, {} points", f.points.len()),
                x: &x,
                y: &y,
                colour: None,
                dots: true,
            }],
            markers: vec![
                Marker {
                    label: "baseline".into(),
                    x: f.baseline[1],
                    y: f.baseline[0],
                    legend: true,
                },
                Marker {
                    label: "knee".into(),
                    x: knee.against,
                    y: knee.objective,
                    legend: true,
                },
            ],
            limits: Vec::new(),
        };
        Ok(line_chart("pareto.svg", &chart)?)
    }

    /// The data files: `pareto.csv`, `pareto.json`.
    pub fn data_files(&self) -> Result<Vec<(String, Vec<u8>)>, ReportError> {
        let f = self.front;
        let mut numbers = vec![
            ("pareto baseline objective".to_string(), f.baseline[0]),
            ("pareto baseline measure".to_string(), f.baseline[1]),
        ];
        for (i, p) in f.points.iter().enumerate() {
            numbers.push((format!("front point {i} objective"), p.objective));
            numbers.push((format!("front point {i} measure"), p.against));
        }
        check_numbers("pareto.csv", &numbers)?;
        Ok(vec![
            ("pareto.csv".into(), self.csv()),
            ("pareto.json".into(), json("pareto.json", f)?),
        ])
    }

    fn lines(&self) -> Vec<String> {
        let f = self.front;
        let (u1, u2) = self.units();
        let first = &f.points[0];
        let last = &f.points[f.points.len() - 1];
        let knee = &f.points[f.knee];
        let converged = f
            .points
            .iter()
            .filter(|p| p.status == crate::optimise::Status::Converged)
            .count();
        vec![
            format!(
                "Pareto front ({} against {}, ε-constraint, {} points, {converged} converged):",
                f.objective_name,
                f.against_name,
                f.points.len()
            ),
            format!(
                "  baseline {} {u1}, {} {u2}",
                fixed(f.baseline[0], 6),
                fixed(f.baseline[1], 6)
            ),
            format!(
                "  best {}: {} {u1} at {} {u2}",
                f.objective_name,
                fixed(first.objective, 6),
                fixed(first.against, 6)
            ),
            format!(
                "  best {}: {} {u2} (single optimum {}), at {} {u1}",
                f.against_name,
                fixed(last.against, 6),
                fixed(f.against_optimum, 6),
                fixed(last.objective, 6)
            ),
            format!(
                "  knee (point {}): {} {u1} at {} {u2}",
                f.knee,
                fixed(knee.objective, 6),
                fixed(knee.against, 6)
            ),
        ]
    }

    /// Lines for stdout.
    pub fn text(&self) -> String {
        let mut s = String::new();
        for l in self.lines() {
            let _ = writeln!(s, "{l}");
        }
        s
    }

    /// The `summary.md` section.
    pub fn markdown(&self) -> String {
        let f = self.front;
        let (u1, u2) = self.units();
        let mut s = String::from("\n## Pareto front\n\n");
        for l in self.lines() {
            let _ = writeln!(s, "{}", l.trim_start());
        }
        let _ = writeln!(
            s,
            "\n| point | {} ({u1}) | {} ({u2}) | ε ({u2}) | status |\n|---:|---:|---:|---:|---|",
            f.objective_name, f.against_name
        );
        for (i, p) in f.points.iter().enumerate() {
            let _ = writeln!(
                s,
                "| {i}{} | {} | {} | {} | {} |",
                if i == f.knee { " (knee)" } else { "" },
                fixed(p.objective, 6),
                fixed(p.against, 6),
                p.epsilon.map(|e| fixed(e, 6)).unwrap_or_else(|| "-".into()),
                p.status
            );
        }
        let _ = writeln!(
            s,
            "\nEvery point is in pareto.csv with its variables; pareto.svg draws the front."
        );
        s
    }

    /// The report.html section.
    pub fn html(&self) -> String {
        let f = self.front;
        let (u1, u2) = self.units();
        let rows: Vec<Vec<String>> = f
            .points
            .iter()
            .enumerate()
            .map(|(i, p)| {
                vec![
                    format!("{i}{}", if i == f.knee { " (knee)" } else { "" }),
                    fixed(p.objective, 6),
                    fixed(p.against, 6),
                    p.epsilon.map(|e| fixed(e, 6)).unwrap_or_else(|| "-".into()),
                    p.status.name().to_string(),
                ]
            })
            .collect();
        let h1 = format!("{} ({u1})", f.objective_name);
        let h2 = format!("{} ({u2})", f.against_name);
        let he = format!("ε ({u2})");
        format!(
            "<pre>{}</pre>{}",
            esc(&self.lines().join("\n")),
            table(&["point", &h1, &h2, &he, "status"], &rows)
        )
    }
}

/// The unit as a column suffix: `deg`, `mm`, `deg_per_mm`.
fn unit_key(u: &str) -> String {
    u.replace('/', "_per_").replace('²', "2").replace('-', "1")
}
