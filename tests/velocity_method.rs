//! The paper's velocity-vector method: its drift falls in proportion to the
//! step (Fig. 10), and with small steps its paths approach the exact ones
//! (Fig. 11).

mod common;

use hpopt::kinematics::velocity_method::sweep;
use hpopt::kinematics::{NewtonSettings, SweepSpec};
use hpopt::metrics::sweep_metrics;

/// The reference document: link 1 off by "about 0.13 mm" after +100 mm at
/// 1 mm steps, "about 0.013 mm" at 0.1 mm; ±4 % covers "about".
const DRIFT_1MM: f64 = 0.13;
const DRIFT_REL_TOL: f64 = 0.04;

fn spec() -> SweepSpec {
    SweepSpec {
        travel_min: 0.0,
        travel_max: 100.0,
        steps: 11,
    }
}

#[test]
fn drift_after_full_bump_matches_the_reference_and_falls_with_the_step() {
    let g = common::reference().geometry;
    let d1 = sweep(&g, &spec(), 1.0).unwrap().last().unwrap().drift[0];
    let d01 = sweep(&g, &spec(), 0.1).unwrap().last().unwrap().drift[0];
    let d001 = sweep(&g, &spec(), 0.01).unwrap().last().unwrap().drift[0];
    assert!(
        (d1 - DRIFT_1MM).abs() <= DRIFT_REL_TOL * DRIFT_1MM,
        "1 mm steps: link 1 drift {d1}"
    );
    assert!(
        (d01 - DRIFT_1MM / 10.0).abs() <= DRIFT_REL_TOL * DRIFT_1MM / 10.0,
        "0.1 mm steps: link 1 drift {d01}"
    );
    // Euler's method is first order: drift ∝ step, ratio 10 to within 1 %.
    assert!((d1 / d01 - 10.0).abs() < 0.1, "ratio {}", d1 / d01);
    assert!((d01 / d001 - 10.0).abs() < 0.1, "ratio {}", d01 / d001);
}

#[test]
fn with_small_steps_the_paths_approach_the_exact_ones() {
    let f = common::reference();
    let spec = SweepSpec {
        travel_min: -100.0,
        travel_max: 100.0,
        steps: 21,
    };
    let exact = sweep_metrics(&f.geometry, &spec, &NewtonSettings::default()).unwrap();
    let worst = |h: f64| {
        sweep(&f.geometry, &spec, h)
            .unwrap()
            .iter()
            .zip(&exact)
            .map(|(v, e)| {
                (v.metrics.wheel_centre - e.wheel_centre)
                    .norm()
                    .max((v.metrics.contact_point - e.contact_point).norm())
            })
            .fold(0.0, f64::max)
    };
    let (w1, w001) = (worst(1.0), worst(0.01));
    assert!(w1 > 0.05, "1 mm steps deviate visibly (Fig. 6): {w1} mm");
    assert!(
        w001 < w1 / 50.0,
        "0.01 mm steps nearly coincide (Fig. 11): {w001} mm vs {w1} mm"
    );
    // At design both methods are the same point.
    let v = sweep(&f.geometry, &spec, 1.0).unwrap();
    assert!((v[10].metrics.camber_deg - exact[10].camber_deg).abs() < 1e-12);
}

#[test]
fn method_velocity_in_the_file_writes_the_drift_columns() {
    let dir = tempfile::tempdir().unwrap();
    let text = common::edited(
        "steps = 201",
        "steps = 21\nmethod = \"velocity\"\nstep_mm = 1.0",
    );
    std::fs::write(dir.path().join("v.toml"), text).unwrap();
    let out = common::hpopt(dir.path(), &["sweep", "v.toml"]);
    assert_eq!(
        out.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let (h, rows) = common::read_csv(&dir.path().join("results/v/sweep.csv"));
    let c = h
        .iter()
        .position(|x| x == "link_1_drift_mm")
        .expect("drift column");
    let t = h.iter().position(|x| x == "travel_mm").unwrap();
    let last = rows.iter().find(|r| r[t] == 100.0).unwrap();
    assert!((last[c] - DRIFT_1MM).abs() <= DRIFT_REL_TOL * DRIFT_1MM);
}

#[test]
fn compare_writes_fig10_and_fig6_11() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(
        dir.path().join("c.toml"),
        common::edited("steps = 201", "steps = 21"),
    )
    .unwrap();
    let out = common::hpopt(dir.path(), &["sweep", "c.toml", "--compare"]);
    assert_eq!(
        out.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let (h, rows) = common::read_csv(&dir.path().join("results/c/fig10_link_drift.csv"));
    assert_eq!(h[0], "travel_mm");
    for name in [
        "link_1_drift_h1mm_mm",
        "link_1_drift_h0.1mm_mm",
        "link_1_drift_h0.01mm_mm",
    ] {
        assert!(h.iter().any(|x| x == name), "missing {name}: {h:?}");
    }
    let last = rows.last().unwrap();
    assert!((last[1] - DRIFT_1MM).abs() <= DRIFT_REL_TOL * DRIFT_1MM);
    let (h, rows) = common::read_csv(&dir.path().join("results/c/fig6_11_paths.csv"));
    assert!(
        h.iter().any(|x| x == "exact_wheel_centre_y_mm")
            && h.iter().any(|x| x == "velocity_h0.01mm_contact_point_y_mm")
    );
    assert_eq!(rows.len(), 21);
}
