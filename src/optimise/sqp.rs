//! The sequential-QP trust-region method (`[solver] method = "qp"`).
//!
//! At the iterate x every function is linearised with its exact gradient
//! (ranges and absolute values in exact epigraph form) and the step δ
//! solves the QP subproblem (module `qp`) within the box and the trust region
//! ‖δ‖∞ ≤ Δ. The merit φ(x) = F(x) + ν·Σ_k max(0, c_k(x)) (an exact ℓ1
//! penalty, ν above every multiplier) judges the step: ρ = (φ(x) −
//! φ(x + δ))/pred with pred the model's decrease of φ for the step taken.
//! ρ ≥ 0.1 accepts; ρ > 0.75 at the boundary doubles Δ; a poor step, a
//! trial point that is rejected, or a QP Clarabel cannot solve shrinks Δ
//! to a quarter of the step. A poor step that raised the violation gets a
//! second-order correction (the constraints re-linearised with their
//! values at the trial point). When the elastic slacks stay positive with
//! their multipliers at ν, ν grows tenfold; at its ceiling, a positive
//! slack with no step left means the constraints cannot be met:
//! `infeasible`, with the least-violating point. The Hessian of the
//! Lagrangian is a damped BFGS matrix started from Gauss–Newton (an RMS or
//! least-squares objective) or a small multiple of the identity.
//!
//! Stop when feasible and the KKT measure ‖P(x − ∇L) − x‖∞ (λ the QP's
//! multipliers) is within tolerance. If the trust region collapses at a
//! feasible point short of the tolerance (the model is no better than the
//! solves' rounding there), the point is finished by the public
//! augmented-Lagrangian solver ([`super::augmented_lagrangian::solve`]),
//! warm-started with the QP's multipliers.

use super::augmented_lagrangian::report;
use super::kkt::{
    constraint_multipliers, inequalities, inequality_values, l1_violation, lagrangian_gradient,
    max_violation, projected_gradient_norm, Inequality, Snapshot, Tracker,
};
use super::observer::{Observer, QpDump};
use super::problem::{Evaluation, Problem, Structure};
use super::qp::{
    build, save, solve as solve_qp, Form, LinearInequality, ObjectiveModel, QpSolution,
};
use super::result::{
    Convergence, OptimisationResult, Status, Ties, RANGE_ZERO, STATIONARY_ITERATIONS,
    STATIONARY_OBJECTIVE, STATIONARY_STEP_MM,
};
use super::settings::SolverSettings;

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
/// A QP step shorter than this fraction of the trust radius with the KKT
/// measure above tolerance, [`STIFF_ITERATIONS`] iterations running,
/// restarts the quasi-Newton matrix.
const STIFF_STEP_FRACTION: f64 = 1e-3;
const STIFF_ITERATIONS: usize = 3;

/// The objective model at an evaluated point.
fn model(e: &Evaluation) -> ObjectiveModel {
    match &e.objective.structure {
        Structure::Range {
            residuals,
            jacobian,
        } => ObjectiveModel::Range {
            r: residuals.clone(),
            jac: jacobian.clone(),
        },
        Structure::Abs { inner, gradient } => ObjectiveModel::Abs {
            m: *inner,
            grad: gradient.clone(),
        },
        // The largest value of a curve: minimised in epigraph form.
        Structure::Extreme {
            values,
            jacobian,
            largest: true,
        } => ObjectiveModel::Max {
            r: values.clone(),
            jac: jacobian.clone(),
        },
        _ => ObjectiveModel::Smooth {
            value: e.objective.value,
            grad: e.objective.gradient.clone(),
        },
    }
}

