//! The files of `hpopt run` on a K&C study: `summary.json` (the
//! [`KcStudyOutcome`] serialised), `summary.md`, `compliances.csv` (every
//! K&C output in both rigs, baseline and optimum), and four files to
//! repeat it: the baseline and optimum geometries and K&C files (every
//! bushing written out at its rates; `hpopt kc optimum_kc.toml` gives the
//! optimum's K&C sequence), and the study itself over the baseline's.

use super::error::{json, ReportError};
use super::format::{check_numbers, csv};
use crate::analysis::kc_study::{file_rates, ConstraintChange, KcStudyOutcome, KcStudyResult};
use crate::compliance::{
    BushingAt, BushingFrame, BushingSpec, ComplianceSpec, CurveSpec, BUSHING_AXES,
};
use crate::config::write::{geometry_to_raw, toml_text};
use crate::config::{coupling_scale, RawBushing, RawCoupling, RawKcFile, RawLinkRate};
use crate::geometry::Geometry;
use crate::optimise::outcome::Bound;
use std::fmt::Write;

fn verdict(c: &ConstraintChange) -> String {
    super::run_report::verdict_of(c.satisfied, c.active, c.violation, c.unit)
}

fn bound(b: Option<Bound>) -> &'static str {
    match b {
        Some(Bound::Lower) => "at lower bound",
        Some(Bound::Upper) => "at upper bound",
        None => "",
    }
}

fn lim(v: Option<f64>) -> String {
    v.map(|v| format!("{v}")).unwrap_or_else(|| "-".into())
}

impl KcStudyOutcome {
    /// The lines `hpopt run` prints.
    pub fn text(&self) -> String {
        let mut s = String::new();
        let _ = writeln!(
            s,
            "K&C optimisation {}: status {} — {}",
            self.study, self.status, self.status_meaning
        );
        let ob = &self.objective;
        let _ = writeln!(
            s,
            "objective {} ({}): baseline {:.6} -> optimum {:.6} (change {:+.6})",
            ob.name,
            ob.unit,
            ob.baseline,
            ob.optimum,
            ob.optimum - ob.baseline
        );
        for v in &self.variables {
            let rate = match (v.rate, v.rate_unit) {
                (Some([b, o]), Some(u)) => format!(" (rate {b:.4} -> {o:.4} {u})"),
                _ => String::new(),
            };
            let _ = writeln!(
                s,
                "  {:<34} {:>10.4} -> {:>10.4} {:<6}{}{}",
                v.name,
                v.baseline,
                v.optimum,
                v.unit,
                rate,
                match bound(v.at_bound) {
                    "" => String::new(),
                    b => format!(", {b}"),
                }
            );
        }
        for c in &self.constraints {
            let _ = writeln!(
                s,
                "  {:<34} {:>12.5} -> {:>12.5} {:<8} [{}, {}] {}",
                c.name,
                c.baseline,
                c.optimum,
                c.unit,
                lim(c.min),
                lim(c.max),
                verdict(c)
            );
        }
        let _ = writeln!(
            s,
            "side effects (every K&C output, every kinematic summary metric):"
        );
        for m in self.compliances.iter().chain(&self.metrics) {
            let _ = writeln!(
                s,
                "  {:<34} {:>12.5} -> {:>12.5} {}{}",
                m.name,
                m.baseline,
                m.optimum,
                m.unit,
                if m.notable_change {
                    "   << large change"
                } else {
                    ""
                }
            );
        }
        let r = &self.optimiser;
        let _ = writeln!(
            s,
            "{} iterations, {} evaluations, {:.3} s, KKT {:.2e}, violation {:.2e} (of the reported point: {})",
            r.iterations, r.evaluations, r.wall_time_s, r.kkt, r.max_violation, r.reported.phrase()
        );
        s
    }

