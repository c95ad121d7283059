//! Hard-point optimisation: move chosen coordinates within box limits to
//! minimise a measure of a kinematic curve subject to constraints.
//!
//! Problem: min f(x) subject to l ≤ x ≤ u and g_lo ≤ g_i(x) ≤ g_hi, with x
//! the variables' absolute coordinates (mm), f and g_i study metrics
//! ([`measures`]) whose gradients come from the exact sensitivities.
//!
//! * [`augmented_lagrangian`]: the L-BFGS method. Each two-sided constraint
//!   is two inequalities c(x) ≤ 0; the outer loop minimises the PHR
//!   augmented Lagrangian
//!   Φ(x) = f(x) + Σ_i (max(0, λ_i + μ·c_i(x))² − λ_i²)/(2μ)
//!   over the box with [`projected_lbfgs`] (an argmin `Solver`: L-BFGS
//!   directions on the free variables, projected Armijo backtracking, so
//!   every bound holds exactly), then updates λ_i ← max(0, λ_i + μ·c_i) and
//!   raises μ tenfold when the violation fails to fall by 4×.
//! * KKT measure: ‖P(x − ∇L) − x‖∞ with ∇L = ∇f + Σ λ_i ∇c_i and P the
//!   projection onto the box: zero exactly at a first-order point.

pub mod augmented_lagrangian;
pub mod evaluator;
pub mod measures;
pub mod projected_lbfgs;
pub mod qp_step;
pub mod result;
pub mod ride_height;
pub mod sqp;
pub mod study;

pub use result::{OptimisationResult, Status};

use crate::Error;
use evaluator::{Evaluator, Solved};
use std::path::Path;
use study::{SolverMethod, Study};

/// The evaluator of a study and its evaluated baseline; an error when the
/// baseline itself does not assemble (bad input).
pub fn evaluate_baseline(study: &Study) -> Result<(Evaluator<'_>, Solved), Error> {
    let ctx = || study.path.display().to_string();
    let ev = Evaluator::new(study).map_err(|source| Error::Baseline {
        context: ctx(),
        source,
    })?;
    let baseline = ev
        .solve(&study.baseline())
        .map_err(|source| Error::Baseline {
            context: ctx(),
            source,
        })?;
    Ok((ev, baseline))
}

/// Runs a study's optimisation; returns the result with the baseline and
/// optimum evaluations.
pub fn optimise(
    study: &Study,
    dump_qp: Option<&Path>,
) -> Result<(OptimisationResult, Solved, Solved), Error> {
    let ctx = || study.path.display().to_string();
    let (ev, baseline) = evaluate_baseline(study)?;
    let result = match study.solver.method {
        SolverMethod::Lbfgs => {
            augmented_lagrangian::solve(study, &ev).map_err(|e| Error::Optimiser {
                context: ctx(),
                message: e.to_string(),
            })?
        }
        SolverMethod::Qp => sqp::solve(study, &ev, dump_qp).map_err(|e| Error::Optimiser {
            context: ctx(),
            message: e,
        })?,
    };
    let optimum = ev.solve(&result.x).map_err(|e| Error::Optimiser {
        context: ctx(),
        message: format!("the reported point does not evaluate: {e}"),
    })?;
    Ok((result, baseline, optimum))
}
