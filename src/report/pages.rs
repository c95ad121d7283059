//! The plots and `report.html` of every command (the `cli` feature): views
//! of the typed results of [`super::sweep_report`], [`super::run_report`],
//! [`super::sensitivity_report`] and [`super::bound_study_report`].

use super::curves::{curve_plots, CurveSet};
use super::drawing::{mechanism_views, packaging_marks};
use super::error::ReportError;
use super::format::fixed;
use super::html::{esc, links, page, para, table};
use super::plots::{bar_chart, legend_number, line_chart, Chart, Limit, Marker, Series, Span};
use super::run_report::{variable_note, verdict};
use super::sensitivity_report::TABLE1_CAPTION;
use crate::analysis::run::RunResult;
use crate::analysis::sensitivity::SensitivityResult;
use crate::analysis::RollResult;
use crate::analysis::{BoundStudyResult, ToleranceResult};
use crate::analysis::{Posed, SweepResult};
use crate::metrics::roll::RollStep;
use crate::metrics::{Metric, MetricRow};
use crate::optimise::measures::{Curve, Measure, StudyMetric};
use crate::optimise::outcome::RunOutcome;

type Files = Vec<(String, Vec<u8>)>;

/// The front, side and top views of these designs, pushed as files.
fn views(files: &mut Files, sets: &[&Posed]) -> Result<Vec<String>, ReportError> {
    Ok(push_svgs(files, mechanism_views(sets, &[])?))
}

fn push_svgs(files: &mut Files, svgs: Vec<(String, String)>) -> Vec<String> {
    let names = svgs.iter().map(|(n, _)| n.clone()).collect();
    files.extend(svgs.into_iter().map(|(n, s)| (n, s.into_bytes())));
    names
}

/// The bump × rack grid as bump steer against travel at five rack
/// positions (both ends, the quarters and the middle of the grid's rack
/// values), one curve each: `grid_bump_steer.svg`.
fn grid_plot(rows: &[MetricRow]) -> Result<Vec<(String, String)>, ReportError> {
    let mut racks: Vec<f64> = Vec::new();
    for r in rows {
        if !racks.contains(&r[Metric::Rack]) {
            racks.push(r[Metric::Rack]);
        }
    }
    racks.sort_by(f64::total_cmp);
    if racks.is_empty() {
        return Ok(Vec::new());
    }
    let last = racks.len() - 1;
    let mut shown: Vec<f64> = [0, last / 4, last / 2, 3 * last / 4, last]
        .iter()
        .map(|&k| racks[k])
        .collect();
    shown.dedup();
    let curves: Vec<(f64, Vec<f64>, Vec<f64>)> = shown
        .iter()
        .map(|&s| {
            let at: Vec<&MetricRow> = rows.iter().filter(|r| r[Metric::Rack] == s).collect();
            (
                s,
                at.iter().map(|r| r[Metric::Travel]).collect(),
                at.iter().map(|r| r[Metric::BumpSteer]).collect(),
            )
        })
        .collect();
    let chart = Chart {
        title: "Bump steer against wheel travel at five rack positions".into(),
        x_label: Metric::Travel.label().into(),
        y_label: Metric::BumpSteer.label().into(),
        series: curves
            .iter()
            .map(|(s, x, y)| Series {
                label: format!("rack {} mm", legend_number(*s)),
                x,
                y,
                colour: None,
                dots: false,
            })
            .collect(),
        markers: Vec::new(),
        limits: Vec::new(),
    };
    let file = "grid_bump_steer.svg";
    Ok(vec![(file.to_string(), line_chart(file, &chart)?)])
}

/// Curves of rows against rack travel.
fn steer_plots(rows: &[MetricRow]) -> Result<Vec<(String, String)>, ReportError> {
    let x: Vec<f64> = rows.iter().map(|r| r[Metric::Rack]).collect();
    let mut out = Vec::new();
    for (file, m, title) in [
        (
            "steer_angle.svg",
            Metric::SteerAngle,
            "Steer angle against rack travel",
        ),
        (
            "steer_camber.svg",
            Metric::Camber,
            "Camber against rack travel",
        ),
    ] {
        let y: Vec<f64> = rows.iter().map(|r| r[m]).collect();
        let chart = Chart {
            title: title.into(),
            x_label: Metric::Rack.label().into(),
            y_label: m.label().into(),
            series: vec![Series {
                label: "at design height".into(),
                x: &x,
                y: &y,
                colour: None,
                dots: false,
            }],
            markers: Vec::new(),
            limits: Vec::new(),
        };
        out.push((file.to_string(), line_chart(file, &chart)?));
    }
    Ok(out)
}

