//! The files of `hpopt run` and `hpopt relocate`: `summary.json` (the
//! [`RunOutcome`] serialised), `summary.md`, `joints.csv`, `curves.csv`,
//! the resolved study and the baseline and candidate geometries.

use super::error::{json, ReportError};
use super::format::{check_numbers, check_rows, csv, fixed};
use crate::analysis::run::RunResult;
use crate::config::write::{geometry_to_raw, study_to_raw, toml_text};
use crate::metrics::Metric;
use crate::optimise::outcome::RunOutcome;
use std::fmt::Write;

impl RunResult {
    /// The front's report, if there is a front.
    pub fn pareto(&self) -> Option<super::pareto_report::ParetoData<'_>> {
        self.pareto
            .as_ref()
            .map(|front| super::pareto_report::ParetoData {
                study: &self.study,
                front,
            })
    }
}

/// The metrics of `curves.csv`.
pub fn curve_metrics(d: &RunResult) -> Vec<Metric> {
    let mut v = vec![
        Metric::Camber,
        Metric::Toe,
        Metric::RollCentreHeight,
        Metric::MotionRatio,
        Metric::WheelCentreX,
        Metric::WheelCentreY,
        Metric::WheelCentreZ,
        Metric::ContactPointX,
        Metric::ContactPointY,
        Metric::ContactPointZ,
        Metric::CamberGain,
        Metric::BumpSteer,
        Metric::HalfTrackChange,
        Metric::Caster,
        Metric::KingpinInclination,
        Metric::MechanicalTrail,
        Metric::ScrubRadius,
        Metric::KingpinOffset,
        Metric::VirtualCaster,
        Metric::VirtualKingpinInclination,
        Metric::VirtualMechanicalTrail,
        Metric::VirtualScrubRadius,
        Metric::VirtualKingpinOffset,
        Metric::AntiDive,
        Metric::AntiLift,
        Metric::AntiSquat,
        Metric::WheelRate,
    ];
    for m in d.study.metrics() {
        if let Some(m) = m.metric() {
            if !v.contains(&m) {
                v.push(m);
            }
        }
    }
    v.retain(|m| m.available(&d.study.geometry));
    v
}

/// A verdict cell: `✔ satisfied` or `✘ violated by 0.0123 mm`.
pub fn verdict(c: &crate::optimise::outcome::ConstraintOutcome) -> String {
    verdict_of(c.satisfied, c.active, c.violation, c.unit)
}

/// The verdict cell of any constraint.
pub fn verdict_of(satisfied: bool, active: bool, violation: f64, unit: &str) -> String {
    if satisfied {
        if active {
            "✔ satisfied (active)".to_string()
        } else {
            "✔ satisfied".to_string()
        }
    } else {
        format!("✘ violated by {} {}", fixed(violation, 6), unit)
    }
}

/// How a variable ended: `at upper bound`, or for a relocation `moved by +5.000 mm`.
pub fn variable_note(o: &RunOutcome, v: &crate::optimise::outcome::VariableOutcome) -> String {
    use crate::optimise::outcome::Bound;
    if o.result.is_none() {
        return format!("moved by {:+.3} mm", v.candidate - v.baseline);
    }
    match v.at_bound {
        Some(Bound::Lower) => "at lower bound".into(),
        Some(Bound::Upper) => "at upper bound".into(),
        None => String::new(),
    }
}

impl RunResult {
    /// The headline lines (terminal and reports).
    pub fn headline(&self) -> String {
        let o = &self.outcome;
        let mut s = String::new();
        let kind = if o.result.is_some() {
            "optimisation"
        } else {
            "relocation"
        };
        let _ = writeln!(
            s,
            "{kind} {}: {}",
            o.study,
            match o.status() {
                Some(st) => format!(
                    "status {st} — {}",
                    o.result.as_ref().map_or(st.meaning(), |r| r.meaning())
                ),
                None => "evaluated (no optimisation)".to_string(),
            }
        );
        let _ = writeln!(
            s,
            "sweep: {:+.1} to {:+.1} mm in {} steps (the RMS and range are taken over these steps)",
            o.sweep.0, o.sweep.1, o.sweep.2
        );
        let ob = &o.objective;
        let _ = writeln!(
            s,
            "objective {} ({}): baseline {:.6} -> {} {:.6} ({:+.1} %)",
            ob.metric,
            ob.unit,
            ob.baseline,
            o.label,
            ob.candidate,
            100.0 * (ob.candidate - ob.baseline) / ob.baseline
        );
        if !o.constraints.is_empty() {
            let bad = o.constraints.iter().filter(|c| !c.satisfied).count();
            let _ = writeln!(
                s,
                "constraints: {}",
                if bad == 0 {
                    "all satisfied".to_string()
                } else {
                    format!("{bad} of {} VIOLATED", o.constraints.len())
                }
            );
        }
        s
    }

