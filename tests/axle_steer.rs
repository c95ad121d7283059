//! Both front wheels on one rack (`axle_steer.csv`): the other wheel equals
//! a solve of the mirrored corner; Ackermann, the steering ratio and the
//! turning circle equal their definitions computed here from the corner's
//! own steering sweep, by other formulas (cotangents, differences, a line
//! intersection).

mod common;

use hpopt::analysis::sweep::{sweep, SweepOptions};
use hpopt::kinematics::{NewtonSettings, SweepSpec, SweepWorkspace};
use hpopt::metrics::{evaluate_all, Metric, MetricRow};

/// Two solves to 1e-10 mm give angles equal to ~1e-10°.
const ANGLE_TOL_DEG: f64 = 1e-8;
const REL_TOL: f64 = 1e-9;
/// Ackermann's percentage divides by δi* − δo, small near the centre.
const PCT_TOL: f64 = 1e-7;
/// Fourth-order differences of the steering-wheel and mean steer angles.
const DIFF_REL_TOL: f64 = 1e-7;
/// Committed figures, to their printed digits.
const PRINTED: f64 = 1e-6;
const PRINTED_MM: f64 = 1e-5;

fn rack_rows(g: &hpopt::geometry::Geometry, spec: &SweepSpec) -> Vec<MetricRow> {
    let mut ws = SweepWorkspace::new();
    ws.solve_rack(g, spec, &NewtonSettings::default())
        .expect("the rack sweep solves");
    let mut rows = Vec::new();
    evaluate_all(g, &ws.states, &mut rows);
    rows
}

#[test]
fn the_other_wheel_is_the_mirrored_corner_at_the_opposite_rack_input() {
    for name in ["double_wishbone.toml", "fsae_front.toml", "macpherson.toml"] {
        let f = common::load(name);
        let rack = f.rack.expect("a rack sweep");
        let r = sweep(&f, &SweepOptions::default()).expect("sweeps");
        let axle = r.axle.expect("axle rows");
        // The mirror's rack direction is mirrored: the shared rack's travel
        // s is −s in its own direction.
        let m = f.geometry.mirrored().expect("mirror");
        let opposite = SweepSpec {
            min: -rack.min,
            max: -rack.max,
            steps: rack.steps,
        };
        let mrows = rack_rows(&m, &opposite);
        for (a, mr) in axle.iter().zip(&mrows) {
            assert!(
                (a.right_steer_deg - mr[Metric::SteerAngle]).abs() < ANGLE_TOL_DEG,
                "{name}"
            );
            assert!(
                (a.right_toe_deg - mr[Metric::Toe]).abs() < ANGLE_TOL_DEG,
                "{name}"
            );
        }
        // And this corner is the left wheel, as swept.
        for (a, row) in axle.iter().zip(r.steer.as_ref().expect("steer rows")) {
            assert_eq!(a.left_steer_deg, row[Metric::SteerAngle]);
            assert_eq!(a.rack_mm, row[Metric::Rack]);
        }
    }
}