/// The plots and report of a sweep (appended to its data files).
pub fn sweep_pages(d: &SweepResult, files: &mut Files) -> Result<(), ReportError> {
    let label = if d.velocity.is_some() {
        "velocity method"
    } else {
        "exact"
    };
    let mut plots = push_svgs(
        files,
        curve_plots(
            &d.geometry,
            &[CurveSet {
                label: label.into(),
                rows: &d.rows,
            }],
            &|_| Vec::new(),
        )?,
    );
    if let Some(c) = &d.compare {
        let travel: Vec<Vec<f64>> = c
            .runs
            .iter()
            .map(|(_, v)| v.iter().map(|s| s.points.travel).collect())
            .collect();
        let drift: Vec<Vec<f64>> = c
            .runs
            .iter()
            .map(|(_, v)| v.iter().map(|s| s.drift[0]).collect())
            .collect();
        let series = c
            .runs
            .iter()
            .enumerate()
            .map(|(i, (h, _))| Series {
                label: format!("Euler step {h} mm"),
                x: &travel[i],
                y: &drift[i],
                colour: None,
                dots: false,
            })
            .collect();
        let chart = Chart {
            title: "Velocity method: length drift of link 1 (the paper's Fig. 10)".into(),
            x_label: Metric::Travel.label().into(),
            y_label: "link 1 length change (mm)".into(),
            series,
            markers: Vec::new(),
            limits: Vec::new(),
        };
        plots.extend(push_svgs(
            files,
            vec![(
                "fig10_link_drift.svg".into(),
                line_chart("fig10_link_drift.svg", &chart)?,
            )],
        ));
    }
    if let Some(steer) = &d.steer {
        plots.extend(push_svgs(files, steer_plots(steer)?));
    }
    if let Some(grid) = &d.grid {
        plots.extend(push_svgs(files, grid_plot(grid)?));
    }
    plots.extend(views(files, &[&d.picture])?);
    let data: Vec<String> = files
        .iter()
        .map(|(n, _)| n.clone())
        .filter(|n| n.ends_with(".csv") || n.ends_with(".json"))
        .collect();
    let sections = vec![
        (
            "Summary".to_string(),
            format!("<pre>{}</pre>", esc(&d.text())),
        ),
        ("Files".to_string(), links(&data)),
    ];
    files.push((
        "report.html".into(),
        page(
            &format!("hpopt sweep: {}", d.geometry.name()),
            &sections,
            &plots,
        ),
    ));
    Ok(())
}

/// The plots and report of a sensitivity analysis.
pub fn sensitivity_pages(d: &SensitivityResult, files: &mut Files) -> Result<(), ReportError> {
    let shown: Vec<_> = d.ranking.iter().take(d.top.max(1)).collect();
    let bars = bar_chart(
        "sensitivity_ranking.svg",
        &format!(
            "Influence on {} (RMS over the sweep; top {} of {})",
            d.metric.header(),
            shown.len(),
            d.ranking.len()
        ),
        "hard-point coordinate",
        &format!(
            "RMS of d({})/d(coordinate), {} per mm",
            d.metric.key(),
            d.metric.unit()
        ),
        &shown
            .iter()
            .map(|i| d.geometry.coordinate_name(i.coordinate))
            .collect::<Vec<_>>(),
        &shown.iter().map(|i| i.rms).collect::<Vec<_>>(),
    )?;
    let mut plots = push_svgs(files, vec![("sensitivity_ranking.svg".into(), bars)]);
    plots.extend(views(files, &[&d.picture])?);
    let mut sections = Vec::new();
    if let Some(t) = &d.table {
        let rows: Vec<Vec<String>> = t
            .rows
            .iter()
            .map(|(p, v)| {
                vec![
                    d.geometry.point_name(*p).to_string(),
                    format!("{:.4e}", v[0]),
                    format!("{:.4e}", v[1]),
                    format!("{:.4e}", v[2]),
                ]
            })
            .collect();
        sections.push((
            "Table 1".to_string(),
            format!(
                "{}{}",
                para(TABLE1_CAPTION),
                table(&["joint", "x", "y", "z"], &rows)
            ),
        ));
    }
    sections.push((
        "Ranking".to_string(),
        format!("<pre>{}</pre>", esc(&d.ranking_text())),
    ));
    if !d.validation.is_empty() {
        sections.push((
            "Validation".to_string(),
            format!("<pre>{}</pre>", esc(&d.validation_text())),
        ));
    }
    let data: Vec<String> = files
        .iter()
        .map(|(n, _)| n.clone())
        .filter(|n| n.ends_with(".csv") || n.ends_with(".json"))
        .collect();
    sections.push(("Files".to_string(), links(&data)));
    files.push((
        "report.html".into(),
        page(
            &format!("hpopt sensitivity: {}", d.geometry.name()),
            &sections,
            &plots,
        ),
    ));
    Ok(())
}

