//! Runs the cases of a bound study in parallel (rayon); a callback reports
//! each finished case (the command-line tool draws a progress bar with it).

use super::cases::{Base, BoundStudy, CaseKind};
use crate::optimise::kc_study::{optimise_kc, KcObjective, KcStudyError};
use crate::optimise::{optimise, OptimiseError, Status};

pub use super::parallel::{RunError, MAX_THREADS};

/// Why a case could not run.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum CaseError {
    #[error(transparent)]
    Study(#[from] OptimiseError),
    #[error(transparent)]
    Kc(#[from] KcStudyError),
}

/// How a case ended.
#[derive(Debug, Clone, PartialEq)]
pub enum CaseStatus {
    /// The optimisation ran and ended with this status.
    Solved(Status),
    /// The case could not run.
    Failed(CaseError),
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
    /// Largest |move| of any length variable at the optimum (a point, an
    /// adjuster), mm; a rate's factor is not a length (0 when only rates
    /// move).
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
    pub fn unsolved(bs: &BoundStudy, index: usize, study: &Base) -> CaseOutcome {
        let kind = &bs.cases[index];
        CaseOutcome {
            index,
            kind: kind.clone(),
            label: bs.base.label(kind),
            variables: study.variable_names(),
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
    let study = bs.base.case(&bs.cases[index]);
    let mut out = CaseOutcome::unsolved(bs, index, &study);
    // (status, objective at baseline and optimum, constraints, x, counts)
    let solved = match &study {
        Base::Kinematic(s) => optimise(s).map_err(CaseError::from).map(|run| {
            let r = run.result;
            (
                r.status,
                run.baseline.value(&s.objective.metric).value,
                run.optimum.value(&s.objective.metric).value,
                s.constraints
                    .iter()
                    .map(|c| run.optimum.value(&c.metric).value)
                    .collect::<Vec<f64>>(),
                r.x,
                r.iterations,
                r.evaluations,
            )
        }),
        Base::Kc(k) => optimise_kc(k, &mut ()).map_err(CaseError::from).map(|run| {
            let kinematic = |s: &crate::optimise::kc_study::KcSolved, m| -> f64 {
                s.kinematic.as_ref().map_or(f64::NAN, |q| q.value(m).value)
            };
            let objective = |s: &crate::optimise::kc_study::KcSolved| -> f64 {
                match (&k.objective, &k.kinematic) {
                    (KcObjective::Compliance { function, .. }, _) => {
                        s.value(function).map_or(f64::NAN, |v| v.value)
                    }
                    (KcObjective::Kinematic, Some(st)) => kinematic(s, &st.objective.metric),
                    (KcObjective::Kinematic, None) => f64::NAN,
                }
            };
            let mut constraints: Vec<f64> = k
                .kinematic
                .iter()
                .flat_map(|st| &st.constraints)
                .map(|c| kinematic(&run.optimum, &c.metric))
                .collect();
            constraints.extend(
                k.constraints
                    .iter()
                    .map(|c| run.optimum.value(&c.function).map_or(f64::NAN, |v| v.value)),
            );
            (
                run.result.status,
                objective(&run.baseline),
                objective(&run.optimum),
                constraints,
                run.result.x,
                run.result.iterations,
                run.result.evaluations,
            )
        }),
    };
    match solved {
        Err(e) => out.status = CaseStatus::Failed(e),
        Ok((status, base, opt, constraints, x, iterations, evaluations)) => {
            out.status = CaseStatus::Solved(status);
            out.objective_baseline = base;
            out.objective_optimum = opt;
            out.constraints = constraints;
            let bounds = study.bounds();
            let baseline = study.baseline();
            for ((name, (lo, hi, _)), v) in out.variables.iter().zip(&bounds).zip(&x) {
                if *v <= *lo {
                    out.active_bounds.push(format!("{name}@lower"));
                } else if *v >= *hi {
                    out.active_bounds.push(format!("{name}@upper"));
                }
            }
            out.largest_move = bounds
                .iter()
                .zip(x.iter().zip(&baseline))
                .filter(|((_, _, mm), _)| *mm)
                .map(|(_, (v, b))| (v - b).abs())
                .fold(0.0, f64::max);
            out.iterations = iterations;
            out.evaluations = evaluations;
            out.optimum = x;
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
