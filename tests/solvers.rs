//! Both solvers on one shared set of problems with published optima:
//! Hock & Schittkowski (1981) problems 21, 35, 71 and 76, a pure box
//! problem and an infeasible one. Every reported number belongs to the
//! reported point.

use hpopt::optimise::kkt::projected_gradient_norm;
use hpopt::optimise::{
    augmented_lagrangian, sqp, Evaluation, Limits, OptimisationResult, Problem, Reported,
    SolverSettings, Status, Value,
};

/// The published optima are given to 7 significant digits.
const OBJECTIVE_REL_TOL: f64 = 1e-6;
const VARIABLE_TOL: f64 = 1e-5;

type F = fn(&[f64]) -> (f64, Vec<f64>);

/// A problem of closed-form functions with their gradients.
struct Closed {
    name: &'static str,
    lower: Vec<f64>,
    upper: Vec<f64>,
    limits: Vec<Limits>,
    objective: F,
    constraints: Vec<F>,
    x0: Vec<f64>,
    x_star: Vec<f64>,
    f_star: f64,
}

#[derive(Debug)]
struct Never;
impl std::fmt::Display for Never {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str("never")
    }
}

impl Problem for Closed {
    type Rejection = Never;
    fn bounds(&self) -> (&[f64], &[f64]) {
        (&self.lower, &self.upper)
    }
    fn limits(&self) -> &[Limits] {
        &self.limits
    }
    fn evaluate(&self, x: &[f64]) -> Result<Evaluation, Never> {
        let (v, g) = (self.objective)(x);
        Ok(Evaluation {
            objective: Value::smooth(v, g),
            constraints: self
                .constraints
                .iter()
                .map(|c| {
                    let (v, g) = c(x);
                    Value::smooth(v, g)
                })
                .collect(),
        })
    }
}

const BIG: f64 = 1e3;

fn min(v: f64) -> Limits {
    Limits {
        min: Some(v),
        max: None,
    }
}
fn max(v: f64) -> Limits {
    Limits {
        min: None,
        max: Some(v),
    }
}

