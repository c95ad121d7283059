//! Gradients of every study metric (objective measures, constraint metrics,
//! the ride-height change) against central differences of re-solved
//! candidates, on every family, and the ride-height model's defining
//! properties.

mod common;

use hpopt::config::parse_study;
use hpopt::kinematics::KinematicState;
use hpopt::metrics::{evaluate_state, Metric};
use hpopt::optimise::measures::{StudyMetric, SUMMARY_METRICS};
use hpopt::optimise::{Problem, StudyProblem};

/// Central-difference step, mm.
const H_MM: f64 = 1e-4;
/// Relative agreement, with an absolute floor for near-zero gradients; the
/// ride height is itself an inner Newton solve (load to 1e-12 relative),
/// which adds ~1e-9 of noise to its differences.
const REL_TOL: f64 = 1e-5;
const ABS_FLOOR: f64 = 1e-7;

const FIVE_LINK: &str = r#"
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
[[constraints]]
metric = "ride_height_change"
min = -5.0
"#;

fn variables(points: &[&str]) -> String {
    let mut s = String::from("[sweep]\ntravel = [-80.0, 80.0]\nsteps = 17\n[objective]\nmetric = \"camber\"\nmeasure = \"rms\"\n");
    for p in points {
        s += &format!("[[variables]]\npoint = \"{p}\"\nbounds = [-10.0, 10.0]\n");
    }
    s += "[[constraints]]\nmetric = \"ride_height_change\"\nmin = -5.0\n";
    s
}

fn check(geometry: &str, body: &str, extra: &[&str], offsets: &[f64]) {
    let mut names: Vec<String> = SUMMARY_METRICS.iter().map(|s| s.to_string()).collect();
    names.extend(extra.iter().map(|s| s.to_string()));
    let g = common::load(geometry).geometry;
    // Every checked metric as a (slack) constraint, so the study needs its
    // derivatives.
    let mut body = body.to_string();
    for n in &names {
        let m = StudyMetric::parse(n).expect("known metric");
        if m.unavailable(&g).is_none() && m != StudyMetric::RideHeightChange {
            body += &format!("[[constraints]]\nmetric = \"{n}\"\nmax = 1e6\n");
        }
    }
    let dir = tempfile::tempdir().expect("temp dir");
    let p = common::study_on(dir.path(), "grad", geometry, &body);
    let sf = parse_study(&std::fs::read_to_string(&p).expect("written"), &p).expect("valid study");
    let study = &sf.study;
    let pr = StudyProblem::new(study).expect("baseline assembles");
    for offs in [vec![0.0; offsets.len()], offsets.to_vec()] {
        let x: Vec<f64> = study
            .baseline()
            .iter()
            .zip(&offs)
            .map(|(b, o)| b + o)
            .collect();
        let s = pr.solve_with(&x, true).expect("solves");
        for name in &names {
            let m = StudyMetric::parse(name).expect("known metric");
            if m.unavailable(&study.geometry).is_some() {
                continue;
            }
            let g = s.value(&m).gradient;
            for k in 0..x.len() {
                let (mut up, mut dn) = (x.clone(), x.clone());
                up[k] += H_MM;
                dn[k] -= H_MM;
                let v = |x: &[f64]| pr.solve_with(x, true).expect("solves").value(&m).value;
                let fd = (v(&up) - v(&dn)) / (2.0 * H_MM);
                assert!(
                    (g[k] - fd).abs() <= REL_TOL * fd.abs() + ABS_FLOOR,
                    "{geometry}: d {name} / d {}: exact {:e}, central difference {fd:e}",
                    study.variable_name(k),
                    g[k]
                );
            }
        }
        // The problem's evaluation is the same numbers.
        let e = pr.evaluate(&x).expect("evaluates");
        assert_eq!(e.objective.value, s.value(&study.objective.metric).value);
    }
}

#[test]
fn every_metric_gradient_matches_central_differences_on_every_family() {
    check(
        "five_link.toml",
        FIVE_LINK,
        &[
            "spring_length",
            "half_track_change_range",
            "toe_rms",
            "camber_gain_abs",
            "roll_camber",
            "roll_steer",
            "anti_squat",
        ],
        &[3.0, -2.0, 4.0, 1.5, -3.0],
    );
    check(
        "double_wishbone.toml",
        &variables(&[
            "lca_outer.z",
            "uca_outer.y",
            "tierod_inner.z",
            "lca_spring.y",
            "uca_front.z",
        ]),
        &[
            "caster",
            "scrub_radius",
            "anti_dive",
            "kingpin_inclination_range",
            "virtual_caster",
            "fvsa_length",
            "wheel_rate",
            "roll_camber",
            "roll_steer_range",
            "svsa_angle",
            "virtual_scrub_radius",
        ],
        &[2.0, -3.0, 1.0, 4.0, -2.0],
    );
    check(
        "macpherson.toml",
        &variables(&[
            "lca_outer.z",
            "strut_top.y",
            "strut_bottom.x",
            "tierod_outer.z",
        ]),
        &[
            "strut_length_range",
            "anti_lift",
            "scrub_radius",
            "caster_range",
            "virtual_kingpin_inclination",
            "roll_steer",
            "roll_camber_rms",
            "mechanical_trail",
        ],
        &[-2.0, 3.0, 1.5, -1.0],
    );
}

