//! The files of `hpopt kc`: `kc.csv` (one row per step of every test of
//! the sequence, [`mod@crate::analysis::kc`]), the summary (JSON, Markdown,
//! text): the compliances at the loaded design in both rig conditions,
//! the bushings with their preloads, the law.

use super::error::{json, ReportError};
use super::format::{check_numbers, csv, fixed};
use crate::analysis::kc::KcResult;
use crate::compliance::kc::{Compliances, Output};
use std::fmt::Write;

/// The columns of `kc.csv`.
pub const KC_COLUMNS: [&str; 14] = [
    "test",
    "rig",
    "input",
    "value",
    "toe_deg",
    "camber_deg",
    "wheel_centre_x_mm",
    "wheel_centre_y_mm",
    "wheel_centre_z_mm",
    "spring_force_n",
    "stop_force_n",
    "vertical_force_n",
    "kinematic_toe_deg",
    "kinematic_camber_deg",
];

fn opt(v: Option<f64>, d: usize) -> String {
    v.map(|x| fixed(x, d)).unwrap_or_else(|| "-".into())
}

/// The compliances as (name, unit, wheel free, patch held) lines.
fn lines(c: &[Compliances]) -> Vec<(&'static str, &'static str, [Option<f64>; 2])> {
    Output::ALL
        .iter()
        .map(|o| {
            (
                o.name(),
                o.unit(),
                [
                    c.first().and_then(|c| o.of(c)),
                    c.get(1).and_then(|c| o.of(c)),
                ],
            )
        })
        .collect()
}

impl KcResult {
    /// The text `hpopt kc` prints.
    pub fn text(&self) -> String {
        let mut t = String::new();
        let _ = writeln!(
            t,
            "{}: K&C of {} (frame {}), corner load {} N, spring force at design {} N",
            self.name,
            self.geometry,
            self.frame,
            fixed(self.corner_load_n, 3),
            fixed(self.design_spring_force_n, 3)
        );
        let _ = writeln!(t, "at the loaded design (derivatives; toe + toe-in, camber + top out; forces along the frame's axes, braking along -forward at the patch, traction along +forward at the wheel centre):");
        let _ = writeln!(
            t,
            "{:<26}{:>9}{:>16}{:>16}",
            "", "unit", "wheel free", "patch held"
        );
        for (name, unit, v) in lines(&self.compliances) {
            let _ = writeln!(
                t,
                "{name:<26}{unit:>9}{:>16}{:>16}",
                opt(v[0], 6),
                opt(v[1], 6)
            );
        }
        // The hard points that move the patch-held lateral-force toe most.
        let mut ranked: Vec<&crate::analysis::kc::KcDerivative> = self
            .derivatives
            .iter()
            .filter(|d| d.rig == crate::compliance::Rig::PatchHeld && d.per == "mm")
            .collect();
        ranked.sort_by(|a, b| {
            b.outputs
                .lateral_toe
                .abs()
                .total_cmp(&a.outputs.lateral_toe.abs())
        });
        if !ranked.is_empty() {
            let top: Vec<String> = ranked
                .iter()
                .take(5)
                .map(|d| format!("{} {:+.3e}", d.parameter, d.outputs.lateral_toe))
                .collect();
            let _ = writeln!(
                t,
                "d(lateral_toe, patch held)/d(coordinate), deg/kN per mm, largest: {}",
                top.join(", ")
            );
        }
        if let Some(b) = &self.anti_roll_bar {
            let _ = writeln!(t, "{}", bar_line(b));
        }
        if let Some(h) = &self.heave_spring {
            let _ = writeln!(t, "{}", heave_line(h));
        }
        if let Some(a) = &self.axle {
            let _ = writeln!(t, "Axle: {a}");
        }
        for b in &self.bushings {
            let _ = writeln!(
                t,
                "{}{}: preload {} N, {} N·m (bushing frame)",
                b.name,
                b.joins
                    .as_ref()
                    .map(|[a, j]| format!(" (the {a} on the {j}, its frame fixed to the {j})"))
                    .unwrap_or_default(),
                b.preload_n.map(|v| fixed(v, 2)).join(" "),
                b.preload_nm.map(|v| fixed(v, 3)).join(" ")
            );
        }
        for l in &self.compliant_links {
            let _ = writeln!(
                t,
                "{}: compliant along its length, {} N/mm, {} N at design (compression +)",
                l.name,
                fixed(l.rate_n_per_mm, 1),
                fixed(l.preload_n, 2)
            );
        }
        if let Some(r) = &self.rate_tolerance {
            let _ = writeln!(
                t,
                "rate tolerances ({} rates{}, linear; kc_tolerance.csv): patch held, ±3σ:",
                r.rates.len(),
                if r.points.is_empty() {
                    String::new()
                } else {
                    format!(" and {} hard-point coordinates", r.points.len())
                }
            );
            for o in r.outputs.iter().filter(|o| {
                o.rig == crate::compliance::Rig::PatchHeld
                    && [
                        "lateral_toe",
                        "lateral_camber",
                        "aligning_torque_toe",
                        "braking_toe",
                    ]
                    .contains(&o.output)
            }) {
                let _ = writeln!(
                    t,
                    "  {} {} ± {} {}{}",
                    o.output,
                    fixed(o.nominal, 6),
                    fixed(3.0 * o.sigma, 6),
                    o.unit,
                    o.largest
                        .as_ref()
                        .map(|n| format!(
                            " (largest share: {n}, {} %)",
                            fixed(o.largest_share_percent, 1)
                        ))
                        .unwrap_or_default()
                );
            }
        }
        t
    }