fn problems() -> Vec<Closed> {
    vec![
        Closed {
            name: "HS21",
            lower: vec![2.0, -50.0],
            upper: vec![50.0, 50.0],
            limits: vec![min(10.0)],
            objective: |x| {
                (
                    0.01 * x[0] * x[0] + x[1] * x[1] - 100.0,
                    vec![0.02 * x[0], 2.0 * x[1]],
                )
            },
            constraints: vec![|x| (10.0 * x[0] - x[1], vec![10.0, -1.0])],
            x0: vec![-1.0, -1.0],
            x_star: vec![2.0, 0.0],
            f_star: -99.96,
        },
        Closed {
            name: "HS35",
            lower: vec![0.0; 3],
            upper: vec![BIG; 3],
            limits: vec![max(3.0)],
            objective: |x| {
                (
                    9.0 - 8.0 * x[0] - 6.0 * x[1] - 4.0 * x[2]
                        + 2.0 * x[0] * x[0]
                        + 2.0 * x[1] * x[1]
                        + x[2] * x[2]
                        + 2.0 * x[0] * x[1]
                        + 2.0 * x[0] * x[2],
                    vec![
                        -8.0 + 4.0 * x[0] + 2.0 * x[1] + 2.0 * x[2],
                        -6.0 + 4.0 * x[1] + 2.0 * x[0],
                        -4.0 + 2.0 * x[2] + 2.0 * x[0],
                    ],
                )
            },
            constraints: vec![|x| (x[0] + x[1] + 2.0 * x[2], vec![1.0, 1.0, 2.0])],
            x0: vec![0.5, 0.5, 0.5],
            x_star: vec![4.0 / 3.0, 7.0 / 9.0, 4.0 / 9.0],
            f_star: 1.0 / 9.0,
        },
        Closed {
            name: "HS71",
            lower: vec![1.0; 4],
            upper: vec![5.0; 4],
            limits: vec![
                min(25.0),
                Limits {
                    min: Some(40.0),
                    max: Some(40.0),
                },
            ],
            objective: |x| {
                let s = x[0] + x[1] + x[2];
                (
                    x[0] * x[3] * s + x[2],
                    vec![
                        x[3] * s + x[0] * x[3],
                        x[0] * x[3],
                        x[0] * x[3] + 1.0,
                        x[0] * s,
                    ],
                )
            },
            constraints: vec![
                |x| {
                    (
                        x[0] * x[1] * x[2] * x[3],
                        vec![
                            x[1] * x[2] * x[3],
                            x[0] * x[2] * x[3],
                            x[0] * x[1] * x[3],
                            x[0] * x[1] * x[2],
                        ],
                    )
                },
                |x| {
                    (
                        x.iter().map(|v| v * v).sum(),
                        x.iter().map(|v| 2.0 * v).collect(),
                    )
                },
            ],
            x0: vec![1.0, 5.0, 5.0, 1.0],
            x_star: vec![1.0, 4.7429994, 3.8211503, 1.3794082],
            f_star: 17.0140173,
        },
        Closed {
            name: "HS76",
            lower: vec![0.0; 4],
            upper: vec![BIG; 4],
            limits: vec![max(5.0), max(4.0), min(1.5)],
            objective: |x| {
                (
                    x[0] * x[0] + 0.5 * x[1] * x[1] + x[2] * x[2] + 0.5 * x[3] * x[3] - x[0] * x[2]
                        + x[2] * x[3]
                        - x[0]
                        - 3.0 * x[1]
                        + x[2]
                        - x[3],
                    vec![
                        2.0 * x[0] - x[2] - 1.0,
                        x[1] - 3.0,
                        2.0 * x[2] - x[0] + x[3] + 1.0,
                        x[3] + x[2] - 1.0,
                    ],
                )
            },
            constraints: vec![
                |x| (x[0] + 2.0 * x[1] + x[2] + x[3], vec![1.0, 2.0, 1.0, 1.0]),
                |x| {
                    (
                        3.0 * x[0] + x[1] + 2.0 * x[2] - x[3],
                        vec![3.0, 1.0, 2.0, -1.0],
                    )
                },
                |x| (x[1] + 4.0 * x[2], vec![0.0, 1.0, 4.0, 0.0]),
            ],
            x0: vec![0.5; 4],
            x_star: vec![3.0 / 11.0, 23.0 / 11.0, 0.0, 6.0 / 11.0],
            f_star: -103.0 / 22.0,
        },
        Closed {
            name: "box",
            lower: vec![-1.0, -1.0],
            upper: vec![2.0, 1.0],
            limits: vec![],
            objective: |x| {
                let (a, b) = (x[0] - 3.0, x[1] + x[0] - 1.0);
                (a * a + 10.0 * b * b, vec![2.0 * a + 20.0 * b, 20.0 * b])
            },
            constraints: vec![],
            x0: vec![0.0, 0.0],
            x_star: vec![2.0, -1.0],
            f_star: 1.0,
        },
    ]
}

/// The KKT measure and violation recomputed at the reported point from the
/// reported multipliers: every number of a result belongs to its point.
fn consistent(p: &Closed, r: &OptimisationResult, label: &str) {
    let e = p.evaluate(&r.x).expect("closed form");
    let mut g = e.objective.gradient.clone();
    for (c, m) in e.constraints.iter().zip(&r.multipliers) {
        for (gi, ci) in g.iter_mut().zip(&c.gradient) {
            *gi += m * ci;
        }
    }
    let kkt = projected_gradient_norm(&r.x, &g, &p.lower, &p.upper);
    assert!(
        (kkt - r.kkt).abs() <= 1e-9 * kkt.max(1.0),
        "{label}: reported KKT {} but {kkt} at the reported point",
        r.kkt
    );
    let viol = p
        .limits
        .iter()
        .zip(&e.constraints)
        .map(|(l, c)| {
            let lo = l.min.map(|m| m - c.value).unwrap_or(0.0);
            let hi = l.max.map(|m| c.value - m).unwrap_or(0.0);
            lo.max(hi).max(0.0)
        })
        .fold(0.0, f64::max);
    assert!(
        (viol - r.max_violation).abs() <= 1e-12 * viol.max(1.0),
        "{label}: reported violation {} but {viol}",
        r.max_violation
    );
    assert!((e.objective.value - r.objective).abs() <= 1e-12 * r.objective.abs().max(1.0));
}