    /// The summary `hpopt run` prints.
    pub fn text(&self) -> String {
        let o = &self.outcome;
        let mut s = self.headline();
        for v in &o.variables {
            let note = variable_note(o, v);
            let _ = writeln!(
                s,
                "  {:<14} {:>10.3} -> {:>10.3} ({}{:+.3} mm){}",
                v.coordinate,
                v.baseline,
                v.candidate,
                if o.result.is_none() { "moved by " } else { "" },
                v.candidate - v.baseline,
                if note.is_empty() || o.result.is_none() {
                    String::new()
                } else {
                    format!(", {note}")
                }
            );
        }
        for a in &o.adjusters {
            let _ = writeln!(
                s,
                "  adjuster {} ({}) {:+.3} mm{}",
                a.name,
                a.kind,
                a.amount_mm,
                match (a.baseline_length_mm, a.candidate_length_mm) {
                    (Some(b), Some(c)) =>
                        format!(": {b:.3} -> {c:.3} mm long (point moves included)"),
                    _ => String::new(),
                }
            );
        }
        let moved = o
            .joints
            .iter()
            .filter(|j| {
                !o.variables
                    .iter()
                    .any(|v| v.coordinate.starts_with(&format!("{}.", j.point)))
            })
            .count();
        if moved > 0 {
            let _ = writeln!(
                s,
                "  {moved} more point(s) moved by the adjusters (joints.csv)"
            );
        }
        for c in &o.constraints {
            let _ = writeln!(
                s,
                "  {:<28} {:>12.4} -> {:>12.4} {:<6} [{}, {}] {}",
                c.metric,
                c.baseline,
                c.candidate,
                c.unit,
                c.min.map(|v| format!("{v}")).unwrap_or_else(|| "-".into()),
                c.max.map(|v| format!("{v}")).unwrap_or_else(|| "-".into()),
                verdict(c)
            );
        }
        for m in &o.metrics {
            let _ = writeln!(
                s,
                "  {:<28} {:>12.4} -> {:>12.4} {}{}",
                m.name,
                m.baseline,
                m.candidate,
                m.unit,
                if m.notable { "   << large change" } else { "" }
            );
        }
        if let Some(r) = &o.result {
            let _ = writeln!(
                s,
                "{} iterations, {} evaluations, {:.3} s, KKT {:.2e}, violation {:.2e} (of the reported point: {})",
                r.iterations,
                r.evaluations,
                r.wall_time_s,
                r.kkt,
                r.max_violation,
                r.reported.phrase()
            );
            if let Some(t) = &r.ties {
                let _ = writeln!(s, "{}", ties_text(t));
            }
        }
        if let Some(p) = self.pareto() {
            s.push_str(&p.text());
        }
        s
    }

