//! The sequential-QP trust-region method (`[solver] method = "qp"`).
//!
//! At the iterate x the objective's residuals and every constraint are
//! linearised with the exact sensitivities and the step δ solves the QP of
//! [`super::qp_step`] within the box and the trust region ‖δ‖∞ ≤ Δ. The
//! merit φ(x) = F(x) + ν·Σ_k max(0, c_k(x)) (an exact ℓ1 penalty, ν above
//! every multiplier) judges the step: ρ = (φ(x) − φ(x + δ))/pred with pred
//! the model's decrease of φ. ρ ≥ 0.1 accepts; ρ > 0.75 at the boundary
//! doubles Δ; a poor step, a trial point that does not assemble, or a QP
//! Clarabel cannot solve shrinks Δ to a quarter of the step. When the
//! elastic slacks stay positive with their multipliers at ν, ν grows
//! tenfold; at its ceiling, a positive slack with no step left means the
//! constraints cannot be met: `infeasible`, with the least-violating point.
//!
//! Stop when feasible and the KKT measure ‖P(x − ∇L) − x‖∞ (λ the QP's
//! multipliers) is within tolerance.

use super::augmented_lagrangian::{
    bounds, constraint_multipliers, inequalities, inequality_values, max_violation, Inequality,
};
use super::evaluator::{Evaluator, Solved};
use super::measures::{Measure, StudyMetric};
use super::projected_lbfgs::projected_gradient_norm;
use super::qp_step::{build, solve as solve_qp, LinearInequality, ObjectiveModel};
use super::result::{OptimisationResult, Status};
use super::study::Study;
use clarabel::solver::SolverStatus;
use nalgebra::DVector;
use std::path::Path;
use std::time::Instant;

const INITIAL_RADIUS_MM: f64 = 1.0;
const MIN_RADIUS_MM: f64 = 1e-10;
const NU_START: f64 = 1.0;
const NU_MAX: f64 = 1e6;
/// At the penalty ceiling, a step that reduces the linearised violation by
/// less than this fraction, three times running, means infeasible.
const INFEASIBLE_PROGRESS: f64 = 1e-6;
const ETA_ACCEPT: f64 = 0.1;
const ETA_GROW: f64 = 0.75;
/// Iterates this close to a bound (mm) are put on it: the interior-point
/// QP stops a hair inside, and an active bound should read exactly.
const SNAP_MM: f64 = 1e-9;
/// Steps shorter than this (mm) do not update the Hessian: their gradient
/// differences are dominated by the solves' rounding.
const BFGS_MIN_STEP_MM: f64 = 1e-4;
/// Curvature of the starting Hessian when no Gauss–Newton term exists.
const IDENTITY_CURVATURE: f64 = 1e-3;

/// The objective model at a solved point.
fn model(study: &Study, s: &Solved) -> ObjectiveModel {
    match study.objective {
        StudyMetric::Curve {
            column,
            measure: Measure::Range,
        } => {
            let (r, jac) = s.residuals(column);
            ObjectiveModel::Range { r, jac }
        }
        m => {
            let (value, grad) = s.metric(&m);
            ObjectiveModel::Smooth { value, grad }
        }
    }
}

/// Starting Hessian: Gauss–Newton GᵀG/(N·rms) for an rms objective, else
/// a small multiple of the identity (objective units per mm²).
fn initial_hessian(study: &Study, s: &Solved, n: usize) -> Vec<Vec<f64>> {
    let mut b = vec![vec![0.0; n]; n];
    if let StudyMetric::Curve {
        column,
        measure: Measure::Rms,
    } = study.objective
    {
        let (r, jac) = s.residuals(column);
        let rms = (r.iter().map(|v| v * v).sum::<f64>() / r.len() as f64).sqrt();
        if rms > 0.0 {
            let w = 1.0 / (r.len() as f64 * rms);
            for g in &jac {
                for i in 0..n {
                    for j in 0..n {
                        b[i][j] += w * g[i] * g[j];
                    }
                }
            }
            return b;
        }
    }
    for (i, row) in b.iter_mut().enumerate() {
        row[i] = IDENTITY_CURVATURE;
    }
    b
}