/// The plots and report of a run or relocation.
pub fn run_pages(d: &RunResult, files: &mut Files) -> Result<(), ReportError> {
    let o = &d.outcome;
    let limits = |m: Metric| constraint_limits(d, m);
    let sets = [
        CurveSet {
            label: "baseline".into(),
            rows: &d.baseline.rows,
        },
        CurveSet {
            label: o.label.into(),
            rows: &d.candidate.rows,
        },
    ];
    let mut plots = push_svgs(files, curve_plots(&d.study.geometry, &sets, &limits)?);
    // The study's packaging limits drawn about the design drawn last.
    let marks = packaging_marks(&d.study.constraints, &d.pictures[1].geometry);
    plots.extend(push_svgs(
        files,
        mechanism_views(&[&d.pictures[0], &d.pictures[1]], &marks)?,
    ));
    let num = |v: f64| fixed(v, 6);
    let mut sections = vec![(
        "Status".to_string(),
        format!("<pre>{}</pre>", esc(&d.headline())),
    )];
    let ob = &o.objective;
    sections.push((
        "Objective".to_string(),
        table(
            &["metric", "unit", "baseline", o.label, "change %"],
            &[vec![
                ob.metric.clone(),
                ob.unit.into(),
                num(ob.baseline),
                num(ob.candidate),
                format!("{:+.2}", 100.0 * (ob.candidate / ob.baseline - 1.0)),
            ]],
        ),
    ));
    sections.push(("Moved joints (mm)".to_string(), joints_table(o)));
    sections.push(("Variables (mm)".to_string(), variables_table(o)));
    if !o.constraints.is_empty() {
        sections.push(("Constraints".to_string(), constraints_table(o)));
    }
    sections.push(("Kinematic metrics".to_string(), metrics_table(o)));
    if let Some(p) = d.pareto() {
        files.push(("pareto.svg".into(), p.svg()?.into_bytes()));
        plots.insert(0, "pareto.svg".into());
        sections.push(("Pareto front".to_string(), p.html()));
    }
    let data: Vec<String> = files
        .iter()
        .map(|(n, _)| n.clone())
        .filter(|n| !n.ends_with(".svg"))
        .collect();
    sections.push((
        "Files".to_string(),
        format!(
            "{}{}",
            para(&format!(
                "The {} geometry is {}_geometry.toml: sweep it, study it or export it.",
                o.label, o.label
            )),
            links(&data)
        ),
    ));
    if let Some(r) = &o.result {
        if !r.log.is_empty() {
            sections.push((
                "Log".to_string(),
                format!("<pre>{}</pre>", esc(&r.log.join("\n"))),
            ));
        }
    }
    let kind = if o.result.is_some() {
        "optimisation"
    } else {
        "relocation"
    };
    files.push((
        "report.html".into(),
        page(&format!("hpopt {kind}: {}", o.study), &sections, &plots),
    ));
    Ok(())
}

/// The study's limits on metric `m` drawn on its curve: a constraint on
/// a curve's design value is marked at travel 0; one on its largest
/// (smallest) value holds at every step, a line across.
fn constraint_limits(d: &RunResult, m: Metric) -> Vec<Limit> {
    let mut out = Vec::new();
    for c in &d.study.constraints {
        let StudyMetric::Curve(Curve { metric, measure }) = &c.metric else {
            continue;
        };
        if *metric != m {
            continue;
        }
        let design = |side: &str, v: f64| Limit {
            label: format!("{side} {} (at design)", legend_number(v)),
            y: v,
            span: Span::Design,
        };
        let every = |side: &str, v: f64| Limit {
            label: format!("{side} {} (every step)", legend_number(v)),
            y: v,
            span: Span::Travel,
        };
        match measure {
            Measure::AtDesign => {
                out.extend(c.min.map(|v| design("min", v)));
                out.extend(c.max.map(|v| design("max", v)));
            }
            Measure::Max => out.extend(c.max.map(|v| every("max", v))),
            Measure::Min => out.extend(c.min.map(|v| every("min", v))),
            _ => {}
        }
    }
    out
}

