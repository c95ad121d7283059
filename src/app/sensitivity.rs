//! `hpopt sensitivity CONFIG [--out DIR] [--metric NAME] [--coordinate C]…`.

use crate::config::load_geometry;
use crate::geometry::{Coordinate, PointId};
use crate::kinematics::{NewtonSettings, SweepWorkspace};
use crate::report::columns::parameter;
use crate::report::sensitivity_csv::{
    long_csv, ranking_csv, ranking_text, table1_csv, table1_text, validation_csv, validation_text,
};
use crate::report::{write_atomically, Replace};
use crate::sensitivity::paper_table::table1;
use crate::sensitivity::ranking::rank;
use crate::sensitivity::validation::{pick, validate};
use crate::sensitivity::CurveSensitivities;
use crate::Error;
use std::path::Path;

pub struct Options<'a> {
    pub config: &'a Path,
    pub out: Option<&'a Path>,
    pub metric: Option<&'a str>,
    pub coordinates: &'a [String],
    pub top: usize,
    pub validate_mm: f64,
}

/// Parses link-joint coordinate names; B0 and unknown names are errors
/// listing the valid ones.
pub fn link_coordinates(names: &[String]) -> Result<Vec<Coordinate>, Error> {
    if names.is_empty() {
        return Ok(Coordinate::link_coordinates());
    }
    names
        .iter()
        .map(|n| {
            let c: Coordinate = n.parse().map_err(Error::Usage)?;
            if c.point == PointId::B0 {
                return Err(Error::Usage(format!(
                    "coordinate `{n}`: B0 is the wheel centre, not a link joint; valid: A1..A5 and B1..B5 with .x, .y or .z"
                )));
            }
            Ok(c)
        })
        .collect()
}

pub fn run(o: &Options) -> Result<u8, Error> {
    let column = parameter(o.metric.unwrap_or("camber_deg")).map_err(Error::Usage)?;
    let coords = link_coordinates(o.coordinates)?;
    if !(o.validate_mm.is_finite() && o.validate_mm != 0.0 && o.validate_mm.abs() <= 50.0) {
        return Err(Error::Usage(format!(
            "--validate-mm {}: expected a move of non-zero size up to 50 mm",
            o.validate_mm
        )));
    }
    let file = load_geometry(o.config)?;
    let geo = &file.geometry;
    let ctx = || o.config.display().to_string();
    let s = NewtonSettings::default();
    let mut ws = SweepWorkspace::new();
    ws.solve(geo, &file.sweep, &s)
        .map_err(|source| Error::Solve {
            context: ctx(),
            source,
        })?;
    let mut sens = CurveSensitivities::default();
    sens.compute(geo, &ws, &coords);
    let travels: Vec<f64> = ws.states.iter().map(|st| st.travel).collect();
    let table = table1(geo).map_err(|source| Error::VelocityMethod {
        context: ctx(),
        source,
    })?;
    let cases =
        validate(geo, &file.sweep, &s, &table, &pick(&table), o.validate_mm).map_err(|source| {
            Error::Validation {
                context: ctx(),
                source,
            }
        })?;

    let mut files = vec![
        ("sensitivity_table1.csv".to_string(), table1_csv(&table)),
        ("sensitivity.csv".to_string(), long_csv(&sens, &travels)),
        (
            "sensitivity_validation.csv".to_string(),
            validation_csv(&cases),
        ),
    ];
    let mut text = table1_text(&table, geo.frame.name());
    let ranked = rank(&sens, column);
    files.push((
        "sensitivity_ranking.csv".to_string(),
        ranking_csv(column, &ranked),
    ));
    let ranking = ranking_text(
        column,
        &ranked,
        file.sweep.travel_min,
        file.sweep.travel_max,
        o.top,
    );
    text.push('\n');
    text.push_str(&ranking);
    let validation = validation_text(&cases);
    text.push('\n');
    text.push_str(&validation);
    let shown: Vec<_> = ranked.iter().take(o.top.max(1)).collect();
    let bars = crate::report::plots::bar_chart(
        &format!("Influence on {} (RMS over the sweep)", column.header),
        &format!("RMS of d({})/d(coordinate) per mm", column.header),
        &shown
            .iter()
            .map(|i| i.coordinate.to_string())
            .collect::<Vec<_>>(),
        &shown.iter().map(|i| i.rms).collect::<Vec<_>>(),
        "RMS sensitivity",
    )
    .map_err(Error::Report)?;
    files.push(("sensitivity_ranking.svg".to_string(), bars.into_bytes()));
    let table_rows: Vec<Vec<String>> = table
        .rows
        .iter()
        .map(|(p, v)| {
            vec![
                p.to_string(),
                format!("{:.4e}", v[0]),
                format!("{:.4e}", v[1]),
                format!("{:.4e}", v[2]),
            ]
        })
        .collect();
    let sections = vec![
        (
            "Table 1".to_string(),
            format!(
                "<p>{}</p>{}",
                crate::report::html::esc(crate::report::sensitivity_csv::TABLE1_CAPTION),
                crate::report::html::table(&["joint", "x", "y", "z"], &table_rows)
            ),
        ),
        (
            "Ranking".to_string(),
            format!("<pre>{}</pre>", crate::report::html::esc(&ranking)),
        ),
        (
            "Validation".to_string(),
            format!("<pre>{}</pre>", crate::report::html::esc(&validation)),
        ),
    ];
    files.push((
        "sensitivity_report.html".to_string(),
        crate::report::html::page(
            &format!("hpopt sensitivity: {}", geo.name),
            &sections,
            &["sensitivity_ranking.svg".to_string()],
        ),
    ));
    let dir = super::output_dir(o.config, o.out);
    write_atomically(&dir, &files, Replace::Files)?;
    super::say!("{text}");
    for (name, _) in &files {
        super::sayln!("wrote {}", dir.join(name).display());
    }
    Ok(0)
}
