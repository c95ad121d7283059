//! The files of `hpopt study`: the table of cases, the trade-off curve
//! (box half-width against the optimum), the subsets ranked, and the
//! typed summary they are rendered from.

use super::error::{json, ReportError};
use super::format::{csv, fixed};
use crate::analysis::bound_study::BoundStudyResult;
use crate::study::{Base, CaseKind};
use std::fmt::Write;

fn f9(v: f64) -> String {
    if v.is_finite() {
        fixed(v, 9)
    } else {
        String::new()
    }
}

impl BoundStudyResult {
    pub fn cases_csv(&self) -> Vec<u8> {
        let base = &self.study.base;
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
        let constraints = base.constraints();
        header.extend(constraints.iter().map(|(name, unit)| {
            format!(
                "{}_{}",
                name,
                unit.replace('/', "_per_")
                    .replace('-', "ratio")
                    .replace('%', "pct")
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
        // Names are space-separated, or "; "-separated throughout when one
        // has a space (an adjuster: `length of "toe link"`).
        let sep = if self
            .outcomes
            .iter()
            .flat_map(|o| &o.variables)
            .any(|v| v.contains(char::is_whitespace))
        {
            "; "
        } else {
            " "
        };
        csv(
            &header,
            self.outcomes.iter().map(|o| {
                let (kind, hw) = match &o.kind {
                    CaseKind::Box { half_width } => ("box", f9(*half_width)),
                    CaseKind::Subset { .. } => ("subset", String::new()),
                };
                let mut rec = vec![
                    (o.index + 1).to_string(),
                    kind.to_string(),
                    hw,
                    o.variables.join(sep),
                    o.status.name().to_string(),
                    f9(o.objective_baseline),
                    f9(o.objective_optimum),
                    if self.improvement(o).is_finite() {
                        fixed(self.improvement(o), 6)
                    } else {
                        String::new()
                    },
                ];
                rec.extend(
                    (0..constraints.len())
                        .map(|k| o.constraints.get(k).map(|v| f9(*v)).unwrap_or_default()),
                );
                rec.extend([
                    o.active_bounds.join(sep),
                    f9(o.largest_move),
                    o.iterations.to_string(),
                    o.evaluations.to_string(),
                ]);
                rec
            }),
        )
    }

    pub fn tradeoff_csv(&self) -> Vec<u8> {
        csv(
            &[
                "half_width_mm",
                "objective_optimum",
                "improvement_pct",
                "largest_move_mm",
                "status",
            ]
            .map(String::from),
            self.boxes().iter().map(|(hw, o)| {
                vec![
                    f9(*hw),
                    f9(o.objective_optimum),
                    fixed(self.improvement(o), 6),
                    f9(o.largest_move),
                    o.status.name().to_string(),
                ]
            }),
        )
    }

    pub fn subsets_csv(&self) -> Vec<u8> {
        csv(
            &[
                "rank",
                "variables",
                "size",
                "objective_optimum",
                "improvement_pct",
                "status",
            ]
            .map(String::from),
            self.ranked_subsets().iter().enumerate().map(|(r, o)| {
                vec![
                    (r + 1).to_string(),
                    o.label.clone(),
                    o.variables.len().to_string(),
                    f9(o.objective_optimum),
                    fixed(self.improvement(o), 6),
                    o.status.name().to_string(),
                ]
            }),
        )
    }

    /// The answer in words.
    pub fn answer(&self) -> String {
        let s = &self.summary;
        let mut t = String::new();
        if let (Some(first), Some(last)) = (s.tradeoff.first(), s.tradeoff.last()) {
            let _ = writeln!(
                t,
                "Trade-off: {} ({}) {} from {:.4} at baseline to {:.4} with ±{} mm ({:.1} %) and {:.4} with ±{} mm ({:.1} %).",
                s.objective, s.unit, if s.maximised { "rises" } else { "falls" }, s.baseline, first.optimum, first.half_width_mm, first.improvement_pct, last.optimum, last.half_width_mm, last.improvement_pct
            );
        }
        let max = s.subsets_ranked.iter().map(|r| r.size).max().unwrap_or(0);
        for size in 1..=max {
            if let Some(best) = s.subsets_ranked.iter().find(|r| r.size == size) {
                let _ = writeln!(
                    t,
                    "Best subset of {size}: {} gives {:.4} ({:.1} % better, {}).",
                    best.variables, best.optimum, best.improvement_pct, best.status
                );
            }
        }
        let _ = writeln!(t, "{} of {} cases converged.", s.converged, s.cases);
        t
    }

    pub fn markdown(&self) -> String {
        let s = &self.summary;
        let base = &self.study.base;
        let sweep = match base.sweep() {
            Some(w) => format!(
                "sweep {:+.1} to {:+.1} mm in {} steps",
                w.min, w.max, w.steps
            ),
            None => "no kinematic sweep: only rates move".to_string(),
        };
        let kind = match base {
            Base::Kinematic(_) => "Base study",
            Base::Kc(_) => "Base K&C study",
        };
        let mut t = format!(
            "# hpopt bound study: {}\n\n{kind}: {} (objective {}{}, {} constraints, solver {}; {sweep}). {} cases.\n\n",
            s.name,
            s.base_study,
            s.objective,
            if s.maximised { ", maximised" } else { "" },
            base.constraints().len(),
            base.method_name(),
            s.cases
        );
        t.push_str(&self.answer());
        t.push_str("\n## Trade-off (box half-width against optimum)\n\n| ± mm | optimum | improvement % | status |\n|---:|---:|---:|---|\n");
        for p in &s.tradeoff {
            let _ = writeln!(
                t,
                "| {} | {:.6} | {:.2} | {} |",
                p.half_width_mm, p.optimum, p.improvement_pct, p.status
            );
        }
        t.push_str("\n## Subsets ranked\n\n| rank | variables | optimum | improvement % | status |\n|---:|---|---:|---:|---|\n");
        for r in &s.subsets_ranked {
            let _ = writeln!(
                t,
                "| {} | {} | {:.6} | {:.2} | {} |",
                r.rank, r.variables, r.optimum, r.improvement_pct, r.status
            );
        }
        if !s.failed.is_empty() {
            t.push_str("\n## Cases that could not run\n\n");
            for f in &s.failed {
                let _ = writeln!(t, "- {}: {}", f.case, f.error);
            }
        }
        t
    }

    /// Every data file (no plots).
    pub fn data_files(&self) -> Result<Vec<(String, Vec<u8>)>, ReportError> {
        Ok(vec![
            ("cases.csv".to_string(), self.cases_csv()),
            ("tradeoff.csv".to_string(), self.tradeoff_csv()),
            ("subsets_ranked.csv".to_string(), self.subsets_csv()),
            ("summary.md".to_string(), self.markdown().into_bytes()),
            (
                "summary.json".to_string(),
                json("summary.json", &self.summary)?,
            ),
        ])
    }
}
