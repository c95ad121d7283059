//! Pareto fronts of two measures by the ε-constraint method.
//!
//! With the study's objective f₁ and a second measure f₂ (`[pareto]
//! against`), every front point solves
//!
//! min f₁(x)  subject to the study's constraints and f₂(x) ≤ ε_k,
//!
//! for ε_k = f₂(x₁*) − k/(N−1)·(f₂(x₁*) − f₂*), k = 0..N−1, where x₁* is the
//! study's own optimum and f₂* the least f₂ under the study's constraints
//! (a second single-objective solve). Point 0 is x₁* (its ε does not bind);
//! the points are solved from the f₂ end: point N−1 starts from the f₂
//! optimum and point k from point k+1 (warm start), a start that is
//! feasible for the looser ε_k, so no solve begins infeasible. A first
//! attempt that has not converged within 60 iterations is restarted from
//! its own last point (a fresh trust region and Hessian), then from the f₂
//! optimum. Every point is a constrained optimum with its own status; a
//! point that does not converge is kept and marked.
//!
//! The **knee** is the point farthest from the straight line joining the
//! two ends in coordinates normalised by the ends' spans (the point of
//! largest "bend"); the **baseline** is the study's starting design.

use super::measures::StudyMetric;
use super::result::Status;
use super::settings::SolverSettings;
use super::study::{Constraint, Objective, Study};
use super::{evaluate_baseline, optimise_from, OptimiseError, Run};
use serde::Serialize;

/// Iterations of a front point's first (warm-started) attempt.
const FIRST_ATTEMPT_ITERATIONS: usize = 60;

/// What a front asks for.
#[derive(Debug, Clone, PartialEq)]
pub struct ParetoSpec {
    /// The second measure f₂ (a constraint metric).
    pub against: StudyMetric,
    /// Number of front points N (≥ 2).
    pub points: usize,
}

/// One point of a front.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FrontPoint {
    /// The ε-constraint bound on f₂ (`None` at point 0, where it does not bind).
    pub epsilon: Option<f64>,
    /// f₁ at the point.
    pub objective: f64,
    /// f₂ at the point.
    pub against: f64,
    pub status: Status,
    pub kkt: f64,
    pub max_violation: f64,
    pub iterations: usize,
    /// The variables (absolute coordinates, mm).
    pub x: Vec<f64>,
}

/// A computed front.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Front {
    pub objective_name: String,
    pub objective_unit: &'static str,
    pub against_name: String,
    pub against_unit: &'static str,
    /// (f₁, f₂) of the baseline.
    pub baseline: [f64; 2],
    /// The least f₂ under the study's constraints (single-objective optimum).
    pub against_optimum: f64,
    pub against_optimum_status: Status,
    pub points: Vec<FrontPoint>,
    /// Index of the knee point.
    pub knee: usize,
    /// On the terminal, not in the files (it varies between runs).
    #[serde(skip)]
    pub wall_time_s: f64,
}

impl Front {
    /// Whether every point converged.
    pub fn all_converged(&self) -> bool {
        self.points.iter().all(|p| p.status == Status::Converged)
            && self.against_optimum_status == Status::Converged
    }
}

fn point(run: &Run, against: &StudyMetric, epsilon: Option<f64>) -> FrontPoint {
    FrontPoint {
        epsilon,
        objective: run.result.objective,
        against: run.optimum.value(against).value,
        status: run.result.status,
        kkt: run.result.kkt,
        max_violation: run.result.max_violation,
        iterations: run.result.iterations,
        x: run.result.x.clone(),
    }
}

/// The study with f₂ as its objective.
fn against_study(study: &Study, against: &StudyMetric) -> Result<Study, OptimiseError> {
    let objective = Objective {
        metric: against.clone(),
        written: (against.name(), "value".into()),
    };
    study
        .rebuilt(
            format!("{}_{}", study.name, against.name()),
            objective,
            study.constraints.clone(),
        )
        .map_err(OptimiseError::Setup)
}

/// The study with f₂ ≤ ε added.
fn bounded_study(study: &Study, against: &StudyMetric, eps: f64) -> Result<Study, OptimiseError> {
    let mut constraints = study.constraints.clone();
    constraints.push(Constraint {
        metric: against.clone(),
        min: None,
        max: Some(eps),
    });
    study
        .rebuilt(study.name.clone(), study.objective.clone(), constraints)
        .map_err(OptimiseError::Setup)
}

