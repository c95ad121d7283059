//! An axle of two given corners (`[axle] other = "right.toml"`): the
//! other wheel is its own geometry's solve, not this corner's mirror
//! image. Given the mirror image as a file, `hpopt sweep`'s axle table and
//! `hpopt roll` reproduce the mirror's; given an asymmetric corner, the
//! axle table is the hand calculation from the two corners' own steering
//! sweeps (ISO 8855 steer angles, Ackermann, turning circle), and the
//! roll sweep's road plane is through the two wheels' own contact points;
//! two corners that disagree on the rack, the side, the frame or the
//! vehicle are refused by name.

mod common;

use hpopt::config::load_geometry;
use hpopt::geometry::Geometry;
use hpopt::kinematics::{NewtonSettings, SweepSpec, SweepWorkspace};
use hpopt::metrics::{evaluate_all, Metric, MetricRow};
use std::path::Path;

/// The same numbers by two routes (the mirror image as a file), printed
/// to 9 decimals: rounding.
const SAME_TOL: f64 = 2e-9;
/// The hand calculation against the written table (9 decimals).
const HAND_TOL: f64 = 2e-9;

fn write_corner(dir: &Path, name: &str, g: &Geometry, extra: &str) {
    let f = common::load("fsae_front_arb.toml");
    let raw = hpopt::config::write::geometry_to_raw(g, &f.sweep, f.rack.as_ref(), Some(&f.roll));
    let text = hpopt::config::write::toml_text(&raw, "").expect("serialises");
    std::fs::write(dir.join(name), format!("{text}{extra}")).expect("written");
}

/// This corner (the Formula Student front with its invented bar and
/// vehicle) with `[axle] other = "right.toml"`, and `right` as that file.
fn axle(dir: &Path, right: &Geometry) -> std::path::PathBuf {
    let text = common::text("fsae_front_arb.toml");
    let p = dir.join("left.toml");
    std::fs::write(&p, format!("{text}\n[axle]\nother = \"right.toml\"\n")).expect("written");
    write_corner(dir, "right.toml", right, "");
    p
}

fn csv(path: &Path) -> (Vec<String>, Vec<Vec<f64>>) {
    common::read_csv(path)
}

fn run(dir: &Path, args: &[&str]) {
    let o = common::hpopt(dir, args);
    assert_eq!(o.status.code(), Some(0), "{args:?}: {}", common::stderr(&o));
}

#[test]
fn the_mirror_given_as_a_file_is_the_mirror() {
    let dir = tempfile::tempdir().expect("temp dir");
    let d = dir.path();
    let g = common::load("fsae_front_arb.toml").geometry;
    let p = axle(d, &g.mirrored().expect("mirror"));
    let f = load_geometry(&p).expect("loads");
    let o = f.other.as_ref().expect("the other corner");
    assert_eq!(
        o.rack_sense, -1.0,
        "a mirrored file's rack points the other way"
    );
    let plain = common::config_path("fsae_front_arb.toml");
    for (args, out) in [
        (
            vec!["sweep", p.to_str().expect("utf-8"), "--out", "given"],
            "given",
        ),
        (
            vec!["sweep", plain.to_str().expect("utf-8"), "--out", "mirror"],
            "mirror",
        ),
        (
            vec!["roll", p.to_str().expect("utf-8"), "--out", "given_roll"],
            "given_roll",
        ),
        (
            vec![
                "roll",
                plain.to_str().expect("utf-8"),
                "--out",
                "mirror_roll",
            ],
            "mirror_roll",
        ),
    ] {
        run(d, &args);
        assert!(d.join(out).exists());
    }
    for (a, b, file) in [
        ("given", "mirror", "axle_steer.csv"),
        ("given_roll", "mirror_roll", "roll.csv"),
    ] {
        let (ha, ra) = csv(&d.join(a).join(file));
        let (hb, rb) = csv(&d.join(b).join(file));
        assert_eq!(ha, hb);
        assert_eq!(ra.len(), rb.len());
        let mut compared = 0;
        for (x, y) in ra.iter().zip(&rb) {
            for (k, (u, v)) in x.iter().zip(y).enumerate() {
                if u.is_nan() && v.is_nan() {
                    continue;
                }
                assert!(
                    (u - v).abs() <= SAME_TOL * u.abs().max(1.0),
                    "{file} {}: {u} given, {v} mirror",
                    ha[k]
                );
                compared += 1;
            }
        }
        assert!(compared > 100, "{file}: {compared}");
    }
    let s = common::read_json(&d.join("given_roll/summary.json"));
    assert!(s["other_corner"].is_string(), "{s}");
}

