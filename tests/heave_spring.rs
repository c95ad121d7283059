//! The third (heave) spring across the axle (`[heave_spring]`, on
//! configs/fsae_front_arb.toml): its length, its ratios in heave and roll
//! and its wheel rate against an independent solve of the rocker
//! (bisection on its angle about its axis until the pullrod, from where
//! hpopt's knuckle carries its wheel end, has its length) and central
//! differences of that solve; zero in roll between mirror-image points;
//! mirror invariance; the file round trip; refusals.

mod common;

use hpopt::geometry::Geometry;
use hpopt::kinematics::SweepSpec;
use hpopt::metrics::Metric;
use nalgebra::{Rotation3, Unit, Vector3};

/// A length from two solves to 1e-10 mm and a 200-step bisection.
const LENGTH_TOL_MM: f64 = 1e-8;
/// Central differences over ±H of independent solves: truncation
/// (~H²·L‴/6 ≈ 1e-8) and rounding (1e-10/H).
const H_MM: f64 = 0.01;
const RATIO_TOL: f64 = 1e-7;
/// A ratio that vanishes identically, to the rounding of its dot product.
const ZERO_TOL: f64 = 1e-12;
/// The same arithmetic in another order.
const ROUNDING: f64 = 1e-12;
/// A mirror image solved afresh: the same equations mirrored, to 1e-10 mm.
const MIRROR_TOL: f64 = 1e-9;
/// Committed figures, to their printed digits.
const PRINTED: f64 = 1e-6;

fn geometry(text: &str) -> Geometry {
    common::parse(text).expect("valid geometry").geometry
}

fn point(g: &Geometry, name: &str) -> Vector3<f64> {
    g.point(g.point_id(name).expect("a point"))
}

fn mirror(v: &Vector3<f64>) -> Vector3<f64> {
    Vector3::new(v.x, -v.y, v.z)
}

/// The rocker's point `name` at travel `s`, the rocker solved alone.
fn rocker_point(g: &Geometry, s: f64, name: &str) -> Vector3<f64> {
    let spec = SweepSpec {
        min: s,
        max: s,
        steps: 1,
    };
    let (ws, _) = common::sweep(g, &spec);
    let rod = &g.pushrods()[0];
    let wheel_end = ws.states[0].placement(g).point(rod.outer);
    let pivot = point(g, "rocker_pivot");
    let axis = Unit::new_normalize(point(g, "rocker_axis") - pivot);
    let q0 = point(g, "pushrod_rocker") - pivot;
    let length = (point(g, "pushrod_rocker") - point(g, "pushrod_upright")).norm();
    let f =
        |t: f64| (pivot + Rotation3::from_axis_angle(&axis, t) * q0 - wheel_end).norm() - length;
    let theta = common::bisect(f, -0.6, 0.6);
    pivot + Rotation3::from_axis_angle(&axis, theta) * (point(g, name) - pivot)
}

#[test]
fn length_ratios_and_rate_agree_with_an_independent_solve_of_the_rocker() {
    let g = geometry(&common::text("fsae_front_arb.toml"));
    let h = g.heave_spring().expect("a heave spring");
    assert_eq!(h.point, h.other, "between mirror-image points");
    let spec = SweepSpec {
        min: -30.0,
        max: 30.0,
        steps: 7,
    };
    let (_, rows) = common::sweep(&g, &spec);
    for row in &rows {
        let s = row[Metric::Travel];
        let len = |s: f64| {
            let p = rocker_point(&g, s, "rocker_heave");
            (p - mirror(&p)).norm()
        };
        assert!(
            (row[Metric::HeaveSpringLength] - len(s)).abs() < LENGTH_TOL_MM,
            "at {s:+}: {} against {}",
            row[Metric::HeaveSpringLength],
            len(s)
        );
        let ratio = -(len(s + H_MM) - len(s - H_MM)) / (2.0 * H_MM);
        assert!(
            (row[Metric::HeaveSpringHeaveRatio] - ratio).abs() < RATIO_TOL,
            "at {s:+}: {} against {ratio}",
            row[Metric::HeaveSpringHeaveRatio]
        );
        // Between mirror-image points it does not move in roll.
        assert!(row[Metric::HeaveSpringRollRatio].abs() < ZERO_TOL);
        let k = h.rate.expect("a rate");
        let rate = k * row[Metric::HeaveSpringHeaveRatio].powi(2) / 2.0;
        assert!((row[Metric::HeaveSpringWheelRate] - rate).abs() <= ROUNDING * rate);
    }
    // Committed (results/fsae_front_arb_sweep/): 380 mm long at design,
    // 0.415887 mm of compression per mm of heave, 2.594 N/mm per wheel.
    let d = &rows[3];
    assert_eq!(d[Metric::Travel], 0.0);
    assert!((d[Metric::HeaveSpringLength] - 380.0).abs() < PRINTED);
    assert!((d[Metric::HeaveSpringHeaveRatio] - 0.4158869).abs() < PRINTED);
    assert!((d[Metric::HeaveSpringWheelRate] - 2.5944287).abs() < PRINTED);
}

