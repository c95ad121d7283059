//! The OptimumG Formula Student front corner (`configs/fsae_front.toml`):
//! its points are the public data's; its pullrod and rocker are checked
//! against an independent solve of the rocker alone, its coil-over ratios
//! against differences and secants of the coil-over length, its pushrod
//! angle against the data's coordinates; and a rocker the file gets wrong
//! is refused by name.

mod common;

use hpopt::geometry::Geometry;
use hpopt::kinematics::SweepSpec;
use hpopt::metrics::Metric;
use nalgebra::{Rotation3, Unit, Vector3};
use std::collections::BTreeMap;

/// The solve's contract, mm.
const CONSTRAINT_TOL_MM: f64 = 1e-9;
/// Angles from two solves that each hold their constraints to 1e-10 mm on
/// levers of ~50 mm agree to ~1e-10 rad.
const ANGLE_TOL_DEG: f64 = 1e-7;
/// Ratios from lengths held to 1e-10 mm.
const RATIO_REL_TOL: f64 = 1e-8;
/// The config's axis point is the data's pivot + 100 mm along its axis:
/// exact to the rounding of 200 mm coordinates.
const DATA_TOL_MM: f64 = 1e-12;
/// A static angle from the data's spin axis, to the solve's rounding.
const STATIC_TOL_DEG: f64 = 1e-9;
/// The coil-over's length from the independently turned rocker.
const LENGTH_TOL_MM: f64 = 1e-8;
/// The wheel rate is the product rate × IR², to rounding.
const PRODUCT_REL_TOL: f64 = 1e-12;
/// Committed figures, to their printed digits.
const PRINTED_ANGLE_DEG: f64 = 1e-4;
const PRINTED_RATIO: f64 = 1e-6;
/// Fourth-order central differences of the coil-over length at 0.5 mm steps
/// (the length's fifth derivative is ~1e-9 /mm⁴ here).
const DIFF_REL_TOL: f64 = 1e-7;

/// The data file's points, by name (ISO 8855, mm).
fn data() -> BTreeMap<String, Vector3<f64>> {
    let path = common::repo().join("../shared/data/fsae_front.csv");
    let text = std::fs::read_to_string(&path)
        .unwrap_or_else(|e| panic!("{} readable: {e}", path.display()));
    let mut out = BTreeMap::new();
    for line in text.lines() {
        if line.starts_with('#') || line.starts_with("frame") || line.starts_with("name") {
            continue;
        }
        let f: Vec<&str> = line.split(',').collect();
        let v = |i: usize| f[i].trim().parse::<f64>().expect("a number");
        out.insert(f[0].to_string(), Vector3::new(v(1), v(2), v(3)));
    }
    out
}

/// The rocker axis the data gives (a direction through rocker_pivot).
fn data_axis() -> Vector3<f64> {
    Vector3::new(0.0, -0.6155664078083067, 0.7880850192574258)
}

fn geometry() -> Geometry {
    common::load("fsae_front.toml").geometry
}

#[test]
fn the_config_holds_the_public_data_unchanged() {
    let g = geometry();
    let d = data();
    // The file's two copies of each ball joint are one point here.
    let alias = |n: &str| match n {
        "lower_front_upright" | "lower_rear_upright" => "lower_upright".to_string(),
        "upper_front_upright" | "upper_rear_upright" => "upper_upright".to_string(),
        other => other.to_string(),
    };
    for (name, p) in &d {
        let id = g
            .point_id(&alias(name))
            .unwrap_or_else(|| panic!("{name} is in the config"));
        assert_eq!(g.point(id), *p, "{name}");
    }
    let pivot = d["rocker_pivot"];
    let axis_point = g.point(g.point_id("rocker_axis").expect("rocker_axis"));
    assert!((axis_point - (pivot + data_axis() * 100.0)).norm() < DATA_TOL_MM);
    // Static camber −2° from the data's spin axis, toe 0 at design.
    let rows = [common::at(&g, 0.0)];
    assert!(
        (rows[0][Metric::Camber] + 2.0).abs() < STATIC_TOL_DEG,
        "{}",
        rows[0][Metric::Camber]
    );
    assert!(rows[0][Metric::Toe].abs() < STATIC_TOL_DEG);
    // A zero-diameter tyre: the contact point is the wheel centre.
    assert_eq!(rows[0][Metric::ContactPointZ], 0.0);
    assert!(!Metric::CamberEq13.available(&g));
}

