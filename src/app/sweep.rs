//! `hpopt sweep CONFIG [--out DIR] [--compare]`.

use crate::config::{load_geometry, SweepMethod};
use crate::geometry::{Geometry, LINKS};
use crate::kinematics::velocity_method::{self, VelocityStep};
use crate::kinematics::{NewtonSettings, SweepSpec};
use crate::metrics::{sweep_metrics, StepMetrics};
use crate::report::sweep_csv::{sweep_csv, velocity_csv};
use crate::report::{write_atomically, Replace};
use crate::Error;
use std::path::Path;

/// Euler steps of the paper's Fig. 10, mm.
pub const FIG10_STEPS_MM: [f64; 3] = [1.0, 0.1, 0.01];

fn velocity(
    geo: &Geometry,
    spec: &SweepSpec,
    h: f64,
    config: &Path,
) -> Result<Vec<VelocityStep>, Error> {
    velocity_method::sweep(geo, spec, h).map_err(|source| Error::VelocityMethod {
        context: config.display().to_string(),
        source,
    })
}

pub fn run(config: &Path, out: Option<&Path>, compare: bool) -> Result<u8, Error> {
    let file = load_geometry(config)?;
    let geo = &file.geometry;
    let exact = || {
        sweep_metrics(geo, &file.sweep, &NewtonSettings::default()).map_err(|source| Error::Solve {
            context: config.display().to_string(),
            source,
        })
    };
    let mut files = Vec::new();
    let rows: Vec<StepMetrics> = match file.method {
        SweepMethod::Exact => {
            let rows = exact()?;
            files.push(("sweep.csv".to_string(), sweep_csv(&rows)));
            rows
        }
        SweepMethod::Velocity { step_mm } => {
            let steps = velocity(geo, &file.sweep, step_mm, config)?;
            files.push(("sweep.csv".to_string(), velocity_csv(&steps)));
            steps.iter().map(|s| s.metrics).collect()
        }
    };
    let mut notes = String::new();
    if compare {
        let exact_rows = match file.method {
            SweepMethod::Exact => rows.clone(),
            SweepMethod::Velocity { .. } => exact()?,
        };
        let runs: Vec<(f64, Vec<VelocityStep>)> = FIG10_STEPS_MM
            .iter()
            .map(|&h| velocity(geo, &file.sweep, h, config).map(|v| (h, v)))
            .collect::<Result<_, _>>()?;
        files.push((
            "fig10_link_drift.csv".to_string(),
            crate::report::compare_csv::drift_csv(&runs),
        ));
        files.push((
            "fig6_11_paths.csv".to_string(),
            crate::report::compare_csv::paths_csv(&exact_rows, &runs),
        ));
        for (h, v) in &runs {
            let last = v.last().map(|s| s.drift).unwrap_or([f64::NAN; LINKS]);
            let worst = last.iter().fold(0.0_f64, |m, d| m.max(d.abs()));
            notes.push_str(&format!(
                "velocity method, {h} mm steps: at {:+.0} mm link 1 is off by {:+.5} mm (worst link {:.5} mm)\n",
                file.sweep.travel_max, last[0], worst
            ));
        }
    }
    let summary = crate::report::summary_text(geo, &file.sweep, &rows);
    let label = match file.method {
        SweepMethod::Exact => "exact",
        SweepMethod::Velocity { .. } => "velocity method",
    };
    let plots = crate::report::plots::curve_plots(&rows, label, &[], "").map_err(Error::Report)?;
    let names: Vec<String> = plots.iter().map(|(n, _)| n.clone()).collect();
    files.extend(plots.into_iter().map(|(n, svg)| (n, svg.into_bytes())));
    let body = format!(
        "<pre>{}{}</pre>",
        crate::report::html::esc(&summary),
        crate::report::html::esc(&notes)
    );
    let data: String = files
        .iter()
        .map(|(n, _)| {
            format!(
                "<li><a href=\"{0}\">{0}</a></li>",
                crate::report::html::esc(n)
            )
        })
        .collect();
    files.push((
        "report.html".to_string(),
        crate::report::html::page(
            &format!("hpopt sweep: {}", geo.name),
            &[
                ("Summary".to_string(), body),
                ("Files".to_string(), format!("<ul>{data}</ul>")),
            ],
            &names,
        ),
    ));
    let dir = super::output_dir(config, out);
    write_atomically(&dir, &files, Replace::Files)?;
    super::say!("{summary}");
    super::say!("{notes}");
    for (name, _) in &files {
        super::sayln!("wrote {}", dir.join(name).display());
    }
    Ok(0)
}
