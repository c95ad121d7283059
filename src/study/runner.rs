//! Runs the cases of a bound study in parallel (rayon), with a progress bar
//! (indicatif) on stderr when it is a terminal.

use super::cases::{case_study, BoundStudy, CaseKind};
use crate::geometry::Coordinate;
use crate::optimise::{optimise, Status};
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use rayon::prelude::*;
use std::io::IsTerminal;

/// The outcome of one case.
#[derive(Debug, Clone)]
pub struct CaseOutcome {
    pub kind: CaseKind,
    pub variables: Vec<Coordinate>,
    /// `Err` when the case could not run (its message).
    pub status: Result<Status, String>,
    pub objective_baseline: f64,
    pub objective_optimum: f64,
    /// Each constraint of the base study at the optimum.
    pub constraints: Vec<f64>,
    /// Coordinates at a bound, with the side: `A5.z@upper`.
    pub active_bounds: Vec<String>,
    /// Largest |move| of any variable at the optimum, mm.
    pub largest_move: f64,
    pub iterations: usize,
    pub evaluations: usize,
    pub wall_time_s: f64,
}

fn run_case(bs: &BoundStudy, kind: &CaseKind) -> CaseOutcome {
    let study = case_study(&bs.base, kind);
    let variables: Vec<Coordinate> = study.variables.iter().map(|v| v.coordinate).collect();
    let mut out = CaseOutcome {
        kind: kind.clone(),
        variables,
        status: Err(String::new()),
        objective_baseline: f64::NAN,
        objective_optimum: f64::NAN,
        constraints: Vec::new(),
        active_bounds: Vec::new(),
        largest_move: f64::NAN,
        iterations: 0,
        evaluations: 0,
        wall_time_s: 0.0,
    };
    match optimise(&study, None) {
        Err(e) => out.status = Err(e.to_string()),
        Ok((r, base, opt)) => {
            out.status = Ok(r.status);
            out.objective_baseline = base.metric(&study.objective).0;
            out.objective_optimum = opt.metric(&study.objective).0;
            out.constraints = study
                .constraints
                .iter()
                .map(|c| opt.metric(&c.metric).0)
                .collect();
            for (v, x) in study.variables.iter().zip(&r.x) {
                if *x <= v.lower {
                    out.active_bounds.push(format!("{}@lower", v.coordinate));
                } else if *x >= v.upper {
                    out.active_bounds.push(format!("{}@upper", v.coordinate));
                }
            }
            out.largest_move = study
                .variables
                .iter()
                .zip(&r.x)
                .map(|(v, x)| (x - v.baseline).abs())
                .fold(0.0, f64::max);
            out.iterations = r.iterations;
            out.evaluations = r.evaluations;
            out.wall_time_s = r.wall_time_s;
        }
    }
    out
}

/// Runs every case; `threads` = 0 uses rayon's default pool. The outcomes
/// are in case order whatever the thread count.
pub fn run_cases(bs: &BoundStudy, threads: usize) -> Result<Vec<CaseOutcome>, String> {
    let pb = ProgressBar::with_draw_target(
        Some(bs.cases.len() as u64),
        if std::io::stderr().is_terminal() {
            ProgressDrawTarget::stderr()
        } else {
            ProgressDrawTarget::hidden()
        },
    );
    if let Ok(style) =
        ProgressStyle::with_template("{bar:40} {pos}/{len} cases, {elapsed} elapsed, ~{eta} left")
    {
        pb.set_style(style);
    }
    let work = || {
        bs.cases
            .par_iter()
            .map(|k| {
                let o = run_case(bs, k);
                pb.inc(1);
                o
            })
            .collect::<Vec<_>>()
    };
    let out = if threads == 0 {
        work()
    } else {
        rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .map_err(|e| format!("cannot start {threads} threads: {e}"))?
            .install(work)
    };
    pb.finish_and_clear();
    Ok(out)
}
