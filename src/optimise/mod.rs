//! Hard-point optimisation: move chosen coordinates within box limits to
//! minimise a measure of a kinematic curve subject to constraints.
//!
//! Problem: min f(x) subject to l ≤ x ≤ u and g_lo ≤ g_i(x) ≤ g_hi, with x
//! the variables' absolute coordinates (mm), f and g_i study metrics
//! ([`measures`]) whose gradients come from the exact sensitivities.
//!
//! * [`problem`]: the problem trait both solvers take, with the functions'
//!   structure (RMS, range, absolute value, least squares).
//! * [`augmented_lagrangian`] over [`lbfgs`]: projected L-BFGS (an argmin
//!   `Solver`, bounds exact by projection) in a PHR augmented Lagrangian.
//! * [`sqp`] over its QP subproblem: a trust-region sequential-QP method on Clarabel.
//! * [`kkt`]: the KKT measure ‖P(x − ∇L) − x‖∞ (P the projection onto the
//!   box) both report, the inequalities, the multipliers.
//! * [`study`], [`measures`] (one file per kind of objective or
//!   constraint), [`solved`] (a solved candidate), [`evaluator`],
//!   [`ride_height`], [`axle`]: a suspension study as a problem;
//!   [`outcome`]: its typed result.

pub mod augmented_lagrangian;
pub mod axle;
mod builder;
pub mod evaluator;
pub mod kc_study;
pub mod kkt;
pub mod lbfgs;
pub mod measures;
pub mod observer;
pub mod outcome;
pub mod pareto;
pub mod problem;
pub(crate) mod qp;
pub mod result;
pub mod ride_height;
pub mod settings;
pub mod solved;
pub mod sqp;
pub mod study;

pub use builder::StudyBuilder;
pub use evaluator::{Rejection, Solved, StudyProblem};
pub use outcome::RunOutcome;
pub use problem::{Evaluation, Limits, Problem, Structure, Value};
pub use result::{Convergence, OptimisationResult, Reported, Status, Ties, TIE};
pub use settings::{SolverMethod, SolverSettings};
pub use study::{Constraint, Objective, Study, StudyError, Target, Variable};

pub use observer::{Observer, QpDump, QpRecorder};

/// Why a study could not be optimised (bad input, not how it ended).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum OptimiseError {
    #[error("the baseline geometry cannot be evaluated: {0}")]
    Baseline(Rejection),
    #[error("the reported point cannot be evaluated: {0}")]
    Reported(Rejection),
    #[error("a derived study is not valid: {0}")]
    Setup(StudyError),
}

/// The result of an optimisation with the evaluated baseline and optimum.
#[derive(Debug, Clone)]
pub struct Run {
    pub result: OptimisationResult,
    /// The method that ran (`auto` resolved).
    pub method: SolverMethod,
    pub baseline: Solved,
    pub optimum: Solved,
}

impl Run {
    /// The typed outcome for reports.
    pub fn outcome(&self, study: &Study) -> RunOutcome {
        RunOutcome::new(
            study,
            &self.baseline,
            &self.optimum,
            Some((&self.result, self.method)),
        )
    }
}

/// The problem of a study and its evaluated baseline; an error when the
/// baseline itself does not assemble (bad input).
pub fn evaluate_baseline(study: &Study) -> Result<(StudyProblem<'_>, Solved), OptimiseError> {
    let p = StudyProblem::new(study).map_err(OptimiseError::Baseline)?;
    let b = p
        .solve_with(&study.baseline(), true)
        .map_err(OptimiseError::Baseline)?;
    Ok((p, b))
}

/// Runs a study's optimisation from its baseline.
pub fn optimise(study: &Study) -> Result<Run, OptimiseError> {
    optimise_observed(study, &mut ())
}

/// As [`optimise`], shown to `observer` as it runs (every QP, every iterate).
pub fn optimise_observed(study: &Study, observer: &mut dyn Observer) -> Result<Run, OptimiseError> {
    let (p, baseline) = evaluate_baseline(study)?;
    optimise_from(study, &p, baseline, &study.baseline(), observer)
}

/// Runs a study's optimisation from `x0`.
pub fn optimise_from(
    study: &Study,
    p: &StudyProblem,
    baseline: Solved,
    x0: &[f64],
    observer: &mut dyn Observer,
) -> Result<Run, OptimiseError> {
    let method = study.method();
    let result = match method {
        SolverMethod::Qp => sqp::solve(p, x0, &study.solver, observer),
        _ => augmented_lagrangian::solve(&Watched::new(p, observer), x0, None, &study.solver),
    }
    .map_err(OptimiseError::Baseline)?;
    let optimum = p
        .solve_with(&result.x, true)
        .map_err(OptimiseError::Reported)?;
    Ok(Run {
        result,
        method,
        baseline,
        optimum,
    })
}

/// A problem whose evaluations are shown to an observer: each evaluated
/// point that lowers the objective below every earlier one is an iterate
/// ([`Observer::iterate`]) of the augmented-Lagrangian L-BFGS path, which
/// has no iterate hook of its own, and the observer's
/// [`Observer::stopped`] is the problem's. The numbers are the inner
/// problem's.
struct Watched<'a, 'o, P: Problem> {
    inner: &'a P,
    observer: std::cell::RefCell<&'o mut dyn Observer>,
    best: std::cell::Cell<f64>,
}

impl<'a, 'o, P: Problem> Watched<'a, 'o, P> {
    fn new(inner: &'a P, observer: &'o mut dyn Observer) -> Self {
        Watched {
            inner,
            observer: std::cell::RefCell::new(observer),
            best: std::cell::Cell::new(f64::INFINITY),
        }
    }
}

impl<P: Problem> Problem for Watched<'_, '_, P> {
    type Rejection = P::Rejection;
    fn bounds(&self) -> (&[f64], &[f64]) {
        self.inner.bounds()
    }
    fn limits(&self) -> &[Limits] {
        self.inner.limits()
    }
    fn evaluate(&self, x: &[f64]) -> Result<Evaluation, Self::Rejection> {
        let e = self.inner.evaluate(x)?;
        let f = e.objective.value;
        if f < self.best.get() {
            self.best.set(f);
            self.observer.borrow_mut().iterate(x, f);
        }
        Ok(e)
    }
    fn describe(&self, x: &[f64]) -> String {
        self.inner.describe(x)
    }
    fn is_smooth(&self, eval: &Evaluation) -> bool {
        self.inner.is_smooth(eval)
    }
    fn stopped(&self) -> bool {
        self.observer.borrow().stopped()
    }
}