/// The steering sweep of `g` over `rack`.
fn steer(g: &Geometry, rack: &SweepSpec) -> Vec<MetricRow> {
    let mut ws = SweepWorkspace::new();
    ws.solve_rack(g, rack, &NewtonSettings::default())
        .expect("steers");
    let mut rows = Vec::new();
    evaluate_all(g, &ws.states, &mut rows);
    rows
}

#[test]
fn an_asymmetric_other_corner_gives_the_hand_calculation() {
    let dir = tempfile::tempdir().expect("temp dir");
    let d = dir.path();
    let f = common::load("fsae_front_arb.toml");
    let g = &f.geometry;
    // The right corner: the mirror image with its steering arm 4 mm longer
    // forward, its outer tie-rod joint 2 mm lower and its wheel centre 5 mm
    // farther out (a wider track on that side).
    let m = g.mirrored().expect("mirror");
    let cx = m.parse_coordinate("tie_rod_upright.x").expect("c");
    let cz = m.parse_coordinate("tie_rod_upright.z").expect("c");
    let wy = m.parse_coordinate("wheel_centre.y").expect("c");
    let right = m
        .with_coordinates(&[
            (cx, m.coordinate(cx) + 4.0),
            (cz, m.coordinate(cz) - 2.0),
            (wy, m.coordinate(wy) - 5.0),
        ])
        .expect("moves");
    let p = axle(d, &right);
    run(d, &["sweep", p.to_str().expect("utf-8"), "--out", "s"]);
    let (h, rows) = csv(&d.join("s/axle_steer.csv"));
    let col = |n: &str| h.iter().position(|c| c == n).expect("a column");
    let rack = f.rack.expect("a rack sweep");
    // This corner at s, the right one (its rack reversed) at −s.
    let this = steer(g, &rack);
    let opposite = SweepSpec {
        min: -rack.max,
        max: -rack.min,
        steps: rack.steps,
    };
    let mut other = steer(&right, &opposite);
    other.reverse();
    let design = |g: &Geometry| common::at(g, 0.0);
    let (d0, d1) = (design(g), design(&right));
    let contact = |r: &MetricRow| {
        nalgebra::Vector3::new(
            r[Metric::ContactPointX],
            r[Metric::ContactPointY],
            r[Metric::ContactPointZ],
        )
    };
    let track = (contact(&d0) - contact(&d1)).y.abs();
    // The summary's track is the two corners' (5 mm more than the mirror's).
    let s = common::read_json(&d.join("s/summary.json"));
    let reported = s["axle_steer"]["track_mm"].as_f64().expect("a track");
    assert!(
        (reported - track).abs() < 1e-9,
        "{reported} against {track}"
    );
    assert!((track - 2.0 * contact(&d0).y.abs() - 5.0).abs() < 1e-9);
    let l = g.vehicle().expect("a vehicle").wheelbase;
    let mut checked = 0;
    for (j, row) in rows.iter().enumerate() {
        let (a, b) = (&this[j], &other[j]);
        assert!((row[col("rack_mm")] - a[Metric::Rack]).abs() < HAND_TOL);
        // ISO 8855 steer angles (+ left) of each wheel, its own solve.
        let (dl, dr) = (a[Metric::SteerAngle], b[Metric::SteerAngle]);
        assert!((row[col("left_steer_angle_deg")] - dl).abs() < HAND_TOL);
        assert!((row[col("right_steer_angle_deg")] - dr).abs() < HAND_TOL);
        assert!((row[col("right_toe_deg")] - b[Metric::Toe]).abs() < HAND_TOL);
        // Ackermann from straight ahead: each wheel's angle less its own
        // design angle; inner is the side turned to.
        let (el, er) = (dl - d0[Metric::SteerAngle], dr - d1[Metric::SteerAngle]);
        if (el + er).abs() < 1e-6 {
            continue;
        }
        let (inner, outer) = if el + er > 0.0 {
            (el.abs(), er.abs())
        } else {
            (er.abs(), el.abs())
        };
        let rad = std::f64::consts::PI / 180.0;
        let ideal = (1.0 / (1.0 / (outer * rad).tan() - track / l)).atan() / rad;
        let pct = 100.0 * (inner - outer) / (ideal - outer);
        assert!(
            (row[col("ackermann_pct")] - pct).abs() < 1e-7 * pct.abs().max(1.0),
            "rack {}: {} against {pct}",
            row[col("rack_mm")],
            row[col("ackermann_pct")]
        );
        assert!((row[col("ackermann_error_deg")] - (inner - ideal)).abs() < 1e-8);
        // Turning circle (SAE J695): the outer wheel's contact point, its
        // own heading, about the rear axle line L behind the wheel centre.
        let rear = g.wheel_centre().x - l;
        let (p_out, heading) = if el + er > 0.0 {
            (contact(b).x, dr.abs())
        } else {
            (contact(a).x, dl.abs())
        };
        let circle = 2.0 * (p_out - rear) / (heading * rad).sin();
        assert!(
            (row[col("turning_circle_mm")] - circle).abs() < 1e-9 * circle.abs(),
            "rack {}: turning circle {} against {circle}",
            row[col("rack_mm")],
            row[col("turning_circle_mm")]
        );
        checked += 1;
    }
    assert!(checked >= 60, "{checked}");
    // The asymmetry shows: the mirror's table differs.
    run(
        d,
        &[
            "sweep",
            common::config_path("fsae_front_arb.toml")
                .to_str()
                .expect("utf-8"),
            "--out",
            "m",
        ],
    );
    let (_, mr) = csv(&d.join("m/axle_steer.csv"));
    let k = col("right_steer_angle_deg");
    assert!(
        (mr[0][k] - rows[0][k]).abs() > 0.05,
        "{} {}",
        mr[0][k],
        rows[0][k]
    );
}

