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

/// `left` with `[axle] other = "right.toml"` and `right` as that file
/// (both written in `d`): refused with every one of `needles` in the
/// message, and `hpopt sweep` exits 2 writing nothing.
fn refused_axle(d: &Path, left: &str, right: &str, needles: &[&str]) {
    std::fs::write(d.join("right.toml"), right).expect("written");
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
    // Every table, the catalogue's with the other corner at each step
    // (roll camber and steer, the bar, the heave spring) among them; the
    // steered tables at the centre (steered, one rack turns the given
    // corner the physical way, and the mirror image the mirrored way:
    // `an_axle_of_given_corners_rolls_steered_on_one_rack`).
    for (a, b, file) in [
        ("given", "mirror", "axle_steer.csv"),
        ("given", "mirror", "sweep.csv"),
        ("given", "mirror", "steer.csv"),
        ("given", "mirror", "grid.csv"),
        ("given_roll", "mirror_roll", "roll.csv"),
    ] {
        let (ha, ra) = csv(&d.join(a).join(file));
        let (hb, rb) = csv(&d.join(b).join(file));
        assert_eq!(ha, hb);
        assert_eq!(ra.len(), rb.len());
        let rack = ha.iter().position(|c| c == "rack_mm");
        let mut compared = 0;
        for (x, y) in ra.iter().zip(&rb) {
            if file != "axle_steer.csv" && rack.is_some_and(|k| x[k] != 0.0) {
                continue;
            }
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
        assert!(compared > 50, "{file}: {compared}");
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
    let check = |right_text: &str, needles: &[&str]| refused_axle(d, &left, right_text, needles);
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

/// Central differences at ±0.01 mm of a first derivative (roll camber,
/// roll steer, twist, ratios): truncation h² × the third derivative, about
/// 1e-8; rounding 1e-12/h.
const FD_TOL: f64 = 1e-7;
/// The same of a squared derivative (the bar's roll stiffness, its share,
/// the heave spring's wheel rate): twice the relative error.
const FD_SQUARED_TOL: f64 = 1e-6;
/// Central differences of a whole study or sweep at ±1e-4 / ±1e-3 mm.
const STUDY_FD_TOL: f64 = 1e-6;
/// One number by two routes in the same arithmetic.
const SAME_VALUE_TOL: f64 = 1e-12;
/// A length (mm) or a table value by two routes from placed points.
const LENGTH_TOL_MM: f64 = 1e-9;
/// steer.csv against grid.csv at travel 0: two continuations to one
/// state, printed to 9 decimals.
const CONTINUATION_TOL: f64 = 1e-8;
/// A value that must differ from the mirror image's (well above rounding).
const DIFFERS: f64 = 1e-4;
/// A committed file against a fresh run (9 decimals, relative).
const COMMITTED_TOL: f64 = 1e-7;

/// `g` solved at `travel` mm.
fn solved(g: &Geometry, travel: f64) -> hpopt::kinematics::KinematicState {
    let mut ws = SweepWorkspace::new();
    let spec = SweepSpec {
        min: travel,
        max: travel,
        steps: 1,
    };
    ws.solve(g, &spec, &NewtonSettings::default())
        .expect("solves");
    ws.states[0]
}

/// The right corner of the Formula Student front made asymmetric: lower
/// ball joint +3 mm, outer tie-rod joint −2 mm, the bar's arm end 10 mm
/// lower, the heave spring's rocker end 4 mm forward (the bar's hinge
/// line kept: one tube).
fn asymmetric_right() -> Geometry {
    let g = common::load("fsae_front_arb.toml").geometry;
    let m = g.mirrored().expect("mirror");
    let moves: Vec<_> = [
        ("lower_upright.z", 3.0),
        ("tie_rod_upright.z", -2.0),
        ("arb_arm.z", -10.0),
        ("rocker_heave.x", 4.0),
    ]
    .iter()
    .map(|(n, d)| {
        let c = m.parse_coordinate(n).expect("c");
        (c, m.coordinate(c) + d)
    })
    .collect();
    m.with_coordinates(&moves).expect("moves")
}

/// Central differences of the axle's own definitions, at three heave
/// positions, against the catalogue evaluated with the given other
/// corner: roll camber and roll steer (the road plane of the two contact
/// points), the U-bar's twist in roll (this arm's turn about the bar's
/// line less the other's) and the roll stiffness and share it gives
/// (rate × (dθ/dφ)²; the springs' (k_w + k_w,other)·(ds/dφ)²), the heave
/// spring from this rocker's point to the other corner's (its length and
/// −dL/ds in heave and in roll).
#[test]
fn an_asymmetric_axles_catalogue_is_its_two_corners_own() {
    use hpopt::metrics::evaluate_state_with;
    use hpopt::metrics::partner::Partner;
    use nalgebra::Vector3;
    let g = common::load("fsae_front_arb.toml").geometry;
    let right = asymmetric_right();
    let (arm, _, rate) = g.anti_roll_bar().expect("a bar");
    let k_bar = rate.expect("a rate");
    let (arm_r, _, _) = right.anti_roll_bar().expect("a bar");
    let axis = |x: &Geometry, r: &hpopt::geometry::Rocker| {
        let p = |k: usize| x.design().points[r.axis[k].index()];
        (p(1) - p(0)).normalize()
    };
    let (u, u_r) = (axis(&g, arm), axis(&right, arm_r));
    // Each arm's turn about this corner's bar axis, deg (ArbArmAngle is
    // + as its own bump turns it, about its own axis).
    let turn = |r: &hpopt::geometry::Rocker, row: &MetricRow, ax: &Vector3<f64>| {
        row[Metric::ArbArmAngle] * r.sense * ax.dot(&u)
    };
    let heave = |x: &Geometry, st: &hpopt::kinematics::KinematicState| {
        let id = x.point_id("rocker_heave").expect("point");
        st.placement(x).point(id)
    };
    let row = |x: &Geometry, t: f64| {
        let st = solved(x, t);
        let r = evaluate_state_with(x, &st, None);
        let a = st.pose().direction(&x.design().spin_axis);
        let n = Vector3::new(
            r[Metric::ContactPointX],
            r[Metric::ContactPointY],
            r[Metric::ContactPointZ],
        );
        (st, r, a, n)
    };
    let h = 0.01;
    let mut checked = 0;
    for t in [-20.0, 0.0, 15.0] {
        let partner = Partner::of_state(&right, &solved(&right, t));
        let exact = evaluate_state_with(&g, &solved(&g, t), Some(&partner));
        // This (left) wheel at t + s, the right one at t − s: φ, each
        // wheel's camber to ground, the mean steer, the bar's twist and
        // the heave spring's length at ±h.
        let at = |s: f64| {
            let (sl, rl, al, nl) = row(&g, t + s);
            let (sr, rr, ar, nr) = row(&right, t - s);
            let normal = Vector3::x().cross(&(nl - nr)).normalize();
            let phi = normal.y.atan2(normal.z);
            let eps = |a: &Vector3<f64>| -(a.dot(&normal)).asin().to_degrees();
            let steer = 0.5 * (rr[Metric::Toe] - rl[Metric::Toe]);
            let twist = turn(arm, &rl, &u) - turn(arm_r, &rr, &u_r);
            let length = (heave(&g, &sl) - heave(&right, &sr)).norm();
            (phi, eps(&al), eps(&ar), steer, twist, length)
        };
        let (p, m) = (at(h), at(-h));
        let d_phi_deg = (p.0 - m.0).to_degrees();
        // This (left) wheel goes into bump as s grows, which rolls the
        // body right side up (φ falls): roll camber is per degree of the
        // roll that puts this wheel into bump.
        let roll_camber = -(p.1 - m.1) / d_phi_deg;
        let roll_steer = (p.3 - m.3) / d_phi_deg;
        let twist_per_mm = (p.4 - m.4) / (2.0 * h) * arm.sense;
        let bar = k_bar * ((p.4 - m.4) / d_phi_deg).powi(2);
        let per_rad = 2.0 * h / (p.0 - m.0);
        let (kw, kw_r) = (
            exact[Metric::WheelRate],
            common::at(&right, t)[Metric::WheelRate],
        );
        let springs = (kw + kw_r) * per_rad * per_rad / 1000.0 / 57.29577951308232;
        let share = 100.0 * bar / (bar + springs);
        let roll_ratio = -(p.5 - m.5) / (2.0 * h);
        // Heave: both wheels at t ± h.
        let hl =
            |s: f64| (heave(&g, &solved(&g, t + s)) - heave(&right, &solved(&right, t + s))).norm();
        let heave_ratio = -(hl(h) - hl(-h)) / (2.0 * h);
        let length = hl(0.0);
        for (metric, fd, tol) in [
            (Metric::RollCamber, roll_camber, FD_TOL),
            (Metric::RollSteer, roll_steer, FD_TOL),
            (Metric::ArbRollTwist, twist_per_mm, FD_TOL),
            (Metric::ArbRollStiffness, bar, FD_SQUARED_TOL),
            (Metric::ArbRollShare, share, FD_SQUARED_TOL),
            (Metric::HeaveSpringLength, length, LENGTH_TOL_MM),
            (Metric::HeaveSpringHeaveRatio, heave_ratio, FD_TOL),
            (Metric::HeaveSpringRollRatio, roll_ratio, FD_TOL),
            (
                Metric::HeaveSpringWheelRate,
                30.0 * heave_ratio * heave_ratio / 2.0,
                FD_SQUARED_TOL,
            ),
        ] {
            let e = exact[metric];
            assert!(
                (e - fd).abs() <= tol * fd.abs().max(1.0),
                "{metric:?} at {t:+} mm: exact {e}, differences {fd}"
            );
            checked += 1;
        }
        // The axle is not the mirror image's: each differs from the
        // corner-and-mirror value (this wheel's roll camber except at
        // design, where the two contact points and their rises are the
        // mirror's: the right wheel's centre, on the ground, keeps them).
        let mirror = common::at(&g, t);
        for m in [
            Metric::RollCamber,
            Metric::RollSteer,
            Metric::ArbRollTwist,
            Metric::HeaveSpringRollRatio,
        ] {
            if m == Metric::RollCamber && t == 0.0 {
                continue;
            }
            assert!(
                (exact[m] - mirror[m]).abs() > DIFFERS,
                "{m:?} at {t:+}: {} given, {} mirror",
                exact[m],
                mirror[m]
            );
        }
    }
    assert_eq!(checked, 27);
}

/// `hpopt sweep` on an axle of two given corners writes the catalogue of
/// the two (sweep.csv's rows are the library's with the other corner at
/// each step).
#[test]
fn hpopt_sweep_writes_the_two_corners_catalogue() {
    use hpopt::metrics::evaluate_all_with;
    use hpopt::metrics::partner::Partner;
    let dir = tempfile::tempdir().expect("temp dir");
    let d = dir.path();
    let g = common::load("fsae_front_arb.toml").geometry;
    let right = asymmetric_right();
    let p = axle(d, &right);
    let f = load_geometry(&p).expect("loads");
    let right = &f.other.as_ref().expect("other").geometry;
    run(d, &["sweep", p.to_str().expect("utf-8"), "--out", "s"]);
    let (hd, rows) = csv(&d.join("s/sweep.csv"));
    let (ws, _) = common::sweep(&g, &f.sweep);
    let (wr, _) = common::sweep(right, &f.sweep);
    let partners: Vec<Partner> = wr
        .states
        .iter()
        .map(|st| Partner::of_state(right, st))
        .collect();
    let mut lib = Vec::new();
    evaluate_all_with(&g, &ws.states, Some(&partners), &mut lib);
    let mut compared = 0;
    for m in [
        Metric::RollCamber,
        Metric::RollSteer,
        Metric::ArbRollTwist,
        Metric::ArbRollStiffness,
        Metric::ArbRollShare,
        Metric::HeaveSpringRollRatio,
        Metric::HeaveSpringHeaveRatio,
    ] {
        let k = hd
            .iter()
            .position(|c| c == m.info().header)
            .unwrap_or_else(|| panic!("{m:?} in {hd:?}"));
        for (row, l) in rows.iter().zip(&lib) {
            assert!(
                (row[k] - l[m]).abs() <= HAND_TOL * l[m].abs().max(1.0),
                "{m:?}: written {}, library {}",
                row[k],
                l[m]
            );
            compared += 1;
        }
    }
    assert_eq!(compared, 7 * f.sweep.steps);
    // steer.csv's rows are grid.csv's at travel 0, rack step by rack step
    // (the other corner on its reversed rack range, read backwards).
    let (hs, steer) = csv(&d.join("s/steer.csv"));
    let (hg, grid) = csv(&d.join("s/grid.csv"));
    let k0 = (0..f.sweep.steps)
        .find(|&j| f.sweep.value(j) == 0.0)
        .expect("travel 0");
    let mut compared = 0;
    for m in [Metric::RollCamber, Metric::RollSteer, Metric::ArbRollTwist] {
        let ks = hs
            .iter()
            .position(|c| c == m.info().header)
            .expect("column");
        let kg = hg
            .iter()
            .position(|c| c == m.info().header)
            .expect("column");
        for (i, row) in steer.iter().enumerate() {
            let gr = &grid[i * f.sweep.steps + k0];
            assert!(
                (row[ks] - gr[kg]).abs() <= CONTINUATION_TOL * row[ks].abs().max(1.0),
                "{m:?} at rack step {i}: steer.csv {}, grid.csv {}",
                row[ks],
                gr[kg]
            );
            compared += 1;
        }
    }
    assert!(compared > 30, "{compared}");
    // The summary's design values are the same axle's.
    let j = common::read_json(&d.join("s/summary.json"));
    let design = j["design"]
        .as_array()
        .expect("design")
        .iter()
        .find(|v| v["metric"] == "roll_camber_deg_per_deg")
        .expect("roll camber")["value"]
        .as_f64()
        .expect("number");
    let c = hpopt::metrics::roll::given_coefficients(&g, right, &NewtonSettings::default())
        .expect("solves");
    assert!(
        (design - c.roll_camber).abs() <= SAME_VALUE_TOL,
        "{design} vs {c:?}"
    );
}

/// Two corners that disagree on the bar or the heave spring are refused
/// by name, with exit 2 and nothing written.
#[test]
fn corners_that_disagree_on_the_bar_or_heave_spring_are_refused() {
    let dir = tempfile::tempdir().expect("temp dir");
    let d = dir.path();
    let g = common::load("fsae_front_arb.toml").geometry;
    let m = g.mirrored().expect("mirror");
    let f = common::load("fsae_front_arb.toml");
    let raw = hpopt::config::write::geometry_to_raw(&m, &f.sweep, f.rack.as_ref(), None);
    let mirrored = hpopt::config::write::toml_text(&raw, "").expect("serialises");
    let edit = |f: &dyn Fn(&mut toml::Table)| {
        let mut t: toml::Table = mirrored.parse().expect("toml");
        f(&mut t);
        toml::to_string(&t).expect("serialises")
    };
    let left = common::text("fsae_front_arb.toml");
    let check = |left: &str, right: &str, needles: &[&str]| refused_axle(d, left, right, needles);
    check(
        &left,
        &edit(&|t| {
            t.remove("anti_roll_bar");
        }),
        &["axle.other", "anti-roll bar", "drop link on each side"],
    );
    check(
        &left,
        &edit(&|t| {
            t["anti_roll_bar"]
                .as_table_mut()
                .expect("table")
                .insert("rate".into(), toml::Value::Float(25.0));
        }),
        &["axle.other", "anti-roll bar's rate", "20", "25"],
    );
    // The other bearing 5 mm higher: off the bar's line.
    let c = m.parse_coordinate("arb_bearing.z").expect("c");
    let tilted = m
        .with_coordinates(&[(c, m.coordinate(c) + 5.0)])
        .expect("moves");
    let raw = hpopt::config::write::geometry_to_raw(&tilted, &f.sweep, f.rack.as_ref(), None);
    check(
        &left,
        &hpopt::config::write::toml_text(&raw, "").expect("serialises"),
        &["axle.other", "hinge point", "one tube"],
    );
    check(
        &left,
        &edit(&|t| {
            t["spring"].as_table_mut().expect("table").remove("rate");
        }),
        &["axle.other", "springs", "both wheel rates"],
    );
    check(
        &left,
        &edit(&|t| {
            t.remove("heave_spring");
        }),
        &["axle.other", "heave spring", "in both files"],
    );
    check(
        &left,
        &edit(&|t| {
            t["heave_spring"]
                .as_table_mut()
                .expect("table")
                .insert("rate".into(), toml::Value::Float(31.0));
        }),
        &["axle.other", "heave spring's rate"],
    );
    // A T-bar's lever is one for both corners.
    let tbar = common::load("fsae_front_tbar.toml");
    let raw = hpopt::config::write::geometry_to_raw(
        &tbar.geometry.mirrored().expect("mirror"),
        &tbar.sweep,
        tbar.rack.as_ref(),
        None,
    );
    check(
        &common::text("fsae_front_tbar.toml"),
        &hpopt::config::write::toml_text(&raw, "").expect("serialises"),
        &["axle.other", "T-bar", "mirror image"],
    );
}

/// Steered, the axle of two given corners is on one rack: at rack r the
/// other corner is at its own rack travel (± r as its rack's sense), and
/// grid.csv's roll camber and roll steer there are the central
/// differences of the road plane of the two wheels (the mirror image as
/// the other file; the corner-and-mirror catalogue steers its mirror the
/// mirrored way, and differs).
#[test]
fn an_axle_of_given_corners_rolls_steered_on_one_rack() {
    use hpopt::kinematics::GridWorkspace;
    use nalgebra::Vector3;
    let dir = tempfile::tempdir().expect("temp dir");
    let g = common::load("fsae_front_arb.toml").geometry;
    let m = g.mirrored().expect("mirror");
    let p = axle(dir.path(), &m);
    let f = load_geometry(&p).expect("loads");
    let sense = f.other.as_ref().expect("other").rack_sense;
    let r = 15.0;
    let one = |v: f64| SweepSpec {
        min: v,
        max: v,
        steps: 1,
    };
    // Rack steps −r, 0, +r: the other corner's grid runs the reversed
    // range (its rack points the other way), read backwards.
    let racks = SweepSpec {
        min: -r,
        max: r,
        steps: 3,
    };
    let rows = hpopt::analysis::sweep::grid_rows(&f, &racks).expect("solves");
    let k = (0..f.sweep.steps)
        .find(|&j| f.sweep.value(j) == 0.0)
        .expect("travel 0");
    let exact = rows[2 * f.sweep.steps + k];
    assert_eq!(exact[Metric::Rack], r);
    let h = 0.01;
    let wheel = |x: &Geometry, rack: f64, s: f64| {
        let mut w = GridWorkspace::new();
        w.solve(x, &one(s), &one(rack), &NewtonSettings::default())
            .expect("solves");
        let st = &w.states[0];
        let mut row = Vec::new();
        hpopt::metrics::evaluate_all(x, std::slice::from_ref(st), &mut row);
        let n = Vector3::new(
            row[0][Metric::ContactPointX],
            row[0][Metric::ContactPointY],
            row[0][Metric::ContactPointZ],
        );
        (
            st.pose().direction(&x.design().spin_axis),
            n,
            row[0][Metric::Toe],
        )
    };
    let at = |s: f64| {
        let (al, nl, tl) = wheel(&g, r, s);
        let (_, nr, tr) = wheel(&m, sense * r, -s);
        let normal = Vector3::x().cross(&(nl - nr)).normalize();
        (
            normal.y.atan2(normal.z).to_degrees(),
            -(al.dot(&normal)).asin().to_degrees(),
            0.5 * (tr - tl),
        )
    };
    let (a, b) = (at(h), at(-h));
    let camber = -(a.1 - b.1) / (a.0 - b.0);
    let steer = (a.2 - b.2) / (a.0 - b.0);
    for (metric, fd) in [(Metric::RollCamber, camber), (Metric::RollSteer, steer)] {
        assert!(
            (exact[metric] - fd).abs() <= FD_TOL * fd.abs().max(1.0),
            "{metric:?} at rack {r}: exact {}, differences {fd}",
            exact[metric]
        );
    }
    let plain = common::load("fsae_front_arb.toml");
    let mirror =
        hpopt::analysis::sweep::grid_rows(&plain, &racks).expect("solves")[2 * f.sweep.steps + k];
    assert!(
        (mirror[Metric::RollSteer] - exact[Metric::RollSteer]).abs() > DIFFERS,
        "{} {}",
        mirror[Metric::RollSteer],
        exact[Metric::RollSteer]
    );
}

/// A study, a sensitivity and a tolerance analysis of an axle of two
/// given corners read the other corner's own solve at every step, held as
/// given: the study's objective and constraints are the sweep's two-corner
/// values, their exact gradients match central differences of the study
/// moving this corner only, and `hpopt sensitivity`'s derivatives match
/// central differences of the two-corner sweep.
#[test]
fn studies_and_sensitivities_of_a_given_axle_move_this_corner_only() {
    use hpopt::metrics::evaluate_all_with;
    use hpopt::metrics::partner::PartnerSweep;
    use hpopt::optimise::problem::Problem;
    let dir = tempfile::tempdir().expect("temp dir");
    let d = dir.path();
    let p = axle(d, &asymmetric_right());
    let f = load_geometry(&p).expect("loads");
    let g = &f.geometry;
    let other = &f.other.as_ref().expect("other").geometry;
    let s = NewtonSettings::default();
    let partners = PartnerSweep::solve(other, &f.sweep, &s).expect("solves");
    let rows_of = |x: &Geometry| {
        let (ws, _) = common::sweep(x, &f.sweep);
        let mut rows = Vec::new();
        evaluate_all_with(x, &ws.states, Some(&partners.steps), &mut rows);
        rows
    };
    let study = common::study_on(
        d,
        "roll",
        p.to_str().expect("utf-8"),
        "[objective]\nmetric = \"roll_camber\"\nmeasure = \"rms\"\n\
         [[variables]]\npoint = \"arb_arm.z\"\nbounds = [-5.0, 5.0]\n\
         [[variables]]\npoint = \"lower_upright.z\"\nbounds = [-5.0, 5.0]\n\
         [[variables]]\npoint = \"rocker_heave.x\"\nbounds = [-5.0, 5.0]\n\
         [[constraints]]\nmetric = \"arb_roll_stiffness\"\nmin = 0.0\n\
         [[constraints]]\nmetric = \"heave_spring_roll_ratio_max\"\nmax = 5.0\n\
         [[constraints]]\nmetric = \"roll_steer\"\nmax = 5.0\n",
    );
    let sf = hpopt::config::load_study(&study).expect("loads");
    assert!(sf.study.other.is_some());
    let problem = hpopt::optimise::StudyProblem::new(&sf.study).expect("assembles");
    let x0: Vec<f64> = sf.study.variables.iter().map(|v| v.baseline).collect();
    let e0 = problem.evaluate(&x0).expect("evaluates");
    // The values are the two-corner sweep's (and not the mirror's).
    let rows = rows_of(g);
    let design = rows
        .iter()
        .find(|r| r[Metric::Travel] == 0.0)
        .expect("design");
    let n = rows.len() as f64;
    let rms = (rows
        .iter()
        .map(|r| (r[Metric::RollCamber] - design[Metric::RollCamber]).powi(2))
        .sum::<f64>()
        / n)
        .sqrt();
    assert!(
        (e0.objective.value - rms).abs() <= SAME_VALUE_TOL,
        "{} vs {rms}",
        e0.objective.value
    );
    assert!(
        (e0.constraints[0].value - design[Metric::ArbRollStiffness]).abs() <= SAME_VALUE_TOL,
        "{} vs {}",
        e0.constraints[0].value,
        design[Metric::ArbRollStiffness]
    );
    let mirror = common::at(g, 0.0);
    assert!((e0.constraints[0].value - mirror[Metric::ArbRollStiffness]).abs() > DIFFERS);
    // Exact gradients against central differences of the study.
    let h = 1e-4;
    for i in 0..x0.len() {
        let at = |dx: f64| {
            let mut x = x0.clone();
            x[i] += dx;
            problem.evaluate(&x).expect("evaluates")
        };
        let (a, b) = (at(h), at(-h));
        let values = |e: &hpopt::optimise::problem::Evaluation| {
            std::iter::once(e.objective.clone())
                .chain(e.constraints.iter().cloned())
                .collect::<Vec<_>>()
        };
        for (k, ((va, vb), v0)) in values(&a)
            .iter()
            .zip(values(&b))
            .zip(values(&e0))
            .enumerate()
        {
            let fd = (va.value - vb.value) / (2.0 * h);
            assert!(
                (v0.gradient[i] - fd).abs() <= STUDY_FD_TOL * fd.abs().max(1.0),
                "term {k}, variable {i}: exact {}, differences {fd}",
                v0.gradient[i]
            );
        }
    }
    // The sensitivity analysis: d(metric)/d(coordinate) at every step.
    let metrics = [
        Metric::RollCamber,
        Metric::ArbRollStiffness,
        Metric::HeaveSpringRollRatio,
    ];
    let c = g.parse_coordinate("arb_arm.z").expect("c");
    let (_, sens) =
        hpopt::analysis::sensitivity::curve_sensitivities(&f, &metrics, &[c]).expect("solves");
    let moved = |dx: f64| {
        rows_of(
            &g.with_coordinates(&[(c, g.coordinate(c) + dx)])
                .expect("moves"),
        )
    };
    let hh = 1e-3;
    let (up, down) = (moved(hh), moved(-hh));
    let mut compared = 0;
    for j in 0..rows.len() {
        for m in metrics {
            let fd = (up[j][m] - down[j][m]) / (2.0 * hh);
            let exact = sens.at(j, 0)[m];
            assert!(
                (exact - fd).abs() <= STUDY_FD_TOL * fd.abs().max(1.0),
                "{m:?} at step {j}: exact {exact}, differences {fd}"
            );
            compared += 1;
        }
    }
    assert_eq!(compared, 3 * rows.len());
    // A tolerance analysis's nominal is the same two-corner sweep.
    let tol = d.join("tol.toml");
    std::fs::write(
        &tol,
        "name = \"t\"\nsamples = 10\n[[bands]]\npoints = [\"arb_arm\"]\nband = 0.3\n",
    )
    .expect("written");
    let tf = hpopt::config::load_tolerances(&tol, &f).expect("loads");
    let lin = tf.analysis.linear().expect("linear");
    for (a, b) in lin.nominal.iter().zip(&rows) {
        assert!((a[Metric::RollCamber] - b[Metric::RollCamber]).abs() <= SAME_VALUE_TOL);
        assert!((a[Metric::ArbRollTwist] - b[Metric::ArbRollTwist]).abs() <= SAME_VALUE_TOL);
    }
}

/// A study's axle measures (Ackermann, the turning circle) on an axle of
/// two given corners: this corner at rack travel +|s|, the other at its
/// own rack travel, held as given. The values are `hpopt sweep`'s axle
/// table's (the hand calculation of `an_asymmetric_other_corner_gives_the_hand_calculation`),
/// and the exact gradients (this corner moving alone) match central
/// differences of the study.
#[test]
fn a_given_axles_ackermann_and_turning_circle_in_a_study() {
    use hpopt::optimise::problem::Problem;
    let dir = tempfile::tempdir().expect("temp dir");
    let d = dir.path();
    let p = axle(d, &asymmetric_right());
    let f = load_geometry(&p).expect("loads");
    let other = &f.other.as_ref().expect("other").geometry;
    let study = common::study_on(
        d,
        "ack",
        p.to_str().expect("utf-8"),
        "[objective]\nmetric = \"camber\"\nmeasure = \"rms\"\n\
         [[variables]]\npoint = \"tie_rod_rack.y\"\nbounds = [-5.0, 5.0]\n\
         [[variables]]\npoint = \"tie_rod_upright.x\"\nbounds = [-5.0, 5.0]\n\
         [[variables]]\npoint = \"wheel_centre.y\"\nbounds = [-5.0, 5.0]\n\
         [[constraints]]\nmetric = \"ackermann\"\nrack = 20.0\nmin = -500.0\n\
         [[constraints]]\nmetric = \"ackermann_error\"\nrack = 20.0\nmax = 50.0\n\
         [[constraints]]\nmetric = \"turning_circle\"\nrack = 20.0\nmax = 1e6\n",
    );
    let sf = hpopt::config::load_study(&study).expect("a given axle's study loads");
    let problem = hpopt::optimise::StudyProblem::new(&sf.study).expect("assembles");
    let x0: Vec<f64> = sf.study.variables.iter().map(|v| v.baseline).collect();
    let e0 = problem.evaluate(&x0).expect("evaluates");
    let row =
        hpopt::optimise::axle::axle_at_full_rack(&f.geometry, Some(other), 20.0).expect("solves");
    assert_eq!(row.rack_mm, 20.0);
    for (k, v) in [
        row.ackermann_pct,
        row.ackermann_error_deg,
        row.turning_circle_mm,
    ]
    .iter()
    .enumerate()
    {
        let e = e0.constraints[k].value;
        assert!(
            (e - v).abs() <= LENGTH_TOL_MM * v.abs().max(1.0),
            "{k}: study {e}, table {v}"
        );
    }
    // The table's row at +20 mm (hpopt sweep over ±30 mm in 1 mm steps).
    run(d, &["sweep", p.to_str().expect("utf-8"), "--out", "s"]);
    let (h, rows) = csv(&d.join("s/axle_steer.csv"));
    let r = rows
        .iter()
        .find(|r| r[h.iter().position(|c| c == "rack_mm").expect("rack")] == 20.0)
        .expect("a row at 20 mm");
    let col = |n: &str| {
        r[h.iter()
            .position(|c| c == n)
            .unwrap_or_else(|| panic!("{n}"))]
    };
    assert!((col("ackermann_pct") - row.ackermann_pct).abs() <= HAND_TOL * 100.0);
    assert!((col("turning_circle_mm") - row.turning_circle_mm).abs() <= HAND_TOL * 1e5);
    // Not the mirror's.
    let mirror = hpopt::optimise::axle::axle_at_full_rack(&f.geometry, None, 20.0).expect("solves");
    assert!((mirror.ackermann_pct - row.ackermann_pct).abs() > DIFFERS);
    let h = 1e-4;
    for i in 0..x0.len() {
        let at = |dx: f64| {
            let mut x = x0.clone();
            x[i] += dx;
            problem.evaluate(&x).expect("evaluates")
        };
        let (a, b) = (at(h), at(-h));
        for k in 0..3 {
            let fd = (a.constraints[k].value - b.constraints[k].value) / (2.0 * h);
            let exact = e0.constraints[k].gradient[i];
            assert!(
                (exact - fd).abs() <= STUDY_FD_TOL * fd.abs().max(1.0),
                "constraint {k}, variable {i}: exact {exact}, differences {fd}"
            );
        }
    }
}

/// `hpopt kc` on a geometry that gives its axle's other corner says what
/// its model does with it (this corner, the other its mirror image, in the
/// roll rate, the bar and the heave spring), and its numbers are the
/// plain corner's.
#[test]
fn hpopt_kc_names_what_it_does_with_a_given_other_corner() {
    let dir = tempfile::tempdir().expect("temp dir");
    let d = dir.path();
    axle(d, &asymmetric_right());
    let kc = common::text("fsae_arb_kc.toml").replace(
        "geometry = \"fsae_front_arb.toml\"",
        "geometry = \"left.toml\"",
    );
    assert!(kc.contains("left.toml"));
    std::fs::write(d.join("kc.toml"), kc).expect("written");
    run(d, &["kc", "kc.toml", "--out", "k"]);
    let j = common::read_json(&d.join("k/summary.json"));
    let note = j["axle"].as_str().expect("an axle note");
    assert!(
        note.contains("right.toml") && note.contains("mirror image"),
        "{note}"
    );
    let md = std::fs::read_to_string(d.join("k/summary.md")).expect("summary.md");
    assert!(
        md.contains("Axle: the geometry gives its axle's other corner"),
        "{md}"
    );
    let plain = common::read_json(&common::repo().join("results/fsae_arb_kc/summary.json"));
    assert!(plain.get("axle").is_none());
    for k in ["compliances", "anti_roll_bar", "heave_spring"] {
        assert_eq!(j[k], plain[k], "{k}");
    }
}

/// The shipped axle of two given corners (configs/fsae_axle_right.toml,
/// the right corner as built on an axle with the drawn left one):
/// `hpopt roll` and `hpopt sweep` reproduce the committed results, and
/// the README's numbers are theirs.
#[test]
fn the_shipped_axle_reproduces_its_results_and_the_readme() {
    let dir = tempfile::tempdir().expect("temp dir");
    let d = dir.path();
    let cfg = common::config_path("fsae_axle_right.toml");
    let cfg = cfg.to_str().expect("utf-8");
    run(d, &["roll", cfg, "--out", "r"]);
    run(d, &["sweep", cfg, "--out", "s"]);
    let committed = common::repo().join("results");
    for (ours, theirs, file) in [
        ("r", "fsae_axle_right_roll", "roll.csv"),
        ("s", "fsae_axle_right_sweep", "sweep.csv"),
        ("s", "fsae_axle_right_sweep", "axle_steer.csv"),
    ] {
        let (ha, a) = csv(&d.join(ours).join(file));
        let (hb, b) = csv(&committed.join(theirs).join(file));
        assert_eq!(ha, hb, "{file}");
        assert_eq!(a.len(), b.len(), "{file}");
        for (x, y) in a.iter().zip(&b) {
            for (k, (u, v)) in x.iter().zip(y).enumerate() {
                assert!(
                    (u.is_nan() && v.is_nan()) || (u - v).abs() <= COMMITTED_TOL * v.abs().max(1.0),
                    "{file} {}: {u} now, {v} committed",
                    ha[k]
                );
            }
        }
    }
    let j = common::read_json(&d.join("r/summary.json"));
    let f = |k: &str| j[k].as_f64().unwrap_or_else(|| panic!("{k} in {j}"));
    // The README's figures, to the digits it prints.
    for (k, readme, tol) in [
        ("roll_camber_deg_per_deg", 0.44847, 5e-6),
        ("other_roll_camber_deg_per_deg", 0.42932, 5e-6),
        ("roll_steer_deg_per_deg", -0.18957, 5e-6),
        ("roll_centre_height_design_mm", 24.86, 5e-3),
    ] {
        assert!(
            (f(k) - readme).abs() <= tol,
            "{k}: {} against the README's {readme}",
            f(k)
        );
    }
    let range = j["roll_centre_y_range_mm"].as_array().expect("range");
    assert!((range[0].as_f64().expect("n") + 272.0).abs() <= 0.5);
    assert!((range[1].as_f64().expect("n") - 394.0).abs() <= 0.5);
    let (h, rows) = csv(&d.join("s/sweep.csv"));
    let design = rows
        .iter()
        .find(|r| r[0] == 0.0)
        .expect("travel 0 is the first column's 0");
    let col = |n: &str| {
        design[h
            .iter()
            .position(|c| c == n)
            .unwrap_or_else(|| panic!("{n}"))]
    };
    assert!((col("arb_roll_stiffness_nm_per_deg") - 140.04).abs() <= 5e-3);
    assert!((col("arb_roll_share_pct") - 31.34).abs() <= 5e-3);
    let s = common::read_json(&d.join("s/summary.json"));
    assert!(
        s["other_corner"]
            .as_str()
            .expect("named")
            .contains("front left"),
        "{s}"
    );
}
