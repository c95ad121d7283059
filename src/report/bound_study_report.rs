//! The files of `hpopt study`: the table of cases, the trade-off curve
//! (box half-width against the optimum), the subsets ranked, plots and
//! report.

use super::html::{esc, page, table};
use super::plots::{bar_chart, line_chart, Series};
use crate::optimise::Status;
use crate::study::{BoundStudy, CaseKind, CaseOutcome};
use serde_json::json;
use std::fmt::Write;

fn status_name(o: &CaseOutcome) -> String {
    match &o.status {
        Ok(s) => s.name().to_string(),
        Err(_) => "error".to_string(),
    }
}

fn improvement(o: &CaseOutcome) -> f64 {
    100.0 * (o.objective_baseline - o.objective_optimum) / o.objective_baseline
}

fn fmt(v: f64) -> String {
    format!("{v:.9}")
}

/// The bound study's results, ready to write.
pub struct BoundStudyReport<'a> {
    pub study: &'a BoundStudy,
    pub outcomes: &'a [CaseOutcome],
    pub wall_time_s: f64,
    pub threads: usize,
}

impl BoundStudyReport<'_> {
    fn boxes(&self) -> Vec<(f64, &CaseOutcome)> {
        self.outcomes
            .iter()
            .filter_map(|o| match o.kind {
                CaseKind::Box { half_width } => Some((half_width, o)),
                _ => None,
            })
            .collect()
    }

    /// Subset cases, best first: converged before the rest, then by optimum.
    pub fn ranked_subsets(&self) -> Vec<&CaseOutcome> {
        let mut v: Vec<&CaseOutcome> = self
            .outcomes
            .iter()
            .filter(|o| matches!(o.kind, CaseKind::Subset { .. }))
            .collect();
        v.sort_by(|a, b| {
            let ca = a.status == Ok(Status::Converged);
            let cb = b.status == Ok(Status::Converged);
            cb.cmp(&ca)
                .then(a.objective_optimum.total_cmp(&b.objective_optimum))
                .then(a.kind.label().cmp(&b.kind.label()))
        });
        v
    }

    pub fn cases_csv(&self) -> Vec<u8> {
        let mut w = csv::Writer::from_writer(Vec::new());
        let mut header: Vec<String> = [
            "case",
            "kind",
            "half_width_mm",
            "variables",
            "status",
            "objective_baseline",
            "objective_optimum",
            "improvement_pct",
        ]
        .map(String::from)
        .to_vec();
        header.extend(self.study.base.constraints.iter().map(|c| {
            format!(
                "{}_{}",
                c.metric.name(),
                c.metric.unit().replace('/', "_per_").replace('-', "ratio")
            )
        }));
        header.extend(
            [
                "active_bounds",
                "largest_move_mm",
                "iterations",
                "evaluations",
            ]
            .map(String::from),
        );
        let _ = w.write_record(&header);
        for (i, o) in self.outcomes.iter().enumerate() {
            let (kind, hw) = match &o.kind {
                CaseKind::Box { half_width } => ("box", fmt(*half_width)),
                CaseKind::Subset { .. } => ("subset", String::new()),
            };
            let mut rec = vec![
                (i + 1).to_string(),
                kind.to_string(),
                hw,
                o.variables
                    .iter()
                    .map(|c| c.to_string())
                    .collect::<Vec<_>>()
                    .join(" "),
                status_name(o),
                fmt(o.objective_baseline),
                fmt(o.objective_optimum),
                format!("{:.6}", improvement(o)),
            ];
            rec.extend(
                self.study
                    .base
                    .constraints
                    .iter()
                    .enumerate()
                    .map(|(k, _)| o.constraints.get(k).map(|v| fmt(*v)).unwrap_or_default()),
            );
            rec.extend([
                o.active_bounds.join(" "),
                fmt(o.largest_move),
                o.iterations.to_string(),
                o.evaluations.to_string(),
            ]);
            let _ = w.write_record(&rec);
        }
        w.into_inner().unwrap_or_default()
    }

    pub fn tradeoff_csv(&self) -> Vec<u8> {
        let mut w = csv::Writer::from_writer(Vec::new());
        let _ = w.write_record([
            "half_width_mm",
            "objective_optimum",
            "improvement_pct",
            "largest_move_mm",
            "status",
        ]);
        for (hw, o) in self.boxes() {
            let _ = w.write_record([
                fmt(hw),
                fmt(o.objective_optimum),
                format!("{:.6}", improvement(o)),
                fmt(o.largest_move),
                status_name(o),
            ]);
        }
        w.into_inner().unwrap_or_default()
    }

    pub fn subsets_csv(&self) -> Vec<u8> {
        let mut w = csv::Writer::from_writer(Vec::new());
        let _ = w.write_record([
            "rank",
            "variables",
            "size",
            "objective_optimum",
            "improvement_pct",
            "status",
        ]);
        for (r, o) in self.ranked_subsets().iter().enumerate() {
            let _ = w.write_record([
                (r + 1).to_string(),
                o.kind.label(),
                o.variables.len().to_string(),
                fmt(o.objective_optimum),
                format!("{:.6}", improvement(o)),
                status_name(o),
            ]);
        }
        w.into_inner().unwrap_or_default()
    }

    fn answer(&self) -> String {
        let mut s = String::new();
        let obj = &self.study.base.objective;
        let boxes = self.boxes();
        if let (Some((h0, first)), Some((h1, last))) = (boxes.first(), boxes.last()) {
            let _ = writeln!(
                s,
                "Trade-off: {} ({}) falls from {:.4} at baseline to {:.4} with ±{} mm ({:.1} %) and {:.4} with ±{} mm ({:.1} %).",
                obj.name(),
                obj.unit(),
                first.objective_baseline,
                first.objective_optimum,
                h0,
                improvement(first),
                last.objective_optimum,
                h1,
                improvement(last)
            );
        }
        let ranked = self.ranked_subsets();
        for size in 1..=ranked.iter().map(|o| o.variables.len()).max().unwrap_or(0) {
            if let Some(best) = ranked.iter().find(|o| o.variables.len() == size) {
                let _ = writeln!(
                    s,
                    "Best subset of {size}: {} gives {:.4} ({:.1} % better, {}).",
                    best.kind.label(),
                    best.objective_optimum,
                    improvement(best),
                    status_name(best)
                );
            }
        }
        s
    }

    pub fn summary_md(&self) -> String {
        let bs = self.study;
        let mut s = format!(
            "# hpopt bound study: {}\n\nBase study: {} (objective {}, {} constraints, solver {}). {} cases in {:.2} s (threads: {}).\n\n",
            bs.name,
            bs.base.name,
            bs.base.objective.name(),
            bs.base.constraints.len(),
            bs.base.solver.method.name(),
            self.outcomes.len(),
            self.wall_time_s,
            self.threads
        );
        s.push_str(&self.answer());
        s.push_str("\n## Trade-off (box half-width against optimum)\n\n| ± mm | optimum | improvement % | status |\n|---:|---:|---:|---|\n");
        for (hw, o) in self.boxes() {
            let _ = writeln!(
                s,
                "| {hw} | {:.6} | {:.2} | {} |",
                o.objective_optimum,
                improvement(o),
                status_name(o)
            );
        }
        s.push_str("\n## Subsets ranked\n\n| rank | variables | optimum | improvement % | status |\n|---:|---|---:|---:|---|\n");
        for (r, o) in self.ranked_subsets().iter().enumerate() {
            let _ = writeln!(
                s,
                "| {} | {} | {:.6} | {:.2} | {} |",
                r + 1,
                o.kind.label(),
                o.objective_optimum,
                improvement(o),
                status_name(o)
            );
        }
        let errors: Vec<String> = self
            .outcomes
            .iter()
            .filter_map(|o| {
                o.status
                    .as_ref()
                    .err()
                    .map(|e| format!("- {}: {e}", o.kind.label()))
            })
            .collect();
        if !errors.is_empty() {
            let _ = write!(
                s,
                "\n## Cases that could not run\n\n{}\n",
                errors.join("\n")
            );
        }
        s
    }

    pub fn summary_json(&self) -> serde_json::Value {
        json!({
            "name": self.study.name,
            "base_study": self.study.base.name,
            "objective": self.study.base.objective.name(),
            "cases": self.outcomes.len(),
            "threads": self.threads,
            "wall_time_s": self.wall_time_s,
            "tradeoff": self.boxes().iter().map(|(h, o)| json!({"half_width_mm": h, "optimum": o.objective_optimum, "status": status_name(o)})).collect::<Vec<_>>(),
            "subsets_ranked": self.ranked_subsets().iter().map(|o| json!({"variables": o.kind.label(), "optimum": o.objective_optimum, "status": status_name(o)})).collect::<Vec<_>>(),
        })
    }

    /// Every file: (name, contents).
    pub fn files(&self) -> Result<Vec<(String, Vec<u8>)>, String> {
        let mut files = vec![
            ("cases.csv".to_string(), self.cases_csv()),
            ("tradeoff.csv".to_string(), self.tradeoff_csv()),
            ("subsets_ranked.csv".to_string(), self.subsets_csv()),
            ("summary.md".to_string(), self.summary_md().into_bytes()),
            (
                "summary.json".to_string(),
                serde_json::to_string_pretty(&self.summary_json())
                    .unwrap_or_default()
                    .into_bytes(),
            ),
        ];
        let obj = &self.study.base.objective;
        let mut plots = Vec::new();
        let boxes = self.boxes();
        if !boxes.is_empty() {
            let x: Vec<f64> = boxes.iter().map(|(h, _)| *h).collect();
            let y: Vec<f64> = boxes.iter().map(|(_, o)| o.objective_optimum).collect();
            let svg = line_chart(
                "Trade-off: optimum against hard-point movement",
                "box half-width (± mm on every variable)",
                &format!("optimum {} ({})", obj.name(), obj.unit()),
                &[Series {
                    label: format!("optimum {}", obj.name()),
                    x: &x,
                    y: &y,
                }],
            )?;
            files.push(("tradeoff.svg".to_string(), svg.into_bytes()));
            plots.push("tradeoff.svg".to_string());
        }
        let ranked = self.ranked_subsets();
        if !ranked.is_empty() {
            let top: Vec<&&CaseOutcome> = ranked.iter().take(12).collect();
            let svg = bar_chart(
                "Subsets ranked by the improvement they allow",
                &format!("improvement of {} (%)", obj.name()),
                &top.iter().map(|o| o.kind.label()).collect::<Vec<_>>(),
                &top.iter().map(|o| improvement(o)).collect::<Vec<_>>(),
                "improvement %",
            )?;
            files.push(("subsets.svg".to_string(), svg.into_bytes()));
            plots.push("subsets.svg".to_string());
        }
        let trade: Vec<Vec<String>> = boxes
            .iter()
            .map(|(h, o)| {
                vec![
                    format!("{h}"),
                    format!("{:.6}", o.objective_optimum),
                    format!("{:.2}", improvement(o)),
                    status_name(o),
                ]
            })
            .collect();
        let subs: Vec<Vec<String>> = ranked
            .iter()
            .enumerate()
            .map(|(r, o)| {
                vec![
                    (r + 1).to_string(),
                    o.kind.label(),
                    format!("{:.6}", o.objective_optimum),
                    format!("{:.2}", improvement(o)),
                    status_name(o),
                ]
            })
            .collect();
        let sections = vec![
            (
                "Answer".to_string(),
                format!("<pre>{}</pre>", esc(&self.answer())),
            ),
            (
                "Trade-off".to_string(),
                table(&["± mm", "optimum", "improvement %", "status"], &trade),
            ),
            (
                "Subsets ranked".to_string(),
                table(
                    &["rank", "variables", "optimum", "improvement %", "status"],
                    &subs,
                ),
            ),
        ];
        files.push((
            "report.html".to_string(),
            page(
                &format!("hpopt bound study: {}", self.study.name),
                &sections,
                &plots,
            ),
        ));
        Ok(files)
    }
}
