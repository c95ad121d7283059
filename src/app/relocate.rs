//! `hpopt relocate CONFIG --move A5.z=+5 [--move …] [--out DIR]`.

use crate::config::{load_geometry, load_study, read_text};
use crate::geometry::{Coordinate, PointId};
use crate::optimise::evaluate_baseline;
use crate::optimise::measures::StudyMetric;
use crate::optimise::study::{SolverSettings, Study, Variable};
use crate::report::study_report::Comparison;
use crate::report::{write_atomically, Replace};
use crate::Error;
use std::path::{Path, PathBuf};

/// Parses `A5.z=+5` into a coordinate and a move in mm.
pub fn parse_move(s: &str) -> Result<(Coordinate, f64), Error> {
    let bad = |why: String| {
        Error::Usage(format!(
            "--move {s}: {why}; expected COORDINATE=DELTA in mm, like A5.z=+5"
        ))
    };
    let (c, d) = s.split_once('=').ok_or_else(|| bad("no `=`".into()))?;
    let c: Coordinate = c.trim().parse().map_err(bad)?;
    if c.point == PointId::B0 {
        return Err(bad(
            "B0 (the wheel centre) cannot be relocated; valid: A1..A5, B1..B5".into(),
        ));
    }
    let d: f64 = d
        .trim()
        .parse()
        .map_err(|_| bad(format!("`{d}` is not a number")))?;
    if !d.is_finite() {
        return Err(bad("the move must be finite".into()));
    }
    Ok((c, d))
}

fn study_for(config: &Path) -> Result<Study, Error> {
    let text = read_text(config)?;
    let is_study = text
        .parse::<toml::Table>()
        .map(|t| t.contains_key("geometry"))
        .unwrap_or(false);
    if is_study {
        return Ok(load_study(config)?);
    }
    let g = load_geometry(config)?;
    let stem = config
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_else(|| "geometry".into());
    Ok(Study {
        name: stem,
        path: config.to_path_buf(),
        geometry_ref: config.display().to_string(),
        geometry: g.geometry,
        sweep: g.sweep,
        objective: StudyMetric::objective("camber", "rms").map_err(Error::Usage)?,
        objective_spec: ("camber".into(), "rms".into()),
        variables: Vec::new(),
        constraints: Vec::new(),
        solver: SolverSettings::default(),
    })
}

pub fn run(config: &Path, moves: &[String], out: Option<&Path>) -> Result<u8, Error> {
    let moves: Vec<(Coordinate, f64)> = moves
        .iter()
        .map(|m| parse_move(m))
        .collect::<Result<_, _>>()?;
    for (i, (c, _)) in moves.iter().enumerate() {
        if moves[..i].iter().any(|(d, _)| d == c) {
            return Err(Error::Usage(format!(
                "--move: {c} is moved twice; give each coordinate once"
            )));
        }
    }
    let mut study = study_for(config)?;
    study.variables = moves
        .iter()
        .map(|&(c, d)| {
            let b = study.geometry.coordinate(c);
            Variable {
                coordinate: c,
                baseline: b,
                lower: b + d.min(0.0),
                upper: b + d.max(0.0),
            }
        })
        .collect();
    let ctx = || config.display().to_string();
    let (ev, baseline) = evaluate_baseline(&study)?;
    let x: Vec<f64> = study
        .variables
        .iter()
        .zip(&moves)
        .map(|(v, (_, d))| v.baseline + d)
        .collect();
    let relocated = ev.solve(&x).map_err(|e| {
        Error::Usage(format!(
            "{}: the relocated geometry cannot be evaluated: {e}",
            ctx()
        ))
    })?;
    let cmp = Comparison {
        study: &study,
        baseline: &baseline,
        candidate: &relocated,
        result: None,
        label: "relocated",
    };
    let stem = config
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_else(|| "geometry".into());
    let dir = out
        .map(Path::to_path_buf)
        .unwrap_or_else(|| PathBuf::from("results").join(format!("{stem}_relocated")));
    write_atomically(
        &dir,
        &cmp.files().map_err(Error::Report)?,
        Replace::Directory,
    )?;
    super::run::print_summary(&cmp);
    super::sayln!("wrote {}/", dir.display());
    Ok(0)
}