#[test]
fn an_asymmetric_axle_rolls_on_both_corners_own_contact_points() {
    let dir = tempfile::tempdir().expect("temp dir");
    let d = dir.path();
    let g = common::load("fsae_front_arb.toml").geometry;
    let m = g.mirrored().expect("mirror");
    let c = m.parse_coordinate("lower_upright.z").expect("c");
    let right = m
        .with_coordinates(&[(c, m.coordinate(c) + 3.0)])
        .expect("moves");
    let p = axle(d, &right);
    run(d, &["roll", p.to_str().expect("utf-8"), "--out", "r"]);
    let (h, rows) = csv(&d.join("r/roll.csv"));
    let col = |n: &str| {
        h.iter()
            .position(|c| c == n)
            .unwrap_or_else(|| panic!("{n} in {h:?}"))
    };
    let mut checked = 0;
    for row in &rows {
        let (tl, tr) = (row[col("left_travel_mm")], row[col("right_travel_mm")]);
        // Each wheel at its travel, its own corner's contact point.
        let (a, b) = (common::at(&g, tl), common::at(&right, tr));
        let n = |r: &MetricRow| {
            nalgebra::Vector3::new(
                r[Metric::ContactPointX],
                r[Metric::ContactPointY],
                r[Metric::ContactPointZ],
            )
        };
        let delta = n(&a) - n(&b);
        let normal = nalgebra::Vector3::x().cross(&delta).normalize();
        let phi = normal.y.atan2(normal.z).to_degrees();
        assert!(
            (phi - row[col("roll_deg")]).abs() < 1e-9,
            "roll {}: the contact points give {phi}",
            row[col("roll_deg")]
        );
        assert!((row[col("toe_left_deg")] - a[Metric::Toe]).abs() < HAND_TOL);
        assert!((row[col("toe_right_deg")] - b[Metric::Toe]).abs() < HAND_TOL);
        checked += 1;
    }
    assert_eq!(checked, rows.len());
    assert!(checked > 10);
}

