//! Projected L-BFGS for box-constrained smooth problems, as an argmin
//! [`Solver`] (argmin 0.11 has no bound-constrained quasi-Newton method).
//!
//! At x with gradient g, the variables at a bound whose gradient pushes
//! outward are fixed; the L-BFGS two-loop recursion (memory m) gives the
//! direction d on the free ones (steepest descent if that is no descent
//! direction). The trial points P(x + α·d), P the projection onto the box,
//! are backtracked (α halved) until Armijo's condition
//! f(x_t) ≤ f(x) + c1·gᵀ(x_t − x) holds; a trial point the problem rejects
//! (its geometry does not assemble) halves α too, and is logged. Every
//! iterate is a projection, so the bounds hold exactly.
//!
//! Stop: projected-gradient norm ‖P(x − g) − x‖∞ ≤ `tolerance`.

use argmin::core::{Error, IterState, Problem, Solver, State, TerminationReason, KV};
use nalgebra::DVector;
use std::collections::VecDeque;

/// A smooth function on a box whose evaluation may reject a point.
pub trait BoxProblem {
    fn lower(&self) -> &[f64];
    fn upper(&self) -> &[f64];
    /// f(x) and ∇f(x), or why x is rejected.
    fn value_gradient(&self, x: &DVector<f64>) -> Result<(f64, DVector<f64>), String>;
    /// Whether the caller asked the run to stop: the solver ends before its
    /// next iteration.
    fn stopped(&self) -> bool {
        false
    }
}

pub type LbfgsState = IterState<DVector<f64>, DVector<f64>, (), (), (), f64>;

/// Armijo constant.
const C1: f64 = 1e-4;
/// Backtracking halvings before the line search gives up.
const MAX_BACKTRACKS: usize = 40;
/// A trial move shorter than this (mm, largest component) is no progress:
/// a nanometre is far below any hard-point tolerance.
const MIN_MOVE_MM: f64 = 1e-9;

/// Settings and memory of the solver.
pub struct ProjectedLbfgs {
    /// L-BFGS memory. Default 10.
    pub memory: usize,
    /// Projected-gradient tolerance.
    pub tolerance: f64,
    /// Largest move of one variable in one step, mm. Default 5.
    pub max_step: f64,
    s: VecDeque<DVector<f64>>,
    y: VecDeque<DVector<f64>>,
    /// Log of rejected trial points and restarts.
    pub log: Vec<String>,
}

impl ProjectedLbfgs {
    pub fn new(tolerance: f64) -> ProjectedLbfgs {
        ProjectedLbfgs {
            memory: 10,
            tolerance,
            max_step: 5.0,
            s: VecDeque::new(),
            y: VecDeque::new(),
            log: Vec::new(),
        }
    }
}

/// Projection onto the box.
pub fn project(x: &DVector<f64>, l: &[f64], u: &[f64]) -> DVector<f64> {
    DVector::from_vec(super::kkt::project(x.as_slice(), l, u))
}

/// ‖P(x − g) − x‖∞: zero exactly at a first-order point of the box problem.
pub fn projected_gradient_norm(x: &DVector<f64>, g: &DVector<f64>, l: &[f64], u: &[f64]) -> f64 {
    super::kkt::projected_gradient_norm(x.as_slice(), g.as_slice(), l, u)
}

fn evaluate<O: BoxProblem>(
    problem: &mut Problem<O>,
    x: &DVector<f64>,
) -> Result<Result<(f64, DVector<f64>), String>, Error> {
    problem.problem("value_gradient", |o| Ok(o.value_gradient(x)))
}

impl ProjectedLbfgs {
    /// Sets a new tolerance, keeping the curvature memory (for warm restarts).
    pub fn with_tolerance(mut self, tolerance: f64) -> ProjectedLbfgs {
        self.tolerance = tolerance;
        self.log.clear();
        self
    }

    /// −H·g by the two-loop recursion, on the free variables only.
    fn direction(&self, g: &DVector<f64>, free: &[bool]) -> DVector<f64> {
        let mask = |v: &DVector<f64>| {
            DVector::from_iterator(
                v.len(),
                v.iter().zip(free).map(|(x, f)| if *f { *x } else { 0.0 }),
            )
        };
        let mut q = mask(g);
        let k = self.s.len();
        let mut alpha = vec![0.0; k];
        let sm: Vec<DVector<f64>> = self.s.iter().map(mask).collect();
        let ym: Vec<DVector<f64>> = self.y.iter().map(mask).collect();
        for i in (0..k).rev() {
            let rho = 1.0 / ym[i].dot(&sm[i]);
            if !rho.is_finite() || rho <= 0.0 {
                continue;
            }
            alpha[i] = rho * sm[i].dot(&q);
            q -= &ym[i] * alpha[i];
        }
        if k > 0 {
            let sy = sm[k - 1].dot(&ym[k - 1]);
            let yy = ym[k - 1].dot(&ym[k - 1]);
            if sy > 0.0 && yy > 0.0 {
                q *= sy / yy;
            }
        }
        for i in 0..k {
            let rho = 1.0 / ym[i].dot(&sm[i]);
            if !rho.is_finite() || rho <= 0.0 {
                continue;
            }
            let b = rho * ym[i].dot(&q);
            q += &sm[i] * (alpha[i] - b);
        }
        -mask(&q)
    }
}

