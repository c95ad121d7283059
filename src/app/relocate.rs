//! `hpopt relocate CONFIG --move A5.z=+5 [--move …] [--out DIR]`: a hand
//! relocation evaluated the way `run` reports an optimum (the paper's
//! Fig. 15–18), no optimisation.

use super::{ctx, say, sayln, Error};
use hpopt::config::{load_geometry, load_study, read_text, SweepMethod};
use hpopt::geometry::{Coordinate, Geometry};
use hpopt::optimise::measures::StudyMetric;
use hpopt::optimise::outcome::RunOutcome;
use hpopt::optimise::{evaluate_baseline, Objective, SolverSettings, Study, Variable};
use hpopt::report::pages::run_pages;
use hpopt::report::run_report::RunData;
use hpopt::report::write_result_dir;
use std::path::{Path, PathBuf};

/// Parses `A5.z=+5` into a coordinate of `geo` and a move in mm.
pub fn parse_move(geo: &Geometry, s: &str) -> Result<(Coordinate, f64), Error> {
    let shown = hpopt::conventions::clip(s);
    let bad = |why: String| {
        Error::Usage(format!(
            "--move {shown}: {why}; expected COORDINATE=DELTA in mm, like A5.z=+5"
        ))
    };
    let (c, d) = s.split_once('=').ok_or_else(|| bad("no `=`".into()))?;
    let c = geo.parse_coordinate(c.trim()).map_err(bad)?;
    if let Some(why) = geo.immovable_reason(c) {
        return Err(bad(why));
    }
    let d: f64 = d
        .trim()
        .parse()
        .map_err(|_| bad(format!("`{}` is not a number", hpopt::conventions::clip(d))))?;
    if !(d.is_finite() && d.abs() <= 1000.0) {
        return Err(bad(
            "the move must be a finite number within ±1000 mm".into()
        ));
    }
    Ok((c, d))
}

/// The study of a study file, or a camber-RMS study of a geometry file.
fn study_for(config: &Path) -> Result<(Study, Vec<PathBuf>), Error> {
    let text = read_text(config)?;
    let is_study = text
        .parse::<toml::Table>()
        .map(|t| t.contains_key("geometry"))
        .unwrap_or(false);
    if is_study {
        let sf = load_study(config)?;
        return Ok((sf.study, vec![config.to_path_buf(), sf.geometry_file.path]));
    }
    let g = load_geometry(config)?;
    if g.method != SweepMethod::Exact {
        return Err(Error::Usage(format!(
            "{}: a relocation uses the exact solve; remove `[sweep] method`",
            ctx(config)
        )));
    }
    let stem = config
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_else(|| "geometry".into());
    Ok((
        Study {
            name: stem,
            geometry: g.geometry,
            sweep: g.sweep,
            objective: Objective {
                metric: StudyMetric::objective("camber", "rms").map_err(Error::Usage)?,
                written: ("camber".into(), "rms".into()),
            },
            variables: Vec::new(),
            constraints: Vec::new(),
            solver: SolverSettings::default(),
            ties: Vec::new(),
        },
        vec![config.to_path_buf()],
    ))
}

pub fn run(config: &Path, moves: &[String], out: Option<&Path>) -> Result<u8, Error> {
    let (mut study, inputs) = study_for(config)?;
    let mut parsed: Vec<(Coordinate, f64)> = Vec::new();
    for m in moves {
        let (c, d) = parse_move(&study.geometry, m)?;
        match parsed.iter_mut().find(|(p, _)| *p == c) {
            Some(p) => p.1 += d,
            None => parsed.push((c, d)),
        }
    }
    study.variables = parsed
        .iter()
        .map(|&(c, d)| Variable::relative(&study.geometry, c, d.min(0.0), d.max(0.0)))
        .collect();
    let (problem, baseline) = evaluate_baseline(&study).map_err(|source| Error::Optimise {
        context: ctx(config),
        source: Box::new(source),
    })?;
    let x: Vec<f64> = study
        .variables
        .iter()
        .zip(&parsed)
        .map(|(v, (_, d))| v.baseline + d)
        .collect();
    let relocated = problem.solve_with(&x, true).map_err(|e| {
        Error::Usage(format!(
            "{}: the relocated geometry cannot be evaluated: {e}",
            ctx(config)
        ))
    })?;
    let outcome = RunOutcome::new(&study, &baseline, &relocated, None);
    let data = RunData {
        pareto: None,
        study: &study,
        outcome: &outcome,
        baseline: &baseline,
        candidate: &relocated,
    };
    let mut files = data.data_files()?;
    run_pages(&data, &mut files)?;
    let stem = config
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_else(|| "geometry".into());
    let dir = out
        .map(Path::to_path_buf)
        .unwrap_or_else(|| PathBuf::from("results").join(format!("{stem}_relocated")));
    let inputs: Vec<&Path> = inputs.iter().map(PathBuf::as_path).collect();
    write_result_dir(&dir, &files, "relocate", &inputs)?;
    say!("{}", data.text());
    sayln!("wrote {}/", dir.display());
    Ok(0)
}
