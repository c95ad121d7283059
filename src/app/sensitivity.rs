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
    let column = o.metric.map(parameter).transpose().map_err(Error::Usage)?;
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
    if let Some(col) = column {
        let ranked = rank(&sens, col);
        files.push((
            "sensitivity_ranking.csv".to_string(),
            ranking_csv(col, &ranked),
        ));
        text.push('\n');
        text.push_str(&ranking_text(
            col,
            &ranked,
            file.sweep.travel_min,
            file.sweep.travel_max,
            o.top,
        ));
    }
    text.push('\n');
    text.push_str(&validation_text(&cases));
    let dir = super::output_dir(o.config, o.out);
    write_atomically(&dir, &files, Replace::Files)?;
    print!("{text}");
    for (name, _) in &files {
        println!("wrote {}", dir.join(name).display());
    }
    Ok(0)
}
