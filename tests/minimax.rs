//! Range objectives (minimax): a run whose optimum ties many steps ends
//! converged, says which test ended it and how many steps tie.

mod common;

use hpopt::config::parse_study;
use hpopt::optimise::{
    optimise, sqp, Convergence, Evaluation, Limits, Problem, SolverSettings, Status, Structure,
    Value,
};
use std::path::Path;

/// The target: the toe range of the five-link to a hundredth.
const TOE_RANGE_TARGET_DEG: f64 = 0.01;
/// The camber-RMS limit of the study and the feasibility tolerance it is held to.
const CAMBER_RMS_MAX_DEG: f64 = 1.1;
const FEASIBILITY_DEG: f64 = 1e-7;
/// The closed-form optima: f to rounding of the QP's steps, x to what a
/// range's flat valley bottom pins down.
const F_TOL: f64 = 1e-9;
const X_TOL: f64 = 1e-6;
/// The range-zero point (1, 2): the test ends within 5e-7 of range, which
/// leaves x free to about this.
const ZERO_X_TOL: f64 = 1e-3;

/// Toe range over 41 steps of ±100 mm, A1..A5 (x, y, z) within ±15 mm,
/// camber RMS ≤ 1.1°, the SQP method (as a new user wrote it).
fn toe_range_study() -> String {
    let mut s = format!(
        "geometry = {:?}\nname = \"toe_range\"\n[sweep]\ntravel = [-100.0, 100.0]\nsteps = 41\n\
         [objective]\nmetric = \"toe\"\nmeasure = \"range\"\n\
         [[constraints]]\nmetric = \"camber_rms\"\nmax = {CAMBER_RMS_MAX_DEG}\n",
        common::config_path("five_link.toml").display().to_string()
    );
    for p in ["A1", "A2", "A3", "A4", "A5"] {
        for c in ["x", "y", "z"] {
            s += &format!("[[variables]]\npoint = \"{p}.{c}\"\nbounds = [-15.0, 15.0]\n");
        }
    }
    s + "[solver]\nmethod = \"qp\"\n"
}

#[test]
fn a_toe_range_driven_near_zero_over_fifteen_coordinates_converges() {
    let sf = parse_study(&toe_range_study(), Path::new("toe_range.toml")).expect("parses");
    let run = optimise(&sf.study).expect("runs");
    let r = &run.result;
    assert_eq!(r.status, Status::Converged, "{:?}", r.log);
    assert_eq!(r.status.exit_code(), 0);
    assert!(r.converged_by.is_some());
    assert!(
        r.objective <= TOE_RANGE_TARGET_DEG,
        "toe range {} deg",
        r.objective
    );
    assert!(r.constraints[0] <= CAMBER_RMS_MAX_DEG + FEASIBILITY_DEG);
    // The baseline's toe range is 1.070 deg: the optimum is a real gain.
    let (p, _) = hpopt::optimise::evaluate_baseline(&sf.study).expect("baseline");
    let base = p.evaluate(&sf.study.baseline()).expect("evaluates");
    assert!(base.objective.value > 1.0, "{}", base.objective.value);
    let t = r.ties.expect("a range objective reports its ties");
    assert_eq!(t.steps, 41);
    assert!(t.at_max >= 1 && t.at_min >= 1);
}

/// Per-step values and their gradients at x.
type Residuals = fn(&[f64]) -> (Vec<f64>, Vec<Vec<f64>>);

/// Per-step values r_j(x) on a box as a range objective.
struct Range {
    lower: Vec<f64>,
    upper: Vec<f64>,
    residuals: Residuals,
}

#[derive(Debug)]
struct Never;
impl std::fmt::Display for Never {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str("never")
    }
}

impl Problem for Range {
    type Rejection = Never;
    fn bounds(&self) -> (&[f64], &[f64]) {
        (&self.lower, &self.upper)
    }
    fn limits(&self) -> &[Limits] {
        &[]
    }
    fn evaluate(&self, x: &[f64]) -> Result<Evaluation, Never> {
        let (r, jac) = (self.residuals)(x);
        let (imax, imin) = (0..r.len()).fold((0, 0), |(a, b), j| {
            (
                if r[j] > r[a] { j } else { a },
                if r[j] < r[b] { j } else { b },
            )
        });
        let gradient = (0..x.len()).map(|i| jac[imax][i] - jac[imin][i]).collect();
        Ok(Evaluation {
            objective: Value {
                value: r[imax] - r[imin],
                gradient,
                structure: Structure::Range {
                    residuals: r,
                    jacobian: jac,
                },
            },
            constraints: Vec::new(),
        })
    }
}

const T: [f64; 11] = [-1.0, -0.8, -0.6, -0.4, -0.2, 0.0, 0.2, 0.4, 0.6, 0.8, 1.0];

/// r_j = (x0 − 1)·t_j + (x1 − 2)·t_j² + (x0 − 1)²·t_j³: zero range at (1, 2).
fn vanishing(x: &[f64]) -> (Vec<f64>, Vec<Vec<f64>>) {
    let (a, b) = (x[0] - 1.0, x[1] - 2.0);
    T.iter()
        .map(|t| {
            (
                a * t + b * t * t + a * a * t * t * t,
                vec![t + 2.0 * a * t * t * t, t * t],
            )
        })
        .unzip()
}