    /// Markdown summary.
    pub fn markdown(&self) -> String {
        let mut m = format!("# hpopt kc: {}\n\n", self.name);
        let _ = writeln!(m, "Law: {}.\n", self.law);
        if let Some(b) = &self.anti_roll_bar {
            let _ = writeln!(m, "{}.\n", bar_line(b));
        }
        if let Some(h) = &self.heave_spring {
            let _ = writeln!(m, "{}.\n", heave_line(h));
        }
        if let Some(a) = &self.axle {
            let _ = writeln!(m, "Axle: {a}.\n");
        }
        m.push_str("| output | unit | wheel free | patch held |\n|---|---|---:|---:|\n");
        for (name, unit, v) in lines(&self.compliances) {
            let _ = writeln!(
                m,
                "| {name} | {unit} | {} | {} |",
                opt(v[0], 6),
                opt(v[1], 6)
            );
        }
        m.push_str("\n```\n");
        m.push_str(&self.text());
        m.push_str("```\n\nFiles: kc.csv, kc_sensitivity.csv (every output's exact derivative to every movable hard-point coordinate and every stiffness, per mm, N/mm or N·m/deg), kc_tolerance.csv (with [[rate_bands]] or [[point_bands]]: every output's linear σ from the rate and hard-point tolerances), summary.json; kc_<test>_toe.svg, kc_<test>_camber.svg (and for the vertical and steer sweeps kc_<test>_<toe|camber>_compliant_minus_kinematic.svg), report.html.\n");
        m
    }

    fn kc_csv(&self) -> Result<Vec<u8>, ReportError> {
        for t in &self.tests {
            for r in &t.rows {
                check_numbers(
                    "kc.csv",
                    &[
                        (
                            format!("{} {} toe at {}", t.test, t.rig.name(), r.input),
                            r.toe_deg,
                        ),
                        (
                            format!("{} {} camber at {}", t.test, t.rig.name(), r.input),
                            r.camber_deg,
                        ),
                        (
                            format!("{} {} spring force at {}", t.test, t.rig.name(), r.input),
                            r.spring_force_n,
                        ),
                        (
                            format!("{} {} vertical force at {}", t.test, t.rig.name(), r.input),
                            r.vertical_force_n,
                        ),
                        (
                            format!("{} {} stop force at {}", t.test, t.rig.name(), r.input),
                            r.stop_force_n,
                        ),
                    ],
                )?;
            }
        }
        let header: Vec<String> = KC_COLUMNS.iter().map(|s| s.to_string()).collect();
        let rows = self.tests.iter().flat_map(|t| {
            t.rows.iter().map(move |r| {
                let o = |v: Option<f64>| v.map(|x| fixed(x, 9)).unwrap_or_default();
                vec![
                    t.test.to_string(),
                    t.rig.name().to_string(),
                    t.input.to_string(),
                    fixed(r.input, 6),
                    fixed(r.toe_deg, 9),
                    fixed(r.camber_deg, 9),
                    fixed(r.wheel_centre_mm[0], 9),
                    fixed(r.wheel_centre_mm[1], 9),
                    fixed(r.wheel_centre_mm[2], 9),
                    fixed(r.spring_force_n, 6),
                    fixed(r.stop_force_n, 6),
                    fixed(r.vertical_force_n, 6),
                    o(r.kinematic_toe_deg),
                    o(r.kinematic_camber_deg),
                ]
            })
        });
        Ok(csv(&header, rows))
    }