/// The moved joints: baseline, candidate and change, mm.
fn joints_table(o: &RunOutcome) -> String {
    let joints: Vec<Vec<String>> = o
        .joints
        .iter()
        .map(|j| {
            let mut r = vec![j.point.clone()];
            r.extend((0..3).map(|k| fixed(j.baseline[k], 6)));
            r.extend((0..3).map(|k| fixed(j.candidate[k], 6)));
            r.extend((0..3).map(|k| fixed(j.candidate[k] - j.baseline[k], 6)));
            r
        })
        .collect();
    let jh: Vec<String> = ["joint", "baseline x", "baseline y", "baseline z"]
        .iter()
        .map(|s| s.to_string())
        .chain(["x", "y", "z"].iter().map(|a| format!("{} {a}", o.label)))
        .chain(["Δx", "Δy", "Δz"].iter().map(|s| s.to_string()))
        .collect();
    let jh: Vec<&str> = jh.iter().map(String::as_str).collect();
    table(&jh, &joints)
}

/// The variables: baseline, candidate, change, bounds and a note, mm.
fn variables_table(o: &RunOutcome) -> String {
    let num = |v: f64| fixed(v, 6);
    let vars: Vec<Vec<String>> = o
        .variables
        .iter()
        .map(|v| {
            vec![
                v.coordinate.clone(),
                num(v.baseline),
                num(v.candidate),
                format!("{:+.6}", v.candidate - v.baseline),
                num(v.lower),
                num(v.upper),
                variable_note(o, v),
            ]
        })
        .collect();
    table(
        &[
            "coordinate",
            "baseline",
            o.label,
            "change",
            "lower",
            "upper",
            "note",
        ],
        &vars,
    )
}

/// The constraints: baseline, candidate, limits and verdict.
fn constraints_table(o: &RunOutcome) -> String {
    let num = |v: f64| fixed(v, 6);
    let cons: Vec<Vec<String>> = o
        .constraints
        .iter()
        .map(|c| {
            let lim = |v: Option<f64>| v.map(|v| format!("{v}")).unwrap_or_else(|| "-".into());
            vec![
                c.metric.clone(),
                c.unit.into(),
                num(c.baseline),
                num(c.candidate),
                lim(c.min),
                lim(c.max),
                verdict(c),
            ]
        })
        .collect();
    table(
        &[
            "metric", "unit", "baseline", o.label, "min", "max", "verdict",
        ],
        &cons,
    )
}

/// Every summary metric, baseline and candidate.
fn metrics_table(o: &RunOutcome) -> String {
    let num = |v: f64| fixed(v, 6);
    let mets: Vec<Vec<String>> = o
        .metrics
        .iter()
        .map(|m| {
            vec![
                m.name.clone(),
                m.unit.into(),
                num(m.baseline),
                num(m.candidate),
            ]
        })
        .collect();
    table(&["metric", "unit", "baseline", o.label], &mets)
}

/// Subsets shown in the bar chart at most.
const SUBSETS_SHOWN: usize = 30;

