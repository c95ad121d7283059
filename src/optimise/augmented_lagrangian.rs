//! The L-BFGS method: an augmented-Lagrangian outer loop around
//! [`super::projected_lbfgs`]. See the module docs of [`super`] for the
//! formulas.

use super::evaluator::{Evaluator, Solved};
use super::projected_lbfgs::{
    project, projected_gradient_norm, BoxProblem, LbfgsState, ProjectedLbfgs,
};
use super::result::{OptimisationResult, Status};
use super::study::Study;
use argmin::core::{Executor, State, TerminationReason};
use nalgebra::DVector;
use std::cell::RefCell;
use std::time::Instant;

/// Initial penalty parameter and its growth factor.
const MU_START: f64 = 10.0;
const MU_GROWTH: f64 = 10.0;
const MU_MAX: f64 = 1e12;
/// Inner tolerance of the first outer iteration and its reduction per outer iteration.
const INNER_TOL_START: f64 = 1e-4;
const INNER_TOL_FACTOR: f64 = 0.1;

/// One inequality c(x) = sign·(g(x) − bound) ≤ 0 of constraint `index`.
#[derive(Debug, Clone, Copy)]
pub struct Inequality {
    pub index: usize,
    pub sign: f64,
    pub bound: f64,
}

/// The study's constraints as inequalities.
pub fn inequalities(study: &Study) -> Vec<Inequality> {
    let mut v = Vec::new();
    for (index, c) in study.constraints.iter().enumerate() {
        if let Some(b) = c.min {
            v.push(Inequality {
                index,
                sign: -1.0,
                bound: b,
            });
        }
        if let Some(b) = c.max {
            v.push(Inequality {
                index,
                sign: 1.0,
                bound: b,
            });
        }
    }
    v
}

/// Values and gradients of every inequality at a solved point.
pub fn inequality_values(study: &Study, ineqs: &[Inequality], s: &Solved) -> Vec<(f64, Vec<f64>)> {
    let metrics: Vec<(f64, Vec<f64>)> = study
        .constraints
        .iter()
        .map(|c| s.metric(&c.metric))
        .collect();
    ineqs
        .iter()
        .map(|q| {
            let (g, gg) = &metrics[q.index];
            (
                q.sign * (g - q.bound),
                gg.iter().map(|v| q.sign * v).collect(),
            )
        })
        .collect()
}

/// The multiplier of each constraint from those of its inequalities:
/// λ_max − λ_min (+ pushes down on the metric).
pub fn constraint_multipliers(study: &Study, ineqs: &[Inequality], lambda: &[f64]) -> Vec<f64> {
    (0..study.constraints.len())
        .map(|i| {
            ineqs
                .iter()
                .zip(lambda)
                .filter(|(q, _)| q.index == i)
                .map(|(q, l)| q.sign * l)
                .sum()
        })
        .collect()
}

/// Largest violation max(0, c_i).
pub fn max_violation(values: &[(f64, Vec<f64>)]) -> f64 {
    values.iter().map(|(c, _)| c.max(0.0)).fold(0.0, f64::max)
}

/// The KKT measure ‖P(x − ∇L) − x‖∞ for multipliers `lambda`.
pub fn kkt_measure(study: &Study, s: &Solved, values: &[(f64, Vec<f64>)], lambda: &[f64]) -> f64 {
    let (_, gf) = s.metric(&study.objective);
    let mut g = DVector::from_vec(gf);
    for ((_, gc), l) in values.iter().zip(lambda) {
        g += DVector::from_vec(gc.clone()) * *l;
    }
    let (lo, hi) = bounds(study);
    projected_gradient_norm(&DVector::from_vec(s.x.clone()), &g, &lo, &hi)
}

pub fn bounds(study: &Study) -> (Vec<f64>, Vec<f64>) {
    (
        study.variables.iter().map(|v| v.lower).collect(),
        study.variables.iter().map(|v| v.upper).collect(),
    )
}

/// The augmented Lagrangian for fixed λ, μ, as a box problem.
struct AlProblem<'e, 's> {
    ev: &'e Evaluator<'s>,
    ineqs: &'e [Inequality],
    lambda: Vec<f64>,
    mu: f64,
    lower: Vec<f64>,
    upper: Vec<f64>,
    last: RefCell<Option<Solved>>,
}

impl BoxProblem for AlProblem<'_, '_> {
    fn lower(&self) -> &[f64] {
        &self.lower
    }
    fn upper(&self) -> &[f64] {
        &self.upper
    }
    fn value_gradient(&self, x: &DVector<f64>) -> Result<(f64, DVector<f64>), String> {
        let s = self.ev.solve(x.as_slice()).map_err(|e| {
            format!(
                "trial point rejected ({}): {e}",
                self.ev.describe(x.as_slice())
            )
        })?;
        let study = self.ev.study;
        let (f, gf) = s.metric(&study.objective);
        let mut value = f;
        let mut grad = DVector::from_vec(gf);
        for ((c, gc), l) in inequality_values(study, self.ineqs, &s)
            .iter()
            .zip(&self.lambda)
        {
            let t = (l + self.mu * c).max(0.0);
            value += (t * t - l * l) / (2.0 * self.mu);
            if t > 0.0 {
                grad += DVector::from_vec(gc.clone()) * t;
            }
        }
        *self.last.borrow_mut() = Some(s);
        Ok((value, grad))
    }
}

