//! Runs the cases of a bound study in parallel (rayon); a callback reports
//! each finished case (the command-line tool draws a progress bar with it).

use super::cases::{case_study, BoundStudy, CaseKind};
use crate::optimise::{optimise, OptimiseError, Status, Study};

pub use super::parallel::{RunError, MAX_THREADS};

/// How a case ended.
#[derive(Debug, Clone, PartialEq)]
pub enum CaseStatus {
    /// The optimisation ran and ended with this status.
    Solved(Status),
    /// The case could not run.
    Failed(OptimiseError),
}

impl CaseStatus {
    pub fn name(&self) -> &'static str {
        match self {
            CaseStatus::Solved(s) => s.name(),
            CaseStatus::Failed(_) => "error",
        }
    }
    pub fn is_converged(&self) -> bool {
        *self == CaseStatus::Solved(Status::Converged)
    }
}

/// The outcome of one case.
#[derive(Debug, Clone, PartialEq)]
pub struct CaseOutcome {
    /// Index in the bound study's case list.
    pub index: usize,
    pub kind: CaseKind,
    pub label: String,
    pub variables: Vec<String>,
    pub status: CaseStatus,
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
    /// The optimum's variables, in the case's order (`variables`), mm;
    /// empty when the case could not run.
    pub optimum: Vec<f64>,
}

impl CaseOutcome {
    /// Case `index` before it is solved: what it is (kind, label, its
    /// variables' names), no numbers yet. Both a run and a shard read back
    /// start from it.
    pub fn unsolved(bs: &BoundStudy, index: usize, study: &Study) -> CaseOutcome {
        let kind = &bs.cases[index];
        CaseOutcome {
            index,
            kind: kind.clone(),
            label: kind.label(&bs.base),
            variables: (0..study.variables.len())
                .map(|i| study.variable_name(i))
                .collect(),
            status: CaseStatus::Solved(Status::Unsolved),
            objective_baseline: f64::NAN,
            objective_optimum: f64::NAN,
            constraints: Vec::new(),
            active_bounds: Vec::new(),
            largest_move: f64::NAN,
            iterations: 0,
            evaluations: 0,
            optimum: Vec::new(),
        }
    }
}

/// Runs case `index`.
pub fn run_case(bs: &BoundStudy, index: usize) -> CaseOutcome {
    let study = case_study(&bs.base, &bs.cases[index]);
    let mut out = CaseOutcome::unsolved(bs, index, &study);
    match optimise(&study) {
        Err(e) => out.status = CaseStatus::Failed(e),
        Ok(run) => {
            let r = &run.result;
            out.status = CaseStatus::Solved(r.status);
            out.objective_baseline = run.baseline.value(&study.objective.metric).value;
            out.objective_optimum = run.optimum.value(&study.objective.metric).value;
            out.constraints = study
                .constraints
                .iter()
                .map(|c| run.optimum.value(&c.metric).value)
                .collect();
            for (i, (v, x)) in study.variables.iter().zip(&r.x).enumerate() {
                let name = study.variable_name(i);
                if *x <= v.lower {
                    out.active_bounds.push(format!("{name}@lower"));
                } else if *x >= v.upper {
                    out.active_bounds.push(format!("{name}@upper"));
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
            out.optimum = r.x.clone();
        }
    }
    out
}

/// Runs the cases `indices` (in that order in the output); `threads` = 0
/// uses one per core. The outcomes do not depend on the thread count.
pub fn run_cases(
    bs: &BoundStudy,
    indices: &[usize],
    threads: usize,
    done: &(dyn Fn() + Sync),
) -> Result<Vec<CaseOutcome>, RunError> {
    super::parallel::map_items(
        indices,
        threads,
        || (),
        |_, &i| {
            let o = run_case(bs, i);
            done();
            o
        },
    )
}
