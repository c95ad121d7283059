//! The files of `hpopt run` and `hpopt relocate`: `summary.json`,
//! `summary.md`, `joints.csv`, `curves.csv`, the resolved study and the
//! baseline and candidate geometries.

use super::geometry_toml::geometry_toml;
use crate::geometry::PointId;
use crate::optimise::evaluator::Solved;
use crate::optimise::measures::{StudyMetric, SUMMARY_METRICS};
use crate::optimise::study::Study;
use crate::optimise::OptimisationResult;
use serde_json::{json, Value};
use std::fmt::Write;

/// A bound or limit counts as active within this distance (mm, or the
/// constraint's unit), relative to max(1, |limit|).
const ACTIVE_TOL: f64 = 1e-6;

/// What a report compares: the baseline and a candidate of one study.
pub struct Comparison<'a> {
    pub study: &'a Study,
    pub baseline: &'a Solved,
    pub candidate: &'a Solved,
    /// The optimiser's result; `None` for a hand relocation.
    pub result: Option<&'a OptimisationResult>,
    /// `optimum` or `relocated`: the name of the candidate in files.
    pub label: &'static str,
}

fn near(a: f64, b: f64) -> bool {
    (a - b).abs() <= ACTIVE_TOL * b.abs().max(1.0)
}