/// r_j = (x0 − t_j)²: the range is least (1, at x0 = 0) where the two ends tie.
fn tied_ends(x: &[f64]) -> (Vec<f64>, Vec<Vec<f64>>) {
    T.iter()
        .map(|t| ((x[0] - t) * (x[0] - t), vec![2.0 * (x[0] - t)]))
        .unzip()
}

#[test]
fn a_range_driven_to_zero_is_converged_with_every_step_tied() {
    let p = Range {
        lower: vec![-5.0; 2],
        upper: vec![5.0; 2],
        residuals: vanishing,
    };
    // A KKT tolerance no rounding meets: only the range-zero test can end it.
    let settings = SolverSettings {
        kkt_tolerance: 1e-300,
        ..SolverSettings::default()
    };
    let r = sqp::solve(&p, &[0.0, 0.0], &settings, &mut ()).expect("closed form");
    assert_eq!(r.status, Status::Converged, "{:?}", r.log);
    assert_eq!(r.converged_by, Some(Convergence::RangeZero));
    assert!(r.objective <= hpopt::optimise::TIE / 2.0, "{}", r.objective);
    let t = r.ties.expect("ties");
    assert_eq!((t.at_max, t.at_min, t.steps), (11, 11, 11));
    assert!(
        (r.x[0] - 1.0).abs() < ZERO_X_TOL && (r.x[1] - 2.0).abs() < ZERO_X_TOL,
        "{:?}",
        r.x
    );
}

#[test]
fn a_range_whose_ends_tie_at_its_optimum_is_converged_and_says_which_test() {
    let p = Range {
        lower: vec![-5.0],
        upper: vec![5.0],
        residuals: tied_ends,
    };
    let r = sqp::solve(&p, &[2.5], &SolverSettings::default(), &mut ()).expect("closed form");
    assert_eq!(r.status, Status::Converged, "{:?}", r.log);
    assert!(r.converged_by.is_some());
    assert!((r.objective - 1.0).abs() <= F_TOL, "{}", r.objective);
    assert!(r.x[0].abs() <= X_TOL, "{:?}", r.x);
    let t = r.ties.expect("ties");
    // Both ends (t = ±1) tie at the maximum; t = 0 alone is the minimum.
    assert_eq!((t.at_max, t.at_min), (2, 1));
    // Without the strict test, the stationary test ends it.
    let loose = SolverSettings {
        kkt_tolerance: 1e-300,
        ..SolverSettings::default()
    };
    let r = sqp::solve(&p, &[2.5], &loose, &mut ()).expect("closed form");
    assert_eq!(r.status, Status::Converged, "{:?}", r.log);
    assert_eq!(r.converged_by, Some(Convergence::Stationary), "{:?}", r.log);
    assert!((r.objective - 1.0).abs() <= F_TOL, "{}", r.objective);
}

/// `measure = "max"`: minimise a curve's largest value, in epigraph form on
/// the SQP method. The toe at design is fixed by the wheel's static angles
/// (moving the toe link does not change it), so the least largest toe over
/// the travel is the design toe itself, reached when no step exceeds it:
/// the optimum's curve peaks at travel 0.
#[test]
fn a_curves_largest_value_is_minimised_down_to_its_fixed_design_value() {
    let text = format!(
        "geometry = {:?}\nname = \"toe_max\"\n[sweep]\ntravel = [-80.0, 80.0]\nsteps = 33\n\
         [objective]\nmetric = \"toe\"\nmeasure = \"max\"\n\
         [[variables]]\npoint = \"A4.z\"\nbounds = [-10.0, 10.0]\n\
         [[variables]]\npoint = \"B4.z\"\nbounds = [-10.0, 10.0]\n\
         [[variables]]\npoint = \"A4.y\"\nbounds = [-10.0, 10.0]\n",
        common::config_path("five_link.toml").display().to_string()
    );
    let p = Path::new("toe_max.toml");
    let sf = parse_study(&text, p).expect("valid study");
    assert_eq!(sf.study.method(), hpopt::optimise::SolverMethod::Qp);
    let run = optimise(&sf.study).expect("runs");
    assert_eq!(run.result.status, Status::Converged, "{:?}", run.result.log);
    let toe0 = run.optimum.design[hpopt::metrics::Metric::Toe];
    let base = run.baseline.value(&sf.study.objective.metric).value;
    assert!(
        base > toe0 + 0.1,
        "the baseline peaks away from design: {base} vs {toe0}"
    );
    assert!(
        (run.result.objective - toe0).abs() < X_TOL,
        "{} vs {toe0}",
        run.result.objective
    );
    let peak = run
        .optimum
        .rows
        .iter()
        .map(|r| r[hpopt::metrics::Metric::Toe])
        .fold(f64::NEG_INFINITY, f64::max);
    assert!(
        peak <= toe0 + X_TOL,
        "every step at most the design toe: {peak} vs {toe0}"
    );
}
