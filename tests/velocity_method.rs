//! The paper's velocity-vector method: its drift falls in proportion to the
//! step (Fig. 10), with small steps its paths approach the exact ones
//! (Fig. 11), its Table 1 equals the exact sensitivities, and it refuses
//! layouts other than the five-link and travel it drifts off.

mod common;

use hpopt::kinematics::velocity_method::{sweep, VelocityError};
use hpopt::kinematics::{NewtonSettings, SweepSpec, SweepWorkspace};
use hpopt::metrics::{sweep_metrics, velocity, Metric};
use hpopt::sensitivity::paper_table::table1;

/// The reference document: link 1 off by "about 0.13 mm" after +100 mm at
/// 1 mm steps, "about 0.013 mm" at 0.1 mm; ±4 % covers "about".
const DRIFT_1MM: f64 = 0.13;
const DRIFT_REL_TOL: f64 = 0.04;

fn spec() -> SweepSpec {
    SweepSpec {
        min: 0.0,
        max: 100.0,
        steps: 11,
    }
}

#[test]
fn drift_after_full_bump_matches_the_reference_and_falls_with_the_step() {
    let g = common::reference().geometry;
    let drift = |h: f64| {
        sweep(&g, &spec(), h)
            .expect("runs")
            .last()
            .expect("steps")
            .drift[0]
    };
    let (d1, d01, d001) = (drift(1.0), drift(0.1), drift(0.01));
    assert!(
        (d1 - DRIFT_1MM).abs() <= DRIFT_REL_TOL * DRIFT_1MM,
        "1 mm steps: link 1 drift {d1}"
    );
    assert!(
        (d01 - DRIFT_1MM / 10.0).abs() <= DRIFT_REL_TOL * DRIFT_1MM / 10.0,
        "0.1 mm steps: {d01}"
    );
    // Euler's method is first order: drift ∝ step, ratio 10 to within 1 %.
    assert!((d1 / d01 - 10.0).abs() < 0.1, "ratio {}", d1 / d01);
    assert!((d01 / d001 - 10.0).abs() < 0.1, "ratio {}", d01 / d001);
}

#[test]
fn with_small_steps_the_paths_approach_the_exact_ones() {
    let f = common::reference();
    let spec = SweepSpec {
        min: -100.0,
        max: 100.0,
        steps: 21,
    };
    let exact = sweep_metrics(&f.geometry, &spec, &NewtonSettings::default()).expect("solves");
    let worst = |h: f64| {
        sweep(&f.geometry, &spec, h)
            .expect("runs")
            .iter()
            .map(|s| velocity::evaluate(&f.geometry, s))
            .zip(&exact)
            .map(|(v, e)| {
                [
                    Metric::WheelCentreX,
                    Metric::WheelCentreY,
                    Metric::ContactPointX,
                    Metric::ContactPointY,
                ]
                .iter()
                .map(|m| (v[*m] - e[*m]).abs())
                .fold(0.0, f64::max)
            })
            .fold(0.0, f64::max)
    };
    let (w1, w001) = (worst(1.0), worst(0.01));
    assert!(w1 > 0.05, "1 mm steps deviate visibly (Fig. 6): {w1} mm");
    assert!(
        w001 < w1 / 50.0,
        "0.01 mm steps nearly coincide (Fig. 11): {w001} mm vs {w1} mm"
    );
}

/// Table 1 (Eq. 22, from the derivative of [A]) is the change of the wheel
/// centre's outward lateral velocity per unit bump: the same number as the
/// exact sensitivity of the bump twist, through the wheel centre's outward
/// lateral rate (central differences of exact twists, 1e-6 relative).
#[test]
fn table1_equals_the_exact_twist_sensitivity_and_has_the_papers_pattern() {
    let f = common::reference();
    let g = &f.geometry;
    let t = table1(g).expect("five-link");
    // The pattern the paper reports: A5/B5 z dominate with opposite signs.
    let a5 = g.parse_coordinate("A5.z").expect("A5.z");
    let b5 = g.parse_coordinate("B5.z").expect("B5.z");
    let (ta5, tb5) = (
        t.get(a5.point, a5.axis).expect("row"),
        t.get(b5.point, b5.axis).expect("row"),
    );
    assert!(ta5 > 1e-3 && tb5 < -1e-3, "A5.z {ta5}, B5.z {tb5}");
    // d(outward lateral rate of the wheel centre at design)/d(coordinate)
    // by central differences of the exact bump twists.
    let spec = SweepSpec {
        min: 0.0,
        max: 1.0,
        steps: 2,
    };
    for c in g.joint_coordinates() {
        let h = 1e-4;
        let rate = |d: f64| {
            let gm = g
                .with_coordinates(&[(c, g.coordinate(c) + d)])
                .expect("valid");
            let mut ws = SweepWorkspace::new();
            ws.solve(
                &gm,
                &spec,
                &NewtonSettings::default()
                    .with_tolerance_mm(1e-12)
                    .expect("valid"),
            )
            .expect("solves");
            ws.states[0].bump().linear.dot(&g.axes().outward)
        };
        let fd = (rate(h) - rate(-h)) / (2.0 * h);
        let tab = t.get(c.point, c.axis).expect("every joint has a row");
        assert!(
            (tab - fd).abs() <= 1e-6 * fd.abs().max(1e-4),
            "{}: table {tab}, exact {fd}",
            g.coordinate_name(c)
        );
    }
}