/// The plots and report of a bound study.
pub fn bound_study_pages(r: &BoundStudyResult, files: &mut Files) -> Result<(), ReportError> {
    let s = &r.summary;
    let mut plots = Vec::new();
    if !s.tradeoff.is_empty() {
        let x: Vec<f64> = s.tradeoff.iter().map(|p| p.half_width_mm).collect();
        let y: Vec<f64> = s.tradeoff.iter().map(|p| p.optimum).collect();
        let chart = Chart {
            title: "Trade-off: optimum against hard-point movement".into(),
            x_label: "box half-width (± mm on every variable)".into(),
            y_label: format!("optimum {} ({})", s.objective, s.unit),
            series: vec![Series {
                label: format!("optimum {}", s.objective),
                x: &x,
                y: &y,
                colour: None,
                dots: false,
            }],
            markers: Vec::new(),
            limits: vec![Limit {
                label: format!("baseline {}", legend_number(s.baseline)),
                y: s.baseline,
                span: Span::Travel,
            }],
        };
        plots.extend(push_svgs(
            files,
            vec![("tradeoff.svg".into(), line_chart("tradeoff.svg", &chart)?)],
        ));
    }
    if !s.subsets_ranked.is_empty() {
        let top: Vec<_> = s.subsets_ranked.iter().take(SUBSETS_SHOWN).collect();
        let svg = bar_chart(
            "subsets.svg",
            &format!(
                "Subsets ranked by the improvement they allow (best {} of {})",
                top.len(),
                s.subsets_ranked.len()
            ),
            "subset of coordinates moved",
            &format!("improvement of {} (%)", s.objective),
            &top.iter().map(|o| o.variables.clone()).collect::<Vec<_>>(),
            &top.iter().map(|o| o.improvement_pct).collect::<Vec<_>>(),
        )?;
        plots.extend(push_svgs(files, vec![("subsets.svg".into(), svg)]));
    }
    let sets: Vec<&Posed> = r.pictures.iter().collect();
    plots.extend(views(files, &sets)?);
    let trade: Vec<Vec<String>> = s
        .tradeoff
        .iter()
        .map(|p| {
            vec![
                format!("{}", p.half_width_mm),
                fixed(p.optimum, 6),
                fixed(p.improvement_pct, 2),
                p.status.to_string(),
            ]
        })
        .collect();
    let subs: Vec<Vec<String>> = s
        .subsets_ranked
        .iter()
        .map(|o| {
            vec![
                o.rank.to_string(),
                o.variables.clone(),
                fixed(o.optimum, 6),
                fixed(o.improvement_pct, 2),
                o.status.to_string(),
            ]
        })
        .collect();
    let mut sections = vec![
        (
            "Answer".to_string(),
            format!("<pre>{}</pre>", esc(&r.answer())),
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
    if !s.failed.is_empty() {
        let f: Vec<Vec<String>> = s
            .failed
            .iter()
            .map(|f| vec![f.case.clone(), f.error.clone()])
            .collect();
        sections.push((
            "Cases that could not run".to_string(),
            table(&["case", "error"], &f),
        ));
    }
    files.push((
        "report.html".into(),
        page(&format!("hpopt bound study: {}", s.name), &sections, &plots),
    ));
    Ok(())
}

/// The plots and report of a roll sweep.
pub fn roll_pages(d: &RollResult, files: &mut Files) -> Result<(), ReportError> {
    let roll: Vec<f64> = d.steps.iter().map(|s| s.roll_deg).collect();
    let col = |f: &dyn Fn(&RollStep) -> f64| -> Vec<f64> { d.steps.iter().map(f).collect() };
    let (cl, cr) = (
        col(&|s| s.camber_to_ground[0]),
        col(&|s| s.camber_to_ground[1]),
    );
    let (tl, tr) = (col(&|s| s.toe[0]), col(&|s| s.toe[1]));
    let height = col(&|s| s.roll_centre_height.unwrap_or(f64::NAN));
    let rc_y = col(&|s| s.roll_centre.map(|r| r.y).unwrap_or(f64::NAN));
    let x_label = "body roll (deg, + left side up)".to_string();
    let two = |file: &str, title: &str, y_label: &str, l: &[f64], r: &[f64]| {
        line_chart(
            file,
            &Chart {
                title: title.into(),
                x_label: x_label.clone(),
                y_label: y_label.into(),
                series: vec![
                    Series {
                        label: "left wheel".into(),
                        x: &roll,
                        y: l,
                        colour: None,
                        dots: false,
                    },
                    Series {
                        label: "right wheel".into(),
                        x: &roll,
                        y: r,
                        colour: None,
                        dots: false,
                    },
                ],
                markers: Vec::new(),
                limits: Vec::new(),
            },
        )
    };
    let mut svgs = vec![
        (
            "camber_to_ground.svg".to_string(),
            two(
                "camber_to_ground.svg",
                "Camber to ground against body roll",
                "camber to ground (deg, + top out)",
                &cl,
                &cr,
            )?,
        ),
        (
            "roll_toe.svg".to_string(),
            two(
                "roll_toe.svg",
                "Toe against body roll",
                "toe (deg, + toe-in)",
                &tl,
                &tr,
            )?,
        ),
    ];
    let one = |file: &str,
               title: &str,
               x_label: &str,
               y_label: &str,
               x: &[f64],
               y: &[f64],
               markers: Vec<Marker>| {
        line_chart(
            file,
            &Chart {
                title: title.into(),
                x_label: x_label.into(),
                y_label: y_label.into(),
                series: vec![Series {
                    label: "kinematic roll centre".into(),
                    x,
                    y,
                    colour: None,
                    dots: false,
                }],
                markers,
                limits: Vec::new(),
            },
        )
    };
    svgs.push((
        "roll_centre_height.svg".into(),
        one(
            "roll_centre_height.svg",
            "Roll-centre height above the road against body roll",
            &x_label,
            "roll-centre height (mm)",
            &roll,
            &height,
            Vec::new(),
        )?,
    ));
    // Where the roll centre is at design (no roll) and at each end of the
    // roll sweep, each named with its roll angle.
    let at = |k: usize, what: &str| Marker {
        label: match roll[k] {
            r if r > 0.0 => format!("{what} +{}°", legend_number(r)),
            r => format!("{what} {}°", legend_number(r)),
        },
        x: rc_y[k],
        y: height[k],
        legend: true,
    };
    let mut ends = Vec::new();
    if let Some(k) = roll.iter().position(|r| *r == 0.0) {
        ends.push(at(k, "design, roll"));
    }
    if let (Some(first), Some(last)) = (roll.first(), roll.last()) {
        if first < last {
            ends.push(at(0, "roll"));
            ends.push(at(roll.len() - 1, "roll"));
        }
    }
    ends.retain(|m| m.x.is_finite() && m.y.is_finite());
    svgs.push((
        "roll_centre_migration.svg".into(),
        one(
            "roll_centre_migration.svg",
            "Roll-centre migration over the roll sweep",
            "roll centre y (mm, frame)",
            "roll-centre height (mm)",
            &rc_y,
            &height,
            ends,
        )?,
    ));
    let mut plots = push_svgs(files, svgs);
    plots.extend(views(files, &[&d.picture])?);
    let data: Vec<String> = files
        .iter()
        .map(|(n, _)| n.clone())
        .filter(|n| n.ends_with(".csv") || n.ends_with(".json"))
        .collect();
    let sections = vec![
        (
            "Summary".to_string(),
            format!("<pre>{}</pre>", esc(&d.text())),
        ),
        (
            "Definitions".to_string(),
            para("The axle is the corner and its mirror in the vehicle's centre plane. At body roll φ (+ left side up) the left wheel is at travel −s and the right at +s, the road through both contact points. Camber to ground is each wheel's inclination against the road normal (+ top outboard). The roll centre is where each contact point's line through its front-view instant centre crosses the other's; its height is measured from the road. Roll camber: camber to ground of the wheel going into bump per degree of roll; roll steer: the mean steer angle (+ left) per degree of roll."),
        ),
        ("Files".to_string(), links(&data)),
    ];
    files.push((
        "report.html".into(),
        page(
            &format!("hpopt roll: {}", d.geometry.name()),
            &sections,
            &plots,
        ),
    ));
    Ok(())
}

/// The specs on a curve's design value, drawn on its envelope (which is
/// about the nominal curve) as marks at travel 0: the limit less the
/// nominal design value, labelled with the limit itself.
fn spec_limits(d: &ToleranceResult, m: Metric) -> Vec<Limit> {
    let mut out = Vec::new();
    for (spec, sp) in d.analysis.specs.iter().zip(&d.summary.specs) {
        let StudyMetric::Curve(Curve {
            metric,
            measure: Measure::AtDesign,
        }) = &spec.metric
        else {
            continue;
        };
        if *metric != m || !sp.nominal.is_finite() {
            continue;
        }
        for (side, v) in [("min", spec.min), ("max", spec.max)] {
            if let Some(v) = v {
                out.push(Limit {
                    label: format!("spec {side} {} {}", legend_number(v), sp.unit),
                    y: v - sp.nominal,
                    span: Span::Design,
                });
            }
        }
    }
    out
}

/// The envelope plots and report of a tolerance analysis.
pub fn tolerance_pages(d: &ToleranceResult, files: &mut Files) -> Result<(), ReportError> {
    let a = &d.analysis;
    let travel: Vec<f64> = d.linear.nominal.iter().map(|r| r[Metric::Travel]).collect();
    let mut svgs = Vec::new();
    for (ci, &m) in a.curves.iter().enumerate() {
        // Drawn about the nominal curve: the bands are a few hundredths of
        // the curve's own range and would vanish on its scale.
        let st = &d.curve_stats[ci];
        let nominal: Vec<f64> = d.linear.nominal.iter().map(|r| r[m]).collect();
        let lo: Vec<f64> = d.linear.sigma.iter().map(|s| -3.0 * s[m]).collect();
        let hi: Vec<f64> = d.linear.sigma.iter().map(|s| 3.0 * s[m]).collect();
        let qlo: Vec<f64> = st.iter().zip(&nominal).map(|(s, n)| s.q_low - n).collect();
        let qhi: Vec<f64> = st.iter().zip(&nominal).map(|(s, n)| s.q_high - n).collect();
        let mean: Vec<f64> = st.iter().zip(&nominal).map(|(s, n)| s.mean - n).collect();
        let file = format!("envelope_{}.svg", m.key());
        let chart = Chart {
            title: format!("{}: tolerance band about the nominal curve", m.key()),
            x_label: "wheel travel (mm, + bump)".into(),
            y_label: format!("{} − nominal ({})", m.key(), m.unit()),
            // One colour per pair of bounds, one legend entry each.
            series: vec![
                Series {
                    label: "linear ±3σ".into(),
                    x: &travel,
                    y: &lo,
                    colour: Some(0),
                    dots: false,
                },
                Series {
                    label: String::new(),
                    x: &travel,
                    y: &hi,
                    colour: Some(0),
                    dots: false,
                },
                Series {
                    label: "MC 0.135 % / 99.865 %".into(),
                    x: &travel,
                    y: &qlo,
                    colour: Some(1),
                    dots: false,
                },
                Series {
                    label: String::new(),
                    x: &travel,
                    y: &qhi,
                    colour: Some(1),
                    dots: false,
                },
                Series {
                    label: "MC mean".into(),
                    x: &travel,
                    y: &mean,
                    colour: Some(2),
                    dots: false,
                },
            ],
            markers: Vec::new(),
            limits: spec_limits(d, m),
        };
        let svg = line_chart(&file, &chart)?;
        svgs.push((file, svg));
    }
    let plots = push_svgs(files, svgs);
    let s = &d.summary;
    let mut sections = vec![(
        "Summary".to_string(),
        format!("<pre>{}</pre>", esc(&d.text())),
    )];
    if !s.specs.is_empty() {
        let rows: Vec<Vec<String>> = s
            .specs
            .iter()
            .map(|sp| {
                vec![
                    sp.metric.clone(),
                    sp.unit.into(),
                    sp.min.map(|v| fixed(v, 4)).unwrap_or_else(|| "-".into()),
                    sp.max.map(|v| fixed(v, 4)).unwrap_or_else(|| "-".into()),
                    fixed(sp.nominal, 5),
                    fixed(sp.linear_sigma, 5),
                    fixed(sp.monte_carlo.sigma, 5),
                    format!("{:.2} %", 100.0 * sp.pass_rate),
                ]
            })
            .collect();
        sections.push((
            "Specs".to_string(),
            table(
                &[
                    "spec",
                    "unit",
                    "min",
                    "max",
                    "nominal",
                    "linear σ",
                    "MC σ",
                    "pass",
                ],
                &rows,
            ),
        ));
    }
    sections.push((
        "Files".to_string(),
        links(&[
            "tolerance.csv".to_string(),
            "contributions.csv".to_string(),
            "summary.json".to_string(),
            "summary.md".to_string(),
        ]),
    ));
    files.push((
        "report.html".into(),
        page(&format!("hpopt tolerance: {}", d.name), &sections, &plots),
    ));
    Ok(())
}

/// The plots and `report.html` of `hpopt kc`: toe and camber against each
/// test's input, both rig conditions on one plot (the vertical test with
/// the kinematic curve beside the compliant one).
pub fn kc_pages(d: &crate::analysis::KcResult, files: &mut Files) -> Result<(), ReportError> {
    let mut svgs = Vec::new();
    let tests = [
        "vertical", "steer", "lateral", "braking", "traction", "aligning",
    ];
    let x_label = |input: &str| match input {
        "travel_mm" => "wheel travel (mm, + bump)".to_string(),
        "rack_mm" => "rack travel (mm, along the rack's direction)".to_string(),
        "lateral_force_n" => "lateral force at the patch (N, + frame y)".to_string(),
        "braking_force_n" => "braking force at the patch (N)".to_string(),
        "traction_force_n" => "traction force at the wheel centre (N)".to_string(),
        "aligning_torque_nm" => "aligning torque (N·m, + about up)".to_string(),
        other => other.to_string(),
    };
    for name in tests {
        let of: Vec<&crate::analysis::kc::KcTest> =
            d.tests.iter().filter(|t| t.test == name).collect();
        let Some(first) = of.first() else { continue };
        for (what, unit, pick, kin) in [
            (
                "toe",
                "toe (deg, + toe-in)",
                (|r: &crate::analysis::kc::KcRow| r.toe_deg)
                    as fn(&crate::analysis::kc::KcRow) -> f64,
                (|r: &crate::analysis::kc::KcRow| r.kinematic_toe_deg)
                    as fn(&crate::analysis::kc::KcRow) -> Option<f64>,
            ),
            (
                "camber",
                "camber (deg, + top out)",
                |r| r.camber_deg,
                |r| r.kinematic_camber_deg,
            ),
        ] {
            let xs: Vec<Vec<f64>> = of
                .iter()
                .map(|t| t.rows.iter().map(|r| r.input).collect())
                .collect();
            let ys: Vec<Vec<f64>> = of
                .iter()
                .map(|t| t.rows.iter().map(pick).collect())
                .collect();
            let mut series: Vec<Series> = of
                .iter()
                .enumerate()
                .map(|(i, t)| Series {
                    label: format!("compliant, {}", t.rig.name().replace('_', " ")),
                    x: &xs[i],
                    y: &ys[i],
                    colour: None,
                    dots: false,
                })
                .collect();
            let kin_y: Vec<f64> = first
                .rows
                .iter()
                .map(|r| kin(r).unwrap_or(f64::NAN))
                .collect();
            if kin_y.iter().all(|v| v.is_finite()) {
                series.push(Series {
                    label: "kinematic (rigid joints)".into(),
                    x: &xs[0],
                    y: &kin_y,
                    colour: None,
                    dots: false,
                });
            }
            // Where the rigid curve stands beside it, the difference too:
            // on one plot the two overlay within a line's width.
            if kin_y.iter().all(|v| v.is_finite()) {
                let diff: Vec<f64> = ys[0].iter().zip(&kin_y).map(|(c, k)| c - k).collect();
                let file = format!("kc_{name}_{what}_compliant_minus_kinematic.svg");
                let svg = line_chart(
                    &file,
                    &Chart {
                        title: format!("{what}: compliant less kinematic ({name} test)"),
                        x_label: x_label(first.input),
                        y_label: format!("{unit}, compliant − kinematic"),
                        series: vec![Series {
                            label: "compliant − kinematic".into(),
                            x: &xs[0],
                            y: &diff,
                            colour: None,
                            dots: false,
                        }],
                        markers: Vec::new(),
                        limits: Vec::new(),
                    },
                )?;
                svgs.push((file, svg));
            }
            let file = format!("kc_{name}_{what}.svg");
            let svg = line_chart(
                &file,
                &Chart {
                    title: format!("{} against {} ({} test)", what, x_label(first.input), name),
                    x_label: x_label(first.input),
                    y_label: unit.into(),
                    series,
                    markers: Vec::new(),
                    limits: Vec::new(),
                },
            )?;
            svgs.push((file, svg));
        }
    }
    let plots = push_svgs(files, svgs);
    let data: Vec<String> = files
        .iter()
        .map(|(n, _)| n.clone())
        .filter(|n| n.ends_with(".csv") || n.ends_with(".json") || n.ends_with(".md"))
        .collect();
    let sections = vec![
        ("Summary".to_string(), format!("<pre>{}</pre>", esc(&d.text()))),
        ("Definitions".to_string(), para(&format!("Law: {}. Wheel free: the loads alone on the knuckle (the corner load on the patch), held by the spring, the bushings and the rigid joints. Patch held: the contact point's height held by a rigid pad (its force is the vertical load). The contact patch is fixed to the knuckle at the loaded radius below the wheel centre. Compliances are derivatives at the loaded design (implicit function theorem); the plots are Newton solves at each load.", d.law))),
        ("Files".to_string(), links(&data)),
    ];
    files.push((
        "report.html".into(),
        page(&format!("hpopt kc: {}", d.name), &sections, &plots),
    ));
    Ok(())
}