#[test]
fn corners_that_disagree_are_refused_by_name() {
    let dir = tempfile::tempdir().expect("temp dir");
    let d = dir.path();
    let g = common::load("fsae_front_arb.toml").geometry;
    let m = g.mirrored().expect("mirror");
    let left = common::text("fsae_front_arb.toml");
    let check = |right_text: &str, needles: &[&str]| {
        std::fs::write(d.join("right.toml"), right_text).expect("written");
        std::fs::write(
            d.join("left.toml"),
            format!("{left}\n[axle]\nother = \"right.toml\"\n"),
        )
        .expect("written");
        let e = load_geometry(&d.join("left.toml"))
            .expect_err("refused")
            .to_string();
        for n in needles {
            assert!(e.contains(n), "`{n}` not in {e}");
        }
        let o = common::hpopt(d, &["sweep", "left.toml", "--out", "o"]);
        assert_eq!(o.status.code(), Some(2), "{}", common::stderr(&o));
        assert!(!d.join("o").exists());
    };
    let raw = |g: &Geometry| {
        let f = common::load("fsae_front_arb.toml");
        let raw = hpopt::config::write::geometry_to_raw(g, &f.sweep, f.rack.as_ref(), None);
        hpopt::config::write::toml_text(&raw, "").expect("serialises")
    };
    let mirrored = raw(&m);
    // The rack turned 10° about the vertical.
    let turned = mirrored.replace(
        "direction = [0.0, -1.0, 0.0]",
        "direction = [0.17364817766693033, -0.984807753012208, 0.0]",
    );
    assert_ne!(
        turned, mirrored,
        "the rack direction is written so: {mirrored}"
    );
    check(
        &turned,
        &[
            "left.toml",
            "axle.other",
            "disagree on the rack",
            "direction",
        ],
    );
    check(
        &mirrored.replace("c_factor = 85.788", "c_factor = 90.0"),
        &["axle.other", "disagree on the rack", "c_factor"],
    );
    check(
        &mirrored.replace("wheelbase = 1530.0", "wheelbase = 1600.0"),
        &["axle.other", "disagree on the vehicle", "wheelbase"],
    );
    // The same side twice.
    check(&raw(&g), &["axle.other", "both corners are left corners"]);
    // This very file.
    std::fs::write(
        d.join("self.toml"),
        format!("{left}\n[axle]\nother = \"self.toml\"\n"),
    )
    .expect("written");
    let e = load_geometry(&d.join("self.toml"))
        .expect_err("refused")
        .to_string();
    assert!(e.contains("names this very file"), "{e}");
    // A study's axle metrics on a geometry with a given other corner.
    std::fs::write(d.join("right.toml"), &mirrored).expect("written");
    let study = common::study_on(
        d,
        "ack",
        d.join("left.toml").to_str().expect("utf-8"),
        "[objective]\nmetric = \"camber\"\nmeasure = \"rms\"\n[[variables]]\npoint = \"tie_rod_rack.y\"\nbounds = [-5.0, 5.0]\n[[constraints]]\nmetric = \"ackermann\"\nrack = 20.0\nmin = 50.0\n",
    );
    common::refused(
        d,
        &["run", study.to_str().expect("utf-8"), "--out", "st"],
        &[
            "ack.toml",
            "constraints[0].metric",
            "ackermann",
            "mirror image",
            "[axle] other",
        ],
    );
}

/// The other corner's file is an input: an output folder holding it is
/// refused (even with --force) and the file kept.
#[test]
fn the_other_corners_file_is_an_input() {
    let dir = tempfile::tempdir().expect("temp dir");
    let d = dir.path();
    let res = d.join("res");
    std::fs::create_dir(&res).expect("created");
    let g = common::load("fsae_front_arb.toml").geometry;
    write_corner(&res, "right.toml", &g.mirrored().expect("mirror"), "");
    let before = std::fs::read(res.join("right.toml")).expect("written");
    let text = common::text("fsae_front_arb.toml");
    std::fs::write(
        d.join("left.toml"),
        format!("{text}\n[axle]\nother = \"res/right.toml\"\n"),
    )
    .expect("written");
    for cmd in ["sweep", "roll"] {
        let o = common::hpopt(d, &[cmd, "left.toml", "--out", "res", "--force"]);
        assert_eq!(o.status.code(), Some(2), "{cmd}: {}", common::stderr(&o));
        assert!(
            common::stderr(&o).contains("right.toml"),
            "{}",
            common::stderr(&o)
        );
        assert_eq!(std::fs::read(res.join("right.toml")).expect("kept"), before);
    }
}