    /// `summary.md`.
    pub fn markdown(&self) -> String {
        let o = &self.outcome;
        let st = &self.study;
        let mut s = String::new();
        let _ = writeln!(
            s,
            "# hpopt {}: {}\n",
            if o.result.is_some() {
                "optimisation"
            } else {
                "relocation"
            },
            o.study
        );
        let _ = writeln!(
            s,
            "Geometry: {} ({} {} corner, frame {}). Units mm, deg, N. Sweep {:+.1} to {:+.1} mm in {} steps (RMS and range measures depend on these steps). {}\n",
            o.geometry, o.family, o.side, o.frame, o.sweep.0, o.sweep.1, o.sweep.2,
            if o.adjusters.is_empty() {
                "The design pose is kept: moving hard points keeps static camber and toe; link lengths follow."
            } else {
                "The adjusters are set first, the design pose solved again (static camber and toe follow them); the hard-point moves are then made on the adjusted corner, keeping its pose; link lengths follow."
            }
        );
        match &o.result {
            Some(r) => {
                let _ = writeln!(
                    s,
                    "Status: **{}** — {}. Solver {} ({}), {} iterations, {} outer, {} evaluations; KKT measure {:.2e} and largest violation {:.2e} at the reported point: {}.\n",
                    r.status,
                    r.meaning(),
                    o.solver.as_ref().map(|(m, _)| m.name()).unwrap_or(""),
                    o.solver.as_ref().map(|(_, w)| w.as_str()).unwrap_or(""),
                    r.iterations,
                    r.outer_iterations,
                    r.evaluations,
                    r.kkt,
                    r.max_violation,
                    r.reported.phrase()
                );
                if let Some(t) = &r.ties {
                    let _ = writeln!(s, "{}\n", ties_text(t));
                }
            }
            None => {
                let _ = writeln!(s, "Hand relocation, evaluated (no optimisation).\n");
            }
        }
        let ob = &o.objective;
        let _ = writeln!(
            s,
            "Objective {} ({}): baseline {:.6}, {} {:.6} ({:+.1} %).\n",
            ob.metric,
            ob.unit,
            ob.baseline,
            o.label,
            ob.candidate,
            100.0 * (ob.candidate - ob.baseline) / ob.baseline
        );
        let _ = writeln!(s, "## Variables (mm)\n\n| coordinate | baseline | {} | change | bounds | note |\n|---|---:|---:|---:|---|---|", o.label);
        for v in &o.variables {
            let _ = writeln!(
                s,
                "| {} | {:.3} | {:.3} | {:+.3} | [{:.3}, {:.3}] | {} |",
                v.coordinate,
                v.baseline,
                v.candidate,
                v.candidate - v.baseline,
                v.lower,
                v.upper,
                variable_note(o, v)
            );
        }
        if !o.adjusters.is_empty() {
            let _ = writeln!(s, "\n## Adjusters (the design pose solved again, every moving point re-placed)\n\n| adjuster | kind | amount (mm) | length before (mm) | length after, point moves included (mm) |\n|---|---|---:|---:|---:|");
            for a in &o.adjusters {
                let l = |v: Option<f64>| v.map(|v| format!("{v:.3}")).unwrap_or_else(|| "-".into());
                let _ = writeln!(
                    s,
                    "| {} | {} | {:+.3} | {} | {} |",
                    a.name,
                    a.kind,
                    a.amount_mm,
                    l(a.baseline_length_mm),
                    l(a.candidate_length_mm)
                );
            }
        }
        if !o.constraints.is_empty() {
            let _ = writeln!(s, "\n## Constraints\n\n| metric | baseline | {} | min | max | verdict |\n|---|---:|---:|---:|---:|---|", o.label);
            for c in &o.constraints {
                let lim = |v: Option<f64>| v.map(|v| format!("{v}")).unwrap_or_else(|| "-".into());
                let _ = writeln!(
                    s,
                    "| {} ({}) | {:.4} | {:.4} | {} | {} | {} |",
                    c.metric,
                    c.unit,
                    c.baseline,
                    c.candidate,
                    lim(c.min),
                    lim(c.max),
                    verdict(c)
                );
            }
        }
        let _ = writeln!(s, "\n## Kinematic metrics\n\nEvery metric the layout gives, at design unless named a range, RMS or gain; **bold** marks a large change (more than a tenth of the larger of the baseline and the unit's scale: 1 deg, 10 mm, 10 %, 0.1, 0.01 deg/mm, 1 N/mm).\n\n| metric | unit | baseline | {} | change |\n|---|---|---:|---:|---:|", o.label);
        for m in &o.metrics {
            let change = format!("{:+.4}", m.candidate - m.baseline);
            let _ = writeln!(
                s,
                "| {} | {} | {:.4} | {:.4} | {} |",
                m.name,
                m.unit,
                m.baseline,
                m.candidate,
                if m.notable {
                    format!("**{change}**")
                } else {
                    change
                }
            );
        }
        let _ = writeln!(
            s,
            "\nThe {} geometry is `{}_geometry.toml` (sweep it, study it, or export it).",
            o.label, o.label
        );
        if let Some(r) = &o.result {
            if !r.log.is_empty() {
                let _ = writeln!(s, "\n## Log\n");
                for l in &r.log {
                    let _ = writeln!(s, "- {l}");
                }
            }
        }
        let _ = st;
        s
    }