/// Starting Hessian: Gauss–Newton GᵀG/(N·rms) for an RMS objective,
/// 2·JᵀWJ for least squares, else a small multiple of the identity
/// (objective units per mm²).
fn initial_hessian(e: &Evaluation, n: usize) -> Vec<Vec<f64>> {
    let mut b = vec![vec![0.0; n]; n];
    let mut gauss_newton = |jac: &[Vec<f64>], w: &dyn Fn(usize) -> f64| {
        for (j, g) in jac.iter().enumerate() {
            for i in 0..n {
                for k in 0..n {
                    b[i][k] += w(j) * g[i] * g[k];
                }
            }
        }
    };
    match &e.objective.structure {
        Structure::Rms {
            residuals,
            jacobian,
        } => {
            let rms =
                (residuals.iter().map(|v| v * v).sum::<f64>() / residuals.len() as f64).sqrt();
            if rms > 0.0 {
                let w = 1.0 / (residuals.len() as f64 * rms);
                gauss_newton(jacobian, &|_| w);
                return b;
            }
        }
        Structure::LeastSquares {
            jacobian, weights, ..
        } => {
            gauss_newton(jacobian, &|j| 2.0 * weights[j]);
            if b.iter().enumerate().any(|(i, r)| r[i] > 0.0) {
                return b;
            }
        }
        _ => {}
    }
    for (i, row) in b.iter_mut().enumerate() {
        row[i] = IDENTITY_CURVATURE;
    }
    b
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

fn dot(g: &[f64], d: &[f64]) -> f64 {
    g.iter().zip(d).map(|(a, b)| a * b).sum()
}

/// The linearised inequalities at `base`; with `shifted = (trial, δ)` the
/// second-order correction: values taken at the trial point x + δ, less
/// their first-order change ∇c(x)ᵀδ, so the corrected QP sees the
/// constraints' curvature along δ.
fn linearise(
    ineqs: &[Inequality],
    base: &Evaluation,
    shifted: Option<(&Evaluation, &[f64])>,
) -> Vec<LinearInequality> {
    let values = inequality_values(ineqs, base);
    let at = shifted.map(|(t, _)| inequality_values(ineqs, t));
    values
        .iter()
        .zip(ineqs)
        .enumerate()
        .map(|(k, ((c, g), q))| {
            let value = match (&at, shifted) {
                (Some(v), Some((_, d))) => v[k].0 - dot(g, d),
                _ => *c,
            };
            let form = match &base.constraints[q.index].structure {
                Structure::Range {
                    residuals,
                    jacobian,
                } if q.sign > 0.0 => {
                    let mut r = residuals.clone();
                    if let Some((t, d)) = shifted {
                        if let Structure::Range { residuals: rt, .. } =
                            &t.constraints[q.index].structure
                        {
                            for (j, rj) in r.iter_mut().enumerate() {
                                *rj = rt[j] - dot(&jacobian[j], d);
                            }
                        }
                    }
                    Form::Range {
                        r,
                        jac: jacobian.clone(),
                        limit: q.bound,
                    }
                }
                Structure::Extreme {
                    values,
                    jacobian,
                    largest,
                } if *largest == (q.sign > 0.0) => {
                    // Every step: sign·(v_j − bound) ≤ 0, corrected with the
                    // trial point's values as a range is.
                    let trial =
                        shifted.and_then(|(t, d)| match &t.constraints[q.index].structure {
                            Structure::Extreme { values: vt, .. } => Some((vt, d)),
                            _ => None,
                        });
                    let c = (0..values.len())
                        .map(|j| match trial {
                            Some((vt, d)) => {
                                q.sign * (vt[j] - q.bound) - q.sign * dot(&jacobian[j], d)
                            }
                            None => q.sign * (values[j] - q.bound),
                        })
                        .collect();
                    Form::Max {
                        c,
                        jac: jacobian
                            .iter()
                            .map(|g| g.iter().map(|v| q.sign * v).collect())
                            .collect(),
                    }
                }
                Structure::Abs { inner, gradient } if q.sign > 0.0 => {
                    let m = match shifted {
                        Some((t, d)) => match &t.constraints[q.index].structure {
                            Structure::Abs { inner: mt, .. } => mt - dot(gradient, d),
                            _ => *inner,
                        },
                        None => *inner,
                    };
                    Form::Abs {
                        m,
                        grad: gradient.clone(),
                        limit: q.bound,
                    }
                }
                _ => Form::Linear,
            };
            LinearInequality {
                value,
                grad: g.clone(),
                form,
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

/// The method's state between iterations.
struct Sqp<'p, P: Problem> {
    problem: &'p P,
    settings: &'p SolverSettings,
    ineqs: Vec<Inequality>,
    lower: Vec<f64>,
    upper: Vec<f64>,
    x: Vec<f64>,
    e: Evaluation,
    hessian: Vec<Vec<f64>>,
    radius: f64,
    radius_max: f64,
    nu: f64,
    duals: Vec<f64>,
    kkt: f64,
    stuck: usize,
    /// Iterations running with a step far inside the trust region and the
    /// KKT measure above tolerance.
    stiff: usize,
    /// Accepted steps running that left a non-smooth objective stationary.
    calm: usize,
    /// The test that ended a converged run.
    converged_by: Option<Convergence>,
    iterations: usize,
    evaluations: usize,
    qp_count: usize,
    observer: &'p mut dyn Observer,
    tracker: Tracker,
    last: Option<Snapshot>,
    log: Vec<String>,
}

/// A trial step the merit accepted: the point, its evaluation, its ratio.
struct Accepted {
    x: Vec<f64>,
    e: Evaluation,
    rho: f64,
}

impl<P: Problem> Sqp<'_, P> {
    fn evaluate(&mut self, x: &[f64]) -> Result<Evaluation, P::Rejection> {
        self.evaluations += 1;
        self.problem.evaluate(x)
    }

    fn dump(&mut self, data: &super::qp::QpData) {
        if !self.observer.wants_qps() {
            return;
        }
        let mut problem = Vec::new();
        if let Err(e) = save(data, &mut problem) {
            self.log
                .push(format!("QP {}: cannot be written: {e}", self.qp_count));
            return;
        }
        let step = serde_json::json!({
            "iteration": self.iterations,
            "x": self.x,
            "trust_radius": data.trust_radius,
            "penalty": data.penalty,
            "step_variables": self.x.len(),
            "inequality_rows": data.inequality_rows,
            "box_rows": [data.box_rows.start, data.box_rows.end],
        });
        self.observer.qp(QpDump {
            index: self.qp_count,
            problem,
            step,
        });
    }

    fn step_bounds(&self) -> (Vec<f64>, Vec<f64>) {
        let n = self.x.len();
        let lo = (0..n)
            .map(|i| (self.lower[i] - self.x[i]).max(-self.radius))
            .collect();
        let hi = (0..n)
            .map(|i| (self.upper[i] - self.x[i]).min(self.radius))
            .collect();
        (lo, hi)
    }

    /// The merit φ at an evaluated point.
    fn merit(&self, e: &Evaluation) -> f64 {
        model(e).value() + self.nu * l1_violation(&inequality_values(&self.ineqs, e))
    }

    /// Tries the QP step (and its second-order correction).
    fn try_step(
        &mut self,
        sol: &QpSolution,
        obj: &ObjectiveModel,
        lin: &[LinearInequality],
        viol1: f64,
    ) -> Option<Accepted> {
        let n = self.x.len();
        let xt = snap(&self.x, &sol.step, &self.lower, &self.upper);
        let taken: Vec<f64> = (0..n).map(|i| xt[i] - self.x[i]).collect();
        let f = obj.value();
        let lin_after: f64 = lin.iter().map(|c| c.violation_after(&taken)).sum();
        let pred = (f - obj.predict(&taken, &self.hessian)) + self.nu * (viol1 - lin_after);
        let phi = f + self.nu * viol1;
        let st = match self.evaluate(&xt) {
            Err(e) => {
                self.log.push(format!(
                    "iteration {}: trial point rejected ({}): {e}; trust region shrunk",
                    self.iterations,
                    self.problem.describe(&xt)
                ));
                return None;
            }
            Ok(st) => st,
        };
        let rho = if pred > 0.0 {
            (phi - self.merit(&st)) / pred
        } else {
            -1.0
        };
        if rho >= ETA_ACCEPT {
            return Some(Accepted { x: xt, e: st, rho });
        }
        let vt = l1_violation(&inequality_values(&self.ineqs, &st));
        if !(vt > viol1 && pred > 0.0) {
            return None;
        }
        // Second-order correction for the constraints' curvature.
        let lin2 = linearise(&self.ineqs, &self.e, Some((&st, &taken)));
        let (lo, hi) = self.step_bounds();
        let data2 = build(obj, &self.hessian, &lin2, &lo, &hi, self.nu, self.radius);
        let sol2 = solve_qp(&data2, n, self.ineqs.len())
            .ok()
            .filter(|s| s.solved())?;
        let x2 = snap(&self.x, &sol2.step, &self.lower, &self.upper);
        let s2 = self.evaluate(&x2).ok()?;
        let rho2 = (phi - self.merit(&s2)) / pred;
        (rho2 >= ETA_ACCEPT).then_some(Accepted {
            x: x2,
            e: s2,
            rho: rho2,
        })
    }

    /// One trust-region iteration; `Some(status)` ends the run.
    fn iterate(&mut self) -> Option<Status> {
        let n = self.x.len();
        let s = self.settings;
        let values = inequality_values(&self.ineqs, &self.e);
        let obj = model(&self.e);
        let viol = max_violation(&values);
        let lin = linearise(&self.ineqs, &self.e, None);
        let (lo, hi) = self.step_bounds();
        let data = build(&obj, &self.hessian, &lin, &lo, &hi, self.nu, self.radius);
        self.qp_count += 1;
        self.dump(&data);
        let sol = match solve_qp(&data, n, self.ineqs.len()) {
            Ok(sol) => sol,
            Err(e) => {
                self.log.push(format!("iteration {}: {e}", self.iterations));
                return Some(Status::NumericalFailure);
            }
        };
        if !sol.solved() {
            self.log.push(format!(
                "iteration {}: Clarabel ended {:?}; trust region shrunk from {:.3e} mm",
                self.iterations, sol.status, self.radius
            ));
            self.radius *= 0.25;
            return (self.radius < MIN_RADIUS_MM).then_some(Status::Stalled);
        }
        self.duals.clone_from(&sol.duals);
        self.kkt =
            projected_gradient_norm(&self.x, &sol.lagrangian_gradient, &self.lower, &self.upper);
        let snap_here = Snapshot {
            x: self.x.clone(),
            objective: obj.value(),
            constraints: self.e.constraints.iter().map(|c| c.value).collect(),
            lambda: self.duals.clone(),
            kkt: self.kkt,
            violation: viol,
        };
        self.tracker.record(&snap_here, s.feasibility_tolerance);
        self.last = Some(snap_here);
        if viol <= s.feasibility_tolerance && self.kkt <= s.kkt_tolerance {
            self.converged_by = Some(Convergence::Kkt);
            return Some(Status::Converged);
        }
        if viol <= s.feasibility_tolerance
            && matches!(obj, ObjectiveModel::Range { .. })
            && obj.value() <= RANGE_ZERO
        {
            self.converged_by = Some(Convergence::RangeZero);
            return Some(Status::Converged);
        }
        let slack_sum: f64 = sol.slacks.iter().sum();
        let binding = sol.duals.iter().any(|y| *y >= 0.99 * self.nu);
        if slack_sum > s.feasibility_tolerance && binding && self.nu < NU_MAX {
            self.nu *= 10.0;
            self.log.push(format!(
                "iteration {}: linearised constraints violated by {slack_sum:.3e}; penalty raised to {:e}",
                self.iterations, self.nu
            ));
            return None;
        }
        let viol1 = l1_violation(&values);
        if self.nu >= NU_MAX
            && slack_sum > s.feasibility_tolerance
            && viol1 - slack_sum <= INFEASIBLE_PROGRESS * viol1
        {
            self.stuck += 1;
            if self.stuck >= 3 {
                self.log.push(format!("iteration {}: the linearised constraints cannot be met (violation {viol:.3e}) and no step reduces it: infeasible", self.iterations));
                return Some(Status::Infeasible);
            }
        } else {
            self.stuck = 0;
        }
        let step_len = sol.step.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
        if step_len <= MIN_RADIUS_MM {
            self.log.push(format!(
                "iteration {}: no step left (violation {viol:.3e}, KKT {:.3e})",
                self.iterations, self.kkt
            ));
            if viol > s.feasibility_tolerance {
                return Some(Status::Infeasible);
            }
            // A non-smooth objective whose QP has no step left: the QP's
            // own first-order conditions hold at δ = 0, so the point is
            // stationary for the epigraph problem.
            if !self.e.objective.structure.is_smooth() {
                self.converged_by = Some(Convergence::Stationary);
                return Some(Status::Converged);
            }
            return Some(Status::Stalled);
        }
        // A quasi-Newton matrix that has grown stiff in some direction (for
        // a range, each update differences the gradients of whichever steps
        // are extreme, and those change) asks for steps far inside the
        // trust region while the KKT measure stays large; the run then
        // creeps for hundreds of iterations. Start it again from the
        // starting matrix at this point.
        if step_len < STIFF_STEP_FRACTION * self.radius && self.kkt > s.kkt_tolerance {
            self.stiff += 1;
            if self.stiff >= STIFF_ITERATIONS {
                self.hessian = initial_hessian(&self.e, n);
                self.stiff = 0;
                self.log.push(format!(
                    "iteration {}: steps of {step_len:.2e} mm inside a trust region of {:.2e} mm with the KKT measure at {:.2e}: quasi-Newton matrix restarted",
                    self.iterations, self.radius, self.kkt
                ));
                return None;
            }
        } else {
            self.stiff = 0;
        }
        match self.try_step(&sol, &obj, &lin, viol1) {
            Some(a) => {
                let step: Vec<f64> = (0..n).map(|i| a.x[i] - self.x[i]).collect();
                let g_old = lagrangian_gradient(&self.e.objective.gradient, &values, &self.duals);
                let g_new = lagrangian_gradient(
                    &a.e.objective.gradient,
                    &inequality_values(&self.ineqs, &a.e),
                    &self.duals,
                );
                let y: Vec<f64> = (0..n).map(|i| g_new[i] - g_old[i]).collect();
                if step.iter().fold(0.0_f64, |m, v| m.max(v.abs())) >= BFGS_MIN_STEP_MM {
                    damped_bfgs(&mut self.hessian, &step, &y);
                }
                let moved = step.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
                let change = (a.e.objective.value - obj.value()).abs();
                let feasible =
                    max_violation(&inequality_values(&self.ineqs, &a.e)) <= s.feasibility_tolerance;
                if !self.e.objective.structure.is_smooth()
                    && feasible
                    && moved <= STATIONARY_STEP_MM
                    && change <= STATIONARY_OBJECTIVE * obj.value().abs().max(1.0)
                {
                    self.calm += 1;
                } else {
                    self.calm = 0;
                }
                self.x = a.x;
                self.e = a.e;
                self.observer.iterate(&self.x, self.e.objective.value);
                if self.calm >= STATIONARY_ITERATIONS {
                    self.converged_by = Some(Convergence::Stationary);
                    return Some(Status::Converged);
                }
                if a.rho > ETA_GROW && step_len >= 0.99 * self.radius {
                    self.radius = (2.0 * self.radius).min(self.radius_max);
                }
            }
            None => self.radius = 0.25 * step_len,
        }
        if self.radius < MIN_RADIUS_MM {
            self.log.push(format!(
                "iteration {}: trust region below {MIN_RADIUS_MM:e} mm",
                self.iterations
            ));
            return Some(Status::Stalled);
        }
        None
    }
}

/// Runs the SQP method from `x0` (clamped to the box); every QP goes to
/// `observer` in Clarabel's JSON format with the step's context. `Err`
/// only when the starting point is rejected.
pub fn solve<P: Problem>(
    problem: &P,
    x0: &[f64],
    settings: &SolverSettings,
    observer: &mut dyn Observer,
) -> Result<OptimisationResult, P::Rejection> {
    let t0 = crate::clock::Stopwatch::start();
    let (lower, upper) = (problem.bounds().0.to_vec(), problem.bounds().1.to_vec());
    let n = lower.len();
    let x: Vec<f64> = x0
        .iter()
        .enumerate()
        .map(|(i, v)| v.clamp(lower[i], upper[i]))
        .collect();
    let e = problem.evaluate(&x)?;
    let radius_max = (0..n).map(|i| upper[i] - lower[i]).fold(0.0, f64::max);
    let ineqs = inequalities(problem.limits());
    let mut m = Sqp {
        problem,
        settings,
        duals: vec![0.0; ineqs.len()],
        hessian: initial_hessian(&e, n),
        ineqs,
        lower,
        upper,
        x,
        e,
        radius: INITIAL_RADIUS_MM.min(radius_max),
        radius_max,
        nu: NU_START,
        kkt: f64::NAN,
        stuck: 0,
        stiff: 0,
        calm: 0,
        converged_by: None,
        iterations: 0,
        evaluations: 1,
        qp_count: 0,
        observer,
        tracker: Tracker::default(),
        last: None,
        log: Vec::new(),
    };
    let mut status = Status::Unsolved;
    while m.iterations < settings.max_iterations {
        if m.observer.stopped() {
            m.log.push(format!(
                "iteration {}: stopped by the caller",
                m.iterations + 1
            ));
            status = Status::Interrupted;
            break;
        }
        m.iterations += 1;
        if let Some(s) = m.iterate() {
            status = s;
            break;
        }
    }
    if status == Status::Unsolved {
        status = Status::MaxIterations;
    }
    let viol = max_violation(&inequality_values(&m.ineqs, &m.e));
    if status == Status::Stalled && viol <= settings.feasibility_tolerance {
        m.log.push(format!(
            "iteration {}: trust region collapsed at a feasible point (KKT {:.2e}); finishing with the augmented-Lagrangian L-BFGS from there",
            m.iterations, m.kkt
        ));
        let mut lambda = m.duals.clone();
        for l in &mut lambda {
            *l = l.max(0.0);
        }
        if let Ok(mut polished) =
            super::augmented_lagrangian::solve(problem, &m.x, Some(&lambda), settings)
        {
            m.log.append(&mut polished.log);
            polished.log = m.log;
            polished.iterations += m.iterations;
            polished.evaluations += m.evaluations;
            polished.wall_time_s = t0.seconds();
            return Ok(polished);
        }
    }
    if !matches!(
        status,
        Status::Converged | Status::MaxIterations | Status::Interrupted
    ) && viol > settings.feasibility_tolerance
    {
        status = Status::Infeasible;
    }
    // The current point, if the loop ended before its QP.
    let current = Snapshot {
        x: m.x.clone(),
        objective: m.e.objective.value,
        constraints: m.e.constraints.iter().map(|c| c.value).collect(),
        lambda: m.duals.clone(),
        kkt: if m.last.as_ref().is_some_and(|l| l.x == m.x) {
            m.kkt
        } else {
            super::kkt::kkt_measure(&m.x, &m.e, &m.ineqs, &m.duals, &m.lower, &m.upper)
        },
        violation: viol,
    };
    let last = match m.last.take() {
        Some(l) if l.x == m.x => l,
        _ => current,
    };
    let (reported, snap) = report(status, last, m.tracker);
    let ties = match &m.e.objective.structure {
        Structure::Range { residuals, .. } if snap.x == m.x => Some(Ties::of(residuals)),
        Structure::Range { .. } => {
            m.evaluations += 1;
            problem
                .evaluate(&snap.x)
                .ok()
                .and_then(|e| match e.objective.structure {
                    Structure::Range { residuals, .. } => Some(Ties::of(&residuals)),
                    _ => None,
                })
        }
        _ => None,
    };
    Ok(OptimisationResult {
        status,
        converged_by: if status == Status::Converged {
            m.converged_by
        } else {
            None
        },
        ties,
        reported,
        multipliers: constraint_multipliers(problem.limits().len(), &m.ineqs, &snap.lambda),
        x: snap.x,
        objective: snap.objective,
        constraints: snap.constraints,
        kkt: snap.kkt,
        max_violation: snap.violation,
        iterations: m.iterations,
        outer_iterations: 0,
        evaluations: m.evaluations,
        wall_time_s: t0.seconds(),
        log: m.log,
    })
}