/// Runs the L-BFGS method on `study` from its baseline.
pub fn solve(study: &Study, ev: &Evaluator) -> Result<OptimisationResult, argmin::core::Error> {
    solve_from(study, ev, &study.baseline(), None)
}

/// Runs the L-BFGS method from `x0`, with starting multipliers `lambda0`
/// (one per inequality of [`inequalities`]; zero when `None`).
pub fn solve_from(
    study: &Study,
    ev: &Evaluator,
    x0: &[f64],
    lambda0: Option<&[f64]>,
) -> Result<OptimisationResult, argmin::core::Error> {
    let t0 = Instant::now();
    let ineqs = inequalities(study);
    let (lower, upper) = bounds(study);
    let settings = &study.solver;
    let mut x = project(&DVector::from_vec(x0.to_vec()), &lower, &upper);
    let mut lambda = match lambda0 {
        Some(l) if l.len() == ineqs.len() => l.iter().map(|v| v.max(0.0)).collect(),
        _ => vec![0.0; ineqs.len()],
    };
    let mut mu = MU_START;
    let mut prev_violation = f64::INFINITY;
    let mut iterations = 0;
    let mut log = Vec::new();
    let mut best_feasible: Option<(f64, DVector<f64>)> = None;
    let mut least_violating: Option<(f64, DVector<f64>)> = None;
    let mut status = Status::Unsolved;
    let mut outer = 0;
    let mut kkt = f64::NAN;
    let mut violation = f64::NAN;
    let mut solver = ProjectedLbfgs::new(settings.kkt_tolerance);
    while outer < settings.max_outer_iterations.max(1) {
        outer += 1;
        // Inexact inner solves while the multipliers are still far off.
        let inner_tol = if ineqs.is_empty() {
            settings.kkt_tolerance
        } else {
            (INNER_TOL_START * INNER_TOL_FACTOR.powi(outer as i32 - 1)).max(settings.kkt_tolerance)
        };
        let problem = AlProblem {
            ev,
            ineqs: &ineqs,
            lambda: lambda.clone(),
            mu,
            lower: lower.clone(),
            upper: upper.clone(),
            last: RefCell::new(None),
        };
        let res = Executor::new(problem, solver.with_tolerance(inner_tol))
            .configure(|s: LbfgsState| s.param(x.clone()).max_iters(settings.max_iterations as u64))
            .run()?;
        iterations += res.state.get_iter() as usize;
        log.extend(res.solver.log.iter().cloned());
        solver = res.solver;
        let reason = res.state.get_termination_reason().cloned();
        x = res.state.get_param().cloned().unwrap_or(x);
        let s = ev
            .solve(x.as_slice())
            .map_err(|e| argmin::core::Error::msg(e.to_string()))?;
        let values = inequality_values(study, &ineqs, &s);
        violation = max_violation(&values);
        let new_lambda: Vec<f64> = values
            .iter()
            .zip(&lambda)
            .map(|((c, _), l)| (l + mu * c).max(0.0))
            .collect();
        kkt = kkt_measure(study, &s, &values, &new_lambda);
        let f = s.metric(&study.objective).0;
        if violation <= settings.feasibility_tolerance
            && best_feasible.as_ref().is_none_or(|(bf, _)| f < *bf)
        {
            best_feasible = Some((f, x.clone()));
        }
        if least_violating.as_ref().is_none_or(|(v, _)| violation < *v) {
            least_violating = Some((violation, x.clone()));
        }
        lambda = new_lambda;
        let inner_done = matches!(reason, Some(TerminationReason::SolverConverged));
        if violation <= settings.feasibility_tolerance && kkt <= settings.kkt_tolerance {
            status = Status::Converged;
            break;
        }
        if ineqs.is_empty() {
            status = if inner_done {
                Status::Converged
            } else if matches!(reason, Some(TerminationReason::MaxItersReached)) {
                Status::MaxIterations
            } else {
                Status::Stalled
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
        status = if violation > settings.feasibility_tolerance {
            Status::Infeasible
        } else {
            Status::MaxIterations
        };
    }
    // Report the best feasible point, else the least violating one.
    let reported = match status {
        Status::Converged => x,
        _ => best_feasible
            .map(|(_, p)| p)
            .or(least_violating.map(|(_, p)| p))
            .unwrap_or(x),
    };
    let multipliers = constraint_multipliers(study, &ineqs, &lambda);
    Ok(OptimisationResult {
        status,
        x: reported.as_slice().to_vec(),
        iterations,
        outer_iterations: outer,
        evaluations: ev.evaluations(),
        wall_time_s: t0.elapsed().as_secs_f64(),
        kkt,
        max_violation: violation,
        multipliers,
        log,
    })
}