    /// `summary.md`.
    pub fn markdown(&self) -> String {
        let mut s = String::new();
        let _ = writeln!(s, "# hpopt K&C optimisation: {}\n", self.study);
        let _ = writeln!(
            s,
            "Geometry: {} (frame {}), K&C file `{}`. Units mm, deg, N; K&C outputs as in `hpopt kc` (ISO 8855: toe + toe-in, camber + top outboard). Bushing law: {}.\n",
            self.geometry, self.frame, self.kc_file, self.law
        );
        if let Some((a, b, n)) = self.sweep {
            let _ = writeln!(s, "Kinematic sweep {a:+.1} to {b:+.1} mm in {n} steps.\n");
        }
        let r = &self.optimiser;
        let _ = writeln!(
            s,
            "Status: **{}** — {}. Solver {} ({}), {} iterations, {} outer, {} evaluations; KKT measure {:.2e} and largest violation {:.2e} at the reported point: {}.\n",
            self.status, self.status_meaning, self.method, self.method_chosen, r.iterations,
            r.outer_iterations, r.evaluations, r.kkt, r.max_violation, r.reported.phrase()
        );
        let ob = &self.objective;
        let _ = writeln!(
            s,
            "Objective {} ({}): baseline {:.6}, optimum {:.6} (change {:+.6}).\n",
            ob.name,
            ob.unit,
            ob.baseline,
            ob.optimum,
            ob.optimum - ob.baseline
        );
        let _ = writeln!(s, "## Variables\n\nPoints in mm; bushing rates as a factor on the baseline rate, the rate beside it.\n\n| variable | unit | baseline | optimum | bounds | rate baseline → optimum | note |\n|---|---|---:|---:|---|---|---|");
        for v in &self.variables {
            let rate = match (v.rate, v.rate_unit) {
                (Some([b, o]), Some(u)) => format!("{b:.4} → {o:.4} {u}"),
                _ => String::new(),
            };
            let _ = writeln!(
                s,
                "| {} | {} | {:.4} | {:.4} | [{:.4}, {:.4}] | {} | {} |",
                v.name,
                v.unit,
                v.baseline,
                v.optimum,
                v.lower,
                v.upper,
                rate,
                bound(v.at_bound)
            );
        }
        if !self.constraints.is_empty() {
            let _ = writeln!(s, "\n## Constraints\n\n| constraint | kind | baseline | optimum | min | max | verdict |\n|---|---|---:|---:|---:|---:|---|");
            for c in &self.constraints {
                let _ = writeln!(
                    s,
                    "| {} ({}) | {} | {:.5} | {:.5} | {} | {} | {} |",
                    c.name,
                    c.unit,
                    c.kind,
                    c.baseline,
                    c.optimum,
                    lim(c.min),
                    lim(c.max),
                    verdict(c)
                );
            }
        }
        let _ = writeln!(s, "\n## Side effects\n\nEvery K&C output in both rigs and every kinematic summary metric; **bold** marks a large change (more than a tenth of the larger of the baseline and the unit's scale).\n\n| quantity | unit | baseline | optimum | change |\n|---|---|---:|---:|---:|");
        for m in self.compliances.iter().chain(&self.metrics) {
            let change = format!("{:+.5}", m.optimum - m.baseline);
            let _ = writeln!(
                s,
                "| {} | {} | {:.5} | {:.5} | {} |",
                m.name,
                m.unit,
                m.baseline,
                m.optimum,
                if m.notable_change {
                    format!("**{change}**")
                } else {
                    change
                }
            );
        }
        let _ = writeln!(s, "\nThe optimum is `optimum_geometry.toml` with `optimum_kc.toml` (its bushings at the optimum rates): `hpopt kc optimum_kc.toml` runs its K&C sequence.");
        if !r.log.is_empty() {
            let _ = writeln!(s, "\n## Log\n");
            for l in &r.log {
                let _ = writeln!(s, "- {l}");
            }
        }
        s
    }
}

/// The raw K&C file of `spec` over `geometry` (a file beside it), with the
/// rig and tyre of `like`: every bushing written out, none from Chrono.
fn kc_file(like: &RawKcFile, name: String, geometry: &str, spec: &ComplianceSpec) -> RawKcFile {
    let mut raw = like.clone();
    raw.name = name;
    raw.geometry = geometry.to_string();
    raw.kc.bushings_from = None;
    raw.bushings = spec
        .bushings
        .iter()
        .map(|b| {
            let (t, r) = file_rates(b);
            let (frame, z, y) = match &b.frame {
                BushingFrame::Chrono => (Some("chrono".to_string()), None, None),
                BushingFrame::Axes { z, y } => (
                    Some("axes".to_string()),
                    Some(vec![z.x, z.y, z.z]),
                    Some(vec![y.x, y.y, y.z]),
                ),
            };
            RawBushing {
                arm: b.arm.clone(),
                at: match &b.at {
                    BushingAt::Midpoint => "midpoint".into(),
                    BushingAt::Pivot(p) => p.clone(),
                },
                frame,
                z,
                y,
                translational: t.to_vec(),
                rotational: r.to_vec(),
                coupling: b
                    .coupling
                    .iter()
                    .map(|c| RawCoupling {
                        axes: c.axes.map(|a| BUSHING_AXES[a].to_string()).to_vec(),
                        rate: c.rate / coupling_scale(c.axes),
                    })
                    .collect(),
                curves: b.curves.iter().map(|c| file_curve(b, c)).collect(),
            }
        })
        .collect();
    raw.compliant_links = spec
        .links
        .iter()
        .map(|l| RawLinkRate {
            link: l.link.clone(),
            rate: l.rate,
        })
        .collect();
    raw
}