#[test]
fn ackermann_and_the_turning_circle_are_their_definitions() {
    let f = common::load("double_wishbone.toml");
    let g = &f.geometry;
    let r = sweep(&f, &SweepOptions::default()).expect("sweeps");
    let axle = r.axle.expect("axle rows");
    let l = g.vehicle().expect("vehicle").wheelbase;
    let track = 2.0 * r.design[Metric::ContactPointY].abs();
    let steer0 = r.design[Metric::SteerAngle];
    let rack = f.rack.expect("rack");
    let rows = r.steer.expect("steer rows");
    let n = rows.len();
    let mut checked = 0;
    for (j, a) in axle.iter().enumerate() {
        let this = &rows[j];
        let other = &rows[n - 1 - j]; // the corner at −s: the right wheel's mirror
        assert_eq!(
            other[Metric::Rack],
            -this[Metric::Rack],
            "a symmetric rack sweep"
        );
        // Steer from straight ahead; a left turn when the rack is negative here.
        let dl = this[Metric::SteerAngle] - steer0;
        let dr = -other[Metric::SteerAngle] + steer0;
        if dl + dr == 0.0 {
            assert!(a.ackermann_pct.is_nan() && a.turning_circle_mm.is_nan());
            continue;
        }
        let left_turn = dl + dr > 0.0;
        let (inner, outer) = if left_turn { (dl, dr) } else { (dr, dl) };
        let (di, d_o) = (inner.abs().to_radians(), outer.abs().to_radians());
        // cot δo − cot δi* = T / L.
        let ideal = (1.0 / d_o.tan() - track / l).recip().atan();
        let pct = 100.0 * (di - d_o) / (ideal - d_o);
        assert!(
            (a.ackermann_pct - pct).abs() <= PCT_TOL * pct.abs().max(1.0),
            "{} {pct}",
            a.ackermann_pct
        );
        assert!((a.ackermann_error_deg - (di - ideal).to_degrees()).abs() < ANGLE_TOL_DEG);
        // The turn centre: the outer wheel's lateral line meets the rear
        // axle line x = x_wc − L (ISO frame, x forward).
        let (p, heading) = if left_turn {
            // The right wheel: the mirror of this corner at −s.
            (
                [other[Metric::ContactPointX], -other[Metric::ContactPointY]],
                -other[Metric::SteerAngle],
            )
        } else {
            (
                [this[Metric::ContactPointX], this[Metric::ContactPointY]],
                this[Metric::SteerAngle],
            )
        };
        let h = heading.to_radians();
        let normal = [-h.sin(), h.cos()]; // perpendicular to the heading (cos h, sin h)
        let x_rear = g.wheel_centre().x - l;
        let lambda = (x_rear - p[0]) / normal[0];
        let centre = [x_rear, p[1] + lambda * normal[1]];
        let radius = ((centre[0] - p[0]).powi(2) + (centre[1] - p[1]).powi(2)).sqrt();
        assert!(
            (a.turning_circle_mm - 2.0 * radius).abs() <= REL_TOL * radius,
            "{} against {}",
            a.turning_circle_mm,
            2.0 * radius
        );
        checked += 1;
    }
    assert_eq!(checked, rack.steps - 1);
    // At full rack: 26.7 % Ackermann, a 17.5 m kerb-to-kerb circle.
    assert!((axle[0].ackermann_pct - 26.690011878).abs() < PRINTED);
    assert!((axle[0].turning_circle_mm - 17478.370329581).abs() < PRINTED_MM);
}

#[test]
fn the_steering_ratio_is_the_steering_wheel_angle_per_mean_road_wheel_angle() {
    let mut f = common::load("fsae_front.toml");
    let h = 0.25;
    f.rack = Some(SweepSpec {
        min: -20.0,
        max: 20.0,
        steps: 161,
    });
    let r = sweep(&f, &SweepOptions::default()).expect("sweeps");
    let a = r.axle.expect("axle rows");
    for j in 2..a.len() - 2 {
        let d = |g: fn(&hpopt::metrics::axle_steer::AxleSteerRow) -> f64| {
            (-g(&a[j + 2]) + 8.0 * g(&a[j + 1]) - 8.0 * g(&a[j - 1]) + g(&a[j - 2])) / (12.0 * h)
        };
        let ratio = d(|x| x.steering_wheel_deg) / d(|x| x.mean_steer_deg);
        assert!(
            (a[j].steering_ratio - ratio).abs() <= DIFF_REL_TOL * ratio,
            "{} {ratio}",
            a[j].steering_ratio
        );
        // The steering-wheel angle is 360° per c-factor of rack, + with the mean steer.
        assert!(
            (a[j].steering_wheel_deg.abs() - 360.0 * a[j].rack_mm.abs() / 85.788).abs()
                < ANGLE_TOL_DEG
        );
        assert!(a[j].steering_wheel_deg * a[j].mean_steer_deg >= 0.0);
    }
    assert!((a[80].steering_ratio - 5.078303977).abs() < PRINTED);
}

#[test]
fn a_c_factor_needs_a_rack_and_a_plausible_value() {
    let text = common::edited_of("fsae_front.toml", "c_factor = 85.788", "c_factor = 0.5");
    let err = common::parse(&text).expect_err("0.5").to_string();
    assert!(
        err.contains("steering.c_factor") && err.contains("0.5") && err.contains("[5, 500]"),
        "{err}"
    );
    let text = common::edited_of(
        "macpherson.toml",
        "[strut]",
        "[steering]\nc_factor = 50.0\n\n[strut]",
    );
    match common::parse(&text) {
        Ok(_) => {
            // The MacPherson ships a rack: the c-factor is accepted.
            assert!(common::text("macpherson.toml").contains("[rack]"));
        }
        Err(e) => panic!("{e}"),
    }
    let text = common::edited("[sweep]", "[steering]\nc_factor = 50.0\n\n[sweep]");
    let err = common::parse(&text).expect_err("no rack").to_string();
    assert!(
        err.contains("c_factor") && err.contains("needs a [rack]"),
        "{err}"
    );
}