/// The rocker alone, solved independently: the angle θ about the data's
/// axis through the pivot at which the pullrod, from where the knuckle
/// carries its wheel end, has its design length (bisection on θ).
fn rocker_angle(d: &BTreeMap<String, Vector3<f64>>, wheel_end: &Vector3<f64>) -> f64 {
    let pivot = d["rocker_pivot"];
    let q0 = d["pushrod_rocker"] - pivot;
    let length = (d["pushrod_rocker"] - d["pushrod_upright"]).norm();
    let axis = Unit::new_normalize(data_axis());
    let f =
        |t: f64| (pivot + Rotation3::from_axis_angle(&axis, t) * q0 - wheel_end).norm() - length;
    common::bisect(f, -0.6, 0.6)
}

#[test]
fn the_rocker_and_the_coil_over_agree_with_an_independent_solve_of_the_rocker() {
    let g = geometry();
    let d = data();
    let spec = SweepSpec {
        min: -30.0,
        max: 30.0,
        steps: 61,
    };
    let (ws, rows) = common::sweep(&g, &spec);
    let rod = &g.pushrods()[0];
    let axis = Unit::new_normalize(data_axis());
    let mut last = f64::NEG_INFINITY;
    for (st, row) in ws.states.iter().zip(&rows) {
        assert!(st.constraint_error(&g) <= CONSTRAINT_TOL_MM);
        let wheel_end = st.placement(&g).point(rod.outer);
        let theta = rocker_angle(&d, &wheel_end);
        // The data's axis is the config's (points[0] → points[1]); bump
        // turns this rocker the negative way about it, so hpopt's angle
        // (+ in bump) is −θ.
        assert!(
            (row[Metric::RockerAngle] - (-theta.to_degrees())).abs() < ANGLE_TOL_DEG,
            "at {:+} mm: {} against {}",
            st.travel,
            row[Metric::RockerAngle],
            -theta.to_degrees()
        );
        assert!(row[Metric::RockerAngle] > last, "+ in bump, monotone");
        last = row[Metric::RockerAngle];
        // The coil-over from the independently turned rocker.
        let pivot = d["rocker_pivot"];
        let s = pivot + Rotation3::from_axis_angle(&axis, theta) * (d["rocker_spring"] - pivot);
        let length = (s - d["spring_chassis"]).norm();
        assert!(
            (row[Metric::SpringLength] - length).abs() < LENGTH_TOL_MM,
            "{length}"
        );
    }
    // Design values (committed in results/fsae_front_sweep/): the rocker
    // turns 14.70° in 30 mm of bump.
    assert!((rows[60][Metric::RockerAngle] - 14.7028).abs() < PRINTED_ANGLE_DEG);
}

#[test]
fn motion_and_installation_ratios_are_the_derivative_and_the_secant_of_the_coil_over_length() {
    let g = geometry();
    let h = 0.5;
    let spec = SweepSpec {
        min: -30.0,
        max: 30.0,
        steps: 121,
    };
    let (_, rows) = common::sweep(&g, &spec);
    let l0 = rows[60][Metric::SpringLength];
    assert_eq!(rows[60][Metric::Travel], 0.0);
    for j in 2..rows.len() - 2 {
        let r = &rows[j];
        let l = |k: usize| rows[k][Metric::SpringLength];
        let dl = (-l(j + 2) + 8.0 * l(j + 1) - 8.0 * l(j - 1) + l(j - 2)) / (12.0 * h);
        let ir = r[Metric::InstallationRatio];
        assert!(
            ((-dl) - ir).abs() <= DIFF_REL_TOL * ir,
            "IR at {:+}: {ir} against {}",
            r[Metric::Travel],
            -dl
        );
        assert_eq!(
            ir,
            r[Metric::MotionRatio],
            "the paper's motion ratio is the installation ratio"
        );
        let mr = r[Metric::MotionRatioInstantaneous];
        assert!((mr * ir - 1.0).abs() <= RATIO_REL_TOL);
        let t = r[Metric::Travel];
        let secant = r[Metric::MotionRatioSecant];
        if t == 0.0 {
            assert_eq!(secant, mr, "the secant's limit at design");
        } else {
            let want = t / (l0 - r[Metric::SpringLength]);
            assert!(
                (secant - want).abs() <= RATIO_REL_TOL * want,
                "{secant} {want}"
            );
        }
        // Wheel rate = 52.5 N/mm × IR².
        assert!(
            (r[Metric::WheelRate] - 52.5 * ir * ir).abs() <= PRODUCT_REL_TOL * r[Metric::WheelRate]
        );
    }
    // The rocker gives a rising motion ratio (falling wheel rate) in bump.
    assert!(
        rows[120][Metric::MotionRatioInstantaneous] > rows[0][Metric::MotionRatioInstantaneous]
    );
    assert!((rows[60][Metric::MotionRatioInstantaneous] - 1.283307).abs() < PRINTED_RATIO);
}