/// The roll camber and roll steer of two given corners at design, from
/// their own twists ([`hpopt::metrics::roll::given_coefficients`]): with
/// the mirror image for the other corner they are the catalogue's (1e-12);
/// for an asymmetric right corner they are central differences of the
/// exact roll sweep at ±0.01° (camber to ground of each wheel and the mean
/// steer angle against the roll angle, 1e-7), the other wheel's roll
/// camber differs from this one's, and `hpopt roll` prints them.
#[test]
fn an_asymmetric_axles_roll_camber_and_steer_are_its_own_corners() {
    use hpopt::metrics::roll::{given_coefficients, sweep_axle};
    let s = NewtonSettings::default();
    let g = common::load("fsae_front_arb.toml").geometry;
    let m = g.mirrored().expect("mirror");
    let mirrored = given_coefficients(&g, &m, &s).expect("solves");
    let design = common::at(&g, 0.0);
    for (a, b, what) in [
        (
            mirrored.roll_camber,
            design[Metric::RollCamber],
            "roll camber",
        ),
        (
            mirrored.other_roll_camber,
            design[Metric::RollCamber],
            "the mirror's roll camber",
        ),
        (mirrored.roll_steer, design[Metric::RollSteer], "roll steer"),
    ] {
        assert!(
            (a - b).abs() <= 1e-12 * b.abs().max(1.0),
            "{what}: {a} vs catalogue {b}"
        );
    }
    // The right corner with its lower ball joint 3 mm higher and its outer
    // tie-rod joint 2 mm lower.
    let moves: Vec<_> = [("lower_upright.z", 3.0), ("tie_rod_upright.z", -2.0)]
        .iter()
        .map(|(n, d)| {
            let c = m.parse_coordinate(n).expect("c");
            (c, m.coordinate(c) + d)
        })
        .collect();
    let right = m.with_coordinates(&moves).expect("moves");
    let c = given_coefficients(&g, &right, &s).expect("solves");
    let h = 0.01;
    let spec = SweepSpec {
        min: -h,
        max: h,
        steps: 3,
    };
    let steps = sweep_axle(&g, Some(&right), &spec, &s).expect("rolls");
    let d = |f: &dyn Fn(&hpopt::metrics::roll::RollStep) -> f64| {
        (f(&steps[2]) - f(&steps[0])) / (2.0 * h)
    };
    // This corner is the left one: its wheel goes into bump in negative roll.
    let left = -d(&|r| r.camber_to_ground[0]);
    let right_camber = d(&|r| r.camber_to_ground[1]);
    let steer = d(&|r| 0.5 * (r.toe[1] - r.toe[0]));
    for (a, b, what) in [
        (c.roll_camber, left, "this corner's roll camber"),
        (c.other_roll_camber, right_camber, "the other's roll camber"),
        (c.roll_steer, steer, "roll steer"),
    ] {
        assert!(
            (a - b).abs() <= 1e-7 * b.abs().max(1.0),
            "{what}: exact {a}, differences {b}"
        );
    }
    assert!((c.roll_camber - c.other_roll_camber).abs() > 1e-4, "{c:?}");
    assert!((c.roll_steer - mirrored.roll_steer).abs() > 1e-4, "{c:?}");
    // `hpopt roll` writes them.
    let dir = tempfile::tempdir().expect("temp dir");
    let p = axle(dir.path(), &right);
    run(
        dir.path(),
        &["roll", p.to_str().expect("utf-8"), "--out", "r"],
    );
    let j = common::read_json(&dir.path().join("r/summary.json"));
    let f = |k: &str| j[k].as_f64().unwrap_or_else(|| panic!("{k} in {j}"));
    assert!((f("roll_camber_deg_per_deg") - c.roll_camber).abs() <= 1e-12);
    assert!((f("other_roll_camber_deg_per_deg") - c.other_roll_camber).abs() <= 1e-12);
    assert!((f("roll_steer_deg_per_deg") - c.roll_steer).abs() <= 1e-12);
}