/// ∇L = ∇f + Σ λ_k ∇c_k (for `range`, the gradient of the active-step
/// difference from [`Solved::metric`]).
fn lagrangian_gradient(
    study: &Study,
    s: &Solved,
    values: &[(f64, Vec<f64>)],
    lambda: &[f64],
) -> Vec<f64> {
    let (_, mut g) = s.metric(&study.objective);
    for ((_, gc), l) in values.iter().zip(lambda) {
        for (a, b) in g.iter_mut().zip(gc) {
            *a += l * b;
        }
    }
    g
}

/// Powell-damped BFGS update of B with the step s and gradient change y.
fn damped_bfgs(b: &mut [Vec<f64>], s: &[f64], y: &[f64]) {
    let n = s.len();
    let bs: Vec<f64> = (0..n)
        .map(|i| (0..n).map(|j| b[i][j] * s[j]).sum())
        .collect();
    let sbs: f64 = s.iter().zip(&bs).map(|(a, c)| a * c).sum();
    let sy: f64 = s.iter().zip(y).map(|(a, c)| a * c).sum();
    if sbs.is_nan() || sbs <= 0.0 {
        return;
    }
    let theta = if sy >= 0.2 * sbs {
        1.0
    } else {
        0.8 * sbs / (sbs - sy)
    };
    let r: Vec<f64> = (0..n)
        .map(|i| theta * y[i] + (1.0 - theta) * bs[i])
        .collect();
    let sr: f64 = s.iter().zip(&r).map(|(a, c)| a * c).sum();
    if sr.is_nan() || sr <= 0.0 {
        return;
    }
    for i in 0..n {
        for j in 0..n {
            b[i][j] += r[i] * r[j] / sr - bs[i] * bs[j] / sbs;
        }
    }
}

/// The linearised inequalities at `base`; with `shifted = (x_t, δ)` the
/// second-order correction: values taken at the trial point x_t = x + δ,
/// less their first-order change ∇c(x)ᵀδ, so the corrected QP sees the
/// constraints' curvature along δ.
fn linearise(
    study: &Study,
    ineqs: &[Inequality],
    base: &Solved,
    shifted: Option<(&Solved, &[f64])>,
) -> Vec<LinearInequality> {
    let values = inequality_values(study, ineqs, base);
    let at = shifted.map(|(t, _)| inequality_values(study, ineqs, t));
    let dot = |g: &[f64], d: &[f64]| g.iter().zip(d).map(|(a, b)| a * b).sum::<f64>();
    values
        .iter()
        .zip(ineqs)
        .enumerate()
        .map(|(k, ((c, g), q))| {
            let value = match (&at, shifted) {
                (Some(v), Some((_, d))) => v[k].0 - dot(g, d),
                _ => *c,
            };
            let range = match study.constraints[q.index].metric {
                StudyMetric::Curve {
                    column,
                    measure: Measure::Range,
                } if q.sign > 0.0 => {
                    let (mut r, jac) = base.residuals(column);
                    if let Some((t, d)) = shifted {
                        let (rt, _) = t.residuals(column);
                        for (j, rj) in r.iter_mut().enumerate() {
                            *rj = rt[j] - dot(&jac[j], d);
                        }
                    }
                    Some((r, jac, q.bound))
                }
                _ => None,
            };
            LinearInequality {
                value,
                grad: g.clone(),
                range,
            }
        })
        .collect()
}