impl<O: BoxProblem> Solver<O, LbfgsState> for ProjectedLbfgs {
    fn name(&self) -> &str {
        "projected L-BFGS"
    }

    fn init(
        &mut self,
        problem: &mut Problem<O>,
        mut state: LbfgsState,
    ) -> Result<(LbfgsState, Option<KV>), Error> {
        let x0 = state
            .take_param()
            .ok_or_else(|| argmin::core::Error::msg("projected L-BFGS needs an initial point"))?;
        let (l, u) = problem.problem("bounds", |o| Ok((o.lower().to_vec(), o.upper().to_vec())))?;
        let x = project(&x0, &l, &u);
        let (f, g) = evaluate(problem, &x)?.map_err(|e| {
            argmin::core::Error::msg(format!("the starting point does not assemble: {e}"))
        })?;
        Ok((state.param(x).cost(f).gradient(g), None))
    }

    fn next_iter(
        &mut self,
        problem: &mut Problem<O>,
        mut state: LbfgsState,
    ) -> Result<(LbfgsState, Option<KV>), Error> {
        let (l, u) = problem.problem("bounds", |o| Ok((o.lower().to_vec(), o.upper().to_vec())))?;
        let x = state
            .take_param()
            .ok_or_else(|| argmin::core::Error::msg("no iterate"))?;
        let g = state
            .take_gradient()
            .ok_or_else(|| argmin::core::Error::msg("no gradient"))?;
        let f = state.get_cost();
        if problem.problem("stopped", |o| Ok(o.stopped()))? {
            return Ok((
                state
                    .param(x)
                    .cost(f)
                    .gradient(g)
                    .terminate_with(TerminationReason::SolverExit(
                        "stopped by the caller".into(),
                    )),
                None,
            ));
        }
        if projected_gradient_norm(&x, &g, &l, &u) <= self.tolerance {
            return Ok((
                state
                    .param(x)
                    .cost(f)
                    .gradient(g)
                    .terminate_with(TerminationReason::SolverConverged),
                None,
            ));
        }
        let free: Vec<bool> = (0..x.len())
            .map(|i| !((x[i] <= l[i] && g[i] > 0.0) || (x[i] >= u[i] && g[i] < 0.0)))
            .collect();
        let mut d = self.direction(&g, &free);
        if d.dot(&g) >= 0.0 || !d.iter().all(|v| v.is_finite()) {
            self.s.clear();
            self.y.clear();
            d = DVector::from_iterator(
                g.len(),
                g.iter().zip(&free).map(|(v, f)| if *f { -v } else { 0.0 }),
            );
        }
        let dmax = d.amax();
        let mut alpha = if dmax > self.max_step {
            self.max_step / dmax
        } else {
            1.0
        };
        if self.s.is_empty() && dmax > 0.0 {
            // Steepest descent has no scale: try a 1 mm move of the largest
            // component (backtracking shortens it where needed).
            alpha = 1.0 / dmax;
        }
        for _ in 0..MAX_BACKTRACKS {
            let xt = project(&(&x + &d * alpha), &l, &u);
            let step = &xt - &x;
            if step.amax() <= MIN_MOVE_MM {
                break;
            }
            match evaluate(problem, &xt)? {
                Err(reason) => {
                    self.log.push(format!("{reason}; step shortened"));
                    alpha *= 0.5;
                }
                Ok((ft, gt)) => {
                    if ft.is_finite() && ft <= f + C1 * g.dot(&step) {
                        let yv = &gt - &g;
                        if step.dot(&yv) > 1e-12 * step.norm() * yv.norm() {
                            self.s.push_back(step);
                            self.y.push_back(yv);
                            if self.s.len() > self.memory {
                                self.s.pop_front();
                                self.y.pop_front();
                            }
                        }
                        return Ok((state.param(xt).cost(ft).gradient(gt), None));
                    }
                    alpha *= 0.5;
                }
            }
        }
        // No decrease along d: the iterate is optimal to rounding, or the
        // memory misleads; restart once from steepest descent.
        if !self.s.is_empty() {
            self.s.clear();
            self.y.clear();
            self.log.push(
                "no decrease along the L-BFGS direction (rounding-level progress); curvature memory cleared, restarting from steepest descent".into(),
            );
            return Ok((state.param(x).cost(f).gradient(g), None));
        }
        Ok((
            state
                .param(x)
                .cost(f)
                .gradient(g)
                .terminate_with(TerminationReason::SolverExit(
                    "line search found no decrease".into(),
                )),
            None,
        ))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use argmin::core::{Executor, State};

    /// The shared test problem: a rotated, badly scaled quadratic bowl
    /// f = (x0 − 3)² + 10·(x1 + x0 − 1)², whose unconstrained minimum
    /// (3, −2) lies outside the box [−1, 2] × [−1, 1]; points where
    /// `reject` holds are "not assembling" and rejected.
    struct Bowl {
        lower: Vec<f64>,
        upper: Vec<f64>,
        reject: fn(&DVector<f64>) -> bool,
    }

    impl BoxProblem for Bowl {
        fn lower(&self) -> &[f64] {
            &self.lower
        }
        fn upper(&self) -> &[f64] {
            &self.upper
        }
        fn value_gradient(&self, x: &DVector<f64>) -> Result<(f64, DVector<f64>), String> {
            if (self.reject)(x) {
                return Err(format!("({}, {}) does not assemble", x[0], x[1]));
            }
            let (a, b) = (x[0] - 3.0, x[1] + x[0] - 1.0);
            Ok((
                a * a + 10.0 * b * b,
                DVector::from_vec(vec![2.0 * a + 20.0 * b, 20.0 * b]),
            ))
        }
    }

    fn f(x: &DVector<f64>) -> f64 {
        (x[0] - 3.0).powi(2) + 10.0 * (x[1] + x[0] - 1.0).powi(2)
    }

    fn run(
        x0: Vec<f64>,
        reject: fn(&DVector<f64>) -> bool,
    ) -> (DVector<f64>, Vec<String>, Option<TerminationReason>) {
        let p = Bowl {
            lower: vec![-1.0, -1.0],
            upper: vec![2.0, 1.0],
            reject,
        };
        let res = Executor::new(p, ProjectedLbfgs::new(1e-10))
            .configure(|s: LbfgsState| s.param(DVector::from_vec(x0)).max_iters(200))
            .run()
            .expect("the solver runs on the test problem");
        (
            res.state
                .get_param()
                .expect("the solver keeps an iterate")
                .clone(),
            res.solver.log.clone(),
            res.state.get_termination_reason().cloned(),
        )
    }

    /// The box optimum: x0 at its upper bound 2, x1 = 1 − x0 = −1 at its
    /// lower bound (both active, KKT exact); 1e-9 is the tolerance's scale.
    #[test]
    fn reaches_the_box_optimum_with_bounds_exact() {
        let (x, _, reason) = run(vec![0.0, 0.0], |_| false);
        assert_eq!(reason, Some(TerminationReason::SolverConverged));
        assert_eq!(x[0], 2.0, "upper bound held exactly");
        assert_eq!(x[1], -1.0, "lower bound held exactly");
    }

    /// A region the descent path runs into (the valley x1 = 1 − x0 near
    /// the optimum) does not assemble: trial points there are rejected,
    /// logged, and the step shortened; the iterate never enters it and the
    /// objective still falls.
    #[test]
    fn rejected_trial_points_shorten_the_step_and_are_logged() {
        let reject: fn(&DVector<f64>) -> bool = |x| x[0] > 1.7 && x[1] > -0.95;
        let x0 = vec![-1.0, 1.0];
        let (x, log, reason) = run(x0.clone(), reject);
        assert!(reason.is_some(), "the solver ends with a reason");
        assert!(
            log.iter()
                .any(|l| l.contains("does not assemble") && l.contains("step shortened")),
            "{log:?}"
        );
        assert!(!reject(&x), "the reported point assembles: {x}");
        assert!(
            f(&x) < 0.5 * f(&DVector::from_vec(x0)),
            "the objective falls: {}",
            f(&x)
        );
    }

    #[test]
    fn projected_gradient_is_zero_at_an_active_bound() {
        let x = DVector::from_vec(vec![2.0, 0.0]);
        let g = DVector::from_vec(vec![-5.0, 0.0]);
        assert_eq!(
            projected_gradient_norm(&x, &g, &[-1.0, -1.0], &[2.0, 1.0]),
            0.0
        );
        let g = DVector::from_vec(vec![5.0, 0.0]);
        assert_eq!(
            projected_gradient_norm(&x, &g, &[-1.0, -1.0], &[2.0, 1.0]),
            3.0
        );
    }
}
