//! `run`: a study's optimisation from its baseline (and its Pareto front
//! when it asks for one), and `relocate`: a hand relocation evaluated the
//! way an optimum is reported (the paper's Fig. 15–18), no optimisation.

use super::error::{ctx, optimise as optimise_error, solve, AnalysisError};
use super::Posed;
use crate::config::{GeometryFile, StudyFile, SweepMethod};
use crate::geometry::{Coordinate, Geometry};
use crate::kinematics::adjust::Adjuster;
use crate::optimise::measures::{AxleMeasure, StudyMetric};
use crate::optimise::outcome::RunOutcome;
use crate::optimise::pareto::Front;
use crate::optimise::{
    evaluate_baseline, optimise_observed, Objective, Observer, Solved, SolverSettings, Study,
    Variable,
};
use serde::Serialize;

/// What a run or a relocation computed.
#[derive(Debug, Clone)]
pub struct RunResult {
    pub study: Study,
    pub outcome: RunOutcome,
    pub baseline: Solved,
    /// The optimum, or the relocated design.
    pub candidate: Solved,
    /// The study's Pareto front, when it asks for one.
    pub pareto: Option<Front>,
    /// The baseline and the candidate, solved for the drawings.
    pub pictures: [Posed; 2],
    /// The geometry file's steering sweep, kept in the geometries the run
    /// writes (the study's own sweep is travel only).
    pub rack: Option<crate::kinematics::SweepSpec>,
}

impl Serialize for RunResult {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        self.outcome.serialize(s)
    }
}

impl RunResult {
    /// 0 when the run converged (and every point of its front), 1 otherwise.
    pub fn exit_code(&self) -> u8 {
        let front_ok = self.pareto.as_ref().is_none_or(|f| f.all_converged());
        match &self.outcome.result {
            Some(r) if front_ok => r.status.exit_code(),
            Some(_) => 1,
            None => 0,
        }
    }
}

fn pictures(
    path: &std::path::Path,
    label: &str,
    baseline: &Geometry,
    candidate: &Geometry,
) -> Result<[Posed; 2], AnalysisError> {
    Ok([
        Posed::design("baseline", baseline).map_err(solve(path))?,
        Posed::design(label, candidate).map_err(solve(path))?,
    ])
}

/// The axle's side effects at full rack (the largest |travel| of the
/// geometry file's steering sweep) that the study does not already show:
/// Ackermann and the turning circle of baseline and candidate, added to
/// the summary's metrics ([`crate::metrics::axle_steer`]'s definitions).
fn add_axle_side_effects(
    outcome: &mut RunOutcome,
    study: &Study,
    baseline: &Geometry,
    candidate: &Geometry,
    rack: Option<crate::kinematics::SweepSpec>,
    path: &std::path::Path,
) -> Result<(), AnalysisError> {
    use crate::optimise::axle::AxleQuantity;
    let Some(rack) = rack else { return Ok(()) };
    let s = rack.min.abs().max(rack.max.abs());
    if s == 0.0 || crate::optimise::axle::unavailable(baseline).is_some() {
        return Ok(());
    }
    let shown: Vec<String> = outcome
        .constraints
        .iter()
        .map(|c| c.metric.clone())
        .chain(std::iter::once(study.objective.metric.name()))
        .collect();
    let (b, c) = (
        crate::optimise::axle::axle_at_full_rack(baseline, study.other.as_deref(), s)
            .map_err(solve(path))?,
        crate::optimise::axle::axle_at_full_rack(candidate, study.other.as_deref(), s)
            .map_err(solve(path))?,
    );
    for (quantity, vb, vc) in [
        (AxleQuantity::AckermannPct, b.ackermann_pct, c.ackermann_pct),
        (
            AxleQuantity::TurningCircle,
            b.turning_circle_mm,
            c.turning_circle_mm,
        ),
    ] {
        let m = StudyMetric::Axle(AxleMeasure { rack: s, quantity });
        if shown.contains(&m.name()) || !(vb.is_finite() && vc.is_finite()) {
            continue;
        }
        outcome
            .metrics
            .push(crate::optimise::outcome::MetricOutcome {
                name: m.name(),
                unit: m.unit(),
                baseline: vb,
                candidate: vc,
                notable: crate::optimise::measures::notable_change(m.unit(), vb, vc),
            });
    }
    Ok(())
}