#[test]
fn between_two_different_points_its_roll_ratio_is_the_roll_derivative() {
    let text = common::edited_of(
        "fsae_front_arb.toml",
        "point = \"rocker_heave\"                           # to the same point of the other rocker",
        "point = \"rocker_heave\"\nother = \"rocker_spring\"",
    );
    let g = geometry(&text);
    let spec = SweepSpec {
        min: -20.0,
        max: 20.0,
        steps: 5,
    };
    let (_, rows) = common::sweep(&g, &spec);
    for row in &rows {
        let s = row[Metric::Travel];
        // Roll: this wheel at s + δ, the other at s − δ (its rocker the
        // mirror image of this one's at s − δ).
        let len = |d: f64| {
            let p = rocker_point(&g, s + d, "rocker_heave");
            let q = rocker_point(&g, s - d, "rocker_spring");
            (p - mirror(&q)).norm()
        };
        let roll = -(len(H_MM) - len(-H_MM)) / (2.0 * H_MM);
        assert!(
            (row[Metric::HeaveSpringRollRatio] - roll).abs() < RATIO_TOL,
            "at {s:+}: {} against {roll}",
            row[Metric::HeaveSpringRollRatio]
        );
        assert!(roll.abs() > 0.05, "a spring that moves in roll");
        assert!((row[Metric::HeaveSpringLength] - len(0.0)).abs() < LENGTH_TOL_MM);
    }
}

#[test]
fn the_mirror_image_corner_reads_alike_and_the_file_round_trips() {
    let f = common::load("fsae_front_arb.toml");
    let m = f.geometry.mirrored().expect("mirror");
    let spec = SweepSpec {
        min: -30.0,
        max: 30.0,
        steps: 13,
    };
    let (_, a) = common::sweep(&f.geometry, &spec);
    let (_, b) = common::sweep(&m, &spec);
    for (x, y) in a.iter().zip(&b) {
        for metric in [
            Metric::HeaveSpringLength,
            Metric::HeaveSpringHeaveRatio,
            Metric::HeaveSpringRollRatio,
            Metric::HeaveSpringWheelRate,
        ] {
            assert!((x[metric] - y[metric]).abs() < MIRROR_TOL, "{metric:?}");
        }
    }
    let back = common::round_trip(&f, &["[heave_spring]", "rate = 30.0"]);
    assert_eq!(back.geometry.heave_spring(), f.geometry.heave_spring());
}

#[test]
fn a_heave_spring_needs_two_rocker_points_apart_and_a_plausible_rate() {
    let table = "point = \"rocker_heave\"                           # to the same point of the other rocker";
    let cases: [(&str, &str); 4] = [
        (
            "point = \"lower_upright\"",
            "`heave_spring.point` = \"lower_upright\": the heave spring's ends are rocker points",
        ),
        ("point = \"nowhere\"", "heave_spring.point"),
        (
            "point = \"rocker_heave\"\nother = \"spring_chassis\"",
            "`heave_spring.other` = \"spring_chassis\"",
        ),
        (
            "point = \"rocker_heave\"\nrate = 0.0",
            "`heave_spring.rate` = 0.0",
        ),
    ];
    for (i, (with, says)) in cases.iter().enumerate() {
        let mut text = common::edited_of("fsae_front_arb.toml", table, with);
        if with.contains("rate") {
            text = text.replacen(
                "rate = 30.0                                      # N/mm\n",
                "",
                1,
            );
        }
        let e = common::parse(&text).expect_err("refused").to_string();
        assert!(e.contains(says), "case {i}: {e}");
    }
    // Both ends the one point on the centre plane: no length.
    let text = common::edited_of(
        "fsae_front_arb.toml",
        "rocker_heave = [-20.0, 190.0, 130.0]",
        "rocker_heave = [-20.0, 0.0, 130.0]",
    );
    let e = common::parse(&text).expect_err("refused").to_string();
    assert!(e.contains("needs a non-zero length across the car"), "{e}");
    // And the command exits 2 naming the file.
    let dir = tempfile::tempdir().expect("temp dir");
    let p = dir.path().join("bad.toml");
    std::fs::write(&p, &text).expect("written");
    let o = common::hpopt(
        dir.path(),
        &[
            "sweep",
            &p.display().to_string(),
            "--out",
            &dir.path().join("o").display().to_string(),
        ],
    );
    assert_eq!(o.status.code(), Some(2));
    assert!(
        common::stderr(&o).contains("bad.toml"),
        "{}",
        common::stderr(&o)
    );
}
