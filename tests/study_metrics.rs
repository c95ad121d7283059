//! Gradients of every study metric (objective measures, constraint metrics,
//! the ride-height change) against central differences of re-solved
//! candidates, and the ride-height model's defining properties.

mod common;

use hpopt::config::parse_study;
use hpopt::optimise::evaluator::Evaluator;
use hpopt::optimise::measures::{StudyMetric, SUMMARY_METRICS};

/// Central-difference step, mm.
const H_MM: f64 = 1e-4;
/// Relative agreement, with an absolute floor for near-zero gradients; the
/// ride height is itself an inner Newton solve (load to 1e-12 relative),
/// which adds ~1e-9 of noise to its differences.
const REL_TOL: f64 = 1e-5;
const ABS_FLOOR: f64 = 1e-7;

const VARIABLES: &str = r#"
[sweep]
travel = [-100.0, 100.0]
steps = 21
[objective]
metric = "camber"
measure = "rms"
[[variables]]
point = "A1.z"
bounds = [-10.0, 10.0]
[[variables]]
point = "B1.y"
bounds = [-10.0, 10.0]
[[variables]]
point = "A5.z"
bounds = [-10.0, 10.0]
[[variables]]
point = "B5.x"
bounds = [-10.0, 10.0]
[[variables]]
point = "B3.z"
bounds = [-10.0, 10.0]
"#;

#[test]
fn every_metric_gradient_matches_central_differences() {
    let dir = tempfile::tempdir().unwrap();
    let p = common::study_in(dir.path(), "grad", VARIABLES);
    let study = parse_study(&std::fs::read_to_string(&p).unwrap(), &p).unwrap();
    let ev = Evaluator::new(&study).unwrap();
    let mut names: Vec<String> = SUMMARY_METRICS.iter().map(|s| s.to_string()).collect();
    names.extend(["spring_length", "half_track_change_range", "toe_rms"].map(String::from));
    // At the baseline and at an interior point away from it.
    for offsets in [[0.0; 5], [3.0, -2.0, 4.0, 1.5, -3.0]] {
        let x: Vec<f64> = study
            .baseline()
            .iter()
            .zip(offsets)
            .map(|(b, o)| b + o)
            .collect();
        let s = ev.solve(&x).unwrap();
        for name in &names {
            let m = StudyMetric::parse(name).unwrap();
            let (_, g) = s.metric(&m);
            for k in 0..x.len() {
                let (mut up, mut dn) = (x.clone(), x.clone());
                up[k] += H_MM;
                dn[k] -= H_MM;
                let fd = (ev.solve(&up).unwrap().metric(&m).0
                    - ev.solve(&dn).unwrap().metric(&m).0)
                    / (2.0 * H_MM);
                assert!(
                    (g[k] - fd).abs() <= REL_TOL * fd.abs() + ABS_FLOOR,
                    "d {name} / d {}: analytic {:e}, central difference {fd:e}",
                    study.variables[k].coordinate,
                    g[k]
                );
            }
        }
    }
}

/// The ride-height change is zero for the baseline and, at z*, the wheel
/// load of the candidate's spring equals the corner load.
#[test]
fn ride_height_change_is_zero_at_baseline_and_balances_the_load() {
    const LOAD_TOL_N: f64 = 1e-6;
    let dir = tempfile::tempdir().unwrap();
    let p = common::study_in(dir.path(), "rh", VARIABLES);
    let study = parse_study(&std::fs::read_to_string(&p).unwrap(), &p).unwrap();
    let ev = Evaluator::new(&study).unwrap();
    let base = ev.solve(&study.baseline()).unwrap();
    assert_eq!(base.metric(&StudyMetric::RideHeightChange).0, 0.0);
    // A candidate: spring link chassis point 5 mm higher.
    let mut x = study.baseline();
    x[0] += 5.0;
    let cand = ev.solve(&x).unwrap();
    let rh = cand.metric(&StudyMetric::RideHeightChange).0;
    let g0 = &study.geometry;
    let st0 = hpopt::kinematics::KinematicState::design(g0, &Default::default()).unwrap();
    let m0 = hpopt::metrics::evaluate(g0, &st0);
    let f0 = g0.spring.corner_load / m0.motion_ratio;
    let g1 = study.geometry_at(&x).unwrap();
    let mut st = hpopt::kinematics::KinematicState::design(&g1, &Default::default()).unwrap();
    st.advance(&g1, -rh, &Default::default()).unwrap();
    let m = hpopt::metrics::evaluate(&g1, &st);
    let load = (f0 + g0.spring.rate * (m0.spring_length - m.spring_length)) * m.motion_ratio;
    assert!(
        (load - g0.spring.corner_load).abs() < LOAD_TOL_N,
        "wheel load {load} N at z* = {} mm",
        -rh
    );
    assert!(
        rh.abs() > 0.01,
        "moving the spring link changes the ride height ({rh} mm)"
    );
}