#[test]
fn the_pullrod_angle_at_design_is_that_of_the_data_to_the_upper_wishbone() {
    let g = geometry();
    let d = data();
    // The pullrod's wheel end is on the upright, nearest the upper ball joint.
    let rod = &g.pushrods()[0];
    assert_eq!(g.arms()[rod.arm.expect("an arm")].name, "upper wishbone");
    let n = (d["upper_rear_chassis"] - d["upper_front_chassis"])
        .cross(&(d["upper_front_upright"] - d["upper_front_chassis"]));
    let n = if n.z < 0.0 { -n } else { n };
    let r = d["pushrod_rocker"] - d["pushrod_upright"];
    let want = (r.dot(&n) / (r.norm() * n.norm())).asin().to_degrees();
    let rows = [common::at(&g, 0.0)];
    assert!(
        (rows[0][Metric::PushrodArmAngle] - want).abs() < STATIC_TOL_DEG,
        "{want}"
    );
    assert!(
        want < -19.0 && want > -21.0,
        "a pullrod: its rocker end below the arm"
    );
}

#[test]
fn the_rocker_layout_survives_writing_and_reading_its_file() {
    let f = common::load("fsae_front.toml");
    let back = common::round_trip(&f, &["[[rockers]]", "[[pushrods]]"]);
    let spec = f.sweep;
    let (_, a) = common::sweep(&f.geometry, &spec);
    let (_, b) = common::sweep(&back.geometry, &spec);
    for (x, y) in a.iter().zip(&b) {
        for m in Metric::available_for(&f.geometry) {
            assert!(
                x[m] == y[m] || x[m].is_nan() && y[m].is_nan(),
                "{}",
                m.header()
            );
        }
    }
}

#[test]
fn a_rocker_the_file_gets_wrong_is_refused_by_name() {
    let cases: [(&str, &str, &[&str]); 6] = [
        (
            "outer = \"pushrod_upright\"",
            "outer = \"lower_front_chassis\"",
            &["pushrods[0].outer", "lower_front_chassis", "knuckle point or a point of an arm"],
        ),
        (
            "rocker = \"pushrod_rocker\"",
            "rocker = \"lower_upright\"",
            &["pushrods[0].rocker", "lower_upright", "[[rockers]]"],
        ),
        (
            "[[pushrods]]\nname = \"pullrod\"\nouter = \"pushrod_upright\"\nrocker = \"pushrod_rocker\"\n",
            "",
            &["rocker \"rocker\"", "0 pushrod"],
        ),
        (
            "axis = [\"rocker_pivot\", \"rocker_axis\"]",
            "axis = [\"rocker_pivot\", \"rocker_pivot\"]",
            &["rockers[0].axis", "coincide"],
        ),
        (
            "radius = 0.0 ",
            "radius = 10.0 ",
            &["wheel.radius", "10.0", "or 0"],
        ),
        (
            "points = [\"pushrod_rocker\", \"rocker_spring\"]",
            "points = [\"pushrod_rocker\", \"rocker_sprung\"]",
            &["rockers[0].points[1]", "rocker_sprung"],
        ),
    ];
    for (from, to, want) in cases {
        let text = common::edited_of("fsae_front.toml", from, to);
        let err = common::parse(&text).expect_err(to).to_string();
        for w in want {
            assert!(err.contains(w), "{to}: `{err}` lacks `{w}`");
        }
    }
}

#[test]
fn a_coil_over_at_its_dead_point_is_reported_not_divided_by() {
    // The coil-over's body end moved square to its rocker end's path: the
    // coil-over stops at design and reverses through it.
    let text = common::edited_of(
        "fsae_front.toml",
        "spring_chassis = [-222.0, 141.0, 65.52]",
        "spring_chassis = [-55.5, 43.53, 198.84]",
    );
    let f = common::parse(&text).expect("a valid corner");
    let r = hpopt::analysis::sweep::sweep(&f, &Default::default()).expect("sweeps");
    let rev = &r.summary.coil_over_reversals;
    assert_eq!(rev.len(), 1, "{rev:?}");
    assert!(
        rev[0][0] <= 0.0 && rev[0][1] >= 0.0 && rev[0][1] - rev[0][0] <= 1.0,
        "{rev:?}"
    );
    assert!(
        r.text().contains("the coil-over stops and reverses"),
        "{}",
        r.text()
    );
    // Either side of it the ratios have opposite signs and are finite.
    let ir: Vec<f64> = r
        .rows
        .iter()
        .map(|x| x[Metric::InstallationRatio])
        .collect();
    assert!(ir[0] * ir[60] < 0.0);
    for x in &r.rows {
        let mr = x[Metric::MotionRatioInstantaneous];
        assert!(mr.is_finite() || x[Metric::InstallationRatio] == 0.0);
    }
    // The shipped corner has none.
    let r = hpopt::analysis::sweep::sweep(&common::load("fsae_front.toml"), &Default::default())
        .expect("sweeps");
    assert!(r.summary.coil_over_reversals.is_empty());
}
