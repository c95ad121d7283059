//! K&C of a corner with a heave (third) spring between the two rockers:
//! the OptimumG Formula Student front with its invented U-bar and heave
//! spring (`configs/fsae_front_arb.toml`), every joint rigid. The other
//! corner moves as this one's mirror image in the symmetric tests and the
//! opposite way in the antisymmetric ones, so the spring adds its
//! catalogue wheel rate in heave (k₃·heave ratio²/2) and, in roll, the
//! same with its roll ratio; the exact derivatives (hard points and the
//! spring's rate) match central differences of moved models.

mod common;

use hpopt::compliance::kc::Compliances;
use hpopt::compliance::model::HEAVE_RATE;
use hpopt::compliance::{ComplianceSpec, Compliant, Parameter, Rig};
use hpopt::config::parse_geometry;
use hpopt::geometry::Geometry;
use hpopt::kinematics::{NewtonSettings, SweepSpec};
use hpopt::metrics::evaluate::sweep_metrics;
use hpopt::metrics::Metric;
use std::path::Path;

/// The heave spring's rate in the shipped geometry, N/mm.
const K3: f64 = 30.0;
/// A rate added in parallel, against the catalogue's wheel rate.
const RATE_TOL: f64 = 1e-9;
/// N·mm/rad → N·m/deg.
const NM_DEG: f64 = std::f64::consts::PI / 180.0 / 1e3;

/// The shipped geometry with its heave spring from `point` to the mirror
/// of `other` (its rate removed with `rate` = None).
fn geometry(other: &str, rate: Option<f64>) -> Geometry {
    let text = common::text("fsae_front_arb.toml");
    let old = "[heave_spring]                                   # invented: a third spring across the car\npoint = \"rocker_heave\"                           # to the same point of the other rocker\nrate = 30.0                                      # N/mm\n";
    assert!(text.contains(old), "the shipped heave spring");
    let new = match rate {
        Some(k) => {
            format!("[heave_spring]\npoint = \"rocker_heave\"\nother = \"{other}\"\nrate = {k}\n")
        }
        None => format!("[heave_spring]\npoint = \"rocker_heave\"\nother = \"{other}\"\n"),
    };
    parse_geometry(&text.replace(old, &new), Path::new("fsae_front_arb.toml"))
        .expect("the corner")
        .geometry
}

fn spec() -> ComplianceSpec {
    ComplianceSpec {
        corner_load: Some(700.0),
        tyre_vertical_rate: Some(100.0),
        tyre_lateral_rate: Some(90.0),
        ..ComplianceSpec::default()
    }
}

fn wheel_free(g: &Geometry) -> Compliances {
    Compliant::new(g, &spec())
        .expect("the model")
        .compliances(Rig::WheelFree)
        .expect("solves")
}

/// A catalogue metric at design (the middle step of a ±1 mm sweep).
fn design(g: &Geometry, m: Metric) -> f64 {
    let spec = SweepSpec {
        min: -1.0,
        max: 1.0,
        steps: 3,
    };
    sweep_metrics(g, &spec, &NewtonSettings::default()).expect("sweeps")[1][m]
}

fn close(a: f64, b: f64, tol: f64, what: &str) {
    assert!(
        (a - b).abs() <= tol * b.abs().max(1.0),
        "{what}: {a} vs {b}"
    );
}

/// Between the same point of the two rockers (the shipped spring): in
/// heave the wheel rate gains exactly the catalogue's
/// heave_spring_wheel_rate (and the ride rate with it); in roll the
/// spring's length does not change to first order, so the roll rate and
/// every antisymmetric output (lateral and aligning-torque compliances,
/// the lateral rates) are those of the corner without it.
#[test]
fn between_mirror_points_it_adds_its_wheel_rate_in_heave_and_nothing_in_roll() {
    let with = geometry("rocker_heave", Some(K3));
    let without = geometry("rocker_heave", None);
    let (a, b) = (wheel_free(&with), wheel_free(&without));
    let added = design(&with, Metric::HeaveSpringWheelRate);
    assert!(added > 1.0, "the spring works in heave: {added} N/mm");
    close(
        a.wheel_rate.unwrap() - b.wheel_rate.unwrap(),
        added,
        RATE_TOL,
        "wheel rate",
    );
    close(
        a.wheel_centre_rate[2].unwrap() - b.wheel_centre_rate[2].unwrap(),
        added,
        RATE_TOL,
        "wheel-centre rate z",
    );
    let t = 100.0;
    let ride = |w: f64| w * t / (w + t);
    close(
        a.ride_rate.unwrap(),
        ride(a.wheel_rate.unwrap()),
        1e-12,
        "ride rate in series",
    );
    assert_eq!(design(&with, Metric::HeaveSpringRollRatio), 0.0);
    for (x, y, what) in [
        (a.lateral_toe, b.lateral_toe, "lateral toe"),
        (a.lateral_camber, b.lateral_camber, "lateral camber"),
        (
            a.aligning_torque_toe,
            b.aligning_torque_toe,
            "aligning torque toe",
        ),
        (a.roll_rate.unwrap(), b.roll_rate.unwrap(), "roll rate"),
        (
            a.roll_rate_with_tyres.unwrap(),
            b.roll_rate_with_tyres.unwrap(),
            "roll rate with tyres",
        ),
        (
            a.patch_lateral_rate.unwrap(),
            b.patch_lateral_rate.unwrap(),
            "patch lateral rate",
        ),
        (
            a.wheel_centre_rate[1].unwrap(),
            b.wheel_centre_rate[1].unwrap(),
            "wheel-centre rate y",
        ),
    ] {
        close(x, y, 1e-9, what);
    }
    // Braking lifts or dives the wheel centre: the symmetric test feels it.
    assert!(
        (a.braking_toe - b.braking_toe).abs() > 0.0
            || (a.longitudinal_compliance - b.longitudinal_compliance).abs() > 0.0
    );
}