/// Optimises a study file's study, shown to `observer` as it runs; when
/// the observer stops it ([`Observer::stopped`]),
/// [`AnalysisError::Interrupted`] (no Pareto front is begun).
pub fn run(sf: &StudyFile, observer: &mut dyn Observer) -> Result<RunResult, AnalysisError> {
    let study = &sf.study;
    let path = &sf.path;
    let run = optimise_observed(study, observer).map_err(optimise_error(path))?;
    // Stopped is stopped: a solve that converged in the very iteration the
    // caller asked to stop is dropped too, so a stop never depends on when
    // the solver last looked at the flag.
    if run.result.status == crate::optimise::Status::Interrupted || observer.stopped() {
        return Err(AnalysisError::Interrupted);
    }
    let mut outcome = run.outcome(study);
    add_axle_side_effects(
        &mut outcome,
        study,
        &run.baseline.geometry,
        &run.optimum.geometry,
        sf.geometry_file.rack,
        path,
    )?;
    let pareto = match &sf.pareto {
        None => None,
        Some(spec) => {
            Some(crate::optimise::pareto::front(study, &run, spec).map_err(optimise_error(path))?)
        }
    };
    Ok(RunResult {
        pictures: pictures(
            path,
            outcome.label,
            &run.baseline.geometry,
            &run.optimum.geometry,
        )?,
        study: study.clone(),
        outcome,
        baseline: run.baseline,
        candidate: run.optimum,
        pareto,
        rack: sf.geometry_file.rack,
    })
}

/// The study a relocation evaluates: a study file's, or the camber-RMS
/// study of a geometry file (its sweep, no constraints).
pub fn relocation_study(g: &GeometryFile) -> Result<Study, AnalysisError> {
    if g.method != SweepMethod::Exact {
        return Err(AnalysisError::Input(format!(
            "{}: a relocation uses the exact solve; remove `[sweep] method`",
            ctx(&g.path)
        )));
    }
    let stem = g
        .path
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_else(|| "geometry".into());
    Ok(Study {
        name: stem,
        geometry: g.geometry.clone(),
        sweep: g.sweep,
        objective: Objective {
            metric: StudyMetric::objective("camber", "rms").map_err(AnalysisError::Input)?,
            written: ("camber".into(), "rms".into()),
        },
        variables: Vec::new(),
        constraints: Vec::new(),
        solver: SolverSettings::default(),
        ties: Vec::new(),
        adjusters: Vec::new(),
        other: g
            .other
            .as_ref()
            .map(|o| std::sync::Arc::new(o.geometry.clone())),
    })
}