    /// Every moved point: baseline and candidate xyz, delta.
    pub fn joints_csv(&self) -> Vec<u8> {
        let l = self.outcome.label;
        let header: Vec<String> = [
            "joint".to_string(),
            "baseline_x_mm".into(),
            "baseline_y_mm".into(),
            "baseline_z_mm".into(),
            format!("{l}_x_mm"),
            format!("{l}_y_mm"),
            format!("{l}_z_mm"),
            "delta_x_mm".into(),
            "delta_y_mm".into(),
            "delta_z_mm".into(),
        ]
        .to_vec();
        csv(
            &header,
            self.outcome.joints.iter().map(|j| {
                let mut rec = vec![j.point.clone()];
                let (b, o) = (j.baseline, j.candidate);
                rec.extend(
                    [
                        b[0],
                        b[1],
                        b[2],
                        o[0],
                        o[1],
                        o[2],
                        o[0] - b[0],
                        o[1] - b[1],
                        o[2] - b[2],
                    ]
                    .iter()
                    .map(|v| fixed(*v, 6)),
                );
                rec
            }),
        )
    }

    /// Baseline and candidate curves against travel.
    pub fn curves_csv(&self) -> Vec<u8> {
        let cols = curve_metrics(self);
        let mut header = vec!["travel_mm".to_string()];
        for c in &cols {
            header.push(format!("baseline_{}", c.header()));
            header.push(format!("{}_{}", self.outcome.label, c.header()));
        }
        csv(
            &header,
            self.baseline
                .rows
                .iter()
                .zip(&self.candidate.rows)
                .map(|(b, o)| {
                    let mut rec = vec![fixed(b[Metric::Travel], 6)];
                    for c in &cols {
                        rec.push(fixed(b[*c], 9));
                        rec.push(fixed(o[*c], 9));
                    }
                    rec
                }),
        )
    }

    /// Every data file (no plots): (name, contents).
    pub fn data_files(&self) -> Result<Vec<(String, Vec<u8>)>, ReportError> {
        let st = &self.study;
        let o = &self.outcome;
        check_numbers("summary.json", &o.numbers())?;
        let cols = curve_metrics(self);
        check_rows("curves.csv (baseline)", &cols, &self.baseline.rows)?;
        check_rows(
            &format!("curves.csv ({})", o.label),
            &cols,
            &self.candidate.rows,
        )?;
        let toml_err = |file: &str| {
            let file = file.to_string();
            move |e: toml::ser::Error| ReportError::Toml {
                file: file.clone(),
                message: e.to_string(),
            }
        };
        let study_toml = toml_text(
            &study_to_raw(st, "geometry.toml"),
            "The resolved study (every default filled in); repeat with: hpopt run <this file> --out <dir>",
        )
        .map_err(toml_err("study.toml"))?;
        let base_geo = toml_text(
            &geometry_to_raw(&st.geometry, &st.sweep, self.rack.as_ref(), None),
            "Baseline geometry of the study, as hpopt read it (every point by name).",
        )
        .map_err(toml_err("geometry.toml"))?;
        let cand_geo = toml_text(
            &geometry_to_raw(
                &self.candidate.geometry,
                &st.sweep,
                self.rack.as_ref(),
                None,
            ),
            &format!(
                "The {} geometry of study {} (written by hpopt).",
                o.label, st.name
            ),
        )
        .map_err(toml_err("candidate geometry"))?;
        let mut md = self.markdown();
        let mut pareto_files = Vec::new();
        if let Some(p) = self.pareto() {
            md.push_str(&p.markdown());
            pareto_files = p.data_files()?;
        }
        let mut files = vec![
            ("summary.json".into(), json("summary.json", o)?),
            ("summary.md".into(), md.into_bytes()),
            ("joints.csv".into(), self.joints_csv()),
            ("curves.csv".into(), self.curves_csv()),
            ("study.toml".into(), study_toml.into_bytes()),
            ("geometry.toml".into(), base_geo.into_bytes()),
            (format!("{}_geometry.toml", o.label), cand_geo.into_bytes()),
        ];
        // A relocation by adjusters alone has no variables: no study to repeat.
        if st.variables.is_empty() {
            files.retain(|(n, _)| n != "study.toml");
        }
        files.extend(pareto_files);
        if let crate::optimise::measures::StudyMetric::Robust(r) = &st.objective.metric {
            files.push((
                crate::config::write::ROBUST_TOLERANCES_FILE.into(),
                r.text.clone().into_bytes(),
            ));
        }
        Ok(files)
    }
}

/// A range objective's ties, in words.
fn ties_text(t: &crate::optimise::Ties) -> String {
    format!(
        "range objective at the reported point: {} of {} steps tie with its maximum and {} with its minimum (within {:e})",
        t.at_max,
        t.steps,
        t.at_min,
        crate::optimise::TIE
    )
}