/// Between two different rocker points the spring also works in roll: the
/// roll rate gains ½·t²·(k₃·roll ratio²/2) and the wheel rate
/// k₃·heave ratio²/2, the two ratios the catalogue's at design.
#[test]
fn between_other_points_it_works_in_roll_by_its_roll_ratio() {
    let with = geometry("rocker_arb", Some(K3));
    let without = geometry("rocker_arb", None);
    let (a, b) = (wheel_free(&with), wheel_free(&without));
    let heave = design(&with, Metric::HeaveSpringHeaveRatio);
    let roll = design(&with, Metric::HeaveSpringRollRatio);
    assert!(roll.abs() > 0.05, "a roll ratio of {roll}");
    close(
        a.wheel_rate.unwrap() - b.wheel_rate.unwrap(),
        0.5 * K3 * heave * heave,
        RATE_TOL,
        "wheel rate in heave",
    );
    let m = Compliant::new(&with, &spec()).unwrap();
    let track = m.track();
    close(
        a.roll_rate.unwrap() - b.roll_rate.unwrap(),
        0.5 * track * track * (0.5 * K3 * roll * roll) * NM_DEG,
        RATE_TOL,
        "roll rate",
    );
    // The in-phase lateral force now moves it too.
    assert!((a.lateral_toe - b.lateral_toe).abs() > 1e-9);
}

/// Exact derivatives in both rigs, in the spring's rate and in the
/// coordinates of both its points, against central differences of moved
/// models (their preloads solved again).
#[test]
fn the_derivatives_in_its_points_and_rate_match_differences() {
    let g = geometry("rocker_arb", Some(K3));
    let m = Compliant::new(&g, &spec()).unwrap();
    let k = m
        .rate_names
        .iter()
        .position(|n| n == HEAVE_RATE)
        .expect("the heave spring's rate is named");
    let pt = |n: &str| g.point_id(n).expect("a point").index();
    let mut params = vec![(Parameter::Rate(k), 1e-2)];
    for (p, axis) in [
        ("rocker_heave", 0),
        ("rocker_heave", 1),
        ("rocker_heave", 2),
        ("rocker_arb", 1),
        ("rocker_arb", 2),
    ] {
        params.push((Parameter::Coordinate { point: pt(p), axis }, 1e-2));
    }
    // Central differences of ±0.01 (mm, N/mm): at 1e-4 mm the longitudinal
    // compliance's (6.7e-6 per mm) are rounding; at 1e-2 they agree to
    // 5e-6. The solves' rounding, 1e-10 of an output, over 2h is allowed
    // (the wheel-centre rate along x, 17532 N/mm, differs by 1e-4 at
    // h = 0.01 from it); a held output (0 with the patch held) differs by
    // rounding of 1e-11, below the absolute floor.
    let mut moving = 0;
    for rig in Rig::ALL {
        let ps: Vec<Parameter> = params.iter().map(|p| p.0).collect();
        let (value, exact) = m.compliance_derivatives(rig, &ps).unwrap();
        for ((p, h), e) in params.iter().zip(&exact) {
            let plus = m.moved(*p, *h).unwrap().compliances(rig).unwrap();
            let minus = m.moved(*p, -*h).unwrap().compliances(rig).unwrap();
            for o in hpopt::compliance::kc::Output::ALL {
                let (Some(e), Some(a), Some(b)) = (o.of(e), o.of(&plus), o.of(&minus)) else {
                    continue;
                };
                let fd = (a - b) / (2.0 * h);
                let base = o.of(&value).unwrap_or(0.0).abs();
                assert!(
                    (e - fd).abs() <= 1e-5 * fd.abs() + 1e-10 * base / h + 1e-9,
                    "{rig:?} {p:?} {}: {e} vs {fd}",
                    o.name()
                );
                moving += usize::from(fd.abs() > 1e-6);
            }
        }
    }
    assert!(moving >= 20, "only {moving} outputs move");
    // The spring carries no preload: the design is where it is free.
    assert_eq!(m.values.preloads[k], 0.0);
}

/// `hpopt kc` on the shipped K&C file of this corner writes the same
/// numbers as the library, and its summary lists the spring's rate among
/// the derivative parameters.
#[test]
fn the_shipped_kc_file_runs_with_the_heave_spring() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("kc");
    let o = common::hpopt(
        &common::repo(),
        &[
            "kc",
            "configs/fsae_arb_kc.toml",
            "--out",
            out.to_str().unwrap(),
        ],
    );
    assert_eq!(o.status.code(), Some(0), "{}", common::stderr(&o));
    let s = common::read_json(&out.join("summary.json"));
    let c = wheel_free(&geometry("rocker_heave", Some(K3)));
    let wf = s["compliances"]
        .as_array()
        .unwrap()
        .iter()
        .find(|c| c["rig"] == "wheel_free")
        .unwrap();
    close(
        wf["wheel_rate"].as_f64().unwrap(),
        c.wheel_rate.unwrap(),
        1e-12,
        "wheel rate",
    );
    close(
        wf["roll_rate"].as_f64().unwrap(),
        c.roll_rate.unwrap(),
        1e-12,
        "roll rate",
    );
    let text = std::fs::read_to_string(out.join("kc_sensitivity.csv")).unwrap();
    assert!(
        text.contains(HEAVE_RATE),
        "its rate is a derivative parameter"
    );
    let committed = common::read_json(&common::repo().join("results/fsae_arb_kc/summary.json"));
    assert_eq!(committed["compliances"], s["compliances"]);
}