    fn sensitivity_csv(&self) -> Result<Vec<u8>, ReportError> {
        let mut header = vec![
            "rig".to_string(),
            "parameter".to_string(),
            "per".to_string(),
        ];
        let names: Vec<&str> = lines(&self.compliances).iter().map(|l| l.0).collect();
        header.extend(names.iter().map(|n| n.to_string()));
        let mut rows = Vec::new();
        for d in &self.derivatives {
            let values = lines(std::slice::from_ref(&d.outputs));
            let mut row = vec![
                d.rig.name().to_string(),
                d.parameter.clone(),
                d.per.to_string(),
            ];
            for (name, _, v) in &values {
                if let Some(x) = v[0] {
                    check_numbers(
                        "kc_sensitivity.csv",
                        &[(format!("d({name})/d({})", d.parameter), x)],
                    )?;
                }
                row.push(v[0].map(|x| format!("{x:.9e}")).unwrap_or_default());
            }
            rows.push(row);
        }
        Ok(csv(&header, rows))
    }

    /// `kc_tolerance.csv`: every output's linear σ from the rate bands.
    fn tolerance_csv(
        &self,
        r: &crate::analysis::kc_tolerance::RateTolerance,
    ) -> Result<Vec<u8>, ReportError> {
        let header = [
            "output",
            "rig",
            "unit",
            "nominal",
            "linear_sigma",
            "minus_3sigma",
            "plus_3sigma",
            "largest_contributor",
            "largest_share_percent",
        ]
        .map(String::from);
        let mut rows = Vec::new();
        for o in &r.outputs {
            check_numbers(
                "kc_tolerance.csv",
                &[(format!("{} ({}) sigma", o.output, o.rig.name()), o.sigma)],
            )?;
            rows.push(vec![
                o.output.to_string(),
                o.rig.name().to_string(),
                o.unit.to_string(),
                format!("{:.9e}", o.nominal),
                format!("{:.9e}", o.sigma),
                format!("{:.9e}", o.nominal - 3.0 * o.sigma),
                format!("{:.9e}", o.nominal + 3.0 * o.sigma),
                o.largest.clone().unwrap_or_default(),
                fixed(o.largest_share_percent, 3),
            ]);
        }
        Ok(csv(&header, rows))
    }

    /// Every data file (no plots).
    pub fn data_files(&self) -> Result<Vec<(String, Vec<u8>)>, ReportError> {
        let mut numbers = vec![(
            "design spring force".to_string(),
            self.design_spring_force_n,
        )];
        for (name, _, v) in lines(&self.compliances) {
            for x in v.iter().flatten() {
                numbers.push((name.to_string(), *x));
            }
        }
        check_numbers("summary.json", &numbers)?;
        let mut files = vec![
            ("kc.csv".into(), self.kc_csv()?),
            ("kc_sensitivity.csv".into(), self.sensitivity_csv()?),
            ("summary.json".into(), json("summary.json", self)?),
            ("summary.md".into(), self.markdown().into_bytes()),
        ];
        if let Some(r) = &self.rate_tolerance {
            files.push(("kc_tolerance.csv".into(), self.tolerance_csv(r)?));
        }
        Ok(files)
    }
}

/// The heave spring's line of the summaries.
fn heave_line(h: &crate::analysis::kc::HeaveRow) -> String {
    format!(
        "heave spring: {} N/mm between the two rockers, {}",
        fixed(h.rate_n_per_mm, 3),
        h.note
    )
}

/// The anti-roll bar's line of the summaries.
fn bar_line(b: &crate::analysis::kc::BarRow) -> String {
    match b.roll_stiffness_nm_per_deg {
        Some(k) => format!(
            "anti-roll bar: roll stiffness {} N·m/deg (arb_roll_stiffness at design, links rigid) {}",
            fixed(k, 3),
            b.note
        ),
        None => "anti-roll bar without its `rate`: the roll rates are not known (give [anti_roll_bar] rate in N·m/deg)".to_string(),
    }
}
