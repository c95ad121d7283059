//! The L-BFGS method: a PHR augmented-Lagrangian outer loop around the
//! projected L-BFGS of [`super::lbfgs`].
//!
//! Each constraint is one or two inequalities c(x) ≤ 0 ([`super::kkt`]).
//! The outer loop minimises
//! Φ(x) = f(x) + Σ_k (max(0, λ_k + μ·c_k(x))² − λ_k²)/(2μ)
//! over the box (every bound held exactly by projection), then updates
//! λ_k ← max(0, λ_k + μ·c_k) and raises μ tenfold when the violation fails
//! to fall by 4×. Inner solves are inexact while the multipliers are still
//! far off (tolerance 1e-4, ten times tighter each outer iteration, down to
//! the KKT tolerance).

use super::kkt::{
    constraint_multipliers, inequalities, inequality_values, Inequality, Snapshot, Tracker,
};
use super::lbfgs::{project, BoxProblem, LbfgsState, ProjectedLbfgs};
use super::problem::Problem;
use super::result::{Convergence, OptimisationResult, Reported, Status};
use super::settings::SolverSettings;
use argmin::core::{Executor, State, TerminationReason};
use nalgebra::DVector;
use std::cell::Cell;

/// Initial penalty parameter and its growth factor.
const MU_START: f64 = 10.0;
const MU_GROWTH: f64 = 10.0;
const MU_MAX: f64 = 1e12;
/// Inner tolerance of the first outer iteration and its reduction per outer iteration.
const INNER_TOL_START: f64 = 1e-4;
const INNER_TOL_FACTOR: f64 = 0.1;

/// The augmented Lagrangian for fixed λ, μ, as a box problem.
struct AlProblem<'p, P: Problem> {
    problem: &'p P,
    ineqs: &'p [Inequality],
    lambda: Vec<f64>,
    mu: f64,
    lower: Vec<f64>,
    upper: Vec<f64>,
    evaluations: &'p Cell<usize>,
}

impl<P: Problem> BoxProblem for AlProblem<'_, P> {
    fn lower(&self) -> &[f64] {
        &self.lower
    }
    fn upper(&self) -> &[f64] {
        &self.upper
    }
    fn stopped(&self) -> bool {
        self.problem.stopped()
    }
    fn value_gradient(&self, x: &DVector<f64>) -> Result<(f64, DVector<f64>), String> {
        self.evaluations.set(self.evaluations.get() + 1);
        let e = self.problem.evaluate(x.as_slice()).map_err(|e| {
            format!(
                "trial point rejected ({}): {e}",
                self.problem.describe(x.as_slice())
            )
        })?;
        let mut value = e.objective.value;
        let mut grad = DVector::from_vec(e.objective.gradient.clone());
        for ((c, gc), l) in inequality_values(self.ineqs, &e).iter().zip(&self.lambda) {
            let t = (l + self.mu * c).max(0.0);
            value += (t * t - l * l) / (2.0 * self.mu);
            if t > 0.0 {
                grad += DVector::from_vec(gc.clone()) * t;
            }
        }
        Ok((value, grad))
    }
}

/// Why a run ended when its caller stopped it.
const STOPPED: &str = "stopped by the caller";