/// x + δ, clamped to the box and snapped onto bounds within [`SNAP_MM`].
fn snap(x: &[f64], d: &[f64], lower: &[f64], upper: &[f64]) -> Vec<f64> {
    (0..x.len())
        .map(|i| {
            let v = (x[i] + d[i]).clamp(lower[i], upper[i]);
            if v - lower[i] <= SNAP_MM {
                lower[i]
            } else if upper[i] - v <= SNAP_MM {
                upper[i]
            } else {
                v
            }
        })
        .collect()
}

/// Σ max(0, c_k + ∇c_kᵀδ): the ℓ1 violation the linearised constraints
/// predict after the step δ (a range limit through its epigraph).
fn linear_violation(lin: &[LinearInequality], d: &[f64]) -> f64 {
    let dot = |g: &[f64]| g.iter().zip(d).map(|(a, b)| a * b).sum::<f64>();
    lin.iter()
        .map(|c| match &c.range {
            Some((r, jac, limit)) => {
                let v: Vec<f64> = r.iter().zip(jac).map(|(r, g)| r + dot(g)).collect();
                let range = v.iter().cloned().fold(f64::NEG_INFINITY, f64::max)
                    - v.iter().cloned().fold(f64::INFINITY, f64::min);
                (range - limit).max(0.0)
            }
            None => (c.value + dot(&c.grad)).max(0.0),
        })
        .sum()
}

fn l1_violation(values: &[(f64, Vec<f64>)]) -> f64 {
    values.iter().map(|(c, _)| c.max(0.0)).sum()
}

fn dump(dir: &Path, it: usize, x: &[f64], data: &super::qp_step::QpData) -> Result<(), String> {
    std::fs::create_dir_all(dir).map_err(|e| format!("--dump-qp {}: {e}", dir.display()))?;
    let v = serde_json::json!({"iteration": it, "x": x, "qp": data});
    let text = serde_json::to_string_pretty(&v).map_err(|e| e.to_string())?;
    std::fs::write(dir.join(format!("qp_{it:04}.json")), text)
        .map_err(|e| format!("--dump-qp {}: {e}", dir.display()))
}