impl Comparison<'_> {
    fn variables(&self) -> Vec<Value> {
        self.study
            .variables
            .iter()
            .zip(&self.candidate.x)
            .map(|(v, &x)| {
                let bound = if near(x, v.lower) {
                    Value::from("lower")
                } else if near(x, v.upper) {
                    Value::from("upper")
                } else {
                    Value::Null
                };
                json!({
                    "coordinate": v.coordinate.to_string(),
                    "baseline": v.baseline,
                    "optimum": x,
                    "delta": x - v.baseline,
                    "lower": v.lower,
                    "upper": v.upper,
                    "active": !bound.is_null(),
                    "active_bound": bound,
                })
            })
            .collect()
    }

    fn constraints(&self) -> Vec<Value> {
        self.study
            .constraints
            .iter()
            .enumerate()
            .map(|(i, c)| {
                let b = self.baseline.metric(&c.metric).0;
                let o = self.candidate.metric(&c.metric).0;
                let active = c.min.is_some_and(|m| near(o, m)) || c.max.is_some_and(|m| near(o, m));
                let satisfied = c.min.is_none_or(|m| o >= m - ACTIVE_TOL)
                    && c.max.is_none_or(|m| o <= m + ACTIVE_TOL);
                json!({
                    "metric": c.metric.name(),
                    "unit": c.metric.unit(),
                    "baseline": b,
                    "optimum": o,
                    "min": c.min,
                    "max": c.max,
                    "active": active,
                    "satisfied": satisfied,
                    "multiplier": self.result.and_then(|r| r.multipliers.get(i).copied()),
                })
            })
            .collect()
    }

    fn metrics(&self) -> serde_json::Map<String, Value> {
        let mut m = serde_json::Map::new();
        for name in SUMMARY_METRICS {
            if let Ok(metric) = StudyMetric::parse(name) {
                m.insert(
                    name.to_string(),
                    json!({"baseline": self.baseline.metric(&metric).0, "optimum": self.candidate.metric(&metric).0, "unit": metric.unit()}),
                );
            }
        }
        m
    }

    pub fn summary_json(&self) -> Value {
        let study = self.study;
        let (obj_b, obj_o) = (
            self.baseline.metric(&study.objective).0,
            self.candidate.metric(&study.objective).0,
        );
        let r = self.result;
        json!({
            "study": study.name,
            "kind": if r.is_some() { "optimisation" } else { "relocation" },
            "geometry": study.geometry.name,
            "frame": study.geometry.frame.name(),
            "side": study.geometry.side.name(),
            "units": {"length": "mm", "angle": "deg", "force": "N"},
            "solver": r.map(|_| study.solver.method.name()),
            "status": r.map(|r| r.status.name()).unwrap_or("evaluated"),
            "iterations": r.map(|r| r.iterations).unwrap_or(0),
            "outer_iterations": r.map(|r| r.outer_iterations).unwrap_or(0),
            "evaluations": r.map(|r| r.evaluations).unwrap_or(2),
            "wall_time_s": r.map(|r| r.wall_time_s).unwrap_or(0.0),
            "kkt": r.map(|r| r.kkt),
            "max_violation": r.map(|r| r.max_violation),
            "sweep": {"travel": [study.sweep.travel_min, study.sweep.travel_max], "steps": study.sweep.steps},
            "objective": {
                "metric": study.objective.name(),
                "measure": study.objective_spec.1,
                "unit": study.objective.unit(),
                "baseline": obj_b,
                "optimum": obj_o,
            },
            "variables": self.variables(),
            "constraints": self.constraints(),
            "metrics": self.metrics(),
            "log": r.map(|r| r.log.clone()).unwrap_or_default(),
        })
    }

    pub fn summary_md(&self) -> String {
        let j = self.summary_json();
        let mut s = String::new();
        let study = self.study;
        let _ = writeln!(
            s,
            "# hpopt {}: {}\n",
            j["kind"].as_str().unwrap_or(""),
            study.name
        );
        let _ = writeln!(
            s,
            "Geometry: {} ({} corner, frame {}). Units mm, deg, N.\n",
            study.geometry.name,
            study.geometry.side.name(),
            study.geometry.frame
        );
        if let Some(r) = self.result {
            let _ = writeln!(
                s,
                "Status: **{}** (solver {}), {} iterations, {} outer, {} evaluations, {:.3} s; KKT measure {:.2e}, largest violation {:.2e}.\n",
                r.status,
                study.solver.method.name(),
                r.iterations,
                r.outer_iterations,
                r.evaluations,
                r.wall_time_s,
                r.kkt,
                r.max_violation
            );
        } else {
            let _ = writeln!(s, "Hand relocation, evaluated (no optimisation).\n");
        }
        let (ob, oo) = (
            j["objective"]["baseline"].as_f64().unwrap_or(f64::NAN),
            j["objective"]["optimum"].as_f64().unwrap_or(f64::NAN),
        );
        let _ = writeln!(
            s,
            "Objective {} ({}): baseline {:.6}, {} {:.6} ({:+.1} %).\n",
            study.objective.name(),
            study.objective.unit(),
            ob,
            self.label,
            oo,
            100.0 * (oo - ob) / ob
        );
        let _ = writeln!(s, "## Relocated joints\n\n| coordinate | baseline | {} | delta | bounds | active |\n|---|---:|---:|---:|---|---|", self.label);
        for v in j["variables"].as_array().into_iter().flatten() {
            let _ = writeln!(
                s,
                "| {} | {:.3} | {:.3} | {:+.3} | [{:.3}, {:.3}] | {} |",
                v["coordinate"].as_str().unwrap_or(""),
                v["baseline"].as_f64().unwrap_or(f64::NAN),
                v["optimum"].as_f64().unwrap_or(f64::NAN),
                v["delta"].as_f64().unwrap_or(f64::NAN),
                v["lower"].as_f64().unwrap_or(f64::NAN),
                v["upper"].as_f64().unwrap_or(f64::NAN),
                v["active_bound"].as_str().unwrap_or("")
            );
        }
        if !study.constraints.is_empty() {
            let _ = writeln!(s, "\n## Constraints\n\n| metric | baseline | {} | min | max | active |\n|---|---:|---:|---:|---:|---|", self.label);
            for c in j["constraints"].as_array().into_iter().flatten() {
                let lim = |k: &str| {
                    c[k].as_f64()
                        .map(|v| format!("{v}"))
                        .unwrap_or_else(|| "-".into())
                };
                let _ = writeln!(
                    s,
                    "| {} ({}) | {:.4} | {:.4} | {} | {} | {} |",
                    c["metric"].as_str().unwrap_or(""),
                    c["unit"].as_str().unwrap_or(""),
                    c["baseline"].as_f64().unwrap_or(f64::NAN),
                    c["optimum"].as_f64().unwrap_or(f64::NAN),
                    lim("min"),
                    lim("max"),
                    if c["active"].as_bool() == Some(true) {
                        "yes"
                    } else {
                        ""
                    }
                );
            }
        }
        let _ = writeln!(s, "\n## Kinematic metrics\n\n| metric | unit | baseline | {} | change |\n|---|---|---:|---:|---:|", self.label);
        for name in SUMMARY_METRICS {
            let m = &j["metrics"][name];
            let (b, o) = (
                m["baseline"].as_f64().unwrap_or(f64::NAN),
                m["optimum"].as_f64().unwrap_or(f64::NAN),
            );
            let _ = writeln!(
                s,
                "| {name} | {} | {b:.4} | {o:.4} | {:+.4} |",
                m["unit"].as_str().unwrap_or(""),
                o - b
            );
        }
        if let Some(r) = self.result {
            if !r.log.is_empty() {
                let _ = writeln!(s, "\n## Log\n");
                for l in &r.log {
                    let _ = writeln!(s, "- {l}");
                }
            }
        }
        s
    }

    /// Every hard point that a variable moves: name, baseline and candidate xyz, delta.
    pub fn joints_csv(&self) -> Vec<u8> {
        let study = self.study;
        let mut points: Vec<PointId> = study.variables.iter().map(|v| v.coordinate.point).collect();
        points.sort();
        points.dedup();
        let moved = study
            .geometry_at(&self.candidate.x)
            .unwrap_or_else(|_| study.geometry.clone());
        let mut w = csv::Writer::from_writer(Vec::new());
        let l = self.label;
        let _ = w.write_record([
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
        ]);
        for p in points {
            let (b, o) = (study.geometry.point(p), moved.point(p));
            let mut rec = vec![p.to_string()];
            rec.extend(
                [
                    b.x,
                    b.y,
                    b.z,
                    o.x,
                    o.y,
                    o.z,
                    o.x - b.x,
                    o.y - b.y,
                    o.z - b.z,
                ]
                .iter()
                .map(|v| format!("{v:.6}")),
            );
            let _ = w.write_record(&rec);
        }
        w.into_inner().unwrap_or_default()
    }

    /// Baseline and candidate curves against travel.
    pub fn curves_csv(&self) -> Vec<u8> {
        let cols = [
            "camber_deg",
            "toe_deg",
            "roll_centre_height_mm",
            "motion_ratio",
            "wheel_centre_x_mm",
            "wheel_centre_y_mm",
            "wheel_centre_z_mm",
            "contact_point_x_mm",
            "contact_point_y_mm",
            "contact_point_z_mm",
        ];
        let columns: Vec<&super::columns::Column> = cols
            .iter()
            .filter_map(|h| super::columns::column(h))
            .collect();
        let mut w = csv::Writer::from_writer(Vec::new());
        let mut header = vec!["travel_mm".to_string()];
        for c in &columns {
            header.push(format!("baseline_{}", c.header));
            header.push(format!("{}_{}", self.label, c.header));
        }
        let _ = w.write_record(&header);
        for (b, o) in self.baseline.rows.iter().zip(&self.candidate.rows) {
            let mut rec = vec![format!("{:.6}", b.travel)];
            for c in &columns {
                rec.push(format!("{:.9}", (c.get)(b)));
                rec.push(format!("{:.9}", (c.get)(o)));
            }
            let _ = w.write_record(&rec);
        }
        w.into_inner().unwrap_or_default()
    }

    /// The study with every default filled in, referring to `geometry.toml`
    /// written beside it.
    pub fn resolved_study(&self) -> String {
        let st = self.study;
        let mut s = String::new();
        let _ = writeln!(s, "# The resolved study (every default filled in); repeat with: hpopt run <this file> --out <dir>");
        let _ = writeln!(
            s,
            "geometry = \"geometry.toml\"\nname = {}\n",
            toml::Value::String(st.name.clone())
        );
        let _ = writeln!(
            s,
            "[sweep]\ntravel = [{:?}, {:?}]\nsteps = {}\n",
            st.sweep.travel_min, st.sweep.travel_max, st.sweep.steps
        );
        let _ = writeln!(
            s,
            "[objective]\nmetric = {}\nmeasure = {}\n",
            toml::Value::String(st.objective_spec.0.clone()),
            toml::Value::String(st.objective_spec.1.clone())
        );
        for v in &st.variables {
            let _ = writeln!(
                s,
                "[[variables]]\npoint = \"{}\"\nbounds = [{:?}, {:?}]\n",
                v.coordinate,
                v.lower - v.baseline,
                v.upper - v.baseline
            );
        }
        for c in &st.constraints {
            let _ = write!(s, "[[constraints]]\nmetric = \"{}\"\n", c.metric.name());
            if let Some(m) = c.min {
                let _ = writeln!(s, "min = {m:?}");
            }
            if let Some(m) = c.max {
                let _ = writeln!(s, "max = {m:?}");
            }
            s.push('\n');
        }
        let sv = &st.solver;
        let _ = writeln!(
            s,
            "[solver]\nmethod = \"{}\"\nmax_iterations = {}\nmax_outer_iterations = {}\nkkt_tolerance = {:e}\nfeasibility_tolerance = {:e}",
            sv.method.name(),
            sv.max_iterations,
            sv.max_outer_iterations,
            sv.kkt_tolerance,
            sv.feasibility_tolerance
        );
        s
    }

    /// `report.html`: status, objective, relocated joints, variables,
    /// constraints, metrics and the plots.
    pub fn report_html(&self, plots: &[String]) -> Vec<u8> {
        let j = self.summary_json();
        let num = |v: &Value| {
            v.as_f64()
                .map(|x| format!("{x:.6}"))
                .unwrap_or_else(|| "-".into())
        };
        let st = self.study;
        let mut sections = Vec::new();
        let status = match self.result {
            Some(r) => format!(
                "<p>Status <b>{}</b>, solver {}, {} iterations ({} outer), {} evaluations, {:.3} s; KKT measure {:.3e}; largest constraint violation {:.3e}.</p>",
                r.status,
                st.solver.method.name(),
                r.iterations,
                r.outer_iterations,
                r.evaluations,
                r.wall_time_s,
                r.kkt,
                r.max_violation
            ),
            None => "<p>Hand relocation, evaluated without optimisation.</p>".to_string(),
        };
        sections.push((
            "Status".to_string(),
            format!(
                "<p>Geometry: {} ({} corner, frame {}).</p>{status}",
                super::html::esc(&st.geometry.name),
                st.geometry.side.name(),
                st.geometry.frame
            ),
        ));
        let o = &j["objective"];
        sections.push((
            "Objective".to_string(),
            super::html::table(
                &["metric", "unit", "baseline", self.label, "change %"],
                &[vec![
                    st.objective.name(),
                    st.objective.unit().into(),
                    num(&o["baseline"]),
                    num(&o["optimum"]),
                    format!(
                        "{:+.2}",
                        100.0
                            * (o["optimum"].as_f64().unwrap_or(f64::NAN)
                                / o["baseline"].as_f64().unwrap_or(f64::NAN)
                                - 1.0)
                    ),
                ]],
            ),
        ));
        let joints = String::from_utf8(self.joints_csv()).unwrap_or_default();
        let mut lines = joints.lines();
        let header: Vec<String> = lines
            .next()
            .unwrap_or("")
            .split(',')
            .map(String::from)
            .collect();
        let rows: Vec<Vec<String>> = lines
            .map(|l| l.split(',').map(String::from).collect())
            .collect();
        let hdr: Vec<&str> = header.iter().map(String::as_str).collect();
        sections.push((
            "Relocated joints (mm)".to_string(),
            super::html::table(&hdr, &rows),
        ));
        let vars: Vec<Vec<String>> = j["variables"]
            .as_array()
            .into_iter()
            .flatten()
            .map(|v| {
                vec![
                    v["coordinate"].as_str().unwrap_or("").to_string(),
                    num(&v["baseline"]),
                    num(&v["optimum"]),
                    num(&v["delta"]),
                    num(&v["lower"]),
                    num(&v["upper"]),
                    v["active_bound"].as_str().unwrap_or("").to_string(),
                ]
            })
            .collect();
        sections.push((
            "Variables (mm)".to_string(),
            super::html::table(
                &[
                    "coordinate",
                    "baseline",
                    self.label,
                    "delta",
                    "lower",
                    "upper",
                    "active bound",
                ],
                &vars,
            ),
        ));
        if !st.constraints.is_empty() {
            let cons: Vec<Vec<String>> = j["constraints"]
                .as_array()
                .into_iter()
                .flatten()
                .map(|c| {
                    vec![
                        c["metric"].as_str().unwrap_or("").to_string(),
                        c["unit"].as_str().unwrap_or("").to_string(),
                        num(&c["baseline"]),
                        num(&c["optimum"]),
                        num(&c["min"]),
                        num(&c["max"]),
                        if c["active"].as_bool() == Some(true) {
                            "active".into()
                        } else {
                            String::new()
                        },
                    ]
                })
                .collect();
            sections.push((
                "Constraints".to_string(),
                super::html::table(
                    &["metric", "unit", "baseline", self.label, "min", "max", ""],
                    &cons,
                ),
            ));
        }
        let mets: Vec<Vec<String>> = SUMMARY_METRICS
            .iter()
            .map(|k| {
                let m = &j["metrics"][*k];
                vec![
                    k.to_string(),
                    m["unit"].as_str().unwrap_or("").to_string(),
                    num(&m["baseline"]),
                    num(&m["optimum"]),
                ]
            })
            .collect();
        sections.push((
            "Kinematic metrics".to_string(),
            super::html::table(&["metric", "unit", "baseline", self.label], &mets),
        ));
        if let Some(r) = self.result {
            if !r.log.is_empty() {
                sections.push((
                    "Log".to_string(),
                    format!("<pre>{}</pre>", super::html::esc(&r.log.join("\n"))),
                ));
            }
        }
        super::html::page(
            &format!("hpopt {}: {}", j["kind"].as_str().unwrap_or(""), st.name),
            &sections,
            plots,
        )
    }

    /// Every file of the report: (name, contents).
    pub fn files(&self) -> Result<Vec<(String, Vec<u8>)>, String> {
        let mut files = self.data_files();
        let plots = super::plots::curve_plots(
            &self.baseline.rows,
            "baseline",
            &self.candidate.rows,
            self.label,
        )?;
        let names: Vec<String> = plots.iter().map(|(n, _)| n.clone()).collect();
        files.extend(plots.into_iter().map(|(n, svg)| (n, svg.into_bytes())));
        files.push(("report.html".into(), self.report_html(&names)));
        Ok(files)
    }

    /// The data files of the report (no plots): (name, contents).
    pub fn data_files(&self) -> Vec<(String, Vec<u8>)> {
        let st = self.study;
        let travel = (st.sweep.travel_min, st.sweep.travel_max);
        let moved = st
            .geometry_at(&self.candidate.x)
            .unwrap_or_else(|_| st.geometry.clone());
        let json = serde_json::to_string_pretty(&self.summary_json()).unwrap_or_default();
        vec![
            ("summary.json".into(), json.into_bytes()),
            ("summary.md".into(), self.summary_md().into_bytes()),
            ("joints.csv".into(), self.joints_csv()),
            ("curves.csv".into(), self.curves_csv()),
            ("study.toml".into(), self.resolved_study().into_bytes()),
            (
                "geometry.toml".into(),
                geometry_toml(
                    &st.geometry,
                    travel,
                    st.sweep.steps,
                    "Baseline geometry of the study, as hpopt read it.",
                )
                .into_bytes(),
            ),
            (
                format!("{}_geometry.toml", self.label),
                geometry_toml(
                    &moved,
                    travel,
                    st.sweep.steps,
                    &format!(
                        "The {} geometry of study {} (written by hpopt).",
                        self.label, st.name
                    ),
                )
                .into_bytes(),
            ),
        ]
    }
}