/// Parses `A5.z=+5` into a coordinate of `geo` and a move in mm; `flag`
/// names the option in messages (`--move`).
pub fn parse_move(geo: &Geometry, s: &str, flag: &str) -> Result<(Coordinate, f64), AnalysisError> {
    let shown = crate::conventions::clip(s);
    let bad = |why: String| {
        AnalysisError::Input(format!(
            "{flag} {shown}: {why}; expected COORDINATE=DELTA in mm, like A5.z=+5"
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
        .map_err(|_| bad(format!("`{}` is not a number", crate::conventions::clip(d))))?;
    if !(d.is_finite() && d.abs() <= 1000.0) {
        return Err(bad(
            "the move must be a finite number within ±1000 mm".into()
        ));
    }
    Ok((c, d))
}

/// The amount of an adjustment (`=MM` after its target), mm.
fn adjustment_amount(
    amount: &str,
    bad: &dyn Fn(String) -> AnalysisError,
) -> Result<f64, AnalysisError> {
    let d: f64 = amount.trim().parse().map_err(|_| {
        bad(format!(
            "`{}` is not a number",
            crate::conventions::clip(amount)
        ))
    })?;
    if !(d.is_finite() && d.abs() <= crate::kinematics::adjust::MAX_ADJUSTMENT_MM) {
        return Err(bad(format!(
            "the adjustment must be a finite number within ±{} mm",
            crate::kinematics::adjust::MAX_ADJUSTMENT_MM
        )));
    }
    Ok(d)
}

/// Parses `--adjust "tie rod=+1.5"`: a part of `geo` lengthened by a
/// number of mm.
pub fn parse_length_adjuster(geo: &Geometry, s: &str) -> Result<(Adjuster, f64), AnalysisError> {
    let shown = crate::conventions::clip(s);
    let bad = |why: String| {
        AnalysisError::Input(format!(
            "--adjust {shown}: {why}; expected PART=MM, like \"tie rod=+1.5\" (the part's name as the geometry file gives it)"
        ))
    };
    let (name, d) = s.rsplit_once('=').ok_or_else(|| bad("no `=`".into()))?;
    let a = Adjuster::length(geo, name.trim()).map_err(|e| bad(e.to_string()))?;
    Ok((a, adjustment_amount(d, &bad)?))
}

/// Parses `--shim "uca_front,uca_rear@0,1,0=+1.5"`: body points of `geo`
/// moved together along a direction by a number of mm.
pub fn parse_shim(geo: &Geometry, s: &str) -> Result<(Adjuster, f64), AnalysisError> {
    let shown = crate::conventions::clip(s);
    let bad = |why: String| {
        AnalysisError::Input(format!(
            "--shim {shown}: {why}; expected POINTS@X,Y,Z=MM, like \"uca_front,uca_rear@0,1,0=+1.5\" (body points, a direction in the file's frame)"
        ))
    };
    let (target, d) = s.rsplit_once('=').ok_or_else(|| bad("no `=`".into()))?;
    let (points, dir) = target
        .rsplit_once('@')
        .ok_or_else(|| bad("no `@` before the direction".into()))?;
    let comps: Vec<&str> = dir.split(',').collect();
    let v: Vec<f64> = comps
        .iter()
        .map(|c| c.trim().parse::<f64>())
        .collect::<Result<_, _>>()
        .map_err(|_| {
            bad(format!(
                "direction `{}` is not three numbers",
                crate::conventions::clip(dir)
            ))
        })?;
    if v.len() != 3 {
        return Err(bad(format!(
            "the direction has {} components, not 3",
            v.len()
        )));
    }
    let names: Vec<&str> = points.split(',').map(str::trim).collect();
    let a = Adjuster::shim(
        geo,
        &format!(
            "shim {} along ({}, {}, {})",
            names.join("+"),
            v[0],
            v[1],
            v[2]
        ),
        &names,
        nalgebra::Vector3::new(v[0], v[1], v[2]),
    )
    .map_err(|e| bad(e.to_string()))?;
    Ok((a, adjustment_amount(d, &bad)?))
}

/// A hand relocation of `study`'s geometry: each coordinate moved by its
/// delta (repeated coordinates add up), evaluated like an optimum;
/// `path` names the input in messages, `rack` is the geometry file's
/// steering sweep (kept in the geometries written).
pub fn relocate(
    mut study: Study,
    moves: &[(Coordinate, f64)],
    adjustments: &[(Adjuster, f64)],
    path: &std::path::Path,
    rack: Option<crate::kinematics::SweepSpec>,
) -> Result<RunResult, AnalysisError> {
    let mut parsed: Vec<(Coordinate, f64)> = Vec::new();
    for &(c, d) in moves {
        match parsed.iter_mut().find(|(p, _)| *p == c) {
            Some(p) => p.1 += d,
            None => parsed.push((c, d)),
        }
    }
    study.variables = parsed
        .iter()
        .map(|&(c, d)| Variable::relative(&study.geometry, c, d.min(0.0), d.max(0.0)))
        .collect();
    let (problem, baseline) = evaluate_baseline(&study).map_err(optimise_error(path))?;
    // The adjusters first (the design pose solved again), then the moves
    // on the adjusted corner.
    let mut adjusted_study = study.clone();
    if !adjustments.is_empty() {
        adjusted_study.geometry = crate::kinematics::adjust::adjusted(
            &study.geometry,
            adjustments,
            &crate::kinematics::NewtonSettings::default(),
        )
        .map_err(|e| AnalysisError::Input(format!("{}: {e}", ctx(path))))?;
        adjusted_study.variables = parsed
            .iter()
            .map(|&(c, d)| Variable::relative(&adjusted_study.geometry, c, d.min(0.0), d.max(0.0)))
            .collect();
    }
    let adjusted_problem = if adjustments.is_empty() {
        None
    } else {
        Some(
            crate::optimise::StudyProblem::new(&adjusted_study)
                .map_err(crate::optimise::OptimiseError::Baseline)
                .map_err(optimise_error(path))?,
        )
    };
    let x: Vec<f64> = adjusted_study
        .variables
        .iter()
        .zip(&parsed)
        .map(|(v, (_, d))| v.baseline + d)
        .collect();
    let relocated = adjusted_problem
        .as_ref()
        .unwrap_or(&problem)
        .solve_with(&x, true)
        .map_err(|e| {
            AnalysisError::Input(format!(
                "{}: the relocated geometry cannot be evaluated: {e}",
                ctx(path)
            ))
        })?;
    let mut outcome = RunOutcome::new(&study, &baseline, &relocated, None);
    outcome.add_adjusters(adjustments, &baseline.geometry, &relocated.geometry);
    add_axle_side_effects(
        &mut outcome,
        &study,
        &baseline.geometry,
        &relocated.geometry,
        rack,
        path,
    )?;
    drop(adjusted_problem);
    drop(problem);
    Ok(RunResult {
        pictures: pictures(path, outcome.label, &baseline.geometry, &relocated.geometry)?,
        study,
        outcome,
        baseline,
        candidate: relocated,
        pareto: None,
        rack,
    })
}