/// Runs the SQP method on `study` from its baseline.
pub fn solve(
    study: &Study,
    ev: &Evaluator,
    dump_dir: Option<&Path>,
) -> Result<OptimisationResult, String> {
    let t0 = Instant::now();
    let ineqs = inequalities(study);
    let (lower, upper) = bounds(study);
    let n = lower.len();
    let mut x: Vec<f64> = study
        .baseline()
        .iter()
        .enumerate()
        .map(|(i, v)| v.clamp(lower[i], upper[i]))
        .collect();
    let mut s = ev
        .solve(&x)
        .map_err(|e| format!("the starting point does not assemble: {e}"))?;
    let radius_max = (0..n).map(|i| upper[i] - lower[i]).fold(0.0, f64::max);
    let mut radius = INITIAL_RADIUS_MM.min(radius_max);
    let mut nu = NU_START;
    let mut log = Vec::new();
    let mut status = Status::Unsolved;
    let mut iterations = 0;
    let mut duals = vec![0.0; ineqs.len()];
    let mut kkt = f64::NAN;
    let mut qp_count = 0;
    let mut least_violating = (f64::INFINITY, x.clone());
    let mut best_feasible: Option<(f64, Vec<f64>)> = None;
    let settings = &study.solver;
    let mut hessian = initial_hessian(study, &s, n);
    let mut stuck = 0;
    while iterations < settings.max_iterations {
        iterations += 1;
        let values = inequality_values(study, &ineqs, &s);
        let obj = model(study, &s);
        let f = obj.value();
        let viol = max_violation(&values);
        if viol < least_violating.0 {
            least_violating = (viol, x.clone());
        }
        if viol <= settings.feasibility_tolerance
            && best_feasible.as_ref().is_none_or(|(bf, _)| f < *bf)
        {
            best_feasible = Some((f, x.clone()));
        }
        let lin = linearise(study, &ineqs, &s, None);
        let lo: Vec<f64> = (0..n).map(|i| (lower[i] - x[i]).max(-radius)).collect();
        let hi: Vec<f64> = (0..n).map(|i| (upper[i] - x[i]).min(radius)).collect();
        let data = build(&obj, &hessian, &lin, &lo, &hi, nu, radius);
        qp_count += 1;
        if let Some(d) = dump_dir {
            dump(d, qp_count, &x, &data)?;
        }
        let sol = solve_qp(&data, n, ineqs.len())?;
        if !matches!(
            sol.status,
            SolverStatus::Solved | SolverStatus::AlmostSolved
        ) {
            log.push(format!("iteration {iterations}: Clarabel ended {:?}; trust region shrunk from {radius:.3e} mm", sol.status));
            radius *= 0.25;
            if radius < MIN_RADIUS_MM {
                status = Status::Stalled;
                break;
            }
            continue;
        }
        duals.clone_from(&sol.duals);
        kkt = projected_gradient_norm(
            &DVector::from_column_slice(&x),
            &DVector::from_column_slice(&sol.lagrangian_gradient),
            &lower,
            &upper,
        );
        if viol <= settings.feasibility_tolerance && kkt <= settings.kkt_tolerance {
            status = Status::Converged;
            break;
        }
        let slack_sum: f64 = sol.slacks.iter().sum();
        let binding = sol.duals.iter().any(|y| *y >= 0.99 * nu);
        if slack_sum > settings.feasibility_tolerance && binding && nu < NU_MAX {
            nu *= 10.0;
            log.push(format!("iteration {iterations}: linearised constraints violated by {slack_sum:.3e}; penalty raised to {nu:e}"));
            continue;
        }
        let viol1_now = l1_violation(&values);
        if nu >= NU_MAX
            && slack_sum > settings.feasibility_tolerance
            && viol1_now - slack_sum <= INFEASIBLE_PROGRESS * viol1_now
        {
            stuck += 1;
            if stuck >= 3 {
                status = Status::Infeasible;
                log.push(format!("iteration {iterations}: the linearised constraints cannot be met (violation {viol:.3e}) and no step reduces it: infeasible"));
                break;
            }
        } else {
            stuck = 0;
        }
        let step_len = sol.step.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
        if step_len <= MIN_RADIUS_MM {
            status = if viol > settings.feasibility_tolerance {
                Status::Infeasible
            } else {
                Status::Stalled
            };
            log.push(format!(
                "iteration {iterations}: no step left (violation {viol:.3e}, KKT {kkt:.3e})"
            ));
            break;
        }
        let viol1 = l1_violation(&values);
        // The model's decrease for the step actually taken (snapping onto a
        // bound moves a variable by up to SNAP_MM beyond the QP's step).
        let xt = snap(&x, &sol.step, &lower, &upper);
        let taken: Vec<f64> = (0..n).map(|i| xt[i] - x[i]).collect();
        let pred =
            (f - obj.predict(&taken, &hessian)) + nu * (viol1 - linear_violation(&lin, &taken));
        let merit = |st: &Solved| {
            model(study, st).value() + nu * l1_violation(&inequality_values(study, &ineqs, st))
        };
        let phi = f + nu * viol1;
        let mut accepted: Option<(Vec<f64>, Solved, f64)> = None;
        match ev.solve(&xt) {
            Err(e) => log.push(format!(
                "iteration {iterations}: trial point rejected ({}): {e}; trust region shrunk",
                ev.describe(&xt)
            )),
            Ok(st) => {
                let rho = if pred > 0.0 {
                    (phi - merit(&st)) / pred
                } else {
                    -1.0
                };
                let vt = l1_violation(&inequality_values(study, &ineqs, &st));
                if rho >= ETA_ACCEPT {
                    accepted = Some((xt, st, rho));
                } else if vt > viol1 && pred > 0.0 {
                    // Second-order correction for the constraints' curvature.
                    let step: Vec<f64> = (0..n).map(|i| xt[i] - x[i]).collect();
                    let lin2 = linearise(study, &ineqs, &s, Some((&st, &step)));
                    let data2 = build(&obj, &hessian, &lin2, &lo, &hi, nu, radius);
                    if let Ok(sol2) = solve_qp(&data2, n, ineqs.len()) {
                        if matches!(
                            sol2.status,
                            SolverStatus::Solved | SolverStatus::AlmostSolved
                        ) {
                            let x2 = snap(&x, &sol2.step, &lower, &upper);
                            if let Ok(s2) = ev.solve(&x2) {
                                let rho2 = (phi - merit(&s2)) / pred;
                                if rho2 >= ETA_ACCEPT {
                                    accepted = Some((x2, s2, rho2));
                                }
                            }
                        }
                    }
                }
            }
        }
        match accepted {
            Some((xn, sn, rho)) => {
                let step: Vec<f64> = (0..n).map(|i| xn[i] - x[i]).collect();
                let g_old = lagrangian_gradient(study, &s, &values, &duals);
                let g_new =
                    lagrangian_gradient(study, &sn, &inequality_values(study, &ineqs, &sn), &duals);
                let y: Vec<f64> = (0..n).map(|i| g_new[i] - g_old[i]).collect();
                if step.iter().fold(0.0_f64, |m, v| m.max(v.abs())) >= BFGS_MIN_STEP_MM {
                    damped_bfgs(&mut hessian, &step, &y);
                }
                x = xn;
                s = sn;
                if rho > ETA_GROW && step_len >= 0.99 * radius {
                    radius = (2.0 * radius).min(radius_max);
                }
            }
            None => radius = 0.25 * step_len,
        }
        if radius < MIN_RADIUS_MM {
            status = Status::Stalled;
            log.push(format!(
                "iteration {iterations}: trust region below {MIN_RADIUS_MM:e} mm"
            ));
            break;
        }
    }
    if status == Status::Unsolved {
        status = Status::MaxIterations;
    }
    if status == Status::Stalled
        && max_violation(&inequality_values(study, &ineqs, &s)) <= settings.feasibility_tolerance
    {
        // The trust region collapsed short of the KKT tolerance at a feasible
        // point (the model is no longer trustworthy at the solves' rounding):
        // finish with the augmented-Lagrangian L-BFGS, warm-started with the
        // QP's multipliers.
        log.push(format!(
            "iteration {iterations}: trust region collapsed at a feasible point (KKT {kkt:.2e}); finishing with the augmented-Lagrangian L-BFGS from there"
        ));
        let mut polished = super::augmented_lagrangian::solve_from(study, ev, &x, Some(&duals))
            .map_err(|e| e.to_string())?;
        log.append(&mut polished.log);
        polished.log = log;
        polished.iterations += iterations;
        polished.wall_time_s = t0.elapsed().as_secs_f64();
        polished.evaluations = ev.evaluations();
        return Ok(polished);
    }
    let final_values = inequality_values(study, &ineqs, &s);
    let mut violation = max_violation(&final_values);
    if !matches!(status, Status::Converged | Status::MaxIterations)
        && violation > settings.feasibility_tolerance
    {
        status = Status::Infeasible;
    }
    let reported = match status {
        Status::Converged => x,
        _ => best_feasible.map(|(_, p)| p).unwrap_or(least_violating.1),
    };
    if let Ok(rs) = ev.solve(&reported) {
        violation = max_violation(&inequality_values(study, &ineqs, &rs));
    }
    let multipliers = constraint_multipliers(study, &ineqs, &duals);
    Ok(OptimisationResult {
        status,
        x: reported,
        iterations,
        outer_iterations: 0,
        evaluations: ev.evaluations(),
        wall_time_s: t0.elapsed().as_secs_f64(),
        kkt,
        max_violation: violation,
        multipliers,
        log,
    })
}