#[test]
fn the_velocity_method_and_table1_refuse_other_layouts() {
    for name in ["double_wishbone.toml", "macpherson.toml"] {
        let g = common::load(name).geometry;
        assert!(
            matches!(table1(&g), Err(VelocityError::NotFiveLink(_))),
            "{name}"
        );
        assert!(
            matches!(sweep(&g, &spec(), 1.0), Err(VelocityError::NotFiveLink(_))),
            "{name}"
        );
    }
}

#[test]
fn method_velocity_in_the_file_writes_the_drift_columns() {
    let dir = tempfile::tempdir().expect("temp dir");
    let text = common::edited(
        "steps = 201",
        "steps = 21\nmethod = \"velocity\"\nstep_mm = 1.0",
    );
    std::fs::write(dir.path().join("v.toml"), text).expect("written");
    let out = common::hpopt(dir.path(), &["sweep", "v.toml"]);
    assert_eq!(out.status.code(), Some(0), "{}", common::stderr(&out));
    let (h, rows) = common::read_csv(&dir.path().join("results/v_sweep/sweep.csv"));
    let drift = common::column(&h, &rows, "link_1_drift_mm");
    let travel = common::column(&h, &rows, "travel_mm");
    let last = travel
        .iter()
        .position(|t| *t == 100.0)
        .expect("+100 mm step");
    assert!((drift[last] - DRIFT_1MM).abs() <= DRIFT_REL_TOL * DRIFT_1MM);
}

#[test]
fn compare_writes_fig10_and_fig6_11() {
    let dir = tempfile::tempdir().expect("temp dir");
    std::fs::write(
        dir.path().join("c.toml"),
        common::edited("steps = 201", "steps = 21"),
    )
    .expect("written");
    let out = common::hpopt(dir.path(), &["sweep", "c.toml", "--compare"]);
    assert_eq!(out.status.code(), Some(0), "{}", common::stderr(&out));
    let (h, rows) = common::read_csv(&dir.path().join("results/c_sweep/fig10_link_drift.csv"));
    assert_eq!(h[0], "travel_mm");
    for name in [
        "link_1_drift_h1mm_mm",
        "link_1_drift_h0.1mm_mm",
        "link_1_drift_h0.01mm_mm",
    ] {
        assert!(h.iter().any(|x| x == name), "missing {name}: {h:?}");
    }
    let last = rows.last().expect("rows");
    assert!((last[1] - DRIFT_1MM).abs() <= DRIFT_REL_TOL * DRIFT_1MM);
    let (h, rows) = common::read_csv(&dir.path().join("results/c_sweep/fig6_11_paths.csv"));
    assert!(
        h.iter().any(|x| x == "exact_wheel_centre_y_mm")
            && h.iter().any(|x| x == "velocity_h0.01mm_contact_point_y_mm")
    );
    assert_eq!(rows.len(), 21);
}

/// The velocity method stops (exit 2) where it drifts off the mechanism, and
/// the exact solve's verdict on unreachable travel comes first.
#[test]
fn velocity_method_at_unreachable_travel_exits_2() {
    let dir = tempfile::tempdir().expect("temp dir");
    let text = common::edited(
        "travel = [-100.0, 100.0]                      # mm, bump positive\nsteps = 201",
        "travel = [-100.0, 1000.0]\nsteps = 21\nmethod = \"velocity\"\nstep_mm = 1.0",
    );
    std::fs::write(dir.path().join("u.toml"), text).expect("written");
    let out = common::hpopt(dir.path(), &["sweep", "u.toml"]);
    assert_eq!(out.status.code(), Some(2), "{}", common::stdout(&out));
    assert!(
        common::stderr(&out).contains("cannot reach travel"),
        "{}",
        common::stderr(&out)
    );
    assert!(!dir.path().join("results").exists(), "nothing written");
}