/// The studies' defaults: KKT and feasibility to 1e-7 (a line search
/// cannot see decreases below the objective's rounding: (1e-8)²/curvature
/// ≈ 1e-17 here); the variables then sit within ~1e-7 of the optimum.
fn settings() -> SolverSettings {
    SolverSettings::default()
}

fn check(p: &Closed, r: &OptimisationResult, solver: &str) {
    let label = format!("{} with {solver}", p.name);
    assert_eq!(
        r.status,
        Status::Converged,
        "{label}: {:?} {:?}",
        r.status,
        r.log
    );
    assert!(
        (r.objective - p.f_star).abs() <= OBJECTIVE_REL_TOL * p.f_star.abs().max(1.0),
        "{label}: f = {} vs {}",
        r.objective,
        p.f_star
    );
    for (a, b) in r.x.iter().zip(&p.x_star) {
        assert!(
            (a - b).abs() <= VARIABLE_TOL,
            "{label}: x = {:?} vs {:?}",
            r.x,
            p.x_star
        );
    }
    consistent(p, r, &label);
}

#[test]
fn both_solvers_reach_the_published_optima() {
    for p in problems() {
        let al = augmented_lagrangian::solve(&p, &p.x0, None, &settings()).expect("closed form");
        check(&p, &al, "augmented Lagrangian L-BFGS");
        let qp = sqp::solve(&p, &p.x0, &settings(), &mut ()).expect("closed form");
        check(&p, &qp, "SQP");
    }
}

/// min x0² + x1² with x0 + x1 ≥ 30 on [−10, 10]²: no point is feasible; the
/// least-violating one is the corner (10, 10), violation 10.
#[test]
fn both_solvers_report_infeasible_with_the_least_violating_point() {
    let p = Closed {
        name: "infeasible",
        lower: vec![-10.0; 2],
        upper: vec![10.0; 2],
        limits: vec![min(30.0)],
        objective: |x| (x[0] * x[0] + x[1] * x[1], vec![2.0 * x[0], 2.0 * x[1]]),
        constraints: vec![|x| (x[0] + x[1], vec![1.0, 1.0])],
        x0: vec![0.0, 0.0],
        x_star: vec![10.0, 10.0],
        f_star: 200.0,
    };
    for (name, r) in [
        (
            "augmented Lagrangian",
            augmented_lagrangian::solve(&p, &p.x0, None, &settings()).expect("closed form"),
        ),
        (
            "SQP",
            sqp::solve(&p, &p.x0, &settings(), &mut ()).expect("closed form"),
        ),
    ] {
        assert_eq!(r.status, Status::Infeasible, "{name}: {:?}", r.log);
        assert!(
            (r.x[0] - 10.0).abs() < VARIABLE_TOL && (r.x[1] - 10.0).abs() < VARIABLE_TOL,
            "{name}: {:?}",
            r.x
        );
        assert!(
            (r.max_violation - 10.0).abs() < 1e-6,
            "{name}: violation {}",
            r.max_violation
        );
        consistent(&p, &r, name);
    }
}

/// min −x with x ≤ 1 from the feasible x = 0 and one outer iteration: the
/// first augmented Lagrangian (μ = 10) ends at x = 1.1, infeasible, so the
/// start is reported — with its own KKT measure, violation and multipliers.
#[test]
fn the_reported_point_carries_its_own_kkt_and_violation() {
    let p = Closed {
        name: "reported",
        lower: vec![-10.0],
        upper: vec![10.0],
        limits: vec![max(1.0)],
        objective: |x| (-x[0], vec![-1.0]),
        constraints: vec![|x| (x[0], vec![1.0])],
        x0: vec![0.0],
        x_star: vec![1.0],
        f_star: -1.0,
    };
    let s = SolverSettings {
        max_outer_iterations: 1,
        ..settings()
    };
    let r = augmented_lagrangian::solve(&p, &p.x0, None, &s).expect("closed form");
    assert_eq!(r.status, Status::MaxIterations);
    assert_eq!(r.reported, Reported::BestFeasible);
    assert_eq!(
        r.x,
        vec![0.0],
        "the feasible start, not the infeasible last iterate"
    );
    assert_eq!(r.max_violation, 0.0);
    assert_eq!(
        r.kkt, 1.0,
        "‖P(0 − (−1)) − 0‖ with the start's zero multiplier"
    );
    consistent(&p, &r, "reported");
}