/// Runs the method from `x0` (projected onto the box) with starting
/// inequality multipliers `lambda0` (zero when `None`). `Err` only when the
/// starting point itself is rejected.
pub fn solve<P: Problem>(
    problem: &P,
    x0: &[f64],
    lambda0: Option<&[f64]>,
    settings: &SolverSettings,
) -> Result<OptimisationResult, P::Rejection> {
    let t0 = crate::clock::Stopwatch::start();
    let ineqs = inequalities(problem.limits());
    let (lower, upper) = (problem.bounds().0.to_vec(), problem.bounds().1.to_vec());
    let evaluations = Cell::new(1);
    let mut x = project(&DVector::from_vec(x0.to_vec()), &lower, &upper);
    let start = problem.evaluate(x.as_slice())?;
    let mut lambda: Vec<f64> = match lambda0 {
        Some(l) if l.len() == ineqs.len() => l.iter().map(|v| v.max(0.0)).collect(),
        _ => vec![0.0; ineqs.len()],
    };
    let mut last = Snapshot::of(x.as_slice(), &start, &ineqs, &lambda, &lower, &upper);
    let mut tracker = Tracker::default();
    tracker.record(&last, settings.feasibility_tolerance);
    let mut mu = MU_START;
    let mut prev_violation = f64::INFINITY;
    let mut iterations = 0;
    let mut log = Vec::new();
    let mut status = Status::Unsolved;
    let mut outer = 0;
    let mut solver = ProjectedLbfgs::new(settings.kkt_tolerance);
    while outer < settings.max_outer_iterations.max(1) {
        if problem.stopped() {
            log.push(format!("outer iteration {}: {STOPPED}", outer + 1));
            status = Status::Interrupted;
            break;
        }
        outer += 1;
        let inner_tol = if ineqs.is_empty() {
            settings.kkt_tolerance
        } else {
            (INNER_TOL_START * INNER_TOL_FACTOR.powi(outer as i32 - 1)).max(settings.kkt_tolerance)
        };
        let al = AlProblem {
            problem,
            ineqs: &ineqs,
            lambda: lambda.clone(),
            mu,
            lower: lower.clone(),
            upper: upper.clone(),
            evaluations: &evaluations,
        };
        let run = Executor::new(al, solver.with_tolerance(inner_tol))
            .configure(|s: LbfgsState| s.param(x.clone()).max_iters(settings.max_iterations as u64))
            .run();
        let res = match run {
            Ok(r) => r,
            Err(e) => {
                log.push(format!(
                    "outer iteration {outer}: the inner solver stopped: {e}"
                ));
                status = if problem.stopped() {
                    Status::Interrupted
                } else {
                    Status::Stalled
                };
                break;
            }
        };
        iterations += res.state.get_iter() as usize;
        log.extend(res.solver.log.iter().cloned());
        solver = res.solver;
        let reason = res.state.get_termination_reason().cloned();
        x = res.state.get_param().cloned().unwrap_or(x);
        if problem.stopped() {
            // The last evaluated outer point is reported.
            log.push(format!("outer iteration {outer}: {STOPPED}"));
            status = Status::Interrupted;
            break;
        }
        evaluations.set(evaluations.get() + 1);
        let e = match problem.evaluate(x.as_slice()) {
            Ok(e) => e,
            Err(err) => {
                log.push(format!(
                    "outer iteration {outer}: the inner solver's point is rejected: {err}"
                ));
                status = Status::Stalled;
                break;
            }
        };
        let values = inequality_values(&ineqs, &e);
        lambda = values
            .iter()
            .zip(&lambda)
            .map(|((c, _), l)| (l + mu * c).max(0.0))
            .collect();
        last = Snapshot::of(x.as_slice(), &e, &ineqs, &lambda, &lower, &upper);
        tracker.record(&last, settings.feasibility_tolerance);
        let violation = last.violation;
        if violation <= settings.feasibility_tolerance && last.kkt <= settings.kkt_tolerance {
            status = Status::Converged;
            break;
        }
        if ineqs.is_empty() {
            status = match reason {
                Some(TerminationReason::SolverConverged) => Status::Converged,
                Some(TerminationReason::MaxItersReached) => Status::MaxIterations,
                _ => Status::Stalled,
            };
            break;
        }
        if violation > settings.feasibility_tolerance && violation > 0.25 * prev_violation {
            if mu >= MU_MAX {
                log.push(format!("penalty at its limit {mu:e} with violation {violation:e}: the constraints cannot be met"));
                status = Status::Infeasible;
                break;
            }
            mu *= MU_GROWTH;
        }
        prev_violation = violation;
    }
    if status == Status::Unsolved {
        // Out of outer iterations: not converged; infeasibility is not proven.
        status = Status::MaxIterations;
    }
    let (reported, snap) = report(status, last, tracker);
    Ok(OptimisationResult {
        status,
        converged_by: (status == Status::Converged).then_some(Convergence::Kkt),
        ties: None,
        reported,
        multipliers: constraint_multipliers(problem.limits().len(), &ineqs, &snap.lambda),
        x: snap.x,
        objective: snap.objective,
        constraints: snap.constraints,
        kkt: snap.kkt,
        max_violation: snap.violation,
        iterations,
        outer_iterations: outer,
        evaluations: evaluations.get(),
        wall_time_s: t0.seconds(),
        log,
    })
}

/// The reported point: the last iterate when converged, else the best
/// feasible one, else the least violating one.
pub(crate) fn report(status: Status, last: Snapshot, tracker: Tracker) -> (Reported, Snapshot) {
    if status == Status::Converged {
        return (Reported::LastIterate, last);
    }
    if let Some(b) = tracker.best_feasible {
        if b.x == last.x {
            return (Reported::LastIterate, last);
        }
        return (Reported::BestFeasible, b);
    }
    match tracker.least_violating {
        Some(l) if l.x != last.x => (Reported::LeastViolating, l),
        _ => (Reported::LastIterate, last),
    }
}