/// The knee: largest distance from the chord between the ends, in
/// coordinates normalised by the ends' spans.
pub fn knee(points: &[(f64, f64)]) -> usize {
    let (Some(a), Some(b)) = (points.first(), points.last()) else {
        return 0;
    };
    let sx = (b.0 - a.0).abs().max(f64::MIN_POSITIVE);
    let sy = (b.1 - a.1).abs().max(f64::MIN_POSITIVE);
    let (dx, dy) = ((b.0 - a.0) / sx, (b.1 - a.1) / sy);
    let len = (dx * dx + dy * dy).sqrt();
    if len == 0.0 {
        return 0;
    }
    let dist = |p: &(f64, f64)| {
        let (px, py) = ((p.0 - a.0) / sx, (p.1 - a.1) / sy);
        (px * dy - py * dx).abs() / len
    };
    let mut best = 0;
    for (i, p) in points.iter().enumerate() {
        if dist(p) > dist(&points[best]) {
            best = i;
        }
    }
    best
}

/// The study's optimum and its front against `spec.against`; `first` is
/// the study's own optimisation (point 0), already run.
pub fn front(study: &Study, first: &Run, spec: &ParetoSpec) -> Result<Front, OptimiseError> {
    let start = crate::clock::Stopwatch::start();
    let against = &spec.against;
    let n = spec.points.max(2);
    let s2 = against_study(study, against)?;
    let (p2, b2) = evaluate_baseline(&s2)?;
    let run2 = optimise_from(&s2, &p2, b2, &s2.baseline(), &mut ())?;
    let f2_star = run2.result.objective;
    let p0 = point(first, against, None);
    let f2_top = p0.against;
    let baseline = [
        first.baseline.value(&study.objective.metric).value,
        first.baseline.value(against).value,
    ];
    // Solved from the f₂ end towards point 0: each start (the tighter
    // neighbour, or the f₂ optimum) is feasible for the looser ε, so no
    // step begins by buying feasibility with a large penalty.
    let mut rest: Vec<FrontPoint> = Vec::new();
    if f2_top - f2_star > 1e-12 * (1.0 + f2_star.abs()) {
        for k in (1..n).rev() {
            let eps = if k == n - 1 {
                f2_star
            } else {
                f2_top - k as f64 / (n - 1) as f64 * (f2_top - f2_star)
            };
            let sk = bounded_study(study, against, eps)?;
            let (pk, bk) = evaluate_baseline(&sk)?;
            let x0 = rest
                .last()
                .map(|p| p.x.clone())
                .unwrap_or_else(|| run2.result.x.clone());
            // The first attempt is capped: a warm start that has not
            // converged in FIRST_ATTEMPT_ITERATIONS iterations is usually
            // crawling along a kink of the range, and a restart with a
            // fresh trust region and Hessian is cheaper than the full limit.
            let first = Study {
                solver: SolverSettings {
                    max_iterations: sk.solver.max_iterations.min(FIRST_ATTEMPT_ITERATIONS),
                    ..sk.solver
                },
                ..sk.clone()
            };
            let mut run = optimise_from(&first, &pk, bk.clone(), &x0, &mut ())?;
            // Restarts when a solve ends short of convergence: from its own
            // reported point (a fresh trust region and Hessian), then from
            // the f₂ optimum, which is feasible for every ε.
            for x in [run.result.x.clone(), run2.result.x.clone()] {
                if run.result.status == Status::Converged {
                    break;
                }
                let retry = optimise_from(&sk, &pk, bk.clone(), &x, &mut ())?;
                if retry.result.status == Status::Converged
                    || retry.result.objective < run.result.objective
                {
                    run = retry;
                }
            }
            rest.push(point(&run, against, Some(eps)));
        }
    }
    let mut points = vec![p0];
    points.extend(rest.into_iter().rev());
    let pairs: Vec<(f64, f64)> = points.iter().map(|p| (p.objective, p.against)).collect();
    Ok(Front {
        objective_name: study.objective.metric.name(),
        objective_unit: study.objective.metric.unit(),
        against_name: against.name(),
        against_unit: against.unit(),
        baseline,
        against_optimum: f2_star,
        against_optimum_status: run2.result.status,
        knee: knee(&pairs),
        points,
        wall_time_s: start.seconds(),
    })
}

#[cfg(test)]
mod tests {
    use super::knee;

    #[test]
    fn the_knee_of_an_l_shaped_front_is_its_corner() {
        // Normalised distances from the chord: 0, 0.53, 0.57, 0.32, 0.
        let pts = [(0.0, 10.0), (0.5, 2.0), (1.0, 1.0), (5.0, 0.5), (10.0, 0.0)];
        assert_eq!(knee(&pts), 2);
        // A convex bend towards the other side is found as well.
        let pts = [(0.0, 10.0), (9.0, 9.0), (10.0, 0.0)];
        assert_eq!(knee(&pts), 1);
    }
}