/// A bushing axis's curve in the K&C file's units (mm, N; deg, N·m), its
/// forces scaled to the axis's rate now (so the file's check, rate = the
/// curve's slope at design, holds for the written file).
fn file_curve(b: &BushingSpec, c: &CurveSpec) -> (String, Vec<Vec<f64>>) {
    let rate = if c.axis < 3 {
        b.translational[c.axis]
    } else {
        b.rotational[c.axis - 3]
    };
    let slope = crate::compliance::curve::check(&c.points).unwrap_or(rate);
    let (dx, df) = crate::config::curve_scale(c.axis);
    let points = c
        .points
        .iter()
        .map(|p| vec![p[0] / dx, p[1] * rate / slope / df])
        .collect();
    (BUSHING_AXES[c.axis].to_string(), points)
}

impl KcStudyResult {
    /// The lines `hpopt run` prints.
    pub fn text(&self) -> String {
        self.outcome.text()
    }

    /// Every file: (name, contents).
    pub fn data_files(&self) -> Result<Vec<(String, Vec<u8>)>, ReportError> {
        let o = &self.outcome;
        check_numbers("summary.json", &o.numbers())?;
        let toml = |file: &str, v: Result<String, toml::ser::Error>| {
            v.map(String::into_bytes).map_err(|e| ReportError::Toml {
                file: file.to_string(),
                message: e.to_string(),
            })
        };
        let kcf = &self.inputs.kc;
        let sweep = self
            .study
            .kinematic
            .as_ref()
            .map_or(kcf.geometry.sweep, |s| s.sweep);
        let geo = |g: &Geometry, what: &str| {
            toml_text(
                &geometry_to_raw(g, &sweep, kcf.geometry.rack.as_ref(), None),
                &format!(
                    "The {what} geometry of K&C study {} (written by hpopt).",
                    o.study
                ),
            )
        };
        let like = &kcf.file.raw;
        let base_kc = kc_file(
            like,
            format!("{}_baseline", o.study),
            "geometry.toml",
            &self.study.spec,
        );
        let opt_kc = kc_file(
            like,
            format!("{}_optimum", o.study),
            "optimum_geometry.toml",
            &self.optimum_spec,
        );
        let mut study = self.inputs.file.raw.clone();
        study.kc = "kc.toml".into();
        let header = ["quantity", "unit", "baseline", "optimum"].map(String::from);
        let rows = o.compliances.iter().map(|c| {
            vec![
                c.name.clone(),
                c.unit.to_string(),
                format!("{:.9e}", c.baseline),
                format!("{:.9e}", c.optimum),
            ]
        });
        Ok(vec![
            ("summary.json".into(), json("summary.json", o)?),
            ("summary.md".into(), o.markdown().into_bytes()),
            ("compliances.csv".into(), csv(&header, rows)),
            (
                "geometry.toml".into(),
                toml("geometry.toml", geo(&self.study.geometry, "baseline"))?,
            ),
            (
                "optimum_geometry.toml".into(),
                toml("optimum_geometry.toml", geo(&self.run.optimum.geometry, "optimum"))?,
            ),
            (
                "kc.toml".into(),
                toml("kc.toml", toml_text(&base_kc, "The baseline's K&C file (every bushing written out); hpopt kc <this file> --out <dir>"))?,
            ),
            (
                "optimum_kc.toml".into(),
                toml("optimum_kc.toml", toml_text(&opt_kc, "The optimum's K&C file (its bushings at the optimum rates); hpopt kc <this file> --out <dir>"))?,
            ),
            (
                "kc_study.toml".into(),
                toml("kc_study.toml", toml_text(&study, "The K&C study over kc.toml; repeat with: hpopt run <this file> --out <dir>"))?,
            ),
        ])
    }
}