/// The race layout: the rocker, the U-bar, the third spring and the axle
/// (steer rate) of the Formula Student front.
#[test]
fn race_layout_metric_gradients_match_central_differences() {
    let body = "[sweep]\ntravel = [-25.0, 25.0]\nsteps = 9\n[objective]\nmetric = \"camber\"\nmeasure = \"rms\"\n".to_string()
        + &["rocker_heave.x", "rocker_pivot.z", "pushrod_rocker.y", "lower_upright.z", "tie_rod_upright.x"]
            .iter()
            .map(|p| format!("[[variables]]\npoint = \"{p}\"\nbounds = [-10.0, 10.0]\n"))
            .collect::<String>();
    check(
        "fsae_front_arb.toml",
        &body,
        &[
            "heave_spring_length",
            "heave_spring_heave_ratio",
            "heave_spring_wheel_rate",
            "heave_spring_heave_ratio_range",
            "arb_roll_stiffness",
            "rocker_angle_max",
            "motion_ratio_instantaneous_min",
            "steering_ratio",
        ],
        &[2.0, -3.0, 1.5, 2.5, -4.0],
    );
}

/// The T-bar: its lever's pitch, twist, roll stiffness and share, with
/// the lever end, the shaft's hub and the drop link's rocker end moved
/// (the hub along the shaft's plane: a T-bar's shaft stays in the centre
/// plane).
#[test]
fn t_bar_metric_gradients_match_central_differences() {
    let body = "[sweep]\ntravel = [-25.0, 25.0]\nsteps = 9\n[objective]\nmetric = \"camber\"\nmeasure = \"rms\"\n".to_string()
        + &["tbar_end.x", "tbar_end.z", "tbar_hub.x", "rocker_arb.y", "lower_upright.z"]
            .iter()
            .map(|p| format!("[[variables]]\npoint = \"{p}\"\nbounds = [-10.0, 10.0]\n"))
            .collect::<String>();
    check(
        "fsae_front_tbar.toml",
        &body,
        &[
            "arb_arm_angle_max",
            "arb_roll_twist",
            "arb_roll_stiffness",
            "arb_roll_share",
            "arb_roll_stiffness_range",
        ],
        &[2.0, -3.0, 4.0, 2.5, -4.0],
    );
}

/// The ride-height change is zero for the baseline and, at z*, the wheel
/// load of the candidate's spring equals the corner load.
#[test]
fn ride_height_change_is_zero_at_baseline_and_balances_the_load() {
    const LOAD_TOL_N: f64 = 1e-6;
    let dir = tempfile::tempdir().expect("temp dir");
    let p = common::study_in(dir.path(), "rh", FIVE_LINK);
    let sf = parse_study(&std::fs::read_to_string(&p).expect("written"), &p).expect("valid");
    let study = &sf.study;
    let pr = StudyProblem::new(study).expect("baseline");
    let base = pr.solve(&study.baseline()).expect("solves");
    assert_eq!(base.value(&StudyMetric::RideHeightChange).value, 0.0);
    // A candidate: the spring link's chassis point 5 mm higher.
    let mut x = study.baseline();
    x[0] += 5.0;
    let rh = pr
        .solve(&x)
        .expect("solves")
        .value(&StudyMetric::RideHeightChange)
        .value;
    let g0 = &study.geometry;
    let s = Default::default();
    let m0 = evaluate_state(g0, &KinematicState::design(g0, &s).expect("design"));
    let sp = g0.spring().expect("spring");
    let (rate, corner_load) = (
        sp.rate.expect("the five-link's spring has a rate"),
        sp.corner_load.expect("and a corner load"),
    );
    let f0 = corner_load / m0[Metric::MotionRatio];
    let g1 = study.geometry_at(&x).expect("valid");
    let mut st = KinematicState::design(&g1, &s).expect("design");
    st.advance(&g1, -rh, &s).expect("reaches");
    let m = evaluate_state(&g1, &st);
    let load =
        (f0 + rate * (m0[Metric::SpringLength] - m[Metric::SpringLength])) * m[Metric::MotionRatio];
    assert!(
        (load - corner_load).abs() < LOAD_TOL_N,
        "wheel load {load} N at z* = {} mm",
        -rh
    );
    assert!(
        rh.abs() > 0.01,
        "moving the spring link changes the ride height ({rh} mm)"
    );
}
